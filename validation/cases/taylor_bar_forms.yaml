title: "Taylor bar, 1018 steel, 200 m/s: SPH FORMs against sphrun's FEM (paper Tables 1-2 analogues)"
description: |
  The seed paper's case (decks/taylor_bar.yaml, 4000 particles at 1 mm; decks/taylor_bar_fem.yaml,
  2993 nodes / 2560 hexahedra), 3 ms. UX_max = max |x-displacement| of the history point over the
  run, VX_max = max x-velocity (rebound). The paper's material constants are unknown; sphrun uses
  decks/materials/steel_1018.k, so the paper rows are for trends (sign and ranking), not values.
runs:
  fem: {deck: decks/taylor_bar_fem.yaml}
  form0: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=0"]}
  form1: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=1"]}
  form2: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=2"]}
  form3: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=3"]}
  form5: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=5"]}
  form6: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=6"]}
reference: fem
quantities: [head_ux_max, head_vx_max, tail_ux_max, tail_vx_max, final_length, face_diameter]
paper: true
figure_time: 6.0e-5
tolerances: {head_ux_max: 5, tail_ux_max: 5, head_vx_max: 10, tail_vx_max: 10}
discussion: |
  Reading (runs of this sphrun version, 2 cores, every run with field output). Against sphrun's own FEM,
  FORM 0 reproduces the sign of all four of the paper's Table 1 errors (paper +0.2 / +2.8 / -0.6 /
  -6.4 %, sphrun +0.05 / +6.4 / -1.2 / -6.6 %). FORM 2 is within 0.7 % of FORM 0 on every entry, as
  in the paper. The renormalised forms (1, 3, 6) bring both velocities within 1 % of the FEM, but
  they raise the displacements (+0.9 to +1.7 %), where the paper has them lowest: that trend is not
  reproduced. FORM 5 (sphrun's interpretation of the unpublished fluid form) is not identical to
  FORM 2 here (head VX +8.8 % against +6.6 %), unlike the paper where the two agree to 0.05 %.
  Absolute values differ from the paper by about 17 % in UX and 10-20 % in VX: the paper's
  material constants are unknown (decks/materials/steel_1018.k documents sphrun's choice), and UX_max
  at 3 ms is dominated by the flight of the rebounded bar. The SPH impact face spreads more than the
  FEM face (14.4 against 12.1 mm): a few particles at the rim of the face are squeezed out along the
  frictionless wall (visible in the deformed-shape figure), a weakness of the uncorrected forms (0, 2,
  5) near a wall with free surfaces. The renormalised forms (1, 3, 6) do not show it: face diameter
  12.3 mm (+2.2 %) and final length 45.82 mm (+0.35 %) against the FEM's 12.07 and 45.66 mm, while
  FORM 0, 2 and 5 end 1.3 % short with a face 19 % too wide.
