# Copper Taylor bar with *MAT_JOHNSON_COOK, SPH (the open-code benchmark of validation-data.md section 4).
#
# Set-up and constants: validation-data.md section 4.1 [confirmed: SPHinXsys taylor_bar.h; Tesserae.jl
# taylor_impact.jl; FinEALE taylor_bar_expl_nl.m]: R0 3.2 mm, L0 32.4 mm, 227 m/s onto a rigid wall,
# E 117 GPa, nu 0.35, rho 8930 kg/m^3, yield stress 0.4 GPa, linear isotropic hardening 0.1 GPa, end time
# 80 us (Tesserae, FinEALE). The material (decks/materials/copper_jc.k) is that bilinear J2 law written
# as Johnson-Cook: A 400, B 100 MPa, N 1, no rate or thermal term, pressure from EOS_LINEAR_POLYNOMIAL
# with C1 = K = 130 GPa, no tensile cutoff.
# Differences from the benchmark codes: a rigid wall (SPHinXsys uses a deformable wall), the bar starts on
# the wall (SPHinXsys starts it 3.24 mm above), pitch 0.648 mm = L0/50 (SPHinXsys 0.64 mm = R0/5; the
# lattice needs a whole number of layers), 3800 particles.
#
# Expected result (validation-data.md sections 4.3 and 9): final length Lf within 21.0-23.0 mm
# (Lf/L0 0.65-0.71); inferred from the SPHinXsys observer about 22.5 mm, remembered FEM values
# 21.4-21.7 mm (unverified). Also: impact-face radius 6.6-7.6 mm, kinetic energy below 1 % of
# KE0 = 239.8 J at 80 us, no particle with effective plastic strain above 5.
# Measured when this deck was written (the solver driven through the new material API by a test shim):
# Lf = 20.82 mm (Lf/L0 0.643), KE 2.5 J at 80 us, max plastic strain 3.6; the same deck with the equivalent
# MAT_PLASTIC_KINEMATIC (SIGY 400, ETAN 99.91, BETA 1) gives Lf = 20.80 mm, so the 1 % shortfall against
# the range is the SPH model's (rigid frictionless wall, 0.648 mm pitch), not the material's.
# Units: mm, s, tonne, N, MPa. The bar lies along +x from x = 0 (impact face, on the wall) to x = 32.4.
TITLE: Taylor bar, copper (Johnson-Cook form of the bilinear benchmark), 227 m/s, SPH 3800 particles
INCLUDE: [materials/copper_jc.k]
CONTROL_UNITS: {LENGTH: mm, TIME: sec, MASS: mtrc_ton, TEMP: k}   # reported as given; sphrun converts nothing
CONTROL_TERMINATION: {ENDTIM: 8.0e-5}
CONTROL_TIMESTEP: {TSSFAC: 0.9}
CONTROL_SPH: {NCBS: 1, FORM: 0}
CONTROL_BULK_VISCOSITY: {Q1: 1.5, Q2: 0.06}
SECTION_SPH: {SECID: 1, CSLH: 1.2, HMIN: 0.2, HMAX: 2.0, SPHKERN: 0}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1, EOSID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 3.2, L: 32.4, PITCH: 0.648}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -2.27e5}   # 227 m/s towards the wall
RIGIDWALL_PLANAR_ID:
  ID: 1
  TITLE: rigid wall x = 0
  XT: 0.0
  YT: 0.0
  ZT: 0.0
  XH: 1.0                                   # normal +x, towards the bar
  FRIC: 0.0
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]                   # on the axis at the impact face
  - [tail, 32.4, 0.0, 0.0]                  # on the axis at the free rear face
DATABASE_GLSTAT: {DT: 1.0e-6}
DATABASE_MATSUM: {DT: 1.0e-6}
DATABASE_RWFORC: {DT: 1.0e-6}
DATABASE_NODOUT: {DT: 1.0e-6}
DATABASE_BINARY_D3PLOT: {DT: 1.0e-5}
