"""The click group ``sphrun`` and its commands (``kernels`` is in :mod:`sphrun.cli.kernels`); :func:`main`
is the console entry point."""

from __future__ import annotations

import sys

import click

from .. import __version__, signals
from .. import log as _log
from ..errors import SphrunError
from .console import console_out
from .kernels import kernels as kernels_cmd
from .render import render_error
from .study import calibrate_cmd, sweep_cmd


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="sphrun")
@click.option("-v", "--verbose", count=True, help="More messages on stderr (debug).")
@click.option("-q", "--quiet", is_flag=True, help="Only warnings and errors on stderr; no progress bar.")
@click.pass_context
def cli(ctx, verbose: int, quiet: bool) -> None:
    """sphrun: batch SPH for impact and solid mechanics, driven by LS-DYNA-style decks."""
    from .. import log

    log.configure(verbose, quiet)
    ctx.obj = {"quiet": quiet, "verbose": verbose}


@cli.command("convert")
@click.argument("src", type=click.Path(dir_okay=False))
@click.argument("dst", type=click.Path(dir_okay=False))
@click.option("--lsdyna", is_flag=True,
              help="Write a deck LS-DYNA itself can read: generators expanded, history points as ids, "
                   "other sphrun extensions dropped with a warning each.")
@click.option("--param", "params", multiple=True, metavar="NAME=V", help="Set a *PARAMETER.")
def convert_cmd(src: str, dst: str, lsdyna: bool, params: tuple[str, ...]) -> None:
    """Convert a deck between the .k and YAML syntaxes (by file suffix)."""
    from .. import api

    api.convert(src, dst, lsdyna=lsdyna, params=_params(params))
    _log.info(f"wrote {dst}")


@cli.command("cards")
@click.argument("keyword", required=False)
@click.option("--markdown", is_flag=True, help="Print the whole schema as the markdown docs page.")
def cards_cmd(keyword: str | None, markdown: bool) -> None:
    """Show the card schema: every keyword, or one keyword's cards with defaults and docs."""
    from rich.table import Table

    from ..deck import REGISTRY, cards
    from ..deck.reader import unknown_keyword
    from ..errors import Where

    if markdown:
        click.echo(cards.markdown(), nl=False)
        return
    console = console_out()
    if keyword is None:
        t = Table(title="sphrun keywords", show_lines=False)
        for col in ("keyword", "group", "options", "effect", "description"):
            t.add_column(col)
        for kw in sorted(REGISTRY, key=lambda k: (k.group, k.name)):
            t.add_row("*" + kw.name, kw.group, " ".join("_" + o.name for o in kw.options), kw.effect, kw.doc)
        console.print(t)
        return
    r = REGISTRY.resolve(keyword.lstrip("*"))
    if r is None:
        raise unknown_keyword(keyword.lstrip("*"), Where("command line"))
    kw = r[0]
    console.print(f"[bold]*{kw.name}[/bold]" + (f"  (aliases: {', '.join(kw.aliases)})" if kw.aliases else ""))
    console.print(kw.doc)
    for head, c in cards.keyword_cards(kw):
        t = Table(title=head, title_justify="left")
        for col in ("field", "columns", "type", "default", "allowed", "meaning"):
            t.add_column(col, overflow="fold")
        for row in cards.card_rows(c):
            t.add_row(*row)
        console.print(t)


@cli.command("check")
@click.argument("deck", type=click.Path(dir_okay=False))
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document on stdout and nothing else.")
@click.option("--set", "sets", multiple=True, metavar="CARD.FIELD=V", help="Override a card field.")
@click.option("--param", "params", multiple=True, metavar="NAME=V", help="Set a *PARAMETER.")
@click.option("--lenient", is_flag=True, help="Warn instead of failing on physics sphrun does not implement.")
def check_cmd(deck: str, as_json: bool, sets, params, lenient: bool) -> None:
    """Build the model a deck describes and report it: parts, counts, mass, h0, time step, history points."""
    import json

    from .. import api

    rep = api.check(deck, list(sets), _params(params), lenient)
    if as_json:
        click.echo(json.dumps(rep, indent=2))
        return
    _print_check(rep)


