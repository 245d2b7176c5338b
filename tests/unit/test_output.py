"""Writers (sphrun.output): LS-DYNA ASCII layouts (keyword reference §12), CSV twins, cadence,
crash safety, VTU/PVD field states, run.json and run.log.

The writers get real Models (a tiny mixed SPH + hexahedron deck written here, and the example
decks) and hand-made States whose values the tests choose.
"""

from __future__ import annotations

import csv
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np
import pytest

from sphrun import __version__, api
from sphrun.output import Writers
from sphrun.output.history import NODOUT_COLUMNS, Cadence, dt_banner
from sphrun.solver.state import PartSums, State, StepLimit, WallState

ROOT = Path(__file__).resolve().parents[2]
DECKS = ROOT / "decks"

MIXED = """\
TITLE: mixed tiny deck for the writers
CONTROL_TERMINATION: {ENDTIM: 1.0e-5}
MAT_ELASTIC_TITLE: {TITLE: steel, MID: 1, RO: 7.87e-9, E: 2.05e5, PR: 0.29}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
SECTION_SOLID: {SECID: 2, ELFORM: 1}
PART:
  - {HEADING: sph block, PID: 1, SECID: 1, MID: 1}
  - {HEADING: hex bar, PID: 2, SECID: 2, MID: 1}
DEFINE_SPH_MESH_BOX:
  {XMIN: 0.0, YMIN: 0.0, ZMIN: 0.0, XLEN: 3.0, YLEN: 2.0, ZLEN: 2.0, IPID: 1, NX: 3, NY: 2, NZ: 2}
SPHRUN_SOLID_CYLINDER:
  {PID: 2, XO: 10.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 1.0, L: 2.0,
   NCORE: 2, MRING: 1, KLAYER: 2, CORE: 0.8}
RIGIDWALL_PLANAR_ID:
  - {ID: 1, TITLE: wall one, XH: 1.0}
  - {ID: 7, TITLE: wall seven, XT: 20.0, XH: -1.0}
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]
  - [tail, 12.0, 0.0, 0.0]
DATABASE_HISTORY_SPH: {IDS: [1, 5]}
DATABASE_GLSTAT: {DT: 1.0e-6}
DATABASE_MATSUM: {DT: 1.0e-6}
DATABASE_RWFORC: {DT: 1.0e-6}
DATABASE_NODOUT: {DT: 1.0e-6}
DATABASE_SPHOUT: {DT: 1.0e-6}
DATABASE_BINARY_D3PLOT: {DT: 2.0e-6}
"""

INFO = {"deck": "mixed.yaml", "deck_digest": "sha256:0123", "overrides": [{"key": "CONTROL_SPH.FORM", "value": 1}],
        "threads": 3, "command": "sphrun run mixed.yaml", "echo": ["*CONTROL_TERMINATION ENDTIM = 1e-05"],
        "files": ["mixed.yaml"]}


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    p = tmp_path_factory.mktemp("deck") / "mixed.yaml"
    p.write_text(MIXED)
    return api.build(p)[1]


@pytest.fixture(scope="module")
def fem():
    return api.build(DECKS / "taylor_bar_fem.yaml")[1]


@pytest.fixture(scope="module")
def elastic():
    return api.build(DECKS / "elastic_bar.yaml")[1]


