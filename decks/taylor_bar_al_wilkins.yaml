# Wilkins & Guinan (1973) Taylor test: 6061-T6 aluminium, 373 m/s onto a rigid anvil
# (J. Appl. Phys. 44, 1200; validation-data.md section 5.1). Measured: final length 16.50 mm,
# impact-face diameter 16.60 mm (L0 23.47 mm, D0 7.62 mm).
# Material as commonly modelled (validation-data 5.1): elastic-perfectly plastic, E 70 GPa, nu 0.3,
# Y 0.29 GPa (MAT_003 with ETAN = 0, no rate effects). Units mm, s, tonne, N, MPa.
# Pitch L0/60 = 0.39117 mm (60 layers, about 9.7 particles per radius).
TITLE: Wilkins-Guinan Taylor test, 6061-T6 aluminium, 373 m/s
CONTROL_UNITS: {LENGTH: mm, TIME: sec, MASS: mtrc_ton, TEMP: k}   # reported as given; sphrun converts nothing
CONTROL_TERMINATION: {ENDTIM: 8.0e-5}
CONTROL_SPH: {FORM: 0}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_PLASTIC_KINEMATIC_TITLE:
  {TITLE: 6061-T6 aluminium (elastic-perfectly plastic), MID: 1, RO: 2.7e-9, E: 7.0e4, PR: 0.3, SIGY: 290.0,
   ETAN: 0.0, BETA: 1.0}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, AX: 1.0, R: 3.81, L: 23.47, PITCH: 0.39116666666666666}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -3.73e5}
RIGIDWALL_PLANAR_ID: {ID: 1, TITLE: anvil x = 0, XH: 1.0}
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]
  - [tail, 23.47, 0.0, 0.0]
DATABASE_GLSTAT: {DT: 1.0e-6}
DATABASE_RWFORC: {DT: 1.0e-6}
DATABASE_NODOUT: {DT: 1.0e-6}
DATABASE_BINARY_D3PLOT: {DT: 1.0e-5}
