"""``sphrun sweep``: every variant of a deck as one Dask task and one run folder, and their table.

* **Variants** (:mod:`sphrun.study.variants`): the product (or ``--zip``) of ``--vary CARD.FIELD=...``
  and ``--param NAME=...`` lists and ranges, on top of the fixed ``--set`` / ``--param`` overrides.
* **One task, one folder**: :func:`run_variant` runs a variant through :func:`sphrun.api.run`, the
  path ``sphrun run`` takes, into ``OUTDIR/<variant name>/`` (exactly what ``sphrun run`` writes
  there, run.json recording the overrides), with ``--threads-per-worker`` Numba threads; one variant
  at a time per worker process (:data:`RUN_LOCK`).
* **Resumable**: a variant whose folder holds a finished run (run.json stop reason ``endtim`` or
  ``endcyc``) of the same overrides, the same deck files (their sha256 unchanged) and, as sweep.json
  recorded, the same parameters is not run again; any other existing folder is rerun with
  ``overwrite`` (which removes only the files its run.json lists, :mod:`sphrun.output.outdir`).
* **Failures stay alone**: a variant whose overrides or deck the deck layer refuses (exit 2), whose run
  stops with ``dtmin``/``nonfinite``/``energy``/``error`` (exit 3), or whose worker process died (Dask's
  ``KilledWorker``) is a row with that stop reason and its message; the other variants go on.
  Ctrl-C cancels the tasks not finished, writes the table of what finished and ends with 130.
* **Table** (:func:`write_tables`): ``sweep.json`` (every variant: overrides, status, stop reason,
  message, cycles, wall time, every metric of :func:`sphrun.post.metrics.run_metrics`, and with a
  reference its errors), ``sweep.csv`` (one row per variant, the same columns) and ``sweep.md`` (the
  chosen quantities and, with ``--ref``, the error table of :mod:`sphrun.post.compare` in the
  paper's shape). sweep.json is written first, when the sweep starts: it marks OUTDIR as a sweep
  folder; an existing non-empty OUTDIR without it is refused (nothing there is touched).
* **Reference** ``--ref``: what ``sphrun compare --ref`` takes (a run folder, a stored reference, an
  LS-DYNA nodout), or a deck (``.k``/``.yaml``), which runs once more as the task ``reference`` into
  ``OUTDIR/reference/`` with the sweep's ``--endtim`` only.
"""

from __future__ import annotations

import json
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import DeckError, SphrunError, Where
from .variants import Variant

FINISHED = ("endtim", "endcyc")
RUN_LOCK = threading.Lock()  # one run per worker process at a time (the module docstring)
DECK_SUFFIXES = (".k", ".key", ".dyn", ".yaml", ".yml")
SWEEP_FILES = ("sweep.json", "sweep.csv", "sweep.md")


@dataclass
class Study:
    """What every variant of a study shares."""

    deck: Path
    outdir: Path
    variants: list[Variant]
    keys: list[str] = field(default_factory=list)  # the varied dimensions' keys, in order
    threads: int = 1
    fields: bool = True
    lenient: bool = False
    endtim: float | None = None
    ref: str | None = None
    quantities: list[str] | None = None
    command: str = ""

    def job(self, v: Variant, deck: Path | None = None, folder: Path | None = None) -> dict:
        sets = list(v.sets) + ([f"CONTROL_TERMINATION.ENDTIM={self.endtim!r}"] if self.endtim is not None else [])
        return {"name": v.name, "deck": str(deck or self.deck), "outdir": str(folder or self.outdir / v.name),
                "sets": sets, "params": dict(v.params), "threads": self.threads, "fields": self.fields,
                "lenient": self.lenient, "command": self.command}


# ------------------------------------------------------------------------------------------------
# one variant (a Dask task)

def folder_record(outdir: str | Path) -> dict:
    """A finished or stopped run folder as a table row: run.json's stop reason, message, cycles, wall
    time and every metric its files allow."""
    from ..post.metrics import run_metrics
    from ..solver.integrator import STOP_EXIT

    outdir = Path(outdir)
    meta = json.loads((outdir / "run.json").read_text())
    reason = meta.get("stop_reason")
    code = STOP_EXIT.get(reason, 3)
    rec = {"status": "finished" if code == 0 else "failed", "stop_reason": reason, "exit_code": code,
           "message": meta.get("message", ""), "cycles": meta.get("cycles"), "wall_s": meta.get("wall_s"),
           "threads": meta.get("threads")}
    try:
        rec["metrics"] = run_metrics(outdir)
    except Exception as exc:  # a run that stopped before writing its files: the row says so, the study goes on
        rec["metrics"] = {}
        rec["message"] += f" (metrics unavailable: {type(exc).__name__}: {exc})"
    return rec


