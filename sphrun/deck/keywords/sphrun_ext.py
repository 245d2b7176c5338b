"""sphrun's own keywords (prefixed SPHRUN_, never extra fields on LS-DYNA cards).

`sphrun convert --lsdyna` expands the generators into *NODE / *ELEMENT_SPH / *ELEMENT_SOLID and the
history points into *DATABASE_HISTORY_NODE ids; other extensions are dropped with a warning each.
"""

from ..schema import REGISTRY, A, F, I, Keyword, card

G = "sphrun"

_AXIS = (F("XO", 0.0, "origin x: centre of the impact end face"), F("YO", 0.0, "origin y"),
         F("ZO", 0.0, "origin z"), F("AX", 1.0, "axis direction x (from the impact end to the rear)"),
         F("AY", 0.0, "axis direction y"), F("AZ", 0.0, "axis direction z"))

REGISTRY.add(Keyword("SPHRUN_SPH_CYLINDER", (
    card(I("PID", None, "part id of the generated particles", required=True), *_AXIS, label="card 1"),
    card(F("R", None, "radius", required=True, gt=0.0), F("L", None, "length", required=True, gt=0.0),
         F("PITCH", None, "particle spacing", required=True, gt=0.0),
         I("NID1", 0, "first particle id (0 = one past the largest id so far, 1 for the first generator)", ge=0),
         label="card 2"),
), "SPH particles on a cell-centred cubic lattice filling a cylinder; particle mass = "
   "RO * pi R^2 L / N (exact bar mass at any pitch).", G, repeat=True))

REGISTRY.add(Keyword("SPHRUN_SOLID_CYLINDER", (
    card(I("PID", None, "part id of the generated hexahedra", required=True), *_AXIS, label="card 1"),
    card(F("R", None, "radius", required=True, gt=0.0), F("L", None, "length", required=True, gt=0.0),
         I("NCORE", None, "core square divided NCORE x NCORE", required=True, gt=0),
         I("MRING", None, "element rings between the square and the circle", required=True, gt=0),
         I("KLAYER", None, "element layers along the axis", required=True, gt=0),
         F("CORE", None, "side length of the core square", required=True, gt=0.0),
         I("NID1", 0, "first node id (0 = one past the largest node id so far)", ge=0),
         I("EID1", 0, "first element id (0 = one past the largest element id so far)", ge=0),
         label="card 2"),
), "Butterfly (O-grid) hexahedral mesh of a cylinder; outer nodes placed so the cross-section "
   "area equals pi R^2.", G, repeat=True))

REGISTRY.add(Keyword("SPHRUN_HISTORY_POINT", (), "Named history points: the particle or node nearest "
                     "to (X, Y, Z) at t = 0 (ties go to the lowest id) is written to nodout under NAME.",
                     G, effect="output",
                     rows=card(A("NAME", None, "name of the point (e.g. head, tail)", required=True),
                               F("X", 0.0, "x"), F("Y", 0.0, "y"), F("Z", 0.0, "z"), label="point card")))

REGISTRY.add(Keyword("SPHRUN_CONTROL_SPH", (card(
    F("ALPHA", None, "Monaghan viscosity alpha (linear); blank = Q2 of *CONTROL_BULK_VISCOSITY", ge=0.0),
    F("BETA", None, "Monaghan viscosity beta (quadratic); blank = Q1 of *CONTROL_BULK_VISCOSITY", ge=0.0),
    F("ASEPS", 0.0, "Monaghan/Gray artificial-stress epsilon (0 = off)", ge=0.0),
    F("ASN", 4.0, "artificial-stress exponent n", gt=0.0),
    F("XSPH", 0.0, "XSPH velocity-smoothing epsilon (0 = off)", ge=0.0),
    F("HGTL", None, "FORM 7/8 hourglass-control coefficient (Ganzenmueller 2015); blank = the default of "
      "docs/formulations.md, 0 = off", ge=0.0),
    I("TLUPD", 0, "FORM 7/8: update the reference configuration every TLUPD cycles (0 = off)", ge=0),
    F("TLSTRN", 0.0, "FORM 7/8: update the reference configuration when some particle's |F - I| exceeds TLSTRN "
      "(0 = off)", ge=0.0),
    label="card 1"),
    card(I("DISS", 0, "SPH pair dissipation: 0 Monaghan artificial viscosity (ALPHA, BETA); 1 Riemann, the "
           "acoustic interface pressure with the limiter RSETA; 2 Riemann without limiter (docs/formulations.md)",
           choices=(0, 1, 2)),
         F("RSETA", 3.0, "DISS 1: slope eta of the Riemann dissipation limiter min(eta max(dU, 0)/c, 1)", gt=0.0),
         F("BMAX", 0.0, "FORM 1/3/6: keep the eigenvalues of each correction matrix B in [1/BMAX, BMAX] by blending "
           "B towards I (0 = unbounded; else > 1; docs/formulations.md, bounded correction)", ge=0.0),
         I("HGTYP", 0, "FORM 7/8 hourglass force of a pair that has yielded (effective plastic strain > 1e-3): "
           "1 the stiffness (penalty) of the elastic pairs; 2 viscous, dissipation only (LAMMPS SMD); 3 the "
           "stiffness, yielding at the pair's yield strain; 0 = the form's default (docs/formulations.md)",
           choices=(0, 1, 2, 3)),
         label="card 2", optional=True),
), "sphrun's SPH options beyond *CONTROL_SPH: artificial viscosity overrides, "
    "artificial stress, XSPH, the total-Lagrangian hourglass control and reference update, the pair "
    "dissipation (Monaghan or Riemann), the bound of the renormalisation.", G))

REGISTRY.add(Keyword("SPHRUN_RIGIDWALL_GHOST", (card(
    I("RWID", None, "ID of the *RIGIDWALL_PLANAR (its ID, or its position in the deck when it has none)",
      required=True, gt=0), label="card 1"),),
    "Complete kernel support at a *RIGIDWALL_PLANAR: while in contact (compressive normal stress, or touching "
    "and not moving away) the SPH particles the wall tracks near it are mirrored across it as ghost particles "
    "(normal velocity mirrored, tangential kept, stress mirrored), beside the wall's kinematic constraint "
    "(docs/contact.md).", G, repeat=True))

REGISTRY.add(Keyword("SPHRUN_CONTROL_GUARDS", (card(
    F("ERMIN", 0.5, "stop (energy) when the energy ratio falls below ERMIN (0 = no lower bound)", ge=0.0),
    F("ERMAX", 2.0, "stop (energy) when the energy ratio exceeds ERMAX (0 = no upper bound)", ge=0.0),
    F("MAXCYC", 1.0e8, "stop (dtmin) when ENDTIM would need more than MAXCYC cycles at the current step "
      "(0 = off)", ge=0.0),
    label="card 1"),), "sphrun's run guards: a sanity band on the energy ratio and a limit on the cycles a "
    "collapsed time step would need (docs/stops.md). Without this card the defaults apply.", G))
