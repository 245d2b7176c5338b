"""Plots of the smoothing kernels and of the approximation-accuracy study (optional matplotlib).

* ``plot_kernel``: W, dW/dr and d^2W/dr^2 of one kernel against q = r/h, in the 3D normalisation
  (h^3 W, h^4 W', h^5 W''), like Figures 3-7 of Nastasescu & Gavrila (2011), with the support
  radius marked.
* ``plot_overlay``: the same three quantities for every kernel on one figure.
* ``plot_accuracy``: errors of <f> and <grad f> against h/dx for every kernel, one figure per
  dimension (rows: regular/jittered lattice x interior/surface particles).

matplotlib is imported lazily with the Agg backend; without it :class:`sphrun.errors.SphrunError`
says how to install the ``plot`` extra.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..plotting import pyplot as _pyplot
from . import checks as KC
from . import functions as K

PLOT_DIM = 3
_COLUMNS = (
    ("linear", "value", False, r"$\langle f\rangle$, linear $f$"),
    ("quadratic", "value", True, r"Shepard $\langle f\rangle$, quadratic $f$"),
    ("linear", "gradient", False, r"$\langle\nabla f\rangle$, linear $f$, uncorrected"),
    ("quadratic", "gradient", False, r"$\langle\nabla f\rangle$, quadratic $f$, uncorrected"),
    ("quadratic", "gradient", True, r"$\langle\nabla f\rangle$, quadratic $f$, corrected"),
)
_ROWS = (("regular", "interior"), ("regular", "surface"), ("jittered", "interior"), ("jittered", "surface"))


def _curves(kid: int, dim: int = PLOT_DIM, n: int = 801):
    r = KC.effective_support(kid, 3.5)
    q = np.linspace(0.0, 1.15 * r, n)
    a = K.alpha(kid, dim)
    return (q, a * KC.eval_array(kid, q, dim, 0), a * KC.eval_array(kid, q, dim, 1),
            a * KC.eval_array(kid, q, dim, 2))


_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
            "#bcbd22", "#17becf", "#000000", "#aec7e8")


def _style(kid: int) -> dict:
    """Same colour for a kernel in every plot; the seed paper's reference definitions dashed."""
    i = list(K.KERNELS).index(kid)
    return {"linestyle": "-" if K.KERNELS[kid].solver_allowed else "--", "color": _COLOURS[i % len(_COLOURS)]}


def _save(fig, path: str | Path, dpi: int) -> Path:
    plt = _pyplot()
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def plot_kernel(kid: int, path: str | Path, dim: int = PLOT_DIM) -> Path:
    """One PNG: W, W', W'' of kernel ``kid`` against q, with its name, code and support."""
    return _save(kernel_figure(kid, dim), path, 110)


def plot_overlay(kids, path: str | Path, dim: int = PLOT_DIM) -> Path:
    """One PNG with W, W', W'' of all ``kids`` (reference definitions dashed)."""
    return _save(overlay_figure(kids, dim), path, 110)


def plot_accuracy(records: list[dict], dim: int, path: str | Path) -> Path:
    """One PNG per dimension: error against h/dx for every kernel (rows: lattice x region)."""
    return _save(accuracy_figure(records, dim), path, 100)