def make_state(model, t=0.0, cycle=0, seed=0, dt=3e-7) -> State:
    """A state with arbitrary but known values (wide exponent range on purpose)."""
    rng = np.random.default_rng(seed)
    n, m, e = len(model.particles), len(model.nodes), len(model.hexes)

    def r(*shape, scale=1.0):
        return rng.uniform(-1, 1, shape) * scale

    s = r(n, 3, 3, scale=100.0)
    s = 0.5 * (s + s.transpose(0, 2, 1))
    s -= np.trace(s, axis1=1, axis2=2)[:, None, None] / 3 * np.eye(3)
    hs = r(e, 3, 3, scale=50.0)
    hs = 0.5 * (hs + hs.transpose(0, 2, 1))
    x0 = model.particles.x.copy()
    nx0 = model.nodes.x.copy()
    return State(
        t=t, cycle=cycle, dt=dt, dt_controlled_by=StepLimit("sph", 3, 1),
        x=x0 + r(n, 3, scale=0.1), x0=x0, v=r(n, 3, scale=2e5), a=r(n, 3, scale=1e12),
        rho=7.87e-9 * (1 + r(n, scale=0.01)), h=1.2 + r(n, scale=0.1), s=s, p=r(n, scale=300.0),
        epsp=np.abs(r(n, scale=0.3)), eps=r(n, 3, 3, scale=0.05), e=np.abs(r(n)), yield_stress=np.full(n, 370.0),
        nneigh=rng.integers(10, 60, n), active=np.ones(n, bool),
        nx=nx0 + r(m, 3, scale=0.1), nx0=nx0, nv=r(m, 3, scale=2e5), na=r(m, 3, scale=1e12),
        hs=hs, hp=r(e, scale=300.0), hepsp=np.abs(r(e, scale=0.2)), hrho=7.87e-9 * (1 + r(e, scale=0.01)),
        hactive=np.ones(e, bool),
        kinetic_energy=1000.0 - cycle, internal_energy=0.5 * cycle, hourglass_energy=0.01 * cycle,
        stonewall_energy=0.25 * cycle, external_work=0.0, initial_energy=1000.0,
        global_velocity=np.array([-2.0e5 + cycle, 3.5, -4.25e-3]),
        walls=[WallState(w.wid, r(3, scale=1e4), float(abs(r(1, scale=1e4)[0])), 0.25 * cycle) for w in model.walls],
        parts=[PartSums(p.pid, internal_energy=0.5 * cycle, kinetic_energy=1000.0 - cycle, hourglass_energy=0.01,
                        momentum=r(3), rigid_body_velocity=r(3, scale=1e5), mass=p.mass,
                        eroded_internal_energy=0.0, eroded_kinetic_energy=0.0) for p in model.parts],
    )


def run_steps(model, outdir, n_steps=12, dt=3e-7, fields=True, stop="endtim", **kw):
    w = Writers(model, outdir, INFO, fields=fields, **kw)
    states = [make_state(model, 0.0, 0, seed=0, dt=dt)]
    w.start(states[0])
    for c in range(1, n_steps + 1):
        st = make_state(model, c * dt, c, seed=c, dt=dt)
        states.append(st)
        w.step(st)
    doc = w.close(states[-1], stop, "")
    return w, states, doc


def read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def e4(v):
    """What a %12.4E field reads back as."""
    return float("%.4E" % v)


def blocks(text: str, marker: str) -> list[str]:
    return text.split(marker)[1:]


# ----------------------------------------------------------------------------------------------------
# nodout (§12.2)
# ----------------------------------------------------------------------------------------------------
def test_nodout_columns_and_values(mixed, tmp_path):
    w = Writers(mixed, tmp_path, INFO)
    st = make_state(mixed, 0.0, 0)
    # a three-digit exponent fills the 12-wide field with no blank: slicing must still work
    st.a[mixed.outputs.history[0].index, 1] = -1.5e-120
    w.start(st)
    w.close(st, "endtim")
    text = (tmp_path / "nodout").read_text()
    lines = text.splitlines()
    assert lines[0] == " " + mixed.title[:72]
    assert lines[1] == "                         ls-dyna %-22s date %s" % (f"sphrun {__version__}", lines[1][-10:])
    assert "{BEGIN LEGEND}" in text and "{END LEGEND}" in text
    legend = [ln for ln in lines if ln.startswith("        1     ") or ln.startswith("       55     ")]
    assert [ln[14:].rstrip() for ln in legend] == ["head", "tail"]
    banner = [ln for ln in lines if ln.startswith(" n o d a l   p r i n t   o u t   f o r   t i m e  s t e p")]
    assert len(banner) == 1
    assert banner[0] == (" n o d a l   p r i n t   o u t   f o r   t i m e  s t e p%8d"
                         "                              ( at time%14.7E )" % (0, 0.0))
    hdr = lines.index(banner[0]) + 2
    assert lines[hdr].startswith(" nodal point  x-disp     y-disp      z-disp      x-vel")
    rows = lines[hdr + 1:hdr + 1 + len(mixed.outputs.history)]
    # 1-based columns of the reference: id 1-9, x-disp 10-22, then 12 wide each
    cuts = [(0, 9), (9, 22)] + [(22 + 12 * k, 34 + 12 * k) for k in range(11)]
    assert cuts[-1] == (142, 154)
    for h, row in zip(mixed.outputs.history, rows):
        assert len(row) == 154
        f = [row[a:b] for a, b in cuts]
        assert int(f[0]) == h.id
        if h.kind == "sph":
            x, x0, v, a = st.x, st.x0, st.v, st.a
        else:
            x, x0, v, a = st.nx, st.nx0, st.nv, st.na
        i = h.index
        want = list(x[i] - x0[i]) + list(v[i]) + list(a[i]) + list(x[i])
        got = [float(s) for s in f[1:]]
        assert got == [e4(q) for q in want]
    assert any(row[94:106] == "-1.5000E-120" for row in rows)
    assert {h.kind for h in mixed.outputs.history} == {"sph", "node"}


