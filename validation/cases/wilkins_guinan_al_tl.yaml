title: "Wilkins & Guinan (1973) Taylor test, 6061-T6, 373 m/s: total-Lagrangian SPH (FORM 7, 8)"
description: |
  decks/taylor_bar_al_wilkins.yaml (18 000 particles, elastic-perfectly plastic Y = 290 MPa, 80 us) with
  CONTROL_SPH FORM 7 and 8 (default hourglass control HGTL 1), without and with a reference-configuration
  update (SPHRUN_CONTROL_SPH TLSTRN 0.3: a particle's |F - I| above 0.3 makes the current state the
  reference). Measured final length 16.50 mm and impact-face diameter 16.60 mm (validation-data.md
  section 5.1; suggested tolerances 3 % and 5 %). FORM 0 gives 13.48 mm and 21.96 mm (wilkins_guinan_al).
  CONTROL_TERMINATION DTMIN 0.1 stops a run (stop reason dtmin) whose step falls below a tenth of the first:
  the sign of a breakdown at the impact face, reported as such rather than run at a crawl.
runs:
  sph_form7: {deck: decks/taylor_bar_al_wilkins.yaml, set: ["CONTROL_SPH.FORM=7", "CONTROL_TERMINATION.DTMIN=0.1"]}
  sph_form8: {deck: decks/taylor_bar_al_wilkins.yaml, set: ["CONTROL_SPH.FORM=8", "CONTROL_TERMINATION.DTMIN=0.1"]}
  sph_form8_update: {deck: decks/taylor_bar_al_wilkins.yaml, set: ["CONTROL_SPH.FORM=8", "SPHRUN_CONTROL_SPH.TLSTRN=0.3",
                                                                   "CONTROL_TERMINATION.DTMIN=0.1"]}
reference_label: experiment (Wilkins & Guinan 1973)
reference_values: {final_length: 16.50, face_diameter: 16.60}
quantities: [final_length, face_diameter, energy_ratio]
tolerances: {final_length: 3, face_diameter: 5}
