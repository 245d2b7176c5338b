"""*SECTION_SPH, *SECTION_SOLID, *HOURGLASS. Layouts: LS-DYNA keyword reference §4, §9, §11."""

from ...kernels.names import KERNEL_NAMES
from ..schema import REGISTRY, TITLE_OPTION, F, I, Keyword, When, card

G = "section"

REGISTRY.add(Keyword("SECTION_SPH", (card(
    I("SECID", None, "section id referenced by *PART", required=True),
    F("CSLH", 1.2, "factor on the computed initial smoothing length (1.05-1.3 advised)", gt=0.0),
    F("HMIN", 0.2, "lower bound factor: h >= HMIN*h0", gt=0.0),
    F("HMAX", 2.0, "upper bound factor: h <= HMAX*h0", gt=0.0),
    F("SPHINI", 0.0, "initial smoothing length; > 0 replaces the computed h0 (CSLH not applied)", ge=0.0),
    F("DEATH", 1.0e20, "time at which this section's SPH approximation stops"),
    F("START", 0.0, "time at which it starts"),
    I("SPHKERN", 0, "kernel: 0 cubic spline, 1 quintic, 2 quadratic, 3 quartic; sphrun: 10 Lucy, "
      "11 Gaussian, 12-14 Wendland C2/C4/C6", choices=(0, 1, 2, 3, 10, 11, 12, 13, 14),
      names=KERNEL_NAMES),
    label="card 1"),), "SPH section: smoothing-length controls and kernel.", G,
    options=(TITLE_OPTION,), repeat=True, id_field="SECID", id_space="SECTION"))

REGISTRY.add(Keyword("SECTION_SOLID", (
    card(I("SECID", None, "section id referenced by *PART", required=True),
         I("ELFORM", 1, "element formulation: 1 constant-stress one-point hexahedron "
           "(others are LS-DYNA's)"),
         I("AET", 0, "ambient element type (ALE forms only)"),
         I("UNUSED1", None, "unused"), I("UNUSED2", None, "unused"), I("UNUSED3", None, "unused"),
         F("COHOFF", None, "cohesive layer offset"), F("GASKETT", None, "gasket thickness"),
         label="card 1"),
    card(I("NIP", None, "user element: integration points"), I("NXDOF", None, "extra dof"),
         I("IHGF", None, "hourglass flag"), I("ITAJ", None, "Jacobian flag"), I("LMC", None, "properties"),
         I("NHSV", None, "history variables"), I("XNOD", 0, "extra nodes"),
         label="card 2 (ELFORM 101-105)", when=When("ELFORM", "in", (101, 102, 103, 104, 105))),
), "Solid (hexahedron) section.", G, options=(TITLE_OPTION,), repeat=False,
    id_field="SECID", id_space="SECTION"))

REGISTRY.add(Keyword("HOURGLASS", (card(
    I("HGID", 0, "id referenced by *PART HGID", required=True),
    I("IHQ", 0, "hourglass type: 1 standard viscous, 2 FB viscous, 3 FB viscous exact volume, "
      "4 FB stiffness, 5 FB stiffness exact volume, 6-10 other LS-DYNA forms (0 -> 1)",
      choices=tuple(range(0, 11))),
    F("QM", 0.1, "hourglass coefficient", ge=0.0),
    I("IBQ", None, "unused"),
    F("Q1", 1.5, "quadratic bulk-viscosity coefficient for this part", ge=0.0),
    F("Q2", 0.06, "linear bulk-viscosity coefficient for this part", ge=0.0),
    F("QB", 0.1, "shell bending coefficient / viscous damping coefficient (IHQ 6-7)"),
    F("QW", 0.1, "shell warping coefficient"),
    label="card 1"),), "Hourglass and bulk-viscosity control of a part.", G,
    options=(TITLE_OPTION,), repeat=True, id_field="HGID", id_space="HOURGLASS"))
