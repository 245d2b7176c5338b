# Elastic square bar striking a rigid wall at 1 m/s: the exact-solution verification case.
# Symmetry planes on the four side faces make the response one-dimensional (uniaxial strain), so the
# wave speed is the plane-wave speed c = sqrt((K + 4G/3)/rho) = 5.84e6 mm/s for these constants:
# contact time 2L/c = 1.712e-5 s, rebound velocity = impact velocity (validation-data.md section 2).
# Units: mm, s, tonne, N, MPa. Bar 4 x 4 x 50 mm along +x, impact face on the wall at x = 0, pitch
# 0.5 mm (100 particles along the bar; the cross-section size does not matter with the four symmetry
# planes). At 1 mm pitch FORM 0 gives a rebound of 0.965 v; at 0.5 mm 0.979 v (see docs/verification.md).
TITLE: elastic square bar, 1 m/s onto a rigid wall, symmetry planes on the side faces
CONTROL_UNITS: {LENGTH: mm, TIME: sec, MASS: mtrc_ton, TEMP: k}   # reported as given; sphrun converts nothing
CONTROL_TERMINATION: {ENDTIM: 3.0e-5}
CONTROL_TIMESTEP: {TSSFAC: 0.9}
CONTROL_SPH: {NCBS: 1, FORM: 0}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC_TITLE: {TITLE: steel (elastic), MID: 1, RO: 7.87e-9, E: 2.05e5, PR: 0.29}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1}
DEFINE_SPH_MESH_BOX:
  {XMIN: 0.0, YMIN: -2.0, ZMIN: -2.0, XLEN: 50.0, YLEN: 4.0, ZLEN: 4.0, IPID: 1, NX: 100, NY: 8, NZ: 8}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -1000.0}
RIGIDWALL_PLANAR_ID: {ID: 1, TITLE: rigid wall x = 0, XH: 1.0}
BOUNDARY_SPH_SYMMETRY_PLANE:                # VT on the plane, VH into the body
  - [0.0, -2.0, 0.0, 0.0, -1.0, 0.0]
  - [0.0, 2.0, 0.0, 0.0, 1.0, 0.0]
  - [0.0, 0.0, -2.0, 0.0, 0.0, -1.0]
  - [0.0, 0.0, 2.0, 0.0, 0.0, 1.0]
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]
  - [tail, 50.0, 0.0, 0.0]
DATABASE_GLSTAT: {DT: 1.0e-7}
DATABASE_RWFORC: {DT: 1.0e-7}
DATABASE_NODOUT: {DT: 1.0e-7}
