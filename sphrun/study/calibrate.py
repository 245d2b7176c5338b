"""``sphrun calibrate``: the variant of a deck that best matches a reference, searched on dask.distributed.

* **Search space** (:mod:`sphrun.study.variants`, ``continuous_ok``): ``--vary CARD.FIELD=V1,V2,...``
  (or ``START:STOP:COUNT``) is a discrete choice (FORM, SPHKERN, ...), ``--vary CARD.FIELD=LOW:HIGH``
  a continuous one within bounds (CSLH, the viscosity Q1/Q2, material constants); ``--param`` alike.
  A continuous value is rounded to 6 significant digits (``%g``) before it runs, so the folder name
  of a variant names exactly the value that ran.
* **Objective**: J = Σ_k w_k · |e_k|, e_k = 100·(value_k − ref_k)/ref_k in percent (the paper's table
  errors, :func:`sphrun.post.compare.errors`) for ``--objective METRIC[:WEIGHT],...`` against REF (a
  run folder such as sphrun's FEM, a stored reference, or a deck run once more with ``--endtim``).
  A variant that fails, or lacks one of the metrics, scores :data:`FAILED` and is not ranked.
* **Optimiser**: ``scipy.optimize.differential_evolution`` (Storn & Price 1997) with ``integrality``
  for the discrete choices (an index into the list of values), ``updating="deferred"`` and
  ``polish=False``: each generation is one **round**, its members submitted together as Dask tasks
  through DE's ``workers`` map (:class:`Rounds`); ``--rounds`` generations including the initial
  population (DE may stop earlier, when the population's objectives agree to ``tol``), ``--population``
  members per round (DE takes at least 5), ``--seed`` makes it repeatable. A variant already run (this
  search, or a finished folder of an earlier one with the same overrides and deck files) is not run
  again.
* **Outputs** in OUTDIR: one ``sphrun run`` folder per variant, ``calibrate.json`` (every round's
  members, objectives, the ranking, the best), ``calibrate.md`` (the ranking), ``best.k`` and
  ``best.yaml`` (the deck with the best variant's overrides; an include file holding an overridden
  card is written inline, the others stay ``*INCLUDE``s; ``--endtim`` of the search is not part of
  it) and ``convergence.png`` (best objective per round; needs the ``plot`` extra).

Why differential evolution from scipy rather than optuna: it is in scipy (a dependency most scientific
installs already have; optuna adds a storage layer, SQLAlchemy and alembic), handles bounds and integer
choices natively, evaluates a whole generation through one map call (exactly the "rounds as Dask
tasks" shape) and is deterministic for a seed.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import DeckError, Where
from . import variants as V
from .sweep import Study, claim_outdir, folder_record, gather, reference_job, reusable

FAILED = 1.0e12  # the objective of a variant that failed or lacks a metric (never ranked)


def parse_objective(text: str) -> list[tuple[str, float]]:
    """``METRIC[:WEIGHT],...`` -> [(metric, weight)]; weights default to 1 and must be positive."""
    out = []
    for item in (t.strip() for t in text.split(",")):
        name, _, w = item.partition(":")
        try:
            weight = float(w) if w else 1.0
        except ValueError:
            weight = float("nan")
        if not name or not weight > 0 or not math.isfinite(weight):
            raise DeckError(f"bad objective term {item!r} in --objective {text!r}", Where("--objective"),
                            expected="METRIC[:WEIGHT],... with positive weights, e.g. head_ux_max,tail_vx_max:2")
        out.append((name.strip(), weight))
    return out


@dataclass
class Search:
    study: Study  # deck, OUTDIR, threads, fields, --endtim, --ref (variants are made per round)
    dims: list[V.Dimension]
    fixed_sets: list[str]
    fixed_params: dict
    objective: list[tuple[str, float]]
    rounds: int = 4
    population: int = 8
    seed: int = 0
    ref_values: dict = field(default_factory=dict)
    ref_label: str = ""

    def decode(self, x) -> V.Variant:
        vals = []
        for d, xi in zip(self.dims, x):
            if d.continuous:
                vals.append(f"{min(max(float(xi), d.bounds[0]), d.bounds[1]):.6g}")
            else:
                vals.append(d.values[min(max(int(round(float(xi))), 0), len(d.values) - 1)])
        return V.variant(self.dims, vals, self.fixed_sets, self.fixed_params)

    def score(self, rec: dict) -> tuple[float, dict]:
        from ..post.compare import errors

        if rec.get("status") != "finished":
            return FAILED, {}
        err = errors(rec.get("metrics", {}), self.ref_values, [m for m, _ in self.objective])
        if any(e is None for e in err.values()):
            return FAILED, err
        return sum(w * abs(err[m]) for m, w in self.objective), err


class Rounds:
    """DE's ``workers`` map: one round of Dask tasks per call, results cached by variant name."""

    def __init__(self, search: Search, client, emit):
        self.search, self.client, self.emit = search, client, emit
        self.records: dict[str, dict] = {}
        self.history: list[dict] = []

    def __call__(self, func, xs):  # func (DE's wrapper of the placeholder objective) is not called
        s = self.search
        members = [s.decode(x) for x in xs]
        jobs = {}
        for v in members:
            job = s.study.job(v)
            if v.name in self.records or v.name in jobs:
                continue
            if reusable(job, None):  # a finished folder of an earlier search (without parameters)
                self.records[v.name] = {"name": v.name, "outdir": job["outdir"], "reused": True,
                                        **folder_record(job["outdir"])}
            else:
                jobs[v.name] = job
        self.emit("more", {"to_run": len(jobs)})
        self.records.update(gather(self.client, list(jobs.values()), self.emit))
        scored = [(v, *s.score(self.records[v.name])) for v in members]
        best = min([j for _, j, _ in scored] + [h["best"] for h in self.history[-1:]])
        self.history.append({"round": len(self.history), "tasks": len(jobs), "best": best,
                             "members": [{"name": v.name, "values": v.values, "objective": j, "error_pct": e}
                                         for v, j, e in scored]})
        self.emit("round", {"round": len(self.history) - 1, "tasks": len(jobs), "best": best})
        return [j for _, j, _ in scored]


