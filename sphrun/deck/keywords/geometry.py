"""Nodes, SPH and solid elements, sets. Layouts: LS-DYNA keyword reference §7, §11.

*NODE and *ELEMENT_* use the I8/F16 layouts. *ELEMENT_SPH NEND is read from columns 33-42 and
written right-justified in 33-40 (its width is not settled between sources); ``convert --lsdyna``
writes *ELEMENT_SPH in the manual's fixed layout NID I8, PID I8, MASS E16 without NEND, one particle
a line (sphrun.deck.kfile.LSDYNA_ROWS).
"""

from ..schema import REGISTRY, TITLE_OPTION, A, F, I, Keyword, Option, card

G = "geometry"

REGISTRY.add(Keyword("NODE", (), "Nodes (SPH particles are nodes too).", G,
                     rows=card(I("NID", None, "node id", width=8, required=True, gt=0),
                               F("X", 0.0, "x coordinate", width=16), F("Y", 0.0, "y coordinate", width=16),
                               F("Z", 0.0, "z coordinate", width=16),
                               I("TC", 0, "translational constraint: 0 free, 1 x, 2 y, 3 z, 4 xy, 5 yz, 6 zx, 7 xyz",
                                 width=8, choices=tuple(range(8))),
                               I("RC", 0, "rotational constraint (no effect for SPH and solids)", width=8,
                                 choices=tuple(range(8))),
                               label="node card"),
                     row_id_field="NID", id_space="NODE"))

REGISTRY.add(Keyword("ELEMENT_SPH", (), "SPH particles: one node each.", G,
                     options=(Option("VOLUME", (), "post"),),
                     rows=card(I("NID", None, "node id = SPH element id", width=8, required=True, gt=0),
                               I("PID", None, "part id", width=8, required=True),
                               F("MASS", 0.0, "> 0 particle mass; < 0 |MASS| is a volume (mass = |MASS| * RO)",
                                 width=16),
                               I("NEND", 0, "> 0: also generate particles NID+1..NEND with this PID and MASS",
                                 width=10, write_width=8, ge=0),
                               label="particle card"),
                     row_id_field="NID", id_space="ELEMENT_SPH"))

REGISTRY.add(Keyword("ELEMENT_SOLID", (), "Hexahedral solid elements (legacy one-line format: "
                     "EID, PID, N1..N8, all I8).", G,
                     rows=card(I("EID", None, "element id", width=8, required=True, gt=0),
                               I("PID", None, "part id", width=8, required=True),
                               *(I(f"N{k}", None, f"node {k}", width=8, required=True) for k in range(1, 9)),
                               label="element card"),
                     row_id_field="EID", id_space="ELEMENT_SOLID"))

_ID8 = tuple(I(f"NID{k}", 0, f"node {k} (0 = none)") for k in range(1, 9))

REGISTRY.add(Keyword("SET_NODE_LIST", (card(
    I("SID", None, "set id", required=True), F("DA1", 0.0, "attribute 1"), F("DA2", 0.0, "attribute 2"),
    F("DA3", 0.0, "attribute 3"), F("DA4", 0.0, "attribute 4"), A("SOLVER", "MECH", "solver"),
    I("ITS", 1, "thermal flag"), label="card 1"),), "A list of node ids.", G, aliases=("SET_NODE",),
    options=(TITLE_OPTION,), rows=card(*_ID8, label="node id card"), id_list=True,
    id_field="SID", id_space="SET_NODE"))

REGISTRY.add(Keyword("SET_PART_LIST", (card(
    I("SID", None, "set id", required=True), F("DA1", 0.0, "attribute 1"), F("DA2", 0.0, "attribute 2"),
    F("DA3", 0.0, "attribute 3"), F("DA4", 0.0, "attribute 4"), A("SOLVER", "MECH", "solver"),
    label="card 1"),), "A list of part ids.", G, aliases=("SET_PART",), options=(TITLE_OPTION,),
    rows=card(*(I(f"PID{k}", 0, f"part {k} (0 = none)") for k in range(1, 9)), label="part id card"),
    id_list=True, id_field="SID", id_space="SET_PART"))
