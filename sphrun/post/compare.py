"""``sphrun compare``: error tables in the shape of the seed paper's Tables 1 and 2.

Rows are runs (or FORMs), columns quantities; every run gets an ``Er. [%]`` row
100·(value − ref)/ref against the reference REF, which may be

* a run directory (anything ``sphrun run`` wrote),
* a stored reference ``validation/references/NAME.json`` (``{"meta": {...provenance...},
  "values": {quantity: value}}``) or its NAME,
* LS-DYNA's own ASCII ``nodout`` (history points matched by id to the first run's names).

``--paper`` adds the paper's LS-DYNA values (sphrun/data/paper_tables.yaml) as separately labelled
rows: they are never used as the reference of our errors.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml

from ..errors import DeckError, Where
from ..units import DECK_UNITS, run_units, unit_of
from . import metrics
from .runinfo import require_finished, run_info

PAPER = Path(__file__).resolve().parents[1] / "data" / "paper_tables.yaml"
STORED = Path(__file__).resolve().parents[2] / "validation" / "references"


def paper_rows() -> dict[str, dict[str, float]]:
    data = yaml.safe_load(PAPER.read_text())
    rows = {"paper FEM (LS-DYNA)": data["table1"]["FEM"], "paper SPH FORM 0 (LS-DYNA)": data["table1"]["SPH"]}
    for k, v in data["table2"].items():
        rows[f"paper SPH {k.replace('_', ' ')} (LS-DYNA)"] = {q: v[q] for q in data["quantities"]}
    return rows


def _label(run: Path) -> str:
    m = run_info(run)
    if m is not None:
        form = m.get("form")
        kind = "FEM" if not m.get("sph_particles") and m.get("solid_elements") else f"SPH FORM {form}"
        return f"{run.name} ({kind})"
    return run.name


def _stored(c: Path) -> tuple[str, dict]:
    """(label, values) of a stored reference JSON; any other shape is a DeckError naming the file."""
    expected = 'a stored sphrun reference: {"meta": {...}, "values": {quantity: number}}'
    try:
        d = json.loads(c.read_bytes().decode("utf-8"))
    except (OSError, ValueError) as exc:
        raise DeckError(f"{c} is not readable JSON ({type(exc).__name__}: {str(exc)[:120]})", Where(str(c)),
                        expected=expected) from None
    vals = d.get("values") if isinstance(d, dict) else None
    if not isinstance(vals, dict):
        raise DeckError(f"{c} has no 'values' mapping", Where(str(c)), expected=expected)
    bad = [k for k, v in vals.items() if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float)))]
    if bad:
        raise DeckError(f"{c}: the value of {bad[0]!r} is not a number", Where(str(c)), expected=expected)
    meta = d.get("meta") if isinstance(d.get("meta"), dict) else {}
    return str(meta.get("label", c.stem)), vals


def reference(ref: str, names: dict[int, str] | None = None, partial: bool = False) -> tuple[str, dict]:
    """(label, values) of a reference given on the command line (a run folder must have finished,
    :mod:`sphrun.post.runinfo`, unless ``partial``)."""
    p = Path(ref)
    if p.is_dir():
        why = require_finished(p, partial)
        return _label(p) + (" [did not finish]" if why else ""), metrics.run_metrics(p)
    cand = [p, STORED / f"{ref}.json", STORED / ref]
    for c in cand:
        if c.is_file() and c.suffix == ".json":
            return _stored(c)
    if p.is_file():
        from .lsdyna_ascii import read_nodout

        nd = read_nodout(p)
        if names:
            nd["name"] = np.array([names.get(int(i), n) for i, n in zip(nd["id"], nd["name"])])
        out = {}
        for name in np.unique(nd["name"]):
            out.update(metrics.point_metrics(nd, str(name)))
        return f"LS-DYNA {p.name}", out
    raise DeckError(f"reference {ref!r} is neither a run directory, a stored reference nor a nodout file",
                    Where("--ref"), expected="a run directory, validation/references/NAME.json, or an LS-DYNA nodout")


def errors(values: dict, ref_values: dict, quantities) -> dict:
    """100·(value − ref)/ref per quantity; None where either is missing or the reference is 0."""
    return {k: (100.0 * (values[k] - ref_values[k]) / ref_values[k]
                if values.get(k) is not None and ref_values.get(k) else None) for k in quantities}


def compare(runs: list[str], ref: str, quantities: list[str] | None = None, paper: bool = False,
            partial: bool = False) -> dict:
    """The table as data: {'quantities', 'ref': (label, values), 'rows': [...], 'paper': {...}}.

    A run (or reference run) that did not finish is refused (:func:`sphrun.post.runinfo.require_finished`),
    or with ``partial`` compared with a warning and its row marked; a table in which no quantity has
    both a value and a reference value is refused too (exit 2: it would be a table of dashes)."""
    from .. import log

    q = list(quantities or metrics.QUANTITIES)
    run_paths = [Path(r) for r in runs]
    late = {}
    for r in run_paths:
        if not r.is_dir():
            raise DeckError(f"run directory {r} does not exist", Where(str(r)), expected="an output directory of sphrun run")
        why = require_finished(r, partial)
        if why:
            log.warn(f"{r}: {why}; compared anyway (--partial): its values come from partial histories")
            late[r] = why
    names = {}
    if run_paths and (run_paths[0] / "nodout.csv").exists():
        nd = metrics.read_csv(run_paths[0] / "nodout.csv")
        names = {int(i): str(n) for i, n in zip(nd["id"], nd["name"])}
    ref_label, ref_vals = reference(ref, names, partial)
    rows = []
    for r in run_paths:
        vals = metrics.run_metrics(r)
        err = errors(vals, ref_vals, q)
        rows.append({"run": _label(r) + (" [did not finish]" if r in late else ""), "path": str(r),
                     "values": {k: vals.get(k) for k in q}, "error_pct": err})
    if rows and not any(v is not None for row in rows for v in row["error_pct"].values()):
        raise DeckError(f"nothing to compare: no quantity of {', '.join(q)} has both a value in the runs and a "
                        f"non-zero value in the reference {ref_label}", Where("--ref"),
                        expected="runs and a reference that share quantities (--quantity NAME ...)")
    return with_units({"quantities": q, "ref": {"label": ref_label, "values": {k: ref_vals.get(k) for k in q}},
                       "rows": rows, "paper": paper_rows() if paper else {}}, run_paths[0] if run_paths else None)


def with_units(table: dict, run: Path | None) -> dict:
    """The table with ``units`` (the run's run.json record, *CONTROL_UNITS) and ``unit`` per quantity."""
    units = run_units(run) if run is not None else {}
    table["units"] = units
    table["unit"] = {k: unit_of(metrics.KINDS.get(k, "-"), units) for k in table["quantities"]}
    return table


def json_rows(table: dict) -> list[dict]:
    """The conventions' JSON: rows ``run, quantity, value, ref_value, error_pct``."""
    out = []
    for r in table["rows"]:
        for k in table["quantities"]:
            out.append({"run": r["run"], "quantity": k, "value": r["values"][k],
                        "ref_value": table["ref"]["values"][k], "error_pct": r["error_pct"][k],
                        "unit": table["unit"][k]})
    return out


def _fmt(v, k) -> str:
    if v is None:
        return "-"
    return f"{v:.3f}" if metrics.KINDS.get(k) == "length" else f"{v:.6g}" if abs(v) < 1e4 else f"{v:.0f}"


def grid(table: dict) -> list[list[str]]:
    """Header + rows of text cells: reference, each run with its Er. [%] line, paper rows."""
    q = table["quantities"]
    head = ["model"] + [f"{k} [{table['unit'][k]}]" for k in q]
    out = [head, [f"REF: {table['ref']['label']}"] + [_fmt(table["ref"]["values"][k], k) for k in q]]
    for r in table["rows"]:
        out.append([r["run"]] + [_fmt(r["values"][k], k) for k in q])
        out.append(["  Er. [%]"] + ["-" if r["error_pct"][k] is None else f"{r['error_pct'][k]:+.2f}" for k in q])
    for name, vals in table["paper"].items():
        out.append([name] + [_fmt(vals.get(k), k) for k in q])
    return out


def markdown(table: dict) -> str:
    g = grid(table)
    lines = ["| " + " | ".join(g[0]) + " |", "|" + "---|" * len(g[0])]
    lines += ["| " + " | ".join(r) + " |" for r in g[1:]]
    if any(u == DECK_UNITS for u in table["unit"].values()):
        lines += ["", "Units: the first run's deck declares none (*CONTROL_UNITS): values are in the deck's own units."]
    if table["paper"]:
        lines.append("")
        lines.append("Paper rows are the seed paper's LS-DYNA values (Nastasescu & Gavrila 2011, Tables 1-2), shown "
                     "for comparison only; errors are relative to REF.")
    return "\n".join(lines) + "\n"


def csv_text(table: dict) -> str:
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf)
    for r in grid(table):
        w.writerow(r)
    return buf.getvalue()