def _print_check(rep: dict) -> None:
    from rich.table import Table

    con = console_out()
    con.print(f"[bold]{rep['deck']}[/bold]: {rep['title']}")
    con.print(f"{rep['particles']} SPH particles, {rep['nodes']} nodes, {rep['elements']} hexahedra")
    t = Table(title="parts", title_justify="left")
    for col in ("pid", "name", "kind", "count", "material", "kernel", "h0", "mass", "mass from geometry", "volume"):
        t.add_column(col)
    for p in rep["parts"]:
        gm = p["geometry_mass"]
        t.add_row(str(p["pid"]), p["name"], p["kind"], str(p["count"]), p["material"]["type"], p.get("kernel", ""),
                  f"{p['h0']:.6g}" if p["h0"] else "", f"{p['mass']:.6g}",
                  f"{gm:.6g} ({100 * (p['mass'] / gm - 1):+.3f} %)" if gm else "n/a", f"{p['volume']:.6g}")
    con.print(t)
    if rep["particles"]:
        con.print(f"FORM {rep['form']}: {rep['form_name']}")
        rn = rep.get("reference_neighbours")
        if rn:
            con.print(f"reference neighbours per particle (FORM 7/8, fixed): min {rn['min']}, mean {rn['mean']:.1f}, "
                      f"max {rn['max']}")
    if rep["dt_estimate"]:
        con.print(f"stable time step ~ {rep['dt_estimate']:.4g} (controlled by {rep['dt_controlled_by']}); "
                  f"~ {rep['steps_estimate']} steps to ENDTIM {rep['endtim']:g}")
    if rep["history_points"]:
        con.print("history points: " + ", ".join(f"{h['name']} = {h['kind']} {h['id']}" for h in rep["history_points"]))
    if rep["overrides"]:
        con.print("overrides: " + ", ".join(r["set"] for r in rep["overrides"]))
    con.print("[bold]interpretations[/bold]")
    for n in rep["interpretations"]:
        con.print("  - " + n, highlight=False)


@cli.command("run")
@click.argument("deck", type=click.Path(dir_okay=False))
@click.option("-o", "outdir", type=click.Path(file_okay=False), default=None,
              help="Output directory (default: <deck stem>.out/ in the current directory).")
@click.option("--set", "sets", multiple=True, metavar="CARD.FIELD=V", help="Override a card field.")
@click.option("--param", "params", multiple=True, metavar="NAME=V", help="Set a *PARAMETER.")
@click.option("--endtim", type=float, default=None, help="Same as --set CONTROL_TERMINATION.ENDTIM=T.")
@click.option("--threads", type=int, default=None,
              help="Numba threads, fixed (default: all cores, switching to one thread while one measures faster, "
                   "as on a busy machine; the results are the same bits at any count). sphrun starts the threads "
                   "with OMP_WAIT_POLICY=PASSIVE and GOMP_SPINCOUNT=30000 unless you set a wait policy or layer "
                   "yourself, so they spin briefly, then sleep while they wait: bench/README.md, Threading.")
@click.option("--no-fields", is_flag=True, help="Write no field state at all (neither fields/ VTU nor the d3plot family; shape metrics then need a run with fields).")
@click.option("--overwrite", is_flag=True,
              help="Replace a previous run's files in OUTDIR (only those its run.json lists; anything else "
                   "there makes the run refuse to start, deleting nothing).")
@click.option("--restart", type=click.Path(dir_okay=False), default=None, help="Continue a run in place from one of its restart dumps (OUTDIR/d3dump/d3dumpNN); "
                   "default OUTDIR: the folder holding that d3dump/.")