def _placeholder(x):  # pragma: no cover - every evaluation goes through Rounds
    raise RuntimeError("calibrate evaluates through its Dask rounds only")


def resolve_reference(search: Search, client, emit) -> None:
    """The reference's metric values (a deck given as REF runs first, as the task ``reference``)."""
    from ..post import compare as C

    study = search.study
    job = reference_job(study)
    ref = study.ref
    if job is not None:
        if not reusable(job, None):
            rec = gather(client, [job], emit)["reference"]
            if rec.get("status") != "finished":
                raise DeckError(f"the reference deck {study.ref} did not finish: {rec.get('stop_reason')}: "
                                f"{rec.get('message')}", Where("--ref"), expected="a reference run that finishes")
        ref = job["outdir"]
    search.ref_label, search.ref_values = C.reference(str(ref))
    missing = [m for m, _ in search.objective if search.ref_values.get(m) in (None, 0)]
    if missing:
        have = ", ".join(k for k, v in search.ref_values.items() if v)
        raise DeckError(f"the reference {search.ref_label} has no (non-zero) {', '.join(missing)}", Where("--objective"),
                        expected=f"metrics of the reference: {have}")


def calibrate(search: Search, client, emit=None) -> dict:
    """Run the search; returns the calibrate.json document (also written, with the other outputs)."""
    import numpy as np
    from scipy.optimize import differential_evolution

    study = search.study
    emit = emit or (lambda kind, info: None)
    claim_outdir(study.outdir, "calibrate.json")
    _write_json(study.outdir, {"sphrun_calibrate": 1, "status": "running", "command": study.command})
    if not search.ref_values:
        resolve_reference(search, client, emit)
    bounds = [d.bounds if d.continuous else (0, len(d.values) - 1) for d in search.dims]
    integrality = np.array([not d.continuous for d in search.dims])
    ndim = len(search.dims)
    rounds = Rounds(search, client, emit)
    t0 = time.perf_counter()
    res = differential_evolution(_placeholder, bounds, maxiter=max(0, search.rounds - 1),
                                 popsize=max(1, math.ceil(search.population / ndim)), rng=search.seed,
                                 integrality=integrality, updating="deferred", workers=rounds, polish=False,
                                 init="latinhypercube")
    doc = document(search, rounds, res, time.perf_counter() - t0)
    write_outputs(search, doc, rounds.history)
    return doc


def document(search: Search, rounds: Rounds, res, wall_s: float) -> dict:
    from .. import __version__

    seen: dict[str, dict] = {}
    for h in rounds.history:
        for m in h["members"]:
            seen.setdefault(m["name"], {**m, "round": h["round"]})
    ranked = sorted((m for m in seen.values() if m["objective"] < FAILED), key=lambda m: (m["objective"], m["name"]))
    failed = [{"name": n, "stop_reason": r.get("stop_reason"), "message": r.get("message")}
              for n, r in rounds.records.items() if r.get("status") != "finished"]
    best = ranked[0] if ranked else None
    if best is not None:
        chosen = _variant_of(search, best["values"])
        best = {**best, "sets": chosen.sets, "params": chosen.params}
    return {"sphrun_calibrate": 1, "sphrun_version": __version__, "status": "done", "command": search.study.command,
            "deck": str(search.study.deck), "endtim": search.study.endtim,
            "reference": {"ref": search.study.ref, "label": search.ref_label,
                          "values": {m: search.ref_values.get(m) for m, _ in search.objective}},
            "objective": [{"metric": m, "weight": w} for m, w in search.objective],
            "dimensions": [{"key": d.key, "values": list(d.values), "bounds": d.bounds} for d in search.dims],
            "optimiser": {"method": "scipy.optimize.differential_evolution", "seed": search.seed,
                          "population": len(rounds.history[0]["members"]) if rounds.history else 0,
                          "rounds": len(rounds.history), "message": str(res.message), "nfev": int(res.nfev)},
            "wall_s": wall_s, "runs": sum(h["tasks"] for h in rounds.history),
            "rounds": [{k: h[k] for k in ("round", "tasks", "best", "members")} for h in rounds.history],
            "ranking": ranked, "failed": failed, "best": best}


