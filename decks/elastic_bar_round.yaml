# Free round elastic bar striking a rigid wall at 1 m/s: verification of the particle approximations
# (CONTROL_SPH FORM) near free surfaces. Unlike decks/elastic_bar.yaml there are no symmetry planes:
# the bar has a free lateral surface, where the uncorrected kernel gradient of FORM 0 is deficient.
# Poisson's ratio is 0, so the bar is one-dimensional exactly (no lateral inertia, no Pochhammer
# dispersion) and its wave speed is c = sqrt(E/rho) = sqrt((K + 4G/3)/rho) = 5.104e6 mm/s:
# contact time 2L/c = 1.959e-5 s, rebound velocity = impact velocity.
# Cylinder R 5 mm, L 50 mm, pitch 1 mm (4000 particles, the Taylor-bar lattice), MAT_ELASTIC
# steel-like constants. Units: mm, s, tonne, N, MPa. The bar lies along +x from x = 0 (impact face on
# the wall) to x = 50.
# Viscosity: Q1 = Q2 = 0 (no Monaghan viscosity), the exact solution is inviscid and the 1 m/s wave
# (strain 2e-4) is linear; contact time = half-plateau-force definition of sphrun.post.metrics.contact.
# Contact time of every FORM: docs/formulations.md.
TITLE: free round elastic bar, nu = 0, 1 m/s onto a rigid wall
CONTROL_UNITS: {LENGTH: mm, TIME: sec, MASS: mtrc_ton, TEMP: k}   # reported as given; sphrun converts nothing
CONTROL_TERMINATION: {ENDTIM: 3.0e-5}
CONTROL_TIMESTEP: {TSSFAC: 0.9}
CONTROL_SPH: {NCBS: 1, FORM: 1}
CONTROL_BULK_VISCOSITY: {Q1: 0.0, Q2: 0.0}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC_TITLE: {TITLE: "steel (elastic, nu = 0)", MID: 1, RO: 7.87e-9, E: 2.05e5, PR: 0.0}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 5.0, L: 50.0, PITCH: 1.0}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -1000.0}
RIGIDWALL_PLANAR_ID: {ID: 1, TITLE: rigid wall x = 0, XH: 1.0}
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]
  - [tail, 50.0, 0.0, 0.0]
DATABASE_GLSTAT: {DT: 1.0e-7}
DATABASE_RWFORC: {DT: 1.0e-7}
DATABASE_NODOUT: {DT: 1.0e-7}