def kernel_figure(kid: int, dim: int = PLOT_DIM):
    """The matplotlib figure of ``plot_kernel``."""
    plt = _pyplot()
    info = K.KERNELS[kid]
    q, w0, w1, w2 = _curves(kid, dim)
    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    ax.plot(q, w0, label=rf"$h^{dim}\,W$")
    ax.plot(q, w1, label=rf"$h^{dim + 1}\,\partial W/\partial r$")
    ax.plot(q, w2, label=rf"$h^{dim + 2}\,\partial^2 W/\partial r^2$")
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    if math.isfinite(info.support):
        ax.axvline(info.support, color="0.3", linestyle=":", label=f"support R = {info.support:g}h")
    for kn in info.knots:
        ax.axvline(kn, color="0.75", linestyle=":", linewidth=0.8)
    kind = "SPHKERN" if info.solver_allowed else "reference id"
    ax.set_title(f"{info.label} ({info.name}, {kind} {kid}), {dim}D normalisation")
    ax.set_xlabel("q = r / h")
    ax.set_ylabel("kernel and derivatives (scaled by powers of h)")
    ax.legend(loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def overlay_figure(kids, dim: int = PLOT_DIM):
    """The matplotlib figure of ``plot_overlay``."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(16.0, 5.0))
    lo = [0.0, 0.0, 0.0]
    hi = [0.0, 0.0, 0.0]
    for kid in kids:
        q, w0, w1, w2 = _curves(kid, dim)
        for i, (ax, y) in enumerate(zip(axes, (w0, w1, w2))):
            ax.plot(q, y, label=f"{K.KERNELS[kid].name} ({kid})", **_style(kid))
            if K.KERNELS[kid].solver_allowed:  # axis limits from the solver's kernels
                lo[i], hi[i] = min(lo[i], float(y.min())), max(hi[i], float(y.max()))
    names = (rf"$h^{dim}\,W$", rf"$h^{dim + 1}\,\partial W/\partial r$", rf"$h^{dim + 2}\,\partial^2 W/\partial r^2$")
    for i, (ax, name) in enumerate(zip(axes, names)):
        ax.set_xlabel("q = r / h")
        ax.set_ylabel(name)
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.grid(alpha=0.3)
        ax.set_xlim(0.0, 3.5)
        pad = 0.05 * (hi[i] - lo[i])
        ax.set_ylim(lo[i] - pad, hi[i] + pad)
    axes[0].legend(loc="upper right", fontsize=8)
    fig.suptitle(f"All sphrun kernels, {dim}D normalisation (dashed: the seed paper's own definitions; "
                 "axes fitted to the solver kernels, the paper's Lucy with support h is clipped)")
    fig.tight_layout()
    return fig


def accuracy_figure(records: list[dict], dim: int):
    """The matplotlib figure of ``plot_accuracy``."""
    plt = _pyplot()
    recs = [r for r in records if r["dim"] == dim]
    kernels: list[str] = []
    for r in recs:
        if r["kernel"] not in kernels:
            kernels.append(r["kernel"])
    fig, axes = plt.subplots(len(_ROWS), len(_COLUMNS), figsize=(4.0 * len(_COLUMNS), 3.2 * len(_ROWS)),
                             sharex=True, squeeze=False)
    for i, (lattice, region) in enumerate(_ROWS):
        for j, (fname, quantity, corrected, title) in enumerate(_COLUMNS):
            ax = axes[i][j]
            for name in kernels:
                sel = KC.select(recs, kernel=name, lattice=lattice, region=region, function=fname,
                                quantity=quantity, corrected=corrected)
                if not sel:
                    continue
                x = [r["h_over_dx"] for r in sel]
                y = [max(r["max_err"], 1e-17) for r in sel]
                kid = K.kernel_id(name, allow_reference=True)
                ax.semilogy(x, y, marker="o", markersize=3, label=name, **_style(kid))
            ax.grid(alpha=0.3, which="both")
            if i == 0:
                ax.set_title(title, fontsize=10)
            if j == 0:
                ax.set_ylabel(f"{lattice}, {region}\nmax relative error")
            if i == len(_ROWS) - 1:
                ax.set_xlabel("h / dx")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 6), fontsize=9)
    fig.suptitle(f"SPH approximation accuracy, {dim}D lattice (jitter ±{KC.JITTER:g} dx); "
                 "corrected gradient of a linear f is exact to round-off (not shown)", fontsize=11)
    fig.tight_layout(rect=(0, 0.06, 1, 0.97))
    return fig


def write_all(outdir: str | Path, kids=None, records: list[dict] | None = None) -> list[Path]:
    """Write one PNG per kernel, the overlay and the accuracy-study plots; return the paths."""
    _pyplot()  # fail early, before the accuracy study runs
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    kids = list(K.KERNELS) if kids is None else list(kids)
    paths = [plot_kernel(k, out / f"kernel_{k:03d}_{K.KERNELS[k].name}.png") for k in kids]
    paths.append(plot_overlay(kids, out / "kernels_overlay.png"))
    if records is None:
        records = KC.accuracy_study()
    for dim in sorted({r["dim"] for r in records}):
        paths.append(plot_accuracy(records, dim, out / f"accuracy_{dim}d.png"))
    return paths
