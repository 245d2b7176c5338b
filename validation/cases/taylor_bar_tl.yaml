title: "Taylor bar, 1018 steel, 200 m/s: total-Lagrangian SPH (FORM 7, 8) against sphrun's FEM"
description: |
  The seed paper's case as in taylor_bar_forms (decks/taylor_bar.yaml, 4000 particles at 1 mm, 3 ms),
  with CONTROL_SPH FORM 7 (total Lagrangian) and FORM 8 (total Lagrangian with the reference
  correction), the default hourglass control (SPHRUN_CONTROL_SPH HGTL 1) and no reference update.
  Reference: the FEM run stored by taylor_bar_forms (validation/references/taylor_bar_forms_fem.json,
  decks/taylor_bar_fem.yaml, 2560 hexahedra). Targets of issue 14: UX within 2 %, VX within 5 %, final
  length within 1 %, face diameter within one particle spacing (1 mm, 8.3 % of the FEM's 12.07 mm).
runs:
  form7: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=7"]}
  form8: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=8"]}
reference: taylor_bar_forms_fem
quantities: [head_ux_max, head_vx_max, tail_ux_max, tail_vx_max, final_length, face_diameter]
paper: true
figure_time: 6.0e-5
tolerances: {head_ux_max: 2, tail_ux_max: 2, head_vx_max: 5, tail_vx_max: 5, final_length: 1, face_diameter: 8.3}