def run_variant(job: dict) -> dict:
    """Run one variant as ``sphrun run`` does (a Dask task; never raises for the run's own failure)."""
    with RUN_LOCK:
        from .. import api

        base = {"name": job["name"], "outdir": job["outdir"], "reused": False}
        try:
            api.run(job["deck"], job["outdir"], job["sets"], job["params"], threads=job["threads"],
                    fields=job["fields"], overwrite=True, lenient=job["lenient"], command=job["command"])
        except SphrunError as err:  # the deck layer's message (file, line, keyword, field, expected)
            reason = "input error" if err.exit_code == 2 else "error"
            rec = {"status": "failed", "stop_reason": reason, "exit_code": err.exit_code, "message": str(err)}
            if (Path(job["outdir"]) / "run.json").exists():  # a set-up error after the folder was opened
                rec = {**folder_record(job["outdir"]), **rec}
            return {**base, **rec}
        except Exception as exc:  # a bug in sphrun: reported in this variant's row, the others go on
            return {**base, "status": "failed", "stop_reason": "error", "exit_code": 3,
                    "message": f"{type(exc).__name__}: {exc}"}
        return {**base, **folder_record(job["outdir"])}


# ------------------------------------------------------------------------------------------------
# resuming

def previous(outdir: Path) -> dict:
    """The variants recorded by an earlier sweep into ``outdir`` (name -> record), or {}."""
    p = outdir / "sweep.json"
    if not p.exists():
        return {}
    return {v["name"]: v for v in json.loads(p.read_text()).get("variants", [])}


def reusable(job: dict, prev: dict | None) -> bool:
    """A finished run of the same overrides, the same (unchanged) deck files and parameters."""
    from ..api import deck_digest

    meta_path = Path(job["outdir"]) / "run.json"
    if not meta_path.exists():
        return False
    try:
        meta = json.loads(meta_path.read_text())
        same_files = deck_digest(meta["deck_files"]) == meta["deck_digest"]
    except (OSError, ValueError, KeyError):
        return False
    same_params = (prev or {}).get("params", {}) == job["params"]
    return (meta.get("stop_reason") in FINISHED and same_files and same_params
            and Path(meta.get("deck", "")).resolve() == Path(job["deck"]).resolve()
            and [r.get("set") for r in meta.get("overrides", [])] == job["sets"])


def claim_outdir(outdir: Path, marker: str = "sweep.json") -> None:
    """OUTDIR must be new, empty, or a study folder (holding ``marker``); nothing else is touched."""
    command = marker.split(".")[0]
    if outdir.exists() and not outdir.is_dir():
        raise DeckError(f"{outdir} is a file", Where(str(outdir)), expected=f"a directory for the {command}")
    if outdir.is_dir() and any(outdir.iterdir()) and not (outdir / marker).exists():
        raise DeckError(f"{outdir} is not empty and holds no {marker}: not a folder sphrun {command} wrote",
                        Where(str(outdir)), expected=f"a new or empty -o OUTDIR, or the folder of an earlier {command}")
    outdir.mkdir(parents=True, exist_ok=True)


# ------------------------------------------------------------------------------------------------
# the sweep

