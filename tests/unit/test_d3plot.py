"""The LS-DYNA d3plot family (sphrun/output/d3plot.py) read back by lasso-python and by struct reads
of the control words, against the VTU states of the same run."""

from __future__ import annotations

import re
import struct
import warnings
from pathlib import Path

import meshio
import numpy as np
import pytest

from sphrun import api
from sphrun.output import d3plot as d3
from sphrun.post.metrics import read_csv

lasso = pytest.importorskip("lasso.dyna", reason="lasso-python (test extra) reads the d3plot back")
ROOT = Path(__file__).resolve().parents[2]
F32 = np.float32


def _run(tmp, deck, sets, name):
    out = tmp / name
    api.run(ROOT / "decks" / deck, out, sets, overwrite=True)
    return out


@pytest.fixture(scope="module")
def sph_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("d3sph")
    return _run(tmp, "taylor_bar.yaml", ["SPHRUN_SPH_CYLINDER.PITCH=2.5", "CONTROL_TERMINATION.ENDTIM=6.0e-5"], "a")


@pytest.fixture(scope="module")
def fem_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("d3fem")
    return _run(tmp, "taylor_bar_fem.yaml", ["CONTROL_TERMINATION.ENDTIM=2.0e-5",
                                             "DATABASE_BINARY_D3PLOT.DT=1.0e-5"], "fem")


def read_d3plot(run: Path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return lasso.D3plot(str(run / "d3plot"))


def vtu_states(run: Path):
    text = (run / "fields.pvd").read_text()
    return [(float(t), meshio.read(run / f)) for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)]


def von_mises6(s6):
    s6 = np.asarray(s6, float)
    p = -(s6[..., 0] + s6[..., 1] + s6[..., 2]) / 3
    d = s6[..., :3] + p[..., None]
    return np.sqrt(1.5 * (np.sum(d ** 2, -1) + 2 * np.sum(s6[..., 3:] ** 2, -1))), p


def words(path: Path, fmt: str, offset: int = 0):
    with open(path, "rb") as fh:
        fh.seek(offset)
        return struct.unpack(fmt, fh.read(struct.calcsize(fmt)))


def header(run: Path) -> dict:
    """Control words by their position in the LS-DYNA database manual's table (own struct reads)."""
    w = words(run / "d3plot", "<10s10s10s10s" + "i" * 54)
    title = b"".join(w[:4]).decode().strip()
    iw = (None,) * 10 + w[4:]  # word k at iw[k] for k >= 10
    version = words(run / "d3plot", "<f", 14 * 4)[0]
    return {"title": title, "filetype": iw[11], "version": version, "ndim": iw[15], "numnp": iw[16],
            "nglbv": iw[18], "nel8": iw[23], "nv3d": iw[27], "nmsph": iw[37], "runtime": iw[10]}


def states_on_disk(run: Path, h: dict) -> int:
    """Number of states from the member sizes: each member holds whole states and one end mark."""
    nsph_vars = 1 + sum(d3.SPH_FLAGS[1:]) if h["nmsph"] else 0
    deletion = h["nel8"] if h["nel8"] else 0
    per_state = 4 * (1 + h["nglbv"] + 6 * h["numnp"] + h["nv3d"] * h["nel8"] + deletion + nsph_vars * h["nmsph"])
    n = 0
    for k in range(1, 100):
        f = run / d3.member_name(k)
        if not f.exists():
            break
        size = f.stat().st_size
        assert (size - 4) % per_state == 0, f"{f.name}: {size} bytes is not whole states + an end mark"
        assert words(f, "<f", size - 4)[0] == -999999.0
        n += (size - 4) // per_state
    return n


def test_sph_d3plot_equals_vtu_states(sph_run):
    d = read_d3plot(sph_run)
    A = lasso.ArrayType
    vtus = vtu_states(sph_run)
    assert len(vtus) == 4  # t = 0, 2e-5, 4e-5 and the final 6e-5
    np.testing.assert_array_equal(d.arrays[A.global_timesteps], np.array([t for t, _ in vtus], dtype=F32))
    for k, (_, m) in enumerate(vtus):
        pd = m.point_data
        np.testing.assert_array_equal(d.arrays[A.node_displacement][k], m.points.astype(F32))  # coordinates
        np.testing.assert_array_equal(d.arrays[A.node_displacement][k] - d.arrays[A.node_coordinates],
                                      (m.points.astype(F32) - (m.points - pd["displacement"]).astype(F32)))
        np.testing.assert_array_equal(d.arrays[A.node_velocity][k], pd["velocity"].astype(F32))
        np.testing.assert_array_equal(d.arrays[A.sph_density][k], pd["density"].astype(F32))
        np.testing.assert_array_equal(d.arrays[A.sph_radius][k], pd["h"].astype(F32))
        np.testing.assert_array_equal(d.arrays[A.sph_pressure][k], pd["pressure"].astype(F32))
        np.testing.assert_array_equal(d.arrays[A.sph_effective_plastic_strain][k], pd["plastic_strain"].astype(F32))
        np.testing.assert_array_equal(d.arrays[A.sph_n_neighbors][k], pd["neighbours"].astype(F32))
        vm, p = von_mises6(d.arrays[A.sph_stress][k])
        scale = max(np.abs(pd["von_mises"]).max(), np.abs(pd["pressure"]).max(), 1.0)
        np.testing.assert_allclose(vm, pd["von_mises"], rtol=0, atol=2e-6 * scale)  # float32 words
        np.testing.assert_allclose(p, pd["pressure"], rtol=0, atol=2e-6 * scale)
        assert not d.arrays[A.sph_deletion][k].any()
    assert d.arrays[A.sph_n_neighbors][-1].max() > 0 and np.abs(d.arrays[A.sph_stress][-1]).max() > 0
    n = len(vtus[0][1].points)
    np.testing.assert_array_equal(d.arrays[A.sph_node_indexes], np.arange(n))
    assert list(d.arrays[A.part_ids]) == [1]
    assert d.arrays[A.part_titles][0].decode().strip() == "bar"
    # global energies equal glstat's at the state times
    gl = read_csv(sph_run / "glstat.csv")
    for k, (t, _) in enumerate(vtus):
        row = np.flatnonzero(gl["time"] == t)[0]
        assert d.arrays[A.global_kinetic_energy][k] == F32(gl["kinetic energy"][row])
        assert d.arrays[A.global_internal_energy][k] == F32(gl["internal energy"][row])