def test_nodout_csv_header_and_roundtrip(mixed, tmp_path):
    _, states, _ = run_steps(mixed, tmp_path, n_steps=4)
    header, rows = read_csv(tmp_path / "nodout.csv")
    assert header == list(NODOUT_COLUMNS)
    assert ",".join(header) == ("time,id,name,x-disp,y-disp,z-disp,x-vel,y-vel,z-vel,x-accl,y-accl,z-accl,"
                                "x-coor,y-coor,z-coor")
    by_time = {s.t: s for s in states}
    hp = {h.id: h for h in mixed.outputs.history}
    assert rows
    for r in rows:
        st, h = by_time[float(r[0])], hp[int(r[1])]
        assert r[2] == h.name
        if h.kind == "sph":
            x, x0, v, a = st.x, st.x0, st.v, st.a
        else:
            x, x0, v, a = st.nx, st.nx0, st.nv, st.na
        i = h.index
        want = list(x[i] - x0[i]) + list(v[i]) + list(a[i]) + list(x[i])
        assert [float(q) for q in r[3:]] == want  # exact: repr round-trips


# ----------------------------------------------------------------------------------------------------
# glstat (§12.3)
# ----------------------------------------------------------------------------------------------------
GLSTAT_LABELS = [
    " time...........................", " time step......................", " kinetic energy.................",
    " internal energy................", " stonewall energy...............", " stonewall energy...............",
    " hourglass energy ..............", " system damping energy..........", " sliding interface energy.......",
    " external work..................", " eroded kinetic energy..........", " eroded internal energy.........",
    " total energy...................", " total energy / initial energy..", " global x velocity..............",
    " global y velocity..............", " global z velocity..............", " number of nodes................",
    " number of elements.............", " time per zone cycle.(nanosec)..",
]


def test_glstat_labels_and_values(mixed, tmp_path):
    w = Writers(mixed, tmp_path, INFO)
    st = make_state(mixed, 2.5e-6, 17)
    st.dt_controlled_by = StepLimit("sph", 123, 1)
    w.start(st)
    w.close(st, "endtim")
    text = (tmp_path / "glstat").read_text()
    assert text.startswith(" " + mixed.title[:72] + "\n                         ls-dyna ")
    assert "{BEGIN LEGEND}" not in text
    block = blocks(text, "\n\n dt of cycle")
    assert len(block) == 1
    lines = (" dt of cycle" + block[0]).splitlines()
    assert lines[0] == " dt of cycle%8d is controlled by %s%10d of part%10d" % (17, "sph   ", 123, 1)
    assert int(lines[0][44:54]) == 123 and int(lines[0][62:72]) == 1  # cols 45-54, 63-72
    body = lines[1:]
    assert [ln[:32] for ln in body] == GLSTAT_LABELS
    assert all(len(ln[:32]) == 32 for ln in body)
    val = {}
    for ln in body:
        val.setdefault(ln[:32].strip(" ."), []).append(ln[32:46])
    assert body[4][46:] == " wall# 1" and body[5][46:] == " wall# 7"
    g = lambda k, i=0: float(val[k][i])  # noqa: E731
    assert g("time") == e4(2.5e-6) and g("time step") == e4(3e-7)
    assert g("kinetic energy") == float("%.5E" % st.kinetic_energy)
    assert g("internal energy") == float("%.5E" % st.internal_energy)
    assert g("stonewall energy", 0) == float("%.5E" % st.walls[0].energy)
    assert g("hourglass energy") == float("%.5E" % st.hourglass_energy)
    assert g("total energy") == float("%.5E" % st.total_energy)
    assert g("total energy / initial energy") == float("%.5E" % st.energy_ratio)
    assert g("global x velocity") == float("%.5E" % st.global_velocity[0])
    assert g("global z velocity") == float("%.5E" % st.global_velocity[2])
    n, m, e = len(mixed.particles), len(mixed.nodes), len(mixed.hexes)
    assert int(val["number of nodes"][0]) == n + m
    assert int(val["number of elements"][0]) == n + e

    header, rows = read_csv(tmp_path / "glstat.csv")
    assert header[:8] == ["time", "time step", "kinetic energy", "internal energy", "hourglass energy",
                          "stonewall energy", "total energy", "total energy / initial energy"]
    assert "global x velocity" in header
    r = dict(zip(header, rows[0]))
    assert float(r["time"]) == 2.5e-6 and float(r["total energy"]) == st.total_energy
    assert float(r["total energy / initial energy"]) == st.energy_ratio
    assert float(r["global y velocity"]) == 3.5 and int(r["cycle"]) == 17


