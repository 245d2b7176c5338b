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
  form7_hg2: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=7", "SPHRUN_CONTROL_SPH.HGTYP=2"]}
  form7_hg3: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=7", "SPHRUN_CONTROL_SPH.HGTYP=3"]}
  form8_hg2: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=8", "SPHRUN_CONTROL_SPH.HGTYP=2"]}
  form8_hg3: {deck: decks/taylor_bar.yaml, set: ["CONTROL_SPH.FORM=8", "SPHRUN_CONTROL_SPH.HGTYP=3"]}
reference: taylor_bar_forms_fem
quantities: [head_ux_max, head_vx_max, tail_ux_max, tail_vx_max, final_length, face_diameter]
paper: true
figure_time: 6.0e-5
tolerances: {head_ux_max: 2, tail_ux_max: 2, head_vx_max: 5, tail_vx_max: 5, final_length: 1, face_diameter: 8.3}
discussion: |
  Reading (runs of this sphrun version on the 2-core machine, shared with other jobs, so the wall times
  measure the load). FORM 8 meets every target of issue 14 against sphrun's FEM: head and tail UX_max
  +0.8 % and +1.3 % (target 2 %), VX_max +4.0 % and +2.5 % (5 %), final length 45.82 mm (+0.34 %, target
  1 %) and face diameter 12.25 mm (+0.18 mm, target one spacing, 1 mm); the energy ratio stays within
  0.9912-1.0 to 3 ms with the hourglass energy at 0.09 % of the initial energy. It matches the
  renormalised updated-Lagrangian FORM 1 on the shape (45.82 / 12.34 mm) and is closer to the FEM on the
  displacements. FORM 7 (no correction) keeps the final length (-0.9 %) and the face (+0.7 mm) but misses
  the history targets: head UX_max +15.7 %, head VX_max +30.6 %, tail UX_max +16.1 % (tail VX_max -2.5 %):
  its uncorrected gradient is soft at the free surfaces, as FORM 0's, and the bar leaves the wall faster;
  its hourglass energy reaches 1.25 % of the initial energy. Neither form squeezes particles out along the
  wall (face 12.25 / 12.76 mm against FORM 0's 14.41 mm). FORM 7 needs 24 520 cycles and FORM 8 21 628
  (FORM 0: 16 299): the step follows the compressed spacing at the face.
