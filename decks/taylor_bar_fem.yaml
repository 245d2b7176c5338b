# The seed paper's FEM reference model of the Taylor bar: 2993 nodes, 2560 one-point hexahedra
# (1.250 x 1.077 x 1.077 mm), the same material, wall and initial velocity as taylor_bar.yaml.
# Butterfly mesh: core square 4 x 4 elements of side 4 x 1.077 mm, 3 rings, 40 layers.
# Run by sphrun's FEM engine (sphrun.fem, docs/fem.md): one-point hexahedra, IHQ 1 viscous hourglass
# control, bulk viscosity, the same MAT_003, wall and writers as the SPH deck.
# Mesh convergence study (docs/fem.md): --set SPHRUN_SOLID_CYLINDER.NCORE=2/4/8 MRING=2/3/6 KLAYER=20/40/80.
TITLE: Taylor bar, 1018 steel, 200 m/s, FEM 2560 hexahedra (Nastasescu & Gavrila 2011)
INCLUDE: [materials/steel_1018.k]
CONTROL_UNITS: {LENGTH: mm, TIME: sec, MASS: mtrc_ton, TEMP: k}   # reported as given; sphrun converts nothing
CONTROL_TERMINATION: {ENDTIM: 3.0e-3}
CONTROL_TIMESTEP: {TSSFAC: 0.9}
CONTROL_BULK_VISCOSITY: {Q1: 1.5, Q2: 0.06}
CONTROL_HOURGLASS: {IHQ: 1, QH: 0.1}
CONTROL_ENERGY: {HGEN: 2}
SECTION_SOLID: {SECID: 1, ELFORM: 1}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1}
SPHRUN_SOLID_CYLINDER:
  {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 5.0, L: 50.0,
   NCORE: 4, MRING: 3, KLAYER: 40, CORE: 4.308}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -2.0e5}
RIGIDWALL_PLANAR_ID: {ID: 1, TITLE: rigid wall x = 0, XH: 1.0, FRIC: 0.0}
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]
  - [tail, 50.0, 0.0, 0.0]
DATABASE_GLSTAT: {DT: 1.0e-6}
DATABASE_MATSUM: {DT: 1.0e-6}
DATABASE_RWFORC: {DT: 1.0e-6}
DATABASE_NODOUT: {DT: 1.0e-6}
DATABASE_BINARY_D3PLOT: {DT: 2.0e-5}