@click.option("--lenient", is_flag=True, help="Warn instead of failing on physics sphrun does not implement.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@click.option("--plot", "plot", is_flag=True, help="Draw the default figures (sphrun plot) into OUTDIR at the end.")
def run_cmd(deck, outdir, sets, params, endtim, threads, no_fields, overwrite, restart, lenient, quiet, plot):
    """Run a deck to its termination time; writes LS-DYNA-style histories, fields and run.json."""
    from .. import api
    from ..solver.integrator import STOP_EXIT

    quiet = quiet or bool((click.get_current_context().obj or {}).get("quiet"))
    con = console_out() if not quiet else None
    if con is not None and sys.stderr.isatty():
        from .progress import RunProgress

        with RunProgress() as bar:
            res = _run(api, deck, outdir, sets, params, endtim, threads, no_fields, overwrite, bar, lenient, restart)
    else:
        res = _run(api, deck, outdir, sets, params, endtim, threads, no_fields, overwrite, None, lenient, restart)
    _print_run(res, con)
    if plot:
        for p in api.plot_run(res.outdir):
            _log.info(f"wrote {p}")
    code = STOP_EXIT.get(res.stop_reason, 3)
    if code:
        raise SystemExit(code)


def _run(api, deck, outdir, sets, params, endtim, threads, no_fields, overwrite, observer, lenient, restart):
    return api.run(deck, outdir, list(sets), _params(params), endtim, threads, not no_fields, overwrite,
                   observer, lenient, command=" ".join(sys.argv), restart=restart)


def _print_run(res, con) -> None:
    from rich.table import Table

    st = res.state
    t = Table(title=f"sphrun run: {res.stop_reason}", title_justify="left")
    t.add_column("quantity")
    t.add_column("value", justify="right")
    rows = [("stop reason", res.stop_reason), ("message", res.message), ("cycles", str(res.cycles)),
            ("simulated time", f"{st.t:.6e}"), ("wall time [s]", f"{res.wall_s:.2f}"),
            ("particle-steps/s", f"{res.particle_steps_per_s:.3e}"), ("neighbour builds", str(res.neighbour_builds)),
            ("kinetic energy", f"{st.kinetic_energy:.6e}"), ("internal energy", f"{st.internal_energy:.6e}"),
            ("stonewall energy", f"{st.stonewall_energy:.6e}"), ("total energy", f"{st.total_energy:.6e}"),
            ("energy ratio", f"{st.energy_ratio:.5f}"), ("output", str(getattr(res, "outdir", "")))]
    for k, v in rows:
        t.add_row(k, v)
    if con is None:
        from rich.console import Console

        con = Console(stderr=True, width=160)
    con.print(t)


@cli.command("compare")
@click.argument("runs", nargs=-1, required=True, type=click.Path(file_okay=False))
@click.option("--ref", required=True, help="Reference: a run directory, a stored reference name/JSON, or an LS-DYNA nodout.")
@click.option("--paper", is_flag=True, help="Add the seed paper's LS-DYNA values as separate, labelled rows.")
@click.option("--format", "fmt", type=click.Choice(["table", "markdown", "csv", "json"]), default="table")
@click.option("--quantity", "quantities", multiple=True, help="Quantities to compare (default: the paper's four).")
@click.option("--partial", is_flag=True,
              help="Compare runs that did not finish (stopped early, or killed) too, with a warning; "
                   "by default such a run is refused.")
def compare_cmd(runs, ref, paper, fmt, quantities, partial):
    """Error table of runs against a reference, in the shape of the seed paper's Tables 1-2."""
    import json

    from ..post import compare as C

    table = C.compare(list(runs), ref, list(quantities) or None, paper, partial=partial)
    if fmt == "json":
        click.echo(json.dumps(C.json_rows(table), indent=2))
    elif fmt == "markdown":
        click.echo(C.markdown(table), nl=False)
    elif fmt == "csv":
        click.echo(C.csv_text(table), nl=False)
    else:
        from rich.table import Table

        g = C.grid(table)
        t = Table(title=f"sphrun compare (errors relative to {table['ref']['label']})", title_justify="left")
        for h in g[0]:
            t.add_column(h, justify="right" if h != "model" else "left")
        for r in g[1:]:
            t.add_row(*r)
        console_out().print(t)


@cli.command("plot")
@click.argument("runs", nargs=-1, required=True, type=click.Path(file_okay=False))
@click.option("-o", "output", type=click.Path(dir_okay=False), default=None,
              help="PNG to write (default: <first run>_<what>.png in the current directory).")
@click.option("--what", type=click.Choice(["histories", "energy", "wall", "shape"]), default="histories",
              help="histories: x-displacement and x-velocity of the history points; energy: glstat's balance; "
                   "wall: rigid-wall normal force; shape: the deformed bar at --times, coloured by --field.")
@click.option("--point", default=None, help="Only this history point (name or id).")
@click.option("--times", default=None, metavar="T1,T2,...", help="shape: the field states nearest these times.")
@click.option("--field", default="plastic_strain", help="shape: the field that colours the points.")
@click.option("--tmax", type=float, default=None, help="Limit the time axis to [0, TMAX] (the curves keep every sample).")
def plot_cmd(runs, output, what, point, times, field, tmax):
    """Figures of one or several run folders (matplotlib; pip install 'sphrun[plot]')."""
    from .. import api
    from ..errors import DeckError, Where

    try:
        tlist = [float(t) for t in times.split(",")] if times else None
    except ValueError:
        raise DeckError(f"--times {times}", Where("--times"), expected="comma-separated times, e.g. 0,1e-3,3e-3") from None
    _log.info(f"wrote {api.plot(list(runs), what, output, point, tlist, field, tmax)}")


@cli.command("bench")
@click.option("--quick", is_flag=True, help="A smoke run: the paper case for a few cycles.")
@click.option("--case", "cases", multiple=True,
              help="Run only these cases (taylor_bar_4k, taylor_bar_32k, taylor_bar_256k, taylor_bar_4k_form7).")
@click.option("--loaded", is_flag=True,
              help="Also run the case (default: the paper case) beside two CPU-bound helper processes that bench "
                   "starts and stops itself, with the default threads and with one thread.")
@click.option("--loaded-only", is_flag=True, help="As --loaded, without the idle numbers.")
def bench_cmd(quick: bool, cases, loaded: bool, loaded_only: bool) -> None:
    """Throughput, scaling and start-up of the solver, printed as one JSON list on stdout."""
    from ..study import bench

    unknown = [c for c in cases if c not in bench.CASES]
    if unknown:
        from ..errors import DeckError, Where

        raise DeckError(f"unknown bench case {unknown[0]}", Where("--case"), expected=", ".join(bench.CASES))
    click.echo(bench.main(quick, list(cases) or None, loaded=loaded or loaded_only, idle=not loaded_only))


@cli.command("validate")
@click.argument("cases", nargs=-1)
@click.option("--reuse", is_flag=True, help="Keep runs in validation/runs/ that already finished.")
@click.option("--store", "store_refs", is_flag=True, help="Store each run's metrics in validation/references/.")
def validate_cmd(cases, reuse: bool, store_refs: bool) -> None:
    """Run validation cases (default: all of validation/cases/) and write validation/report.md."""
    from ..study import validate

    validate.validate(list(cases) or None, reuse=reuse, store_refs=store_refs,
                      log=_log.info)
    _log.info(f"wrote {validate.REPORT}")


def _params(items: tuple[str, ...]) -> dict:
    """--param NAME=V pairs (typed like YAML parameters: integer, real or text)."""
    from ..deck.yamlfile import _infer
    from ..errors import DeckError, Where

    out = {}
    for it in items:
        if "=" not in it:
            raise DeckError(f"bad --param {it!r}", Where("--param"), expected="NAME=VALUE")
        k, v = it.split("=", 1)
        out[k.strip()] = _infer(v.strip())[0]
    return out


cli.add_command(kernels_cmd)
cli.add_command(sweep_cmd)
cli.add_command(calibrate_cmd)


def main(argv: list[str] | None = None) -> int:
    """Console entry point: run the click group, turning user errors into exit code 2.

    SIGTERM and SIGHUP end a command as Ctrl-C does (:mod:`sphrun.signals`, installed here unless
    the process did it already): a run stops with ``interrupted`` and its outputs written; before or
    outside a run, one line on stderr. Both exit with 130."""
    restore = signals.install()
    try:
        return _main(argv)
    finally:
        restore()


def _main(argv: list[str] | None) -> int:
    try:
        cli.main(args=argv, prog_name="sphrun", standalone_mode=False)
    except SphrunError as err:
        click.echo(render_error(err), err=True)
        return err.exit_code
    except (click.exceptions.Abort, KeyboardInterrupt):
        return _interrupted()
    except click.ClickException as err:
        err.show()
        return 2
    except OSError as err:  # the machine, not the input: a full disk, a folder that became read-only
        name = f" {err.filename}:" if getattr(err, "filename", None) else ""
        click.echo(f"error:{name} {err.strerror or err} (sphrun could not write its outputs; what was written "
                   "before stays in place, run.json says how far the run got)", err=True)
        return 3
    except SystemExit as exc:  # run: the stop reason's exit code
        return int(exc.code or 0)
    except Exception as exc:  # a signal's KeyboardInterrupt wrapped on its way up (signals.interrupted)
        if not signals.interrupted(exc):
            raise
        return _interrupted()
    return 0


def _interrupted() -> int:
    """One line on stderr naming the signal, and the exit code of an interrupted command."""
    sig = signals.received()
    click.echo("interrupted" + (f" ({sig})" if sig else ""), err=True)
    return 130


def _entry() -> None:  # pragma: no cover - the former console script; now sphrun.__main__:main
    signals.install()
    sys.exit(main())
