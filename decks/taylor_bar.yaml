# The seed paper's Taylor bar (Nastasescu & Gavrila 2011, section 6), SPH model.
# 1018 steel cylinder R 5 mm, L 50 mm, 200 m/s onto a rigid wall; 4000 particles at 1 mm.
# Units: mm, s, tonne, N, MPa. The bar lies along +x from x = 0 (impact face, on the wall) to x = 50.
TITLE: Taylor bar, 1018 steel, 200 m/s, SPH 4000 particles (Nastasescu & Gavrila 2011)
INCLUDE: [materials/steel_1018.k]
CONTROL_UNITS: {LENGTH: mm, TIME: sec, MASS: mtrc_ton, TEMP: k}   # reported as given; sphrun converts nothing
CONTROL_TERMINATION: {ENDTIM: 3.0e-3}
CONTROL_TIMESTEP: {TSSFAC: 0.9}
CONTROL_SPH: {NCBS: 1, FORM: 0}            # LS-DYNA defaults; FORM is varied in the paper's Table 2
CONTROL_BULK_VISCOSITY: {Q1: 1.5, Q2: 0.06}
SECTION_SPH: {SECID: 1, CSLH: 1.2, HMIN: 0.2, HMAX: 2.0, SPHKERN: 0}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 5.0, L: 50.0, PITCH: 1.0}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -2.0e5}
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
  - [tail, 50.0, 0.0, 0.0]                  # on the axis at the free rear face
DATABASE_GLSTAT: {DT: 1.0e-6}
DATABASE_MATSUM: {DT: 1.0e-6}
DATABASE_RWFORC: {DT: 1.0e-6}
DATABASE_NODOUT: {DT: 1.0e-6}
DATABASE_BINARY_D3PLOT: {DT: 2.0e-5}        # a state falls at the paper's 6e-5 s
