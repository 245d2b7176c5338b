"""``sphrun sweep`` and ``sphrun calibrate``: thin click commands over :mod:`sphrun.study.sweep` and
:mod:`sphrun.study.calibrate`, with a rich progress view (done / running / failed, ETA) on stderr.

Exit codes of ``sweep``: 0 when every variant finished, 3 when any failed (its row says why; the
table is written all the same), 2 for a mistake in the command itself (nothing run), 130 on Ctrl-C
(the unfinished tasks cancelled, the table of the finished ones written).
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from .console import console_out

_COMMON = [
    click.option("--set", "sets", multiple=True, metavar="CARD.FIELD=V", help="A fixed override of every variant."),
    click.option("--param", "params", multiple=True, metavar="NAME=V[,V...]",
                 help="A *PARAMETER: one value for every variant, or a list / START:STOP:COUNT range to vary."),
    click.option("--endtim", type=float, default=None, help="Same as --set CONTROL_TERMINATION.ENDTIM=T."),
    click.option("-o", "outdir", type=click.Path(file_okay=False), default=None, help="Output folder."),
    click.option("--workers", type=int, default=None, help="Local worker processes (default: one per core)."),
    click.option("--scheduler", default=None, metavar="ADDRESS", help="Use the running Dask cluster at ADDRESS."),
    click.option("--threads-per-worker", "threads", type=int, default=1, show_default=True,
                 help="Numba threads of each run."),
    click.option("--dashboard-address", default="127.0.0.1:8787", show_default=True,
                 help="Where a local cluster's dashboard listens."),
    click.option("--no-fields", is_flag=True, help="Do not write field states (none at all: no final_length / face_diameter metrics)."),
    click.option("--lenient", is_flag=True, help="Warn instead of failing on physics sphrun does not implement."),
    click.option("--quiet", is_flag=True, help="No progress view."),
]


def _common(f):
    for opt in reversed(_COMMON):
        f = opt(f)
    return f


class _Progress:
    """The rich progress view of a study's tasks: done / running / failed and the ETA."""

    def __init__(self, quiet: bool, label: str):
        from rich.console import Console

        self.err = Console(stderr=True, width=160 if not sys.stderr.isatty() else None)
        self.quiet, self.label, self.bar, self.task = quiet, label, None, None
        self.done = self.failed = self.running = 0

    def __call__(self, kind: str, info: dict) -> None:
        if kind == "start":
            self.err.print(f"{self.label}: {info['total']} variants, {info['reused']} finished already, "
                           f"{info['to_run']} task{'s' if info['to_run'] != 1 else ''} to run", highlight=False)
            if not self.quiet and info["to_run"]:
                self._start(info["to_run"])
        elif kind == "done":
            self.done += 1
            if info.get("status") != "finished":
                self.failed += 1
                self.err.print(f"  {info['name']}: {info.get('stop_reason')}: {info.get('message', '')}", highlight=False)
        elif kind == "more" and not self.quiet and info["to_run"]:  # calibrate: the next round's tasks
            self._start(info["to_run"])
        elif kind == "tick":
            self.running = info["running"]
        elif kind == "round":
            self.err.print(f"round {info['round']}: {info['tasks']} tasks, best so far {info['best']:.6g}", highlight=False)
        if self.bar is not None and kind in ("done", "tick"):
            self.bar.update(self.task, completed=self.done, done=self.done, running=self.running, failed=self.failed)

    def _start(self, total: int) -> None:
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        if self.bar is None:
            self.bar = Progress(TextColumn(self.label), BarColumn(),
                                TextColumn("{task.fields[done]} done / {task.fields[running]} running / "
                                           "{task.fields[failed]} failed"),
                                TextColumn("ETA"), TimeRemainingColumn(), console=self.err, transient=False)
            self.bar.start()
            self.task = self.bar.add_task(self.label, total=total, done=0, running=0, failed=0)
        else:
            self.bar.update(self.task, total=(self.bar.tasks[0].total or 0) + total)

    def stop(self) -> None:
        if self.bar is not None:
            self.bar.stop()


@click.command("sweep")
@click.argument("deck", type=click.Path(dir_okay=False))
@click.option("--vary", "varies", multiple=True, metavar="CARD.FIELD=V1,V2|START:STOP:COUNT",
              help="A varied field: a list, or COUNT values from START to STOP (ends included).")
