"""Output requests: the DATABASE cards' cadences and the history points (ids and positions)."""

from __future__ import annotations

import numpy as np

from ..errors import ModelError
from .model import HistoryPoint, Outputs


def outputs(deck, b, particles, nodes, pidx, nidx) -> Outputs:
    dts = {}
    for name in ("GLSTAT", "MATSUM", "RWFORC", "NODOUT", "SPHOUT"):
        e = deck.first("DATABASE_" + name)
        dts[name.lower()] = e["DT"] if e is not None else 0.0
        if e is not None and e["BINARY"] == 2:
            from ..log import warn

            warn(f"{e.where_of('BINARY')}: BINARY = 2 (binout only): sphrun writes the ASCII {name.lower()} instead")
        if e is not None and e["LCUR"]:
            b.unsupported(e, "LCUR", "an output-interval curve (LCUR)")
    d3 = deck.first("DATABASE_BINARY_D3PLOT")
    d3dt = 0.0
    if d3 is not None:
        endtim = deck.first("CONTROL_TERMINATION")["ENDTIM"]
        d3dt = endtim / d3["NPLTC"] if d3["NPLTC"] else (d3["DT"] or 0.0)
        if d3["LCDT"]:
            b.unsupported(d3, "LCDT", "a d3plot interval curve (LCDT)")
    dump = deck.first("DATABASE_BINARY_D3DUMP")
    every = 0
    if dump is not None:  # LS-DYNA: for D3DUMP the first field is a cycle count (CYCL)
        v = dump["DT"] or 0.0
        if not (v >= 0 and float(v).is_integer() and v < 2**62):
            raise ModelError(f"the restart-dump interval {v!r} is not a whole number of cycles", dump.where_of("DT"),
                             dump.full_name, "DT", expected="cycles between restart dumps: 0 (none) or a whole "
                                                            "number >= 1 (LS-DYNA's CYCL)")
        every = int(v)
        if dump["NPLTC"]:
            b.unsupported(dump, "NPLTC", "a restart-dump count (NPLTC; give DT, the cycles between dumps)")
    history: list[HistoryPoint] = []
    seen = set()
    for e in deck.find("DATABASE_HISTORY_NODE"):
        for r, w in zip(e.rows, e.row_where):
            for k, i in enumerate(r):
                if not i or i in seen:
                    continue
                if i in pidx:
                    history.append(HistoryPoint(str(i), i, "sph", pidx[i]))
                elif i in nidx:
                    history.append(HistoryPoint(str(i), i, "node", nidx[i]))
                else:
                    raise ModelError(f"history id {i} is neither a particle nor an element node", w, e.full_name,
                                     f"ID{k + 1}", expected="the id of an SPH particle or a hexahedron node")
                seen.add(i)
    for e in deck.find("SPHRUN_HISTORY_POINT"):
        for r, w in zip(e.rows, e.row_where):
            name, px = r[0], np.array(r[1:4])
            cands = []
            if len(particles):
                dp = np.linalg.norm(particles.x - px, axis=1)
                cands += [(float(d), int(particles.ids[k]), "sph", int(k)) for k in np.nonzero(dp <= dp.min() * (1 + 1e-9) + 1e-300)[0] for d in [dp[k]]]
            if len(nodes):
                dn = np.linalg.norm(nodes.x - px, axis=1)
                cands += [(float(d), int(nodes.ids[k]), "node", int(k)) for k in np.nonzero(dn <= dn.min() * (1 + 1e-9) + 1e-300)[0] for d in [dn[k]]]
            if not cands:
                raise ModelError("a history point in a deck without particles or nodes", w, e.full_name, "NAME")
            dmin = min(c[0] for c in cands)
            tied = [c for c in cands if c[0] <= dmin * (1 + 1e-9) + 1e-300]
            d, i, kind, k = min(tied, key=lambda c: c[1])
            history.append(HistoryPoint(name, i, kind, k, d))
            b.note(f"history point {name} at ({px[0]:g}, {px[1]:g}, {px[2]:g}) -> {kind} id {i} "
                   f"(distance {d:.4g}{', lowest id among ' + str(len(tied)) + ' at equal distance' if len(tied) > 1 else ''})")
    hsph = []
    for e in deck.find("DATABASE_HISTORY_SPH"):
        for r, w in zip(e.rows, e.row_where):
            for k, i in enumerate(r):
                if i:
                    if i not in pidx:
                        raise ModelError(f"SPH history id {i} is not a particle", w, e.full_name, f"ID{k + 1}",
                                         expected="the id of an SPH particle")
                    hsph.append(pidx[i])
    return Outputs(dts["glstat"], dts["matsum"], dts["rwforc"], dts["nodout"], dts["sphout"], d3dt,
                   every, tuple(history), tuple(hsph))
