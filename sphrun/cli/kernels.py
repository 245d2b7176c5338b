"""``sphrun kernels``: the kernel table (support, alpha, the seven properties with verdicts).

* default: a rich table on stdout, followed by the details of every failed property;
* ``--json``: one JSON document on stdout, a list with one object per kernel (``name``, ``code``,
  ``support`` (null when infinite), ``alpha`` [1D, 2D, 3D], ``properties`` {name: {value, ok,
  detail, ...}}, ``neighbours`` at CSLH 1.2, ...); nothing else is written to stdout;
* ``--plot DIR``: one PNG per kernel (W, W', W'' against q), an overlay of all kernels and the
  accuracy-study plots (needs the ``plot`` extra).

The numbers come from :mod:`sphrun.kernels.checks`; see ``docs/kernels.md``.
"""

from __future__ import annotations

import json
import math
import sys

import click

from ..kernels import checks as KC
from .console import console_out


def _fmt(v) -> str:
    if v is None:
        return "inf"
    v = float(v)
    if v == 0.0:
        return "0"
    if not math.isfinite(v):
        return str(v)
    return f"{v:.3g}" if 1e-3 <= abs(v) < 1e4 else f"{v:.1e}"


_SHORT = {"normalisation": "normalised", "compact_support": "compact", "positivity": "positive",
          "monotonic": "monotonic", "evenness": "even", "smoothness": "smooth", "delta": "delta order"}


def _render_table(table: list[dict], cslh: float) -> None:
    from rich import box
    from rich.table import Table

    console = console_out()
    t1 = Table(title="sphrun smoothing kernels: W = alpha_d h^-d theta(r/h), W = 0 for r >= R",
               box=box.SIMPLE_HEAD)
    t1.add_column("kernel")
    t1.add_column("code", justify="right")
    t1.add_column("R/h", justify="right")
    for d in (1, 2, 3):
        t1.add_column(f"alpha {d}D", justify="right")
    for d in (1, 2, 3):
        t1.add_column(f"nbrs {d}D", justify="right")
    for k in table:
        nb = k["neighbours"]
        row = [k["name"] + ("" if k["solver_allowed"] else " *"), str(k["code"]), _fmt(k["support"])]
        row += [f"{a:.6g}" for a in k["alpha"]]
        row += ["all" if nb[f"{d}d"] is None else str(nb[f"{d}d"]) for d in (1, 2, 3)]
        t1.add_row(*row)
    console.print(t1)
    console.print(f"nbrs: neighbours (0 < r < R) of an interior particle of a cubic lattice at h = CSLH dx, "
                  f"CSLH = {cslh:g}; * reference definition of the seed paper (not accepted by the solver)")
    t2 = Table(title="kernel properties (measured value, verdict)", box=box.SIMPLE_HEAD)
    t2.add_column("kernel")
    for name in KC.PROPERTY_NAMES:
        t2.add_column(_SHORT[name], justify="right")
    for k in table:
        row = [k["name"]]
        for name in KC.PROPERTY_NAMES:
            p = k["properties"][name]
            mark = "[green]ok[/green]" if p["ok"] else "[red]FAIL[/red]"
            val = f"{p['value']:.2f}" if name == "delta" else _fmt(p["value"])
            row.append(f"{val} {mark}")
        t2.add_row(*row)
    console.print(t2)
    console.print("normalised: max |int W - 1| (1D/2D/3D); compact: max |theta|,|theta'| beyond R; positive: "
                  "min theta; monotonic: max theta'; even: max |W(x) - W(-x)|; smooth: max jump of theta, "
                  "theta', theta'' at knots and R and |theta'(0)|; delta order: p in ||<f> - f|| ~ h^p.")
    for k in table:
        for name in KC.PROPERTY_NAMES:
            p = k["properties"][name]
            if not p["ok"]:
                console.print(f"[bold]{k['name']}[/bold] {name}: {p['detail']}")


@click.command("kernels")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document (a list of kernels) on stdout.")
@click.option("--plot", "plot_dir", type=click.Path(file_okay=False), default=None,
              help="Write PNG plots (one per kernel, overlay, accuracy study) into DIR.")
def kernels(as_json: bool, plot_dir: str | None) -> None:
    """Smoothing kernels: support, normalisation constants and property checks."""
    cslh = 1.2
    table = KC.kernel_table(cslh=cslh)
    if plot_dir is not None:
        from ..kernels.plots import write_all

        paths = write_all(plot_dir)
        stream = sys.stderr if as_json else sys.stdout
        for p in paths:
            click.echo(f"wrote {p}", file=stream)
    if as_json:
        click.echo(json.dumps(table, indent=1, allow_nan=False))
    else:
        _render_table(table, cslh)