def run_sweep(study: Study, client, on_event=None) -> dict:
    """Run every variant not already finished on ``client``; returns the sweep document (sweep.json).

    ``on_event(kind, info)`` is called with ``("start", {"total", "reused", "to_run"})``, ``("done",
    record)`` after each task and ``("tick", {"running"})`` about once a second."""
    claim_outdir(study.outdir)
    prev = previous(study.outdir)
    emit = on_event or (lambda kind, info: None)
    records: dict[str, dict] = {}
    jobs = []
    for v in study.variants:
        job = study.job(v)
        if reusable(job, prev.get(v.name)):
            records[v.name] = {"name": v.name, "outdir": job["outdir"], "reused": True, **folder_record(job["outdir"])}
        else:
            jobs.append(job)
    ref_job = reference_job(study)
    if ref_job is not None and not reusable(ref_job, prev.get("reference")):
        jobs.append(ref_job)
    doc = document(study, records, None, status="running")
    write_tables(study, doc)
    emit("start", {"total": len(study.variants), "reused": len(records), "to_run": len(jobs)})
    t0 = time.perf_counter()
    ran: dict[str, dict] = {}
    try:
        gather(client, jobs, emit, ran)
    except KeyboardInterrupt:  # the finished variants' rows are kept, the others are "not run"
        ran.pop("reference", None)
        doc = document(study, {**records, **ran}, None, status="interrupted")
        write_tables(study, doc)
        raise
    ref_rec = ran.pop("reference", None) if ref_job is not None else None
    records.update(ran)
    wall = time.perf_counter() - t0
    doc = document(study, records, ref_rec, status="done", wall_s=wall, ran=list(ran))
    write_tables(study, doc)
    return doc


def reference_job(study: Study) -> dict | None:
    if study.ref is None or Path(study.ref).suffix.lower() not in DECK_SUFFIXES or not Path(study.ref).is_file():
        return None
    ref = Variant("reference", [], {})
    return study.job(ref, deck=Path(study.ref).resolve(), folder=study.outdir / "reference")


def gather(client, jobs: list[dict], emit, out: dict | None = None) -> dict[str, dict]:
    """Submit one task per job and collect the records (into ``out``) as they finish; Ctrl-C cancels
    the rest."""
    from distributed import wait

    futures = {client.submit(run_variant, j, key=f"sphrun-{j['name']}-{time.time_ns()}", pure=False, retries=0): j
               for j in jobs}
    pending = set(futures)
    out = {} if out is None else out
    try:
        while pending:
            try:
                done, pending = wait(pending, timeout=1.0, return_when="FIRST_COMPLETED")
            except TimeoutError:
                done = set()
            for fut in done:
                rec = _result(fut, futures[fut])
                out[rec["name"]] = rec
                emit("done", rec)
            emit("tick", {"running": _running(client, pending)})
    except KeyboardInterrupt:
        client.cancel(list(pending))
        raise
    return out


def _result(fut, job: dict) -> dict:
    try:
        return fut.result()
    except Exception as exc:  # KilledWorker: the process running it died (the allowed number of times)
        name = type(exc).__name__
        reason = "worker lost" if name == "KilledWorker" else "error"
        return {"name": job["name"], "outdir": job["outdir"], "reused": False, "status": "failed",
                "stop_reason": reason, "exit_code": 3, "message": f"{name}: {exc}"}


def _running(client, pending) -> int:
    try:
        busy = sum(len(v) for v in client.processing().values())
    except Exception:  # an older scheduler without the call: all busy workers
        busy = sum(client.nthreads().values())
    return min(busy, len(pending))


# ------------------------------------------------------------------------------------------------
# the table

def document(study: Study, records: dict[str, dict], ref_rec: dict | None, status: str,
             wall_s: float | None = None, ran: list[str] | None = None) -> dict:
    """sweep.json: the study, every variant's record (in variant order) and, with a reference, errors."""
    from .. import __version__

    rows = []
    for v in study.variants:
        r = records.get(v.name) or {"status": "pending" if status == "running" else "not run", "reused": False,
                                    "outdir": str(study.outdir / v.name)}
        rows.append({**v.as_dict(), **{k: x for k, x in r.items() if k != "name"}})
    doc = {"sphrun_sweep": 1, "sphrun_version": __version__, "status": status, "deck": str(study.deck),
           "command": study.command, "dimensions": study.keys, "endtim": study.endtim,
           "threads_per_variant": study.threads, "variants": rows}
    if ran is not None:
        serial = [records[n].get("wall_s") for n in ran if n in records]
        doc["timing"] = {"wall_s": wall_s, "variants_run": len(ran),
                         "serial_sum_wall_s": sum(w for w in serial if w is not None)}
    if study.ref is not None and status == "done":
        doc["reference"] = _errors(study, rows, ref_rec)
    return doc