def test_dt_banner_forms():
    # LS-DYNA's banner: type name in 6 characters, element id and part id in 10 columns each (§12.3)
    assert dt_banner(5, StepLimit("solid", 45, 2)) == "\n\n dt of cycle       5 is controlled by solid         45 of part         2\n"
    assert dt_banner(5, StepLimit("sph", 9, 1)) == "\n\n dt of cycle       5 is controlled by sph            9 of part         1\n"
    assert dt_banner(5, StepLimit()) == "\n\n dt of cycle       5 is controlled by unknown\n"


# ----------------------------------------------------------------------------------------------------
# rwforc (§12.5), matsum (§12.4), sphout (§12.6)
# ----------------------------------------------------------------------------------------------------
def test_rwforc_layout(mixed, tmp_path):
    _, states, _ = run_steps(mixed, tmp_path, n_steps=4)
    text = (tmp_path / "rwforc").read_text()
    assert "\n    time       wall#   normal-force    x-force        y-force        z-force\n" in text
    assert text.count("    time       wall#") == 1  # newer revision: once, before the first state
    assert "wall one" in text and "wall seven" in text
    rows = [ln for ln in text.splitlines() if len(ln) == 80 and ln[12:20].strip().isdigit()]
    sampled = [s for s in states if s.cycle in (0, 4)]
    assert len(rows) >= 2 * len(sampled)
    for k, st in enumerate(sampled):
        for j, wall in enumerate(mixed.walls):
            row = rows[2 * k + j]
            ws = st.walls[j]
            assert float(row[0:12]) == float("%.5E" % st.t)
            assert int(row[12:20]) == wall.wid
            assert float(row[20:35]) == float("%.6E" % ws.normal_force)
            assert [float(row[a:a + 15]) for a in (35, 50, 65)] == [float("%.6E" % f) for f in ws.force]
    header, crows = read_csv(tmp_path / "rwforc.csv")
    assert header == ["time", "wall#", "normal-force", "x-force", "y-force", "z-force"]
    st = states[0]
    assert [float(q) for q in crows[0]] == [st.t, 1, st.walls[0].normal_force] + list(st.walls[0].force)


