"""sphrun plot: the figures' data are the CSV columns themselves; labels carry the run's units."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from sphrun import api  # noqa: E402
from sphrun.cli import main  # noqa: E402
from sphrun.post import plots  # noqa: E402
from sphrun.post.metrics import field_states, read_csv  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SETS = ["SPHRUN_SPH_CYLINDER.PITCH=2.5", "CONTROL_TERMINATION.ENDTIM=6.0e-5"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("plot")
    a, b = base / "form0", base / "form1"
    api.run(ROOT / "decks" / "taylor_bar.yaml", a, SETS)
    api.run(ROOT / "decks" / "taylor_bar.yaml", b, SETS + ["CONTROL_SPH.FORM=1"])
    return a, b


def lines_by_label(ax):
    return {ln.get_label(): ln for ln in ax.get_lines()}


def test_histories_overlay_equals_nodout_columns(runs):
    fig = plots.figure("histories", list(runs))
    ax_u, ax_v = fig.axes[:2]
    for run in runs:
        nd = read_csv(run / "nodout.csv")
        for name in ("head", "tail"):
            sel = nd["name"] == name
            lu, lv = lines_by_label(ax_u)[f"{run.name} {name}"], lines_by_label(ax_v)[f"{run.name} {name}"]
            np.testing.assert_array_equal(lu.get_xdata(), nd["time"][sel])
            np.testing.assert_array_equal(lu.get_ydata(), nd["x-disp"][sel])
            np.testing.assert_array_equal(lv.get_ydata(), nd["x-vel"][sel])
    assert len(ax_u.get_lines()) == 4
    assert ax_u.get_ylabel() == "x-displacement [mm]" and ax_v.get_ylabel() == "x-velocity [mm/s]"
    assert ax_u.get_xlabel() == "time [s]"
    zoom = plots.figure("histories", [runs[0]], tmax=3e-5).axes[0]
    nd0 = read_csv(runs[0] / "nodout.csv")
    assert zoom.get_xlim() == (0.0, 3e-5) and len(zoom.get_lines()[0].get_xdata()) == int((nd0["name"] == "head").sum())
    one = plots.figure("histories", [runs[0]], point="tail")
    assert list(lines_by_label(one.axes[0])) == [f"{runs[0].name} tail"]


def test_energy_and_wall_equal_glstat_and_rwforc(runs):
    run = runs[0]
    g = read_csv(run / "glstat.csv")
    ax = plots.figure("energy", [run]).axes[0]
    got = lines_by_label(ax)
    for q in plots.ENERGIES:
        np.testing.assert_array_equal(got[q].get_xdata(), g["time"])
        np.testing.assert_array_equal(got[q].get_ydata(), g[q])
    assert ax.get_ylabel() == "energy [mJ]"
    rw = read_csv(run / "rwforc.csv")
    ax = plots.figure("wall", [run]).axes[0]
    (line,) = ax.get_lines()
    np.testing.assert_array_equal(line.get_ydata(), rw["normal-force"])
    assert line.get_ydata().max() > 0 and ax.get_ylabel() == "wall normal force [N]"


def test_shape_colours_the_states_nearest_the_times(runs):
    import meshio

    run = runs[0]
    states = field_states(run)
    fig = plots.figure("shape", [run], times=[0.0, 6.0e-5])
    axes = [a for a in fig.axes if a.get_title().startswith("t =")]
    assert [a.get_title() for a in axes] == [f"t = {states[0][0]:.4g}", f"t = {states[-1][0]:.4g}"]
    x, y, v = plots.shape_points(meshio.read(states[-1][1]), "plastic_strain")
    coll = axes[1].collections[0]
    np.testing.assert_array_equal(coll.get_offsets()[:, 0], x)
    np.testing.assert_array_equal(coll.get_array(), v)
    assert v.max() > 0 and x.max() < 48.75  # the bar has yielded and shortened (rear centres start at 48.75)


def test_cli_plot_writes_png_and_refuses_foreign_files(runs, tmp_path, capsys):
    out = tmp_path / "h.png"
    assert main(["plot", str(runs[0]), str(runs[1]), "-o", str(out)]) == 0
    assert out.read_bytes().startswith(b"\x89PNG") and plots.written_by_sphrun(out)
    assert main(["plot", str(runs[0]), "-o", str(out), "--what", "energy"]) == 0  # our own file: replaced
    mine = tmp_path / "mine.png"
    mine.write_bytes(b"not sphrun's")
    capsys.readouterr()
    assert main(["plot", str(runs[0]), "-o", str(mine)]) == 2
    err = capsys.readouterr().err
    assert "not written by sphrun plot" in err and "Traceback" not in err and mine.read_bytes() == b"not sphrun's"
    assert main(["plot", str(runs[0]), "--point", "nowhere", "-o", str(tmp_path / "x.png")]) == 2
    assert "history point 'nowhere'" in capsys.readouterr().err


def test_run_plot_lists_the_figures_for_overwrite(tmp_path):
    out = tmp_path / "r"
    deck = str(ROOT / "decks" / "elastic_bar.yaml")
    assert main(["run", deck, "-o", str(out), "--quiet", "--endtim", "3e-7", "--plot"]) == 0
    doc = json.loads((out / "run.json").read_text())
    made = sorted(p.name for p in out.glob("plot_*.png"))
    assert made and set(made) <= set(doc["files"]) and "plot_histories.png" in made
    assert main(["run", deck, "-o", str(out), "--quiet", "--endtim", "3e-7", "--overwrite"]) == 0
    assert not list(out.glob("plot_*.png"))  # removed as files of the previous run