def _errors(study: Study, rows: list[dict], ref_rec: dict | None) -> dict:
    """The errors of the finished variants against the reference, by :func:`sphrun.post.compare.compare`."""
    from ..post import compare as C

    ref = study.ref
    if ref_rec is not None or reference_job(study) is not None:
        ref_dir = study.outdir / "reference"
        if ref_rec is not None and ref_rec.get("status") != "finished":
            return {"ref": ref, "error": f"the reference run failed: {ref_rec.get('stop_reason')}: {ref_rec.get('message')}"}
        ref = str(ref_dir)
    done = [r for r in rows if r.get("status") == "finished"]
    if not done:
        return {"ref": ref, "error": "no variant finished"}
    table = C.compare([r["outdir"] for r in done], ref, study.quantities)
    for r, t in zip(done, table["rows"]):
        r["error_pct"] = t["error_pct"]
    return {"ref": study.ref, "label": table["ref"]["label"], "values": table["ref"]["values"],
            "quantities": table["quantities"], "markdown": C.markdown(table)}


def columns(doc: dict) -> tuple[list[str], list[str]]:
    """(metric names in order of first appearance, quantities with errors) of a sweep document."""
    metrics, seen = [], set()
    for r in doc["variants"]:
        for k in r.get("metrics", {}):
            if k not in seen:
                seen.add(k)
                metrics.append(k)
    return metrics, list((doc.get("reference") or {}).get("quantities", []))


def flat_rows(doc: dict) -> list[dict]:
    """One flat row per variant (sweep.csv): name, varied values, status, timing, metrics, errors."""
    metrics, errq = columns(doc)
    out = []
    for r in doc["variants"]:
        row = {"variant": r["name"], **{k: r["values"].get(k) for k in doc["dimensions"]},
               "status": r.get("status"), "stop_reason": r.get("stop_reason"), "reused": r.get("reused"),
               "cycles": r.get("cycles"), "wall_s": r.get("wall_s")}
        row.update({k: r.get("metrics", {}).get(k) for k in metrics})
        row.update({f"{k}_error_pct": (r.get("error_pct") or {}).get(k) for k in errq})
        row["message"] = r.get("message", "") if r.get("status") == "failed" else ""
        out.append(row)
    return out


def _cell(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else ""
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def markdown(doc: dict, quantities: list[str]) -> str:
    """sweep.md: the variants with their status and ``quantities``, failures, and the error table."""
    head = ["variant", *doc["dimensions"], "status", "cycles", "wall [s]", *quantities]
    lines = [f"# sphrun sweep of {doc['deck']}", "", f"`{doc['command']}`" if doc["command"] else "", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in doc["variants"]:
        cells = [r["name"], *(r["values"].get(k, "") for k in doc["dimensions"]),
                 r.get("status", "") + (f" ({r['stop_reason']})" if r.get("status") == "failed" else ""),
                 _cell(r.get("cycles")), _cell(r.get("wall_s")), *(_cell(r.get("metrics", {}).get(q)) for q in quantities)]
        lines.append("| " + " | ".join(cells) + " |")
    failed = [r for r in doc["variants"] if r.get("status") == "failed"]
    if failed:
        lines += ["", "Failed variants:", ""] + [f"- {r['name']}: {r['stop_reason']}: {r.get('message', '')}" for r in failed]
    ref = doc.get("reference")
    if ref:
        lines += ["", f"Errors against {ref.get('label', ref['ref'])} (`--ref {ref['ref']}`):", ""]
        lines.append(ref.get("markdown") or ref.get("error", ""))
    t = doc.get("timing")
    if t:
        lines += ["", f"Wall time {t['wall_s']:.1f} s for {t['variants_run']} runs; the sum of their own wall "
                      f"times (run.json wall_s) is {t['serial_sum_wall_s']:.1f} s."]
    return "\n".join(lines).rstrip() + "\n"


def write_tables(study: Study, doc: dict) -> None:
    """sweep.json, sweep.csv and sweep.md (each written to a temporary name and renamed)."""
    import csv
    import io

    from ..fileio import atomic_write_text
    from ..post.metrics import QUANTITIES

    atomic_write_text(study.outdir / "sweep.json", json.dumps(doc, indent=2) + "\n")
    rows = flat_rows(doc)
    buf = io.StringIO()
    if rows:
        w = csv.DictWriter(buf, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if v is None else repr(v) if isinstance(v, float) else v) for k, v in r.items()})
    atomic_write_text(study.outdir / "sweep.csv", buf.getvalue())
    metrics, _ = columns(doc)
    quantities = [q for q in (study.quantities or QUANTITIES) if q in metrics] or metrics[:6]
    atomic_write_text(study.outdir / "sweep.md", markdown(doc, quantities))
