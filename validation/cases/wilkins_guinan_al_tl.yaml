title: "Wilkins & Guinan (1973) Taylor test, 6061-T6, 373 m/s: total-Lagrangian SPH (FORM 7, 8)"
description: |
  decks/taylor_bar_al_wilkins.yaml (18 000 particles, elastic-perfectly plastic Y = 290 MPa, 80 us) with
  CONTROL_SPH FORM 7 and 8 (default hourglass control HGTL 1), without and with a reference-configuration
  update (SPHRUN_CONTROL_SPH TLSTRN 0.3: a particle's |F - I| above 0.3 makes the current state the
  reference). Measured final length 16.50 mm and impact-face diameter 16.60 mm (validation-data.md
  section 5.1; suggested tolerances 3 % and 5 %). face_diameter_p99 and profile_error(_rms) as in the
  wilkins_guinan_al case. FORM 0 gives 13.48 mm and 21.96 mm (wilkins_guinan_al).
  CONTROL_TERMINATION DTMIN 0.1 stops a run (stop reason dtmin) whose step falls below a tenth of the first:
  the sign of a breakdown at the impact face, reported as such rather than run at a crawl.
runs:
  sph_form7: {deck: decks/taylor_bar_al_wilkins.yaml, set: ["CONTROL_SPH.FORM=7", "CONTROL_TERMINATION.DTMIN=0.1"]}
  sph_form8: {deck: decks/taylor_bar_al_wilkins.yaml, set: ["CONTROL_SPH.FORM=8", "CONTROL_TERMINATION.DTMIN=0.1"]}
  sph_form8_update: {deck: decks/taylor_bar_al_wilkins.yaml, set: ["CONTROL_SPH.FORM=8", "SPHRUN_CONTROL_SPH.TLSTRN=0.3",
                                                                   "CONTROL_TERMINATION.DTMIN=0.1"]}
  sph_form8_hg3: {deck: decks/taylor_bar_al_wilkins.yaml, set: ["CONTROL_SPH.FORM=8", "SPHRUN_CONTROL_SPH.HGTYP=3",
                                                                "CONTROL_TERMINATION.DTMIN=0.1"]}
reference_label: experiment (Wilkins & Guinan 1973)
reference_values: {final_length: 16.50, face_diameter: 16.60, face_diameter_p99: 16.60}
profile: al_wilkins_373
quantities: [final_length, face_diameter, face_diameter_p99, profile_error, profile_error_rms, energy_ratio]
tolerances: {final_length: 3, face_diameter: 5, face_diameter_p99: 5}
discussion: |
  Reading (this sphrun version, HGTL 1). FORM 8 runs to 80 us and gives a final length of 15.05 mm
  (-8.8 % against the measured 16.50 mm; FORM 0: 13.48 mm, -18 %) and a face diameter of 16.38 mm
  (-1.3 % against 16.60 mm, inside the 5 % tolerance; FORM 0: 21.96 mm, +32 %): the total-Lagrangian
  neighbourhoods keep the face particles from being squeezed out along the wall, which was FORM 0's
  failure here. The length stays short of the experiment, and the hourglass energy reaches 7.7 % of the
  initial energy (the energy ratio stays within 0.987-1.0): at plastic strains above 2 at the face
  the hourglass penalty at the default HGTL is large, and a penalty on E resists plastic flow (that it
  is the cause of the short bar is not established). FORM 7 (no correction) breaks down at 6.2 us:
  the spacing of a face pair collapses and the step falls below DTMIN. The reference update
  (TLSTRN 0.3) does not help: the run stops at 16.2 us (step below DTMIN). Part of the earlier stop
  (14.2 us) was the step's bookkeeping across updates, the product of each update's most compressed
  pair ratio, which falls with every update even where the spacing does not; the step now follows the
  new reference's nearest spacing (docs/formulations.md), and what stops the run is the face spacing
  itself, which falls steadily to a tenth of the initial by 16 us. A step on h_ref after each update
  (the new kernel is a sphere again) was tried and ran away (energy ratio 2.0 at 11 us). So the
  large-strain remedy the issue asks for still does not work at this speed.
  sph_form8_hg3 (SPHRUN_CONTROL_SPH HGTYP 3: the hourglass spring of the yielded pairs yields at their
  yield strain, which takes two thirds of FORM 7's rebound error away on the paper's bar at 200 m/s)
  stops at 17.5 us the same way: the stiffness of the default hourglass control is what keeps FORM 8's
  face pairs apart at 373 m/s (HGTYP 2, viscous, likewise stops at 17 us).
