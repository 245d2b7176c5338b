title: "Elastic bar against a rigid wall (exact 1D solution)"
description: |
  decks/elastic_bar.yaml (4 x 4 x 50 mm, symmetry planes on the side faces: uniaxial strain),
  1 m/s, artificial viscosity off. Exact: contact 2L/c = 100 mm / 5842.5 m/s = 1.7116e-5 s,
  rebound velocity = 1000 mm/s, wall force A rho c v = 735.7 N (validation-data.md section 2).
runs:
  sph_form0: {deck: decks/elastic_bar.yaml, set: ["CONTROL_BULK_VISCOSITY.Q1=0", "CONTROL_BULK_VISCOSITY.Q2=0"],
              fields: false}
  sph_form7: {deck: decks/elastic_bar.yaml, set: ["CONTROL_BULK_VISCOSITY.Q1=0", "CONTROL_BULK_VISCOSITY.Q2=0",
                                                  "CONTROL_SPH.FORM=7"], fields: false}
  sph_form8: {deck: decks/elastic_bar.yaml, set: ["CONTROL_BULK_VISCOSITY.Q1=0", "CONTROL_BULK_VISCOSITY.Q2=0",
                                                  "CONTROL_SPH.FORM=8"], fields: false}
reference_label: exact 1D solution (plane-wave speed)
reference_values: {contact_duration: 1.7115940e-05, rebound_velocity: 1000.0, peak_wall_force: 735.66}
quantities: [contact_duration, rebound_velocity, peak_wall_force, energy_ratio]
tolerances: {contact_duration: 3, rebound_velocity: 3}
