"""The SPH solver against independent answers: the elastic bar on a rigid wall (exact 1D solution),
momentum conservation, CONT, thread independence, stop reasons, output safety."""

import json
import math

import numba
import numpy as np
import pytest

from sphrun import api
from sphrun.cli import main
from sphrun.deck.yamlfile import read_yaml_string
from sphrun.model.build import build_model
from sphrun.post import metrics
from sphrun.solver.integrator import Integrator
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DECKS = ROOT / "decks"

# constants of decks/elastic_bar.yaml
RHO, E, NU, V0, L, A = 7.87e-9, 2.05e5, 0.29, 1000.0, 50.0, 16.0
K, G = E / (3 * (1 - 2 * NU)), E / (2 * (1 + NU))
C_P = math.sqrt((K + 4 * G / 3) / RHO)  # laterally confined bar: plane-wave speed


@pytest.fixture(scope="module")
def elastic_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("elastic")
    res = api.run(DECKS / "elastic_bar.yaml", out, ["CONTROL_BULK_VISCOSITY.Q1=0", "CONTROL_BULK_VISCOSITY.Q2=0"],
                  fields=False, overwrite=True)
    return res, out


def test_elastic_bar_contact_time_rebound_energy(elastic_run):
    res, out = elastic_run
    assert res.stop_reason == "endtim"
    c = metrics.contact(out)
    t_exact = 2 * L / C_P
    assert abs(c["contact_duration"] / t_exact - 1) < 0.03
    assert abs(c["plateau_force"] / (A * RHO * C_P * V0) - 1) < 0.05
    v = metrics.rebound_velocity(out)
    assert v[0] >= 0.97 * V0  # rebounds away from the wall (+x)
    e = metrics.energy(out)
    assert abs(e["ratio_max"] - 1) < 0.01 and abs(e["ratio_min"] - 1) < 0.01
    # wall impulse = change of momentum: m (v_final + v0)
    t, f = metrics.wall_force(out)
    impulse = float(np.sum(f[1:] * np.diff(t)))
    mass = RHO * A * L
    assert impulse == pytest.approx(mass * (v[0] + V0), rel=0.02)


def test_run_directory_contents(elastic_run):
    res, out = elastic_run
    for name in ("glstat", "glstat.csv", "nodout", "nodout.csv", "rwforc", "rwforc.csv", "run.json", "run.log"):
        assert (out / name).exists(), name
    meta = json.loads((out / "run.json").read_text())
    for key in ("sphrun_version", "deck_digest", "overrides", "threads", "stop_reason", "cycles", "time", "wall_s"):
        assert key in meta
    assert meta["stop_reason"] == "endtim" and meta["cycles"] == res.cycles
    assert [o["field"] for o in meta["overrides"]] == ["Q1", "Q2"]
    head = metrics.history(out, "head")
    assert head["x-vel"][0] == -V0 and head["x-vel"][-1] > 0.9 * V0


TWO_BARS = """
CONTROL_TERMINATION: {ENDTIM: 2.0e-6}
CONTROL_SPH: {CONT: %d}
SECTION_SPH: {SECID: 1}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: [{PID: 1, SECID: 1, MID: 1}, {PID: 2, SECID: 1, MID: 1}]
DEFINE_SPH_MESH_BOX:
  - {XMIN: 0.0, YMIN: 0.0, ZMIN: 0.0, XLEN: 6.0, YLEN: 3.0, ZLEN: 3.0, IPID: 1, NX: 6, NY: 3, NZ: 3}
  - {XMIN: 6.2, YMIN: 0.4, ZMIN: 0.0, XLEN: 6.0, YLEN: 3.0, ZLEN: 3.0, IPID: 2, NX: 6, NY: 3, NZ: 3}
INITIAL_VELOCITY_GENERATION:
  - {ID: 1, STYP: 2, VX: 5.0e4, VY: 1.0e3}
  - {ID: 2, STYP: 2, VX: -3.0e4}
"""