def test_sph_header_words_by_struct(sph_run):
    h = header(sph_run)
    n = len(vtu_states(sph_run)[0][1].points)
    title = api.build(ROOT / "decks" / "taylor_bar.yaml")[1].title
    assert len(title) > 40 and h["title"] == title[:40]  # the 40 characters the control words hold
    assert (h["filetype"], h["ndim"], h["numnp"], h["nmsph"], h["nel8"], h["runtime"]) == (1, 4, n, n, 0, 0)
    assert h["version"] == 971.0
    assert states_on_disk(sph_run, h) == 4
    doc = __import__("json").loads((sph_run / "run.json").read_text())
    assert {"d3plot", "d3plot01"} <= set(doc["files"])  # listed: --overwrite may remove them


def test_fem_d3plot_equals_vtu_states(fem_run):
    d = read_d3plot(fem_run)
    A = lasso.ArrayType
    vtus = vtu_states(fem_run)
    assert len(vtus) == 3
    np.testing.assert_array_equal(d.arrays[A.global_timesteps], np.array([t for t, _ in vtus], dtype=F32))
    h = header(fem_run)
    m0 = vtus[0][1]
    hexes = m0.cells_dict["hexahedron"]
    assert (h["numnp"], h["nel8"], h["nmsph"], h["nv3d"]) == (len(m0.points), len(hexes), 0, 7)
    assert states_on_disk(fem_run, h) == 3
    np.testing.assert_array_equal(d.arrays[A.element_solid_node_indexes], hexes)
    for k, (_, m) in enumerate(vtus):
        np.testing.assert_array_equal(d.arrays[A.node_displacement][k], m.points.astype(F32))
        np.testing.assert_array_equal(d.arrays[A.node_velocity][k], m.point_data["velocity"].astype(F32))
        s6 = d.arrays[A.element_solid_stress][k][:, 0, :]
        vm, p = von_mises6(s6)
        cd = {key: np.concatenate(v) for key, v in m.cell_data.items()}
        scale = max(np.abs(cd["von_mises"]).max(), np.abs(cd["pressure"]).max(), 1.0)
        np.testing.assert_allclose(vm, cd["von_mises"], rtol=0, atol=2e-6 * scale)
        np.testing.assert_allclose(p, cd["pressure"], rtol=0, atol=2e-6 * scale)
        np.testing.assert_array_equal(d.arrays[A.element_solid_effective_plastic_strain][k][:, 0],
                                      cd["plastic_strain"].astype(F32))
        assert d.arrays[A.element_solid_is_alive][k].all()
    assert np.abs(d.arrays[A.element_solid_stress][-1]).max() > 0
    # the wall force of the last state equals rwforc's normal force at that time
    rw = read_csv(fem_run / "rwforc.csv")
    rows = np.flatnonzero(rw["time"] == vtus[-1][0])
    assert rows.size and rw["normal-force"][rows[0]] > 0
    assert d.arrays[A.rigid_wall_force][-1, 0] == F32(rw["normal-force"][rows[0]])


def test_identical_runs_write_identical_files_and_families_split(sph_run, tmp_path, monkeypatch):
    again = _run(tmp_path, "taylor_bar.yaml", ["SPHRUN_SPH_CYLINDER.PITCH=2.5", "CONTROL_TERMINATION.ENDTIM=6.0e-5"], "b")
    for name in ("d3plot", "d3plot01"):
        assert (again / name).read_bytes() == (sph_run / name).read_bytes()
    h = header(sph_run)
    per_state = ((sph_run / "d3plot01").stat().st_size - 4) // 4
    monkeypatch.setattr(d3, "FAMILY_BYTES", 2 * per_state + 4)  # two states a member
    split = _run(tmp_path, "taylor_bar.yaml", ["SPHRUN_SPH_CYLINDER.PITCH=2.5", "CONTROL_TERMINATION.ENDTIM=6.0e-5"], "c")
    assert [p.name for p in sorted(split.glob("d3plot*"))] == ["d3plot", "d3plot01", "d3plot02"]
    assert states_on_disk(split, h) == 4
    A = lasso.ArrayType
    np.testing.assert_array_equal(read_d3plot(split).arrays[A.sph_density], read_d3plot(sph_run).arrays[A.sph_density])