def _variant_of(search: Search, values: dict) -> V.Variant:
    return V.variant(search.dims, [values[d.key] for d in search.dims], search.fixed_sets, search.fixed_params)


def _write_json(outdir: Path, doc: dict) -> None:
    from ..fileio import atomic_write_text

    atomic_write_text(outdir / "calibrate.json", json.dumps(doc, indent=2) + "\n")


def write_outputs(search: Search, doc: dict, history: list[dict]) -> None:
    from ..fileio import atomic_write_text

    out = search.study.outdir
    _write_json(out, doc)
    if doc["best"] is not None:
        write_best(search.study.deck, doc["best"]["sets"], doc["best"]["params"], out)
    atomic_write_text(out / "calibrate.md", markdown(doc))
    plot = convergence_plot(history, out / "convergence.png")
    doc["convergence_plot"] = str(plot) if plot else None
    _write_json(out, doc)


def write_best(deck_path: Path, sets: list[str], params: dict, outdir: Path) -> list[Path]:
    """best.k and best.yaml: the deck with ``sets`` applied, through sphrun convert's writers."""
    from ..deck import load_deck, save_deck
    from ..deck.overrides import apply_sets

    deck = load_deck(deck_path, params)
    apply_sets(deck, list(sets))
    touched = {e.origin for e in deck.entries
               if e.origin is not None and any(w.file.startswith("--set") for w in e.field_where.values())}
    for e in deck.entries:  # an include holding an overridden card is written inline, whole
        if e.origin in touched:
            e.origin = None
    paths = [outdir / "best.k", outdir / "best.yaml"]
    for p in paths:
        save_deck(deck, p)
    return paths


def markdown(doc: dict, top: int = 20) -> str:
    keys = [d["key"] for d in doc["dimensions"]]
    metrics = [o["metric"] for o in doc["objective"]]
    terms = " + ".join(f"{o['weight']:g}·|e({o['metric']})|" for o in doc["objective"])
    lines = [f"# sphrun calibrate of {doc['deck']}", "", f"`{doc['command']}`", "",
             f"Objective J = {terms} (errors in % against {doc['reference']['label']}); "
             f"{doc['optimiser']['method']}, {doc['optimiser']['rounds']} rounds of {doc['optimiser']['population']}, "
             f"{doc['runs']} runs, {doc['wall_s']:.1f} s.", "",
             "| rank | variant | " + " | ".join(keys) + " | J | " + " | ".join(f"{m} Er. [%]" for m in metrics) + " |",
             "|" + "---|" * (3 + len(keys) + len(metrics))]
    for i, m in enumerate(doc["ranking"][:top], 1):
        errs = [f"{m['error_pct'][k]:+.2f}" for k in metrics]
        lines.append(f"| {i} | {m['name']} | " + " | ".join(str(m["values"][k]) for k in keys)
                     + f" | {m['objective']:.4g} | " + " | ".join(errs) + " |")
    if doc["failed"]:
        lines += ["", "Failed variants:", ""] + [f"- {f['name']}: {f['stop_reason']}: {f['message']}" for f in doc["failed"]]
    return "\n".join(lines) + "\n"


def convergence_plot(history: list[dict], path: Path) -> Path | None:
    """Best objective so far and each round's best against the round; None without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    rounds = [h["round"] for h in history]
    round_best = [min((m["objective"] for m in h["members"] if m["objective"] < FAILED), default=math.nan)
                  for h in history]
    so_far = [h["best"] if h["best"] < FAILED else math.nan for h in history]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(rounds, so_far, "o-", label="best so far")
    ax.plot(rounds, round_best, "s--", alpha=0.6, label="best of the round")
    for h in history:
        ok = [m["objective"] for m in h["members"] if m["objective"] < FAILED]
        ax.scatter([h["round"]] * len(ok), ok, s=8, color="grey", alpha=0.5,
                   label="a variant" if h is history[0] else None)
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("round")
    ax.set_ylabel("objective J [%]")
    if all(v > 0 for v in so_far if not math.isnan(v)):
        ax.set_yscale("log")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
