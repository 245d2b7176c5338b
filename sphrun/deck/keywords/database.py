"""Output requests. Layouts: LS-DYNA keyword reference §10."""

from ..schema import REGISTRY, F, I, Keyword, card

G = "database"


def _ascii(name: str, doc: str, nodout: bool = False) -> None:
    fields = [F("DT", 0.0, "output interval (0 = no output)", ge=0.0),
              I("BINARY", 0, "1 ASCII, 2 binout only, 3 both (sphrun writes ASCII for 0, 1, 3)",
                choices=(0, 1, 2, 3)),
              I("LCUR", 0, "curve of output interval versus time"),
              I("IOOPT", 1, "with LCUR: 1, 2 or 3", choices=(1, 2, 3))]
    if nodout:
        fields += [F("OPTION1", 0.0, "interval of the high-frequency nodouthf file"),
                   I("OPTION2", 0, "BINARY flag of nodouthf")]
    REGISTRY.add(Keyword(name, (card(*fields, label="card 1"),), doc, G, effect="output"))


_ascii("DATABASE_GLSTAT", "Global energies and time step (glstat).")
_ascii("DATABASE_MATSUM", "Energies and momenta per part (matsum).")
_ascii("DATABASE_RWFORC", "Rigid-wall forces (rwforc).")
_ascii("DATABASE_SPHOUT", "Stresses, strains, density, h of SPH particles listed in *DATABASE_HISTORY_SPH (sphout).")
_ascii("DATABASE_NODOUT", "Displacements, velocities, accelerations of history nodes (nodout).", nodout=True)

for _name, _doc in (("DATABASE_HISTORY_NODE", "Node (and SPH particle) ids written to nodout."),
                    ("DATABASE_HISTORY_SPH", "SPH element ids written to sphout.")):
    REGISTRY.add(Keyword(_name, (), _doc, G, effect="output", id_list=True,
                         rows=card(*(I(f"ID{k}", 0, f"id {k} (0 = none)") for k in range(1, 9)), label="id card")))

REGISTRY.add(Keyword("DATABASE_BINARY_D3PLOT", (
    card(F("DT", None, "interval between field states"), I("LCDT", None, "curve of the interval versus time"),
         I("BEAM", 0, "discrete-element display option (no effect)"),
         I("NPLTC", None, "DT = ENDTIM/NPLTC (overrides DT)"), I("PSETID", None, "part set excluded"),
         label="card 1"),
    card(I("IOOPT", 0, "LCDT behaviour"), F("RATE", None, "filter sampling interval"),
         F("CUTOFF", None, "filter cut-off frequency"), F("WINDOW", None, "filter window"),
         I("TYPE", 0, "0 no filter, 1 Butterworth, 2 two-pass", choices=(0, 1, 2)), I("PSET", 0, "part set filtered"),
         label="card 2", optional=True),
), "Field states at these times: the LS-DYNA binary d3plot family (d3plot, d3plot01 ...) and ParaView VTU files (fields/state_NNNN.vtu + fields.pvd).", G,
    effect="output"))

REGISTRY.add(Keyword("DATABASE_BINARY_D3DUMP", (
    card(F("DT", None, "cycles between restart dumps (LS-DYNA's CYCL; a whole number, 0 = none)"),
         I("LCDT", None, "unused for D3DUMP"),
         I("BEAM", 0, "unused"), I("NPLTC", None, "not for D3DUMP (refused: give DT in cycles)"),
         I("PSETID", None, "unused"),
         I("CID", None, "unused"), I("NSKIP", None, "MPP full-deck restart skip factor"), label="card 1"),
    card(I("IOOPT", 0, "unused for D3DUMP"), label="card 2", optional=True),
), "Restart dumps every DT cycles: OUTDIR/d3dump/d3dump01 ... (sphrun's own format; the newest 3 kept; "
   "sphrun run --restart continues one, docs/stops.md).", G, effect="output"))
