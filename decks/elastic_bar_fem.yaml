# Elastic cylinder striking a rigid wall at 1 m/s, FEM (one-point hexahedra): the exact-solution
# verification case of the FEM reference engine (validation-data.md section 2).
# The paper's bar and cross-section (R 5 mm, L 50 mm, butterfly mesh: 4 x 4 core of side 4.308 mm,
# 3 rings) with 100 layers of 0.5 mm, and an elastic steel of Poisson's ratio 0: then K + 4G/3 = E,
# the bar speed equals the plane-wave speed, a uniaxial stress state has no lateral strain and 1D
# wave theory is exact for the 3D bar:
#   c = sqrt(E/rho) = 5.1038e6 mm/s, contact time 2L/c = 1.9593e-5 s, wall force A rho c v = 3155 N,
#   rebound velocity = impact velocity (+1000 mm/s), maximum shortening v L/c = 9.80e-3 mm.
# Why 0.5 mm layers: the element step is set by the smallest l_e = V / largest face (about 0.5 mm
# here), so the axial Courant number c dt / dx is 0.9 and the lumped-mass central difference is
# nearly dispersion-free along the bar. With the paper's 1.25 mm layers (KLAYER 40) the axial Courant
# number is 0.46, the wave trains ring, and the rebound is 0.976 v (contact time -0.2 %).
# Bulk viscosity is off: it is an artificial dissipation the exact solution does not have; with the
# LS-DYNA defaults Q1 1.5, Q2 0.06 the rebound is 0.974 v (KLAYER 100) and 0.965 v (KLAYER 40).
# Units: mm, s, tonne, N, MPa. Impact face on the wall plane x = 0 at t = 0 (no gap).
TITLE: elastic cylinder (nu = 0), 1 m/s onto a rigid wall, FEM 6400 hexahedra
CONTROL_UNITS: {LENGTH: mm, TIME: sec, MASS: mtrc_ton, TEMP: k}   # reported as given; sphrun converts nothing
CONTROL_TERMINATION: {ENDTIM: 3.0e-5}
CONTROL_TIMESTEP: {TSSFAC: 0.9}
CONTROL_BULK_VISCOSITY: {Q1: 0.0, Q2: 0.0}
CONTROL_HOURGLASS: {IHQ: 1, QH: 0.1}
SECTION_SOLID: {SECID: 1, ELFORM: 1}
MAT_ELASTIC_TITLE: {TITLE: "steel (elastic, nu = 0)", MID: 1, RO: 7.87e-9, E: 2.05e5, PR: 0.0}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1}
SPHRUN_SOLID_CYLINDER:
  {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 5.0, L: 50.0,
   NCORE: 4, MRING: 3, KLAYER: 100, CORE: 4.308}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -1000.0}
RIGIDWALL_PLANAR_ID: {ID: 1, TITLE: rigid wall x = 0, XH: 1.0}
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]
  - [tail, 50.0, 0.0, 0.0]
DATABASE_GLSTAT: {DT: 1.0e-7}
DATABASE_MATSUM: {DT: 1.0e-7}
DATABASE_RWFORC: {DT: 1.0e-7}
DATABASE_NODOUT: {DT: 1.0e-7}