@pytest.mark.parametrize("cont", [0, 1])
def test_two_parts_momentum_and_cont(cont):
    model = build_model(read_yaml_string(TWO_BARS % cont))
    m = model.particles.mass
    p0 = (m[:, None] * model.particles.v).sum(axis=0)
    run = Integrator(model)
    res = run.run()
    st = res.state
    p1 = (m[:, None] * st.v).sum(axis=0)
    scale = float((m[:, None] * np.abs(model.particles.v)).sum())
    assert np.all(np.abs(p1 - p0) < 1e-12 * scale)  # no wall: momentum conserved to round-off
    part2 = model.parts[1]
    v2 = st.v[part2.start:part2.stop, 0].mean()
    if cont == 0:
        assert v2 > -2.9e4  # the bars met: part 2 was slowed down
    else:
        assert v2 == pytest.approx(-3.0e4, rel=1e-12)  # CONT = 1: the parts do not interact


def test_threads_1_and_2_agree():
    deck = api.build(DECKS / "taylor_bar.yaml", ["CONTROL_TERMINATION.ENDCYC=20"])[1]
    old = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        a = Integrator(deck).run().state
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        deck2 = api.build(DECKS / "taylor_bar.yaml", ["CONTROL_TERMINATION.ENDCYC=20"])[1]
        b = Integrator(deck2).run().state
    finally:
        numba.set_num_threads(old)
    assert a.cycle == b.cycle == 20
    assert np.array_equal(a.x, b.x) and np.array_equal(a.v, b.v) and np.array_equal(a.s, b.s)


def test_taylor_bar_short_energy_ratio():
    model = api.build(DECKS / "taylor_bar.yaml", ["CONTROL_TERMINATION.ENDTIM=5.0e-5"])[1]
    res = Integrator(model).run()
    st = res.state
    assert res.stop_reason == "endtim"
    assert abs(st.energy_ratio - 1) < 0.02
    assert st.epsp.max() > 0.01  # the impact face yields
    head = st.x[:, 0] < 1.0
    assert st.v[head, 0].mean() > -0.2e5  # the impact face has been stopped by the wall


def test_stop_reasons_and_exit_codes(tmp_path):
    out = tmp_path / "a"
    rc = main(["run", str(DECKS / "taylor_bar.yaml"), "-o", str(out), "--set", "CONTROL_TERMINATION.ENDCYC=3",
               "--no-fields", "--quiet"])
    assert rc == 0 and json.loads((out / "run.json").read_text())["stop_reason"] == "endcyc"
    # a non-empty output directory needs --overwrite
    assert main(["run", str(DECKS / "taylor_bar.yaml"), "-o", str(out), "--quiet"]) == 2
    # DTMIN larger than 1 stops at the first step: exit code 3, files still written
    rc = main(["run", str(DECKS / "taylor_bar.yaml"), "-o", str(out), "--overwrite", "--quiet", "--no-fields",
               "--set", "CONTROL_TERMINATION.DTMIN=1.5"])
    meta = json.loads((out / "run.json").read_text())
    assert rc == 3 and meta["stop_reason"] == "dtmin"
    assert (out / "glstat.csv").read_text().count("\n") >= 2


def test_skin_lists_give_the_every_cycle_result():
    """Verlet lists with a skin hold every interacting pair: the run equals one that rebuilds the lists
    at every cycle up to the order of the additions (the slab colouring of sph.pairs depends on the
    positions at the build, so the pairs are summed in another order: round-off, 1e-12 relative)."""
    sets = ["CONTROL_TERMINATION.ENDCYC=40"]
    a = Integrator(api.build(DECKS / "taylor_bar.yaml", sets)[1])
    ra = a.run()
    b = Integrator(api.build(DECKS / "taylor_bar.yaml", sets)[1])
    b.sph.passes.cache.skin = 0.0  # rebuild at every cycle
    rb = b.run()
    assert rb.neighbour_builds == 41 and ra.neighbour_builds < 41
    for name in ("v", "s", "e"):
        u, w = getattr(ra.state, name), getattr(rb.state, name)
        assert np.abs(u - w).max() <= 1e-12 * np.abs(w).max(), name
    disp = rb.state.x - rb.state.x0
    assert np.abs(ra.state.x - rb.state.x).max() <= 1e-12 * np.abs(disp).max()