def test_matsum_layout(mixed, tmp_path):
    w = Writers(mixed, tmp_path, INFO)
    st = make_state(mixed, 1e-6, 3)
    w.start(st)
    w.close(st, "endtim")
    text = (tmp_path / "matsum").read_text()
    assert "\n\n time =%13.4E\n" % 1e-6 in text
    assert "sph block" in text and "hex bar" in text
    lines = text.splitlines()
    for ps, part in zip(st.parts, mixed.parts):
        i = next(k for k, ln in enumerate(lines) if ln.startswith(" mat.#=") and int(ln[7:12]) == part.pid)
        l1, l2, l3, l4 = lines[i:i + 4]
        assert float(l1[31:44]) == e4(ps.internal_energy) and float(l1[55:68]) == e4(ps.kinetic_energy)
        assert l1[73:83] == "eroded_ie=" and l1[101:111] == "eroded_ke=" and float(l1[83:96]) == 0.0 and float(l1[111:124]) == 0.0
        assert l2.startswith(" x-mom=") and [float(l2[a:b]) for a, b in ((7, 20), (31, 44), (55, 68))] == \
            [e4(c) for c in ps.momentum]
        assert l3.startswith(" x-rbv=") and [float(l3[a:b]) for a, b in ((7, 20), (31, 44), (55, 68))] == \
            [e4(c) for c in ps.rigid_body_velocity]
        assert l4[49:55] == "+mass=" and float(l4[55:68]) == e4(part.mass)
        if part.kind == "solid":
            assert l4[25:31] == "hgeng=" and float(l4[31:44]) == e4(ps.hourglass_energy)
        else:
            assert l4[:49] == " " * 49
    header, rows = read_csv(tmp_path / "matsum.csv")
    assert header == ["time", "mat.#", "inten", "kinen", "eroded_ie", "eroded_ke", "x-mom", "y-mom", "z-mom",
                      "x-rbv", "y-rbv", "z-rbv", "hgeng", "mass"]
    r = rows[1]
    assert int(r[1]) == 2 and float(r[2]) == st.parts[1].internal_energy and float(r[13]) == mixed.parts[1].mass