@click.option("--zip", "zipped", is_flag=True, help="Pair the --vary lists instead of their cartesian product.")
@click.option("--ref", default=None, help="Reference of the error table: a run folder, a stored reference, an "
              "LS-DYNA nodout, or a deck (run once more with --endtim).")
@click.option("--quantity", "quantities", multiple=True, help="Quantities of the error table (default: the paper's four).")
@_common
def sweep_cmd(deck, varies, zipped, ref, quantities, sets, params, endtim, outdir, workers, scheduler, threads,
              dashboard_address, no_fields, lenient, quiet):
    """Run every variant of a deck on dask.distributed and tabulate their metrics."""
    from ..study import cluster, variants
    from ..study import sweep as S

    cluster.require("sweep")
    fixed_sets, fixed_params, dims = _split(varies, sets, params)
    study = S.Study(Path(deck).resolve(), Path(outdir or Path(deck).stem + ".sweep").resolve(),
                    variants.expand(dims, zipped, fixed_sets, fixed_params), [d.key for d in dims], threads,
                    not no_fields, lenient, endtim, ref, list(quantities) or None, " ".join(["sphrun", *sys.argv[1:]]))
    _check_deck(deck)
    doc = _on_cluster("sweep", quiet, (workers, scheduler, threads, dashboard_address),
                      lambda client, progress: S.run_sweep(study, client, progress))
    _print_sweep(doc, study)
    if any(r.get("status") != "finished" for r in doc["variants"]):
        raise SystemExit(3)


def _split(varies, sets, params, continuous_ok: bool = False):
    """(fixed --set specs, fixed --param values, the varied dimensions) of the command line: a
    ``--param`` of one value is fixed (and for calibrate, a ``--vary`` of one value too)."""
    from ..errors import DeckError, Where
    from ..study import variants

    dims = variants.parse_dimensions(list(varies), list(params), continuous_ok)
    fixed = [d for d in dims if not d.continuous and len(d.values) == 1
             and (d.option == "--param" or continuous_ok)]
    one = variants.variant(fixed, [d.values[0] for d in fixed], list(sets), {})
    dims = [d for d in dims if d not in fixed]
    if not dims:
        raise DeckError("nothing is varied", Where("--vary"), expected="at least one --vary CARD.FIELD=V1,V2 "
                        "or --param NAME=V1,V2" + (" or an interval CARD.FIELD=LOW:HIGH" if continuous_ok else ""))
    return one.sets, one.params, dims


def _on_cluster(label: str, quiet: bool, where: tuple, work):
    """``work(client, progress)`` on the cluster ``where`` = (workers, scheduler, threads, dashboard)."""
    from ..study import cluster

    progress = _Progress(quiet, label)
    with cluster.connect(*where) as (client, desc):
        progress.err.print(desc, highlight=False)
        try:
            return work(client, progress)
        finally:
            progress.stop()


def _check_deck(deck: str) -> None:
    from ..errors import DeckError, Where

    if not Path(deck).is_file():
        raise DeckError(f"deck {deck} does not exist", Where(deck), expected="a .k or .yaml deck file")


def _print_sweep(doc: dict, study) -> None:
    from rich.table import Table

    from ..post.metrics import QUANTITIES
    from ..study.sweep import _cell, columns

    metrics, errq = columns(doc)
    q = [k for k in (study.quantities or QUANTITIES) if k in metrics]
    t = Table(title=f"sphrun sweep: {study.outdir}", title_justify="left")
    for h in ["variant", "status", "wall [s]", *q, *(f"{k} Er.[%]" for k in errq)]:
        left = h in ("variant", "status")
        t.add_column(h, justify="left" if left else "right", no_wrap=left)
    for r in doc["variants"]:
        st = r.get("status", "") + (f" ({r.get('stop_reason')})" if r.get("status") == "failed" else "")
        err = r.get("error_pct") or {}
        t.add_row(r["name"], st, _cell(r.get("wall_s")), *(_cell(r.get("metrics", {}).get(k)) for k in q),
                  *("-" if err.get(k) is None else f"{err[k]:+.2f}" for k in errq))
    con = console_out()
    con.print(t)
    tm = doc.get("timing")
    if tm and tm["variants_run"]:
        con.print(f"wall time {tm['wall_s']:.1f} s for {tm['variants_run']} runs (their own wall times add up to "
                  f"{tm['serial_sum_wall_s']:.1f} s)", highlight=False)
    click.echo("wrote " + ", ".join(str(study.outdir / f) for f in ("sweep.csv", "sweep.md", "sweep.json")), err=True)


