"""*CONTROL_ keywords. Layouts and defaults: LS-DYNA keyword reference §3 and §9."""

from ..schema import REGISTRY, A, F, I, Keyword, card

G = "control"
FORMS = (0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 13, 15, 16)

REGISTRY.add(Keyword("CONTROL_TERMINATION", (card(
    F("ENDTIM", 0.0, "termination time", ge=0.0),
    I("ENDCYC", 0, "termination cycle (0 = none)", ge=0),
    F("DTMIN", 0.0, "factor on the initial time step giving the minimum step; the run stops below it", ge=0.0),
    F("ENDENG", 0.0, "percent change of the energy ratio that stops the run (0 = inactive)", ge=0.0),
    F("ENDMAS", 1.0e8, "percent mass increase that stops the run (mass scaling only)"),
    I("NOSOL", 0, "1 = stop after initialisation", choices=(0, 1)),
    label="card 1"),), "Termination time and criteria.", G))

REGISTRY.add(Keyword("CONTROL_TIMESTEP", (
    card(F("DTINIT", 0.0, "initial time step (0 = computed)", ge=0.0),
         F("TSSFAC", 0.9, "scale factor on the computed stable time step (blank or 0 -> 0.90); "
           "< 0: |TSSFAC| is a curve of the factor versus time"),
         I("ISDO", 0, "shell characteristic length option (no effect for SPH and solids)"),
         F("TSLIMT", 0.0, "shell minimum time step assignment (no effect)"),
         F("DT2MS", 0.0, "mass-scaled target time step (0 = no mass scaling)"),
         I("LCTM", 0, "curve limiting the maximum time step"),
         I("ERODE", 0, "1: SPH particles whose step falls below DTMIN are deactivated"),
         I("MS1ST", 0, "1: mass scaling only in the first step", choices=(0, 1)),
         label="card 1"),
    card(F("DT2MSF", None, "DT2MS as a factor on the initial step"),
         I("DT2MSLC", None, "curve of DT2MS versus time"),
         I("IMSCL", None, "selective mass scaling flag / part set"),
         I("UNUSED1", None, "unused"), I("UNUSED2", None, "unused"),
         F("RMSCL", 0.0, "rotational inertia in selective mass scaling"),
         F("EMSCL", 0.0, "fraction of added mass contributing to gravity"),
         I("IHDO", 0, "solid time-step method (1 = modified for continuity)"),
         label="card 2", optional=True),
    card(F("RMAVG", None, "average rotational mass"), I("IGADO", 0, "IGA time-step method"),
         F("DTUSR", None, "user time-step hook"), F("DTDYNV", None, "dynamic-viscosity effect on dt"),
         label="card 3", optional=True),
), "Time-step control.", G))

REGISTRY.add(Keyword("CONTROL_SPH", (
    card(I("NCBS", 1, "cycles between particle sorts (neighbour-list rebuilds)", ge=1),
         I("BOXID", 0, "SPH computed only inside this *DEFINE_BOX (0 = everywhere)", ge=0),
         F("DT", 1.0e20, "death time: SPH computation stops"),
         I("IDIM", 3, "3 = 3D, 2 = 2D plane strain, -2 = 2D axisymmetric (blank -> 3)", choices=(3, 2, -2)),
         I("NMNEIGH", 150, "initial neighbours per particle (memory only; grows automatically)", ge=1),
         I("FORM", 0, "particle approximation theory: 0 default, 1 renormalisation, 2 symmetric, "
           "3 symmetric renormalised, 4 tensor, 5 fluid, 6 fluid renormalised, 7 total Lagrangian, "
           "8 total Lagrangian renormalised, 9/10 ASPH, 12 MLS, 13 implicit incompressible, "
           "15/16 enhanced fluid", choices=FORMS),
         F("START", 0.0, "time at which particle approximations start"),
         F("MAXV", 1.0e15, "speed limit: |v| > MAXV deactivates the particle; 0 switches the check "
           "off; < 0 caps the speed at |MAXV| instead"),
         label="card 1"),
    card(I("CONT", 0, "0: SPH parts interact; 1: particle approximation between parts not computed",
           choices=(0, 1)),
         I("DERIV", 0, "smoothing-length time law: 0 or 1", choices=(0, 1)),
         I("INI", 0, "initial h: 0 bucket-sort nearest-neighbour search, 1 global search, 2 from mass",
           choices=(0, 1, 2)),
         I("ISHOW", 0, "0 show all particles; 1 hide deactivated ones", choices=(0, 1)),
         I("IEROD", 0, "0 particles stay active; 1 deactivated with stresses zeroed on failure; "
           "2 totally deactivated; 3 as 2 keeping the EOS response", choices=(0, 1, 2, 3)),
         I("ICONT", 0, "0 contact active for deactivated particles; 1 inactive", choices=(0, 1)),
         I("IAVIS", 0, "0 Monaghan artificial viscosity; 1 solid-element bulk viscosity", choices=(0, 1)),
         I("ISYMP", 100, "percent of particles reserved as symmetry-plane ghosts", ge=0),
         label="card 2", optional=True),
    card(I("ITHK", 0, "contact thickness: 0 zero, 1 from particle volume", choices=(0, 1)),
         I("ISTAB", 0, "FORM 12 only: 0 incremental, 1 total stabilisation", choices=(0, 1)),
         F("QL", 0.01, "FORM 12 only: quasi-linear coefficient"),
         I("UNUSED", None, "unused"),
         I("SPHSORT", 0, "implicit only: move SPH nodes to the end of the node list", choices=(0, 1)),
         I("ISHIFT", 0, "1 applies particle shifting", choices=(0, 1)),
         label="card 3", optional=True),
), "Global SPH controls: neighbour sorting, formulation (FORM), smoothing-length law, erosion.", G))