def test_sphout_layout(mixed, tmp_path):
    w = Writers(mixed, tmp_path, INFO)
    st = make_state(mixed, 1e-6, 3)
    k = mixed.outputs.history_sph[1]
    st.active[k] = False
    w.start(st)
    w.close(st, "endtim")
    text = (tmp_path / "sphout").read_text()
    assert "\n\n\n S P H   o u t p u t       at time%11.4E     for  time  step%10d\n" % (1e-6, 3) in text
    lines = text.splitlines()
    i = lines.index(" particle  mat    sig-xx      sig-yy      sig-zz      sig-xy      sig-yz      sig-zx  ")
    comp = ((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (2, 0))
    for j, idx in enumerate(mixed.outputs.history_sph):
        row = lines[i + 1 + j]
        assert int(row[0:8]) == mixed.particles.ids[idx] and int(row[8:14]) == 1
        sig = st.s[idx] - st.p[idx] * np.eye(3)
        assert [float(row[14 + 12 * c:26 + 12 * c]) for c in range(6)] == [e4(sig[a, b]) for a, b in comp]
    i = lines.index(" particle  mat    density     smooth     neigh   act  temperature")
    row = lines[i + 2]
    assert float(row[14:26]) == e4(st.rho[k]) and float(row[26:38]) == e4(st.h[k])
    assert int(row[38:45]) == st.nneigh[k] and int(row[45:51]) == 0
    i = lines.index(" particle  mat    yield       effsg       state ")
    assert lines[i + 2][41:48] == "deleted"
    header, rows = read_csv(tmp_path / "sphout.csv")
    assert header[:9] == ["time", "particle", "mat", "sig-xx", "sig-yy", "sig-zz", "sig-xy", "sig-yz", "sig-zx"]
    r = dict(zip(header, rows[0]))
    i0 = mixed.outputs.history_sph[0]
    assert float(r["eps-zx"]) == st.eps[i0][2, 0] and float(r["density"]) == st.rho[i0]
    s = st.s[i0]
    assert math.isclose(float(r["effsg"]), math.sqrt(1.5 * np.sum(s * s)), rel_tol=1e-12)


# ----------------------------------------------------------------------------------------------------
# cadence, buffering, crash safety
# ----------------------------------------------------------------------------------------------------
def test_cadence_first_step_at_or_after_each_output_time(mixed, tmp_path):
    _, states, _ = run_steps(mixed, tmp_path, n_steps=20, dt=3e-7)
    _, rows = read_csv(tmp_path / "glstat.csv")
    times = [float(r[0]) for r in rows]
    steps = [s.t for s in states]
    want = [0.0]
    for k in range(1, 7):
        want.append(next(t for t in steps if t >= k * 1e-6 * (1 - 1e-9)))
    assert want[1:] == [4 * 3e-7, 7 * 3e-7, 10 * 3e-7, 14 * 3e-7, 17 * 3e-7, 20 * 3e-7]
    assert times == want  # the last one (t = 6e-6) is also the final state: not repeated at close
    # d3plot at 2e-6: t = 0, 2.1e-6, 4.2e-6, 6e-6 (that last one is the final state too)
    root = ET.parse(tmp_path / "fields.pvd").getroot()
    assert [float(d.get("timestep")) for d in root.iter("DataSet")] == [0.0, 7 * 3e-7, 14 * 3e-7, 20 * 3e-7]


def test_cadence_step_longer_than_dt():
    c = Cadence(1e-6)
    written = []
    for n in range(0, 8):
        t = n * 2.5e-6
        if c.due(t):
            written.append(t)
            c.advance(t)
    assert written == [n * 2.5e-6 for n in range(8)]  # one sample per step, never a backlog
    assert not Cadence(0.0).due(1.0)


def test_final_sample_at_close(mixed, tmp_path):
    _, states, _ = run_steps(mixed, tmp_path, n_steps=5)
    _, rows = read_csv(tmp_path / "glstat.csv")
    assert [float(r[0]) for r in rows] == [0.0, 4 * 3e-7, 5 * 3e-7]


def test_chunked_flush_and_crash(mixed, tmp_path):
    w = Writers(mixed, tmp_path, INFO, chunk=2)
    w.start(make_state(mixed, 0.0, 0))
    dt = 1.1e-6  # every step is an output step
    for c in range(1, 4):
        w.step(make_state(mixed, c * dt, c, seed=c, dt=dt))
    # start flushes the t = 0 sample (with run.json "running" at t = 0), then chunks of two samples
    # are on disk before close, as complete lines; cycle 3 is still in the buffer
    _, rows = read_csv(tmp_path / "glstat.csv")
    assert [int(r[-1]) for r in rows] == [0, 1, 2]
    assert (tmp_path / "glstat.csv").read_text().endswith("\n")
    try:
        raise FloatingPointError("non-finite velocity")
    except FloatingPointError as exc:
        bad = make_state(mixed, 4 * dt, 4, seed=4, dt=dt)
        bad.v[0] = np.nan
        doc = w.close(bad, "error", str(exc))
    assert doc["stop_reason"] == "error" and doc["message"] == "non-finite velocity"
    for name in ("glstat", "nodout", "rwforc", "matsum", "sphout"):
        text = (tmp_path / f"{name}.csv").read_text()
        assert text.endswith("\n")
        header, rows = read_csv(tmp_path / f"{name}.csv")
        assert rows and all(len(r) == len(header) for r in rows)
        assert float(rows[-1][0]) == 4 * dt
        assert (tmp_path / name).read_text().endswith("\n")
    _, rows = read_csv(tmp_path / "nodout.csv")
    assert rows[-2][6] == "nan"  # particle 0 is the head point
    assert json.loads((tmp_path / "run.json").read_text())["stop_reason"] == "error"
    assert w.close(bad, "endtim") is doc  # idempotent


def test_interrupt_in_finally(mixed, tmp_path):
    w = Writers(mixed, tmp_path, INFO)
    st = make_state(mixed)
    with pytest.raises(KeyboardInterrupt):
        try:
            w.start(st)
            st2 = make_state(mixed, 3e-7, 1, seed=1)
            w.step(st2)
            raise KeyboardInterrupt
        finally:
            w.close(st2, "interrupted", "Ctrl-C")
    doc = json.loads((tmp_path / "run.json").read_text())
    assert doc["stop_reason"] == "interrupted" and doc["cycles"] == 1
    assert "fields/state_0001.vtu" in doc["files"]
    assert "end of run" in (tmp_path / "run.log").read_text()


def test_close_without_start(mixed, tmp_path):
    w = Writers(mixed, tmp_path, INFO)
    doc = w.close(None, "error", "failed before the first step")
    assert doc["stop_reason"] == "error" and doc["cycles"] == 0
    header, rows = read_csv(tmp_path / "glstat.csv")
    assert header[0] == "time" and rows == []
    assert json.loads((tmp_path / "run.json").read_text())["message"] == "failed before the first step"


def test_writer_errors_recorded_not_masking(mixed, tmp_path):
    w = Writers(mixed, tmp_path, INFO, fields=True)
    st = make_state(mixed)
    w.start(st)
    (tmp_path / "fields").rename(tmp_path / "moved")
    (tmp_path / "fields").write_text("not a directory")
    st2 = make_state(mixed, 3e-7, 1, seed=1)
    doc = w.close(st2, "error", "boom")  # a failed run: close records, never raises
    assert doc["writer_errors"] and doc["writer_errors"][0].startswith("fields:")
    assert json.loads((tmp_path / "run.json").read_text())["writer_errors"]
    _, rows = read_csv(tmp_path / "glstat.csv")
    assert int(rows[-1][-1]) == 1  # the histories were still finished

    out2 = tmp_path / "b"
    w2 = Writers(mixed, out2, INFO)
    w2.start(st)
    (out2 / "fields").rename(out2 / "moved")
    (out2 / "fields").write_text("not a directory")
    with pytest.raises(OSError):
        w2.close(st2, "endtim")  # a finished run must not hide a lost output
    doc2 = json.loads((out2 / "run.json").read_text())  # nor may run.json call it finished (issue #18)
    assert doc2["stop_reason"] == "error" and doc2["termination"]["normal"] is False
    assert doc2["message"].startswith("the run reached its end") and "fields:" in doc2["message"]


# ----------------------------------------------------------------------------------------------------
# fields (VTU + PVD)
# ----------------------------------------------------------------------------------------------------
SPH_POINT = {"displacement", "velocity", "density", "pressure", "von_mises", "plastic_strain", "h", "neighbours",
             "part_id", "active"}
HEX_CELL = {"pressure", "von_mises", "plastic_strain", "density", "part_id"}


def test_vtu_mixed_and_pvd(mixed, tmp_path):
    _, states, doc = run_steps(mixed, tmp_path, n_steps=8)
    root = ET.parse(tmp_path / "fields.pvd").getroot()
    assert root.get("type") == "Collection"
    ds = list(root.iter("DataSet"))
    files = [d.get("file") for d in ds]
    assert files == [f"fields/state_{k:04d}.vtu" for k in range(len(ds))]
    assert [float(d.get("timestep")) for d in ds] == [0.0, 7 * 3e-7, 8 * 3e-7]
    assert set(files) <= set(doc["files"])
    n, m, e = len(mixed.particles), len(mixed.nodes), len(mixed.hexes)
    last = states[-1]
    mesh = meshio.read(tmp_path / files[-1])
    assert [c.type for c in mesh.cells] == ["vertex", "hexahedron"]
    assert len(mesh.points) == n + m
    assert np.array_equal(mesh.cells[1].data, mixed.hexes.nodes + n)
    assert SPH_POINT <= set(mesh.point_data)
    assert HEX_CELL <= set(mesh.cell_data)
    np.testing.assert_array_equal(mesh.points[:n], last.x)
    np.testing.assert_array_equal(mesh.points[n:], last.nx)
    np.testing.assert_array_equal(mesh.point_data["displacement"][:n], last.x - last.x0)
    np.testing.assert_array_equal(mesh.point_data["velocity"][n:], last.nv)
    np.testing.assert_array_equal(mesh.point_data["pressure"][:n], last.p)
    np.testing.assert_array_equal(mesh.cell_data["pressure"][1], last.hp)
    np.testing.assert_allclose(mesh.cell_data["von_mises"][1][0],
                               math.sqrt(1.5 * np.sum((last.hs[0] - np.trace(last.hs[0]) / 3 * np.eye(3)) ** 2)))
    assert set(mesh.cell_data["part_id"][1]) == {2} and set(mesh.point_data["part_id"][:n]) == {1}
    assert not list((tmp_path / "fields").glob(".*tmp"))


def test_vtu_hexahedra(fem, tmp_path):
    w = Writers(fem, tmp_path, INFO)
    st = make_state(fem)
    w.start(st)
    w.close(st, "endtim")
    mesh = meshio.read(tmp_path / "fields" / "state_0000.vtu")
    assert [c.type for c in mesh.cells] == ["hexahedron"]
    assert np.array_equal(mesh.cells[0].data, fem.hexes.nodes)
    assert {"displacement", "velocity"} <= set(mesh.point_data)
    assert HEX_CELL <= set(mesh.cell_data)
    # the final state equals the t = 0 state here: not written twice
    assert len(list(ET.parse(tmp_path / "fields.pvd").getroot().iter("DataSet"))) == 1
    # node outputs read the FEM arrays
    _, rows = read_csv(tmp_path / "nodout.csv")
    h = fem.outputs.history[0]
    assert h.kind == "node" and float(rows[0][12]) == st.nx[h.index, 0]


def test_only_requested_files_and_final_field_state(elastic, tmp_path):
    # elastic_bar.yaml requests glstat, rwforc, nodout; no matsum, no d3plot
    w = Writers(elastic, tmp_path, INFO)
    w.start(make_state(elastic))
    for c in range(1, 3):
        w.step(make_state(elastic, c * 3e-8, c, seed=c, dt=3e-8))
    doc = w.close(make_state(elastic, 2 * 3e-8, 2, seed=2, dt=3e-8), "endcyc")
    for name in ("glstat", "rwforc", "nodout"):
        assert (tmp_path / name).exists() and (tmp_path / f"{name}.csv").exists()
    for name in ("matsum", "sphout", "matsum.csv", "sphout.csv"):
        assert not (tmp_path / name).exists()
    ds = list(ET.parse(tmp_path / "fields.pvd").getroot().iter("DataSet"))
    assert [d.get("file") for d in ds] == ["fields/state_0000.vtu"] and float(ds[0].get("timestep")) == 6e-8
    mesh = meshio.read(tmp_path / "fields/state_0000.vtu")
    assert [c.type for c in mesh.cells] == ["vertex"] and SPH_POINT <= set(mesh.point_data)
    assert doc["stop_reason"] == "endcyc"


def test_no_fields(elastic, tmp_path):
    w = Writers(elastic, tmp_path, INFO, fields=False)
    st = make_state(elastic)
    w.start(st)
    doc = w.close(st, "endtim")
    assert not (tmp_path / "fields.pvd").exists() and not (tmp_path / "fields").exists()
    assert not any(f.startswith(("fields", "d3plot")) for f in doc["files"])


# ----------------------------------------------------------------------------------------------------
# run.json, run.log
# ----------------------------------------------------------------------------------------------------
def test_run_json_and_log(mixed, tmp_path):
    w = Writers(mixed, tmp_path, INFO)
    st = make_state(mixed)
    w.start(st)
    doc0 = json.loads((tmp_path / "run.json").read_text())
    assert doc0["stop_reason"] == "running" and doc0["ended"] is None
    st2 = make_state(mixed, 3e-7, 1, seed=1)
    w.step(st2)
    w.close(st2, "endtim", "")
    doc = json.loads((tmp_path / "run.json").read_text())
    for k in ("sphrun_version", "deck_digest", "overrides", "threads", "stop_reason", "cycles", "time", "wall_s",
              "deck", "message", "started", "ended", "particles", "nodes", "elements", "particle_steps_per_s",
              "files"):
        assert k in doc, k
    assert doc["sphrun_version"] == __version__ and doc["deck_digest"] == "sha256:0123"
    assert doc["overrides"] == INFO["overrides"] and doc["threads"] == 3
    assert doc["deck_files"] == ["mixed.yaml"]  # info["files"] (deck inputs) does not clobber "files"
    assert not any(k.startswith("info_") for k in doc)
    assert doc["stop_reason"] == "endtim" and doc["cycles"] == 1 and doc["time"] == 3e-7
    assert (doc["particles"], doc["nodes"], doc["elements"]) == (len(mixed.particles), len(mixed.nodes),
                                                                 len(mixed.hexes))
    assert doc["wall_s"] > 0 and doc["particle_steps_per_s"] > 0
    for f in ("glstat", "glstat.csv", "nodout.csv", "rwforc.csv", "matsum.csv", "sphout.csv", "fields.pvd",
              "fields/state_0000.vtu", "run.json", "run.log"):
        assert f in doc["files"]
    assert all((tmp_path / f).exists() for f in doc["files"])
    log = (tmp_path / "run.log").read_text()
    assert INFO["echo"][0] in log
    assert all(i in log for i in mixed.interpretations)
    assert "stop reason: endtim" in log and "end of run" in log