@click.command("calibrate")
@click.argument("deck", type=click.Path(dir_okay=False))
@click.option("--ref", required=True, help="Reference: a run folder (e.g. sphrun's FEM), a stored reference, an LS-DYNA "
              "nodout, or a deck (run once more with --endtim).")
@click.option("--vary", "varies", multiple=True, metavar="CARD.FIELD=V1,V2|LOW:HIGH",
              help="A discrete choice (list or START:STOP:COUNT) or a continuous interval LOW:HIGH.")
@click.option("--objective", required=True, metavar="METRIC[:WEIGHT],...",
              help="Minimise the weighted sum of |error %| of these metrics against the reference.")
@click.option("--rounds", type=click.IntRange(1), default=4, show_default=True,
              help="Rounds (generations of differential evolution, the first population included).")
@click.option("--population", type=click.IntRange(1), default=8, show_default=True,
              help="Variants per round (at least 5).")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the search.")
@_common
def calibrate_cmd(deck, ref, varies, objective, rounds, population, seed, sets, params, endtim, outdir, workers,
                  scheduler, threads, dashboard_address, no_fields, lenient, quiet):
    """Search discrete and continuous deck choices that minimise the error against a reference."""
    from ..study import calibrate as K
    from ..study import cluster
    from ..study import sweep as S

    cluster.require("calibrate", ("distributed", "scipy"))
    fixed_sets, fixed_params, dims = _split(varies, sets, params, continuous_ok=True)
    _check_deck(deck)
    study = S.Study(Path(deck).resolve(), Path(outdir or Path(deck).stem + ".calibrate").resolve(), [],
                    [d.key for d in dims], threads, not no_fields, lenient, endtim, ref, None,
                    " ".join(["sphrun", *sys.argv[1:]]))
    search = K.Search(study, dims, fixed_sets, fixed_params, K.parse_objective(objective), rounds, population, seed)
    if S.reference_job(study) is None:  # a folder or stored reference: checked before any cluster starts
        K.resolve_reference(search, None, None)
    doc = _on_cluster("calibrate", quiet, (workers, scheduler, threads, dashboard_address),
                      lambda client, progress: K.calibrate(search, client, progress))
    _print_ranking(doc, study.outdir)


def _print_ranking(doc: dict, outdir: Path) -> None:
    from rich.table import Table

    keys = [d["key"] for d in doc["dimensions"]]
    metrics = [o["metric"] for o in doc["objective"]]
    t = Table(title=f"sphrun calibrate: ranking against {doc['reference']['label']}", title_justify="left")
    for h in ["rank", "variant", *keys, "J [%]", *(f"{m} Er.[%]" for m in metrics)]:
        t.add_column(h, justify="left" if h == "variant" else "right", no_wrap=h == "variant")
    for i, m in enumerate(doc["ranking"][:10], 1):
        t.add_row(str(i), m["name"], *(str(m["values"][k]) for k in keys), f"{m['objective']:.4g}",
                  *(f"{m['error_pct'][k]:+.2f}" for k in metrics))
    con = console_out()
    con.print(t)
    for f in doc["failed"]:
        con.print(f"failed: {f['name']}: {f['stop_reason']}: {f['message']}", highlight=False)
    o = doc["optimiser"]
    con.print(f"{o['method']}: {o['rounds']} rounds of {o['population']}, {doc['runs']} runs, {doc['wall_s']:.1f} s "
              f"({o['message']})", highlight=False)
    if doc["best"] is None:
        click.echo("no variant finished: no best deck written", err=True)
        raise SystemExit(3)
    files = ["best.k", "best.yaml", "calibrate.json", "calibrate.md"] + (["convergence.png"] if doc.get("convergence_plot") else [])
    click.echo("best: " + doc["best"]["name"] + "; wrote " + ", ".join(str(outdir / f) for f in files), err=True)
    if not doc.get("convergence_plot"):
        click.echo("no convergence plot: matplotlib is not installed (pip install 'sphrun[plot]')", err=True)