REGISTRY.add(Keyword("CONTROL_BULK_VISCOSITY", (card(
    F("Q1", 1.5, "quadratic bulk-viscosity coefficient (sphrun: SPH Monaghan beta)", ge=0.0),
    F("Q2", 0.06, "linear bulk-viscosity coefficient (sphrun: SPH Monaghan alpha)", ge=0.0),
    I("TYPE", 1, "1 standard; -1/-2 also some shells; 2 Richards-Wilkins (2D)", choices=(1, -1, -2, 2)),
    I("BTYPE", 0, "beam bulk viscosity (no effect)"),
    I("TSTYPE", 0, "thick-shell bulk viscosity (no effect)"),
    label="card 1"),), "Bulk (artificial) viscosity coefficients.", G))

REGISTRY.add(Keyword("CONTROL_HOURGLASS", (card(
    I("IHQ", 1, "default hourglass type (codes of *HOURGLASS)", choices=tuple(range(0, 11))),
    F("QH", 0.1, "default hourglass coefficient", ge=0.0),
    label="card 1"),), "Default hourglass control for solid elements.", G))

_EN = (1, 2)
REGISTRY.add(Keyword("CONTROL_ENERGY", (card(
    I("HGEN", 1, "hourglass energy: 1 not computed, 2 computed and in the balance", choices=_EN),
    I("RWEN", 2, "stonewall energy dissipation: 1 not computed, 2 computed", choices=_EN),
    I("SLNTEN", 1, "sliding-interface energy", choices=_EN),
    I("RYLEN", 1, "Rayleigh damping energy", choices=_EN),
    I("IRGEN", 2, "initial reference-geometry energy", choices=_EN),
    I("MATEN", 1, "detailed material energies", choices=_EN),
    I("DRLEN", 1, "drilling energy (implicit shells)", choices=_EN),
    I("DISEN", 1, "dissipated energy (implicit)", choices=_EN),
    label="card 1"),), "Which energies are computed and enter the energy balance.", G))


# *CONTROL_UNITS: layout and words as ansys-dyna-core 0.12.1 models the keyword (its class ControlUnits,
# generated from the LS-DYNA keyword manual): one card, LENGTH, TIME, MASS, TEMP, A10 each in columns
# 1-40, defaults m, sec, kg, k. sphrun reports the units (run.log, run.json, tables, plot axes) and
# converts nothing.
_UNIT_WORDS = {"LENGTH": (("m", "mm", "cm", "mil", "in", "ft", "yd"), "m", "length unit"),
               "TIME": (("sec", "min", "hr", "ms", "micro_s"), "sec", "time unit"),
               "MASS": (("kg", "g", "oz", "lb", "ton", "mtrc_ton"), "kg", "mass unit (mtrc_ton = tonne)"),
               "TEMP": (("k", "c", "f", "r"), "k", "temperature unit (kelvin, celsius, fahrenheit, rankine)")}
REGISTRY.add(Keyword("CONTROL_UNITS", (card(
    *(A(name, default, doc, choices=words)
      for name, (words, default, doc) in _UNIT_WORDS.items()),
    label="card 1"),), "Units of the deck, reported in run.log, run.json, compare tables and plot axes; never "
    "converted (layout: ansys-dyna-core 0.12.1 ControlUnits, from the LS-DYNA keyword manual).", G,
    effect="output"))
