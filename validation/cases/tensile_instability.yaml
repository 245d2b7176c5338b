title: "SPH tensile instability (Swegle et al. 1995): elastic bar in uniaxial tension, FORM 0, cubic spline"
description: |
  Decks written by validation/cases/tensile_block.py (its docstring has the set-up): a 100 x 4 x 4 mm
  steel bar (elastic, 1600 particles, pitch 1 mm, h = 1.2 mm, FORM 0), symmetry planes at x = 0 and
  on the four side faces (uniaxial strain), free end at x = 100 mm, initial velocity
  v = (RATE x, 0, 0) by *INITIAL_VELOCITY_NODE, positions perturbed by +-1e-3 mm (seed 1995),
  30 us (< 2L/c = 34 us). Tension: RATE = +5e2/s, without and with the Gray et al. (2001) artificial
  stress (SPHRUN_CONTROL_SPH ASEPS 0.3, ASN 4); control: the same in compression, RATE = -5e2/s;
  and the tension at twice the rate (1e3/s) with artificial stress, the limit of the remedy. Metrics of the
  final state (sphrun.post.metrics, "clumping"): r = nearest-neighbour distance / initial spacing
  over all particles. The reference is the undisturbed lattice (r = 1 everywhere); a smooth tensile
  strain only increases r, so r well below 1 in tension is particle pairing.
runs:
  tension: {generate: [validation/cases/tensile_block.py, "--rate=5e2"]}
  tension_as: {generate: [validation/cases/tensile_block.py, "--rate=5e2", --aseps, "0.3", --asn, "4"]}
  compression: {generate: [validation/cases/tensile_block.py, "--rate=-5e2"]}
  tension_1e3_as: {generate: [validation/cases/tensile_block.py, "--rate=1e3", --aseps, "0.3", --asn, "4"]}
  tension_form7: {generate: [validation/cases/tensile_block.py, "--rate=5e2", --form, "7"]}
  tension_form8: {generate: [validation/cases/tensile_block.py, "--rate=5e2", --form, "8"]}
reference_label: undisturbed lattice (r = 1)
reference_values: {nn_min: 1.0, nn_p01: 1.0, nn_mean: 1.0}
quantities: [nn_min, nn_p01, nn_mean, nn_cov, paired_fraction, clumped_fraction, energy_ratio]
discussion: |
  Without artificial stress the tension run pairs: from about 12 us (axial stress about 1.7 GPa)
  neighbouring layers near the symmetry plane close to about 0.8 mm (the cubic spline's inflection,
  q = 2/3 at h = 1.2 mm) and open to about 1.25 mm, the 2-dx mode of Swegle's analysis, and the
  interior stress is relieved (spurious fracture). The compression run deforms smoothly (r follows
  the strain, 1 - 5e2/s x t). With artificial stress (ASEPS 0.3, ASN 4) the tension run stays as
  regular as the compression run to 30 us (1 % quantile of r 0.987, spread 0.26 %) and keeps its energy balance
  (0.997 against 0.964 without). At 1e3/s (2.8 GPa at 10 us) the artificial stress only delays the
  pairing, from about 10 us to about 20 us: once a pair has relieved its stress, R (built from the
  particle's own tensile stress) vanishes and nothing pushes the pair apart. ASEPS = 1 is unstable
  (the energy ratio explodes): keep ASEPS about 0.3 (Gray et al.). tests/unit/test_tensile_instability.py
  asserts all of this. The total-Lagrangian forms (tension_form7, tension_form8: the same tension,
  FORM 7 and 8, no artificial stress) do not pair: their kernel is fixed in the reference
  configuration, so Swegle's instability does not arise (1 % quantile of r above 0.97 throughout,
  asserted by tests/unit/test_tensile_instability.py).
