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
  +0.55 % and +1.04 % (target 2 %), VX_max +2.8 % and +1.6 % (5 %), final length 45.82 mm (+0.34 %, target
  1 %) and face diameter 12.25 mm (+0.18 mm, target one spacing, 1 mm). (Stored on 2026-12-16 it gave
  +0.80, +1.32, +4.0 and +2.5 %: since then the order of its pair sums changed by round-off (neighbour
  rows in search order, the force loop with the Riemann option), and in 21 600 cycles of a plastic impact
  that moves the peaks by up to 1.2 %, the length and face by less than 0.01 mm.) The energy ratio stays within
  0.9912-1.0 to 3 ms with the hourglass energy at 0.09 % of the initial energy. It matches the
  renormalised updated-Lagrangian FORM 1 on the shape (45.82 / 12.34 mm) and is closer to the FEM on the
  displacements. FORM 7 (no correction) keeps the final length (-0.9 %) and the face (+0.7 mm) but misses
  the history targets: head UX_max +15.7 %, head VX_max +30.6 %, tail UX_max +16.1 % (tail VX_max -2.5 %):
  the bar leaves the wall 16 % faster (rebound 19.87 m/s against the FEM's 17.14). The cause is the
  hourglass penalty: an elastic spring that does not yield, loaded where the face flows and unloaded at
  rebound (its energy, 1.25 % of the initial energy, exceeds the bar's whole rebound kinetic energy, 0.73 %;
  without it, HGTL 0, FORM 7 rebounds at 16.98 m/s). Neither form squeezes particles out along the
  wall (face 12.25 / 12.76 mm against FORM 0's 14.41 mm). FORM 7 needs 24 520 cycles and FORM 8 21 627
  (FORM 0: 16 299): the step follows the compressed spacing at the face.

  The _hg2 and _hg3 rows change only the hourglass force of the pairs that have yielded
  (SPHRUN_CONTROL_SPH HGTYP; docs/formulations.md). HGTYP 3, a spring that yields at the pair's yield
  strain, takes two thirds of FORM 7's error away (head and tail UX_max +5.0 % and +4.4 %, rebound +5.3 %)
  without clumping, at a wider face (+8.7 %, just outside one spacing) and a length of -1.12 %; for
  FORM 8 it changes little (every target still met). HGTYP 2, a viscous force, brings FORM 7's
  displacements to -2.5 % and -4.1 % but lets its face particles clump (nearest-neighbour ratio 0.31,
  4.6 % of the particles clumped; the step halves, 52 148 cycles); FORM 8's head VX_max with HGTYP 2
  (+36 %) is the head particle's impact transient at 2 us, which the default run has too, between its
  1 us samples. At 373 m/s (wilkins_guinan_al_tl) HGTYP 2 and 3 stop FORM 8 at 17 us, where the
  default runs to the end, so the stiffness stays the default of both forms; FORM 7 meets neither the
  2 % displacement nor the 5 % velocity target with any of the three.
