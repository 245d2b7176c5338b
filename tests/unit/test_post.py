"""Post-processing: metrics from files, the LS-DYNA nodout reader, sphrun compare, the paper's data."""

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from sphrun import api
from sphrun.cli import cli
from sphrun.post import compare as C
from sphrun.post import metrics
from sphrun.post.lsdyna_ascii import read_nodout

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "tb"
    api.run(ROOT / "decks" / "taylor_bar.yaml", out, ["CONTROL_TERMINATION.ENDTIM=2.0e-6"], overwrite=True)
    return out


def test_lsdyna_nodout_reader_reads_what_sphrun_wrote(short_run):
    csv = metrics.read_csv(short_run / "nodout.csv")
    asc = read_nodout(short_run / "nodout")
    assert np.array_equal(asc["id"], csv["id"])
    for col in ("x-disp", "x-vel", "x-coor", "z-accl"):
        # the ASCII file has 4 significant digits (E12.4)
        assert np.allclose(asc[col], csv[col], rtol=6e-5, atol=1e-30 + 6e-5 * np.abs(csv[col]).max())
    assert np.allclose(asc["time"], csv["time"], rtol=1e-7)


def test_shape_metrics_initial_state(short_run):
    import meshio

    first = meshio.read(sorted((short_run / "fields").glob("state_*.vtu"))[0])
    m = metrics.shape_metrics(first)
    assert m["final_length"] == pytest.approx(50.0, abs=1e-9)  # 0.5..49.5 centres +- half a spacing
    # outer surface of the cell-centred lattice: largest centre radius inside R = 5, plus half a pitch
    rmax = max(np.hypot(i + 0.5, j + 0.5) for i in range(-5, 5) for j in range(-5, 5)
               if (i + 0.5) ** 2 + (j + 0.5) ** 2 <= 25.0)
    assert m["face_diameter"] == pytest.approx(2 * (rmax + 0.5), abs=1e-9)


def test_compare_against_itself_and_paper(short_run):
    table = C.compare([str(short_run)], str(short_run), paper=True)
    rows = C.json_rows(table)
    assert {r["quantity"] for r in rows} == set(metrics.QUANTITIES)
    assert all(r["error_pct"] == 0.0 for r in rows)
    assert "paper FEM (LS-DYNA)" in table["paper"]
    md = C.markdown(table)
    assert "Er. [%]" in md and "paper SPH FORM 3 (LS-DYNA)" in md
    res = CliRunner().invoke(cli, ["compare", str(short_run), "--ref", str(short_run / "nodout"), "--format", "json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    for r in data:
        assert set(r) == {"run", "quantity", "value", "ref_value", "error_pct", "unit"}
        assert abs(r["error_pct"]) < 0.01  # the ASCII file only loses digits
        assert r["unit"] == {"head_ux_max": "mm", "tail_ux_max": "mm"}.get(r["quantity"], "mm/s")  # CONTROL_UNITS
    assert "head_vx_max [mm/s]" in md and "head_ux_max [mm]" in md


def test_compare_bad_reference_is_a_user_error(short_run):
    from sphrun.cli import main

    assert main(["compare", str(short_run), "--ref", "no-such-reference"]) == 2


def test_paper_tables_data_integrity():
    """The printed errors are (SPH - FEM)/FEM, truncated (validation-data §1.4): recompute them."""
    d = yaml.safe_load((ROOT / "sphrun" / "data" / "paper_tables.yaml").read_text())
    fem = d["table1"]["FEM"]
    for q in d["quantities"]:
        e = 100 * (d["table1"]["SPH"][q] - fem[q]) / fem[q]
        assert abs(e - d["table1"]["er_pct"][q]) < 0.1
    for form, row in d["table2"].items():
        for q in d["quantities"]:
            e = 100 * (row[q] - fem[q]) / fem[q]
            tol = 0.03 if (form, q) == ("FORM_3", "head_ux_max") else 0.011  # the one misprint noted in §1.4
            assert abs(e - row["er_pct"][q]) < tol, (form, q, e)


def test_clumping_metric_on_known_lattices():
    g = np.arange(10) + 0.5
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3) * 2.0  # pitch 2
    sp = np.full(len(x), 2.0)
    c = metrics.clumping(x, sp)
    assert c["count"] == 1000 and c["nn_min"] == pytest.approx(1.0) and c["nn_cov"] == pytest.approx(0.0, abs=1e-12)
    assert c["paired_fraction"] == 0.0 and c["clumped_fraction"] == 0.0
    # move particle 0 towards its +x neighbour (index 100) to 0.8 mm: both have r = 0.4
    y = x.copy()
    y[0, 0] = y[100, 0] - 0.8
    c = metrics.clumping(y, sp)
    assert c["nn_min"] == pytest.approx(0.4) and c["clumped_fraction"] == pytest.approx(2 / 1000)
    assert c["paired_fraction"] == pytest.approx(2 / 1000)
    # interior: 2 spacings from every face leaves the 6 x 6 x 6 core; six margins select per face
    assert metrics.interior(x, sp, 2.0).sum() == 6 ** 3
    assert metrics.interior(x, sp, (0, 2, 0, 0, 0, 0)).sum() == 8 * 100
    assert metrics.clumping(y, sp, metrics.interior(x, sp, 2.0))["clumped_fraction"] == 0.0


def test_mesh_clumping_reads_the_field_state(short_run):
    import meshio

    st = metrics.field_states(short_run)
    assert st[0][0] == 0.0 and [t for t, _ in st] == sorted(t for t, _ in st)
    c = metrics.mesh_clumping(meshio.read(st[0][1]))
    # the initial Taylor-bar lattice (1 mm, cell-centred): every nearest neighbour at one pitch
    assert c["count"] == 4000 and c["nn_min"] == pytest.approx(1.0) and c["nn_cov"] == pytest.approx(0.0, abs=1e-9)
    assert metrics.run_metrics(short_run)["clumped_fraction"] == 0.0


def test_field_states_of_a_run_folder_written_before_the_fields_rename(tmp_path):
    """Older run folders (d3plot.pvd + d3plot/state_NNNN.vtu) are still read, from their own .pvd."""
    (tmp_path / "d3plot").mkdir()
    (tmp_path / "d3plot.pvd").write_text(
        '<?xml version="1.0"?>\n<VTKFile type="Collection"><Collection>\n'
        '<DataSet timestep="2e-06" part="0" file="d3plot/state_0001.vtu"/>\n'
        '<DataSet timestep="0" part="0" file="d3plot/state_0000.vtu"/>\n</Collection></VTKFile>\n')
    from sphrun.post import metrics as M

    assert M.field_states(tmp_path) == [(0.0, tmp_path / "d3plot/state_0000.vtu"),
                                        (2e-06, tmp_path / "d3plot/state_0001.vtu")]