SMALL = """
CONTROL_TERMINATION: {ENDTIM: 1.0e-6}
CONTROL_SPH: {MAXV: %s}
SECTION_SPH: {SECID: 1}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {PID: 1, SECID: 1, MID: 1}
DEFINE_SPH_MESH_BOX: {XMIN: 0.0, YMIN: 0.0, ZMIN: 0.0, XLEN: 4.0, YLEN: 4.0, ZLEN: 4.0, IPID: 1, NX: 4, NY: 4, NZ: 4}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: 1.0e4, OMEGA: 2.0e4, NX: 0.0, NY: 0.0, NZ: 1.0, XC: 2.0, YC: 2.0}
BOUNDARY_SPC_NODE: [[1, 0, 1, 1, 1]]
"""


def test_spc_fixes_a_particle_and_maxv_deactivates_or_caps():
    model = build_model(read_yaml_string(SMALL % "1.0e15"))
    st = Integrator(model).run().state
    assert np.array_equal(st.x[0], model.particles.x[0]) and np.all(st.v[0] == 0)  # particle id 1 fixed
    assert not np.array_equal(st.x[1], model.particles.x[1])
    speeds = np.linalg.norm(model.particles.v, axis=1)
    limit = float(np.median(speeds))
    run = Integrator(build_model(read_yaml_string(SMALL % repr(limit))))
    st = run.run().state
    assert 0 < (~st.active).sum() < len(speeds)  # faster than MAXV -> deactivated
    assert np.linalg.norm(run.sph.vh[st.active], axis=1).max() <= limit  # no active particle is faster
    run = Integrator(build_model(read_yaml_string(SMALL % repr(-limit))))  # MAXV < 0: speed capped
    st = run.run().state
    assert st.active.all() and np.linalg.norm(run.sph.vh, axis=1).max() <= limit * (1 + 1e-12)


def test_field_states_report_the_neighbour_count_of_their_state(tmp_path):
    """Every d3plot state's `neighbours` equals a brute-force count from that state's own positions and h
    (interacting neighbours with r < 2h, cubic spline) — not the count of the first cycle."""
    import meshio

    from sphrun.post import metrics

    out = tmp_path / "tb"
    res = api.run(DECKS / "taylor_bar.yaml", out, ["CONTROL_TERMINATION.ENDTIM=3.0e-5",
                                                  "DATABASE_BINARY_D3PLOT.DT=1.0e-5"], overwrite=True)
    assert res.stop_reason == "endtim"
    states = metrics.field_states(out)
    assert len(states) >= 3
    changed = False
    first = None
    for t, f in states:
        mesh = meshio.read(f)
        x, h, nn = mesh.points, mesh.point_data["h"], mesh.point_data["neighbours"]
        d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=2)
        ref = ((d2 < (2.0 * h[:, None]) ** 2).sum(axis=1) - 1)
        assert np.array_equal(nn, ref), t
        first = nn if first is None else first
        changed |= not np.array_equal(nn, first)
    assert changed  # the impact face compresses: counts do change over the run


def test_non_finite_positions_stop_the_run_before_the_neighbour_search(tmp_path):
    """A NaN position (here injected) ends the run with stop reason `nonfinite` naming the particle,
    and the outputs written so far stay; the lists are never built from it."""
    model = api.build(DECKS / "taylor_bar.yaml", ["CONTROL_TERMINATION.ENDCYC=50"])[1]
    run = Integrator(model)

    def poison(st):
        if st.cycle == 10:
            st.x[7, 1] = np.nan
            run.sph.passes.cache.x_build = None  # force a list build on the next cycle

    res = run.run(observer=poison)
    assert res.stop_reason == "nonfinite" and res.cycles == 10
    assert f"particles [{int(model.particles.ids[7])}]" in res.message and "cycle 11" in res.message
