"""``sphrun plot``: figures of run folders (matplotlib, the ``plot`` extra; reads files only).

* ``histories`` — x-displacement and x-velocity of the history points (nodout) against time, every
  run overlaid (the seed paper's Figure-10 kind); ``point`` picks one point by name or id.
* ``energy`` — kinetic, internal, hourglass, stonewall and total energy (glstat) against time.
* ``wall`` — the normal force of each rigid wall (rwforc) against time.
* ``shape`` — the deformed bar at chosen times (nearest field states): x against y of the SPH
  particles (or of the hexahedra's centres) in the slab |z − z̄| ≤ one spacing, coloured by a field
  (``plastic_strain`` by default).

Every curve is the CSV column itself (no resampling, no smoothing): the tests compare the Line2D
data with the files. Axis labels carry the run's units (run.json ``units``, from *CONTROL_UNITS);
without them they say "deck units". A PNG carries the text chunk ``Software: sphrun plot``, and an
existing file without it is never overwritten.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import DeckError, Where
from ..plotting import pyplot
from .metrics import field_states, read_csv
from ..units import label as unit_label
from ..units import run_units

WHAT = ("histories", "energy", "wall", "shape")
SOFTWARE = "sphrun plot"
ENERGIES = ("kinetic energy", "internal energy", "hourglass energy", "stonewall energy", "total energy")


def _need(run: Path, name: str) -> Path:
    p = run / name
    if not p.exists():
        raise DeckError(f"{run} has no {name}", Where(str(run)), expected=f"a run folder with {name}")
    return p


def _label(run: Path, runs: list[Path]) -> str:
    return run.name if len({r.name for r in runs}) == len(runs) else str(run)


def histories(runs: list[Path], point: str | None = None):
    plt = pyplot()
    u = run_units(runs[0])
    fig, (ax_u, ax_v) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for run in runs:
        nd = read_csv(_need(run, "nodout.csv"))
        names = list(dict.fromkeys(nd["name"].astype(str)))
        if point is not None:
            ids = {str(n): str(int(i)) for n, i in zip(nd["name"], nd["id"])}
            names = [n for n in names if point in (n, ids[n])]
            if not names:
                raise DeckError(f"history point {point!r} is not in {run}/nodout.csv", Where("--point"),
                                expected="one of " + ", ".join(dict.fromkeys(nd["name"].astype(str))))
        for name in names:
            sel = nd["name"].astype(str) == name
            tag = f"{_label(run, runs)} {name}"
            ax_u.plot(nd["time"][sel], nd["x-disp"][sel], label=tag)
            ax_v.plot(nd["time"][sel], nd["x-vel"][sel], label=tag)
    ax_u.set_ylabel(unit_label("x-displacement", "length", u))
    ax_v.set_ylabel(unit_label("x-velocity", "velocity", u))
    for ax in (ax_u, ax_v):
        ax.set_xlabel(unit_label("time", "time", u))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("history points (nodout)")
    return fig


def _time_plot(runs: list[Path], curves, ylabel: str, kind: str, title: str):
    """One axes against time: ``curves(run)`` yields (label, time, values) for each run."""
    u = run_units(runs[0])
    fig, ax = pyplot().subplots(figsize=(7.5, 4.5), constrained_layout=True)
    for run in runs:
        for name, t, v in curves(run):
            ax.plot(t, v, label=f"{_label(run, runs)} {name}" if len(runs) > 1 else name)
    ax.set_xlabel(unit_label("time", "time", u))
    ax.set_ylabel(unit_label(ylabel, kind, u))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title)
    return fig


def energy(runs: list[Path]):
    def curves(run):
        g = read_csv(_need(run, "glstat.csv"))
        return [(q, g["time"], g[q]) for q in ENERGIES]

    return _time_plot(runs, curves, "energy", "energy", "energy balance (glstat)")


def wall(runs: list[Path]):
    def curves(run):
        rw = read_csv(_need(run, "rwforc.csv"))
        return [(f"wall {int(w)}", rw["time"][rw["wall#"] == w], rw["normal-force"][rw["wall#"] == w])
                for w in np.unique(rw["wall#"])]

    return _time_plot(runs, curves, "wall normal force", "force", "rigid wall force (rwforc)")


def shape_points(mesh, field: str):
    """(x, y, value) of the slab |z - mean z| <= one spacing: SPH particles, or hexahedra centres."""
    cells = {c.type: k for k, c in enumerate(mesh.cells)}
    if "hexahedron" in cells:
        k = cells["hexahedron"]
        conn = mesh.cells[k].data
        pts = mesh.points[conn].mean(axis=1)
        val = np.asarray(mesh.cell_data[field][k], float) if field in mesh.cell_data else np.zeros(len(pts))
        edge = np.linalg.norm(mesh.points[conn[:, 0]] - mesh.points[conn[:, 1]], axis=1)
        spacing = float(np.median(edge)) if len(edge) else 1.0
    else:
        pts = np.asarray(mesh.points, float)
        val = np.asarray(mesh.point_data.get(field, np.zeros(len(pts))), float)
        sp = mesh.point_data.get("spacing")
        spacing = float(np.median(sp)) if sp is not None and len(sp) else 1.0
    zc = pts[:, 2].mean() if len(pts) else 0.0
    sel = np.abs(pts[:, 2] - zc) <= spacing
    return pts[sel, 0], pts[sel, 1], val[sel]


def shape(runs: list[Path], times: list[float] | None = None, field: str = "plastic_strain"):
    import meshio

    plt = pyplot()
    run = runs[0]
    u = run_units(run)
    states = field_states(run)
    if not states:
        raise DeckError(f"{run} has no field states (fields.pvd)", Where(str(run)), expected="a run with fields")
    if times:
        picks = sorted({min(range(len(states)), key=lambda k: abs(states[k][0] - t)) for t in times})
    else:
        picks = sorted({0, len(states) // 2, len(states) - 1})
    fig, axes = plt.subplots(1, len(picks), figsize=(3.6 * len(picks) + 1, 4.2), squeeze=False, constrained_layout=True)
    data = [shape_points(meshio.read(states[k][1]), field) for k in picks]
    vals = np.concatenate([d[2] for d in data]) if data else np.zeros(0)
    finite = vals[np.isfinite(vals)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    sc = None
    for ax, k, (x, y, v) in zip(axes[0], picks, data):
        sc = ax.scatter(x, y, c=v, s=6, cmap="viridis", vmin=vmin, vmax=vmax)
        ax.set_title(f"t = {states[k][0]:.4g}")
        ax.set_aspect("equal")
        ax.set_xlabel(unit_label("x", "length", u))
        ax.set_ylabel(unit_label("y", "length", u))
    fig.colorbar(sc, ax=list(axes[0]), label=field)
    fig.suptitle(f"{run.name}: deformed shape, slab around z = mean")
    return fig


def figure(what: str, runs: list[Path], point: str | None = None, times: list[float] | None = None,
           field: str = "plastic_strain", tmax: float | None = None):
    """The figure ``what`` of run folders; ``tmax`` limits the time axis (the curves keep every sample)."""
    fig = _figure(what, [Path(r) for r in runs], point, times, field)
    if what == "shape":
        return fig
    for ax in fig.axes:
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 3))
        if tmax is not None:
            _clip_time(ax, float(tmax))
    return fig


def _clip_time(ax, tmax: float) -> None:
    """Time axis [0, tmax]; the value axis fitted to what is visible there."""
    ax.set_xlim(0.0, tmax)
    seen = [np.asarray(ln.get_ydata(), float)[np.asarray(ln.get_xdata(), float) <= tmax] for ln in ax.get_lines()]
    seen = np.concatenate([v[np.isfinite(v)] for v in seen]) if seen else np.zeros(0)
    if seen.size:
        lo, hi = float(seen.min()), float(seen.max())
        pad = 0.05 * (hi - lo) if hi > lo else max(abs(hi), 1.0) * 0.05
        ax.set_ylim(lo - pad, hi + pad)


def _figure(what: str, runs: list[Path], point, times, field):
    for r in runs:
        if not r.is_dir():
            raise DeckError(f"run directory {r} does not exist", Where(str(r)), expected="an output folder of sphrun run")
    if what == "histories":
        return histories(runs, point)
    if what == "energy":
        return energy(runs)
    if what == "wall":
        return wall(runs)
    if what == "shape":
        return shape(runs, times, field)
    raise DeckError(f"--what {what}", Where("--what"), expected=", ".join(WHAT))


def written_by_sphrun(path: Path) -> bool:
    """True when ``path`` is a PNG this module wrote (its Software text chunk)."""
    try:
        head = Path(path).read_bytes()[:4096]
    except OSError:
        return False
    return head.startswith(b"\x89PNG") and SOFTWARE.encode() in head


def save(fig, path: Path) -> Path:
    """Write the figure as PNG; an existing file that sphrun plot did not write is refused."""
    path = Path(path)
    if path.exists() and not written_by_sphrun(path):
        raise DeckError(f"{path} exists and was not written by sphrun plot; not overwriting it", Where(str(path)),
                        expected="another -o FILE, or remove the file yourself")
    from ..fileio import atomic_write

    atomic_write(path, lambda tmp: fig.savefig(tmp, format="png", dpi=110, metadata={"Software": SOFTWARE}))
    pyplot().close(fig)
    return path


def default_set(run: Path) -> list[str]:
    """The figures a run folder allows, in order (``sphrun run --plot``)."""
    have = {"histories": "nodout.csv", "energy": "glstat.csv", "wall": "rwforc.csv", "shape": "fields.pvd"}
    return [w for w in WHAT if (Path(run) / have[w]).exists()]
