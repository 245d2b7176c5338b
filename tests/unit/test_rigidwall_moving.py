"""``*RIGIDWALL_PLANAR_MOVING`` against independent answers (sphrun.contact.rigidwall).

* the wall-velocity solver against a bisection of its defining equation (written here);
* a point of mass m at speed v on a free wall of mass M at rest: the perfectly inelastic impact,
  common velocity m v/(m + M), energy loss ½ m M/(m + M) v², momentum conserved to round-off;
* a very heavy wall moving at V0 into a resting bar acts as a piston: its velocity stays V0, the bar's
  face moves with it, the wall force is the 1D impedance force ρ c A V0;
* the elastic bar striking a free rigid mass M (exact 1D solution, derived below), SPH and FEM;
* SPH particles and FEM nodes on the same wall; _FINITE + _MOVING + _FORCES; .k and YAML decks;
  MASS checks; the rwforc columns of a moving wall.

Exact 1D solution of an elastic bar (mass m_b, length L, wave speed c, impedance z = ρ c A) at speed
v0 striking a free rigid mass M at rest: while the contact face moves with the mass (velocity U), the
face force is F = z (v0 − U) + 2 p_L, with p_L the wave coming back from the free rear end, which is
zero before t = 2L/c. So M dU/dt = z (v0 − U), U(t) = v0 (1 − exp(−t z / M)) for t < 2L/c. At
t = 2L/c the reflected (tensile) front arrives: p_L = −z v0 exp(−(t − 2L/c) z/M) and F jumps to
z v0 (exp(−2 m_b/M) − 2) < 0: the bar separates at exactly 2L/c for any M, with
U = v0 (1 − exp(−2 m_b / M)) (z 2L/c = 2 m_b), and m_b v0 = m_b v_b + M U.
"""

import math

import numpy as np
import pytest

from sphrun import api
from sphrun.contact.rigidwall import solve_wall_velocity
from sphrun.deck.yamlfile import read_yaml_string
from sphrun.errors import ModelError
from sphrun.model.build import build_model
from sphrun.post import metrics
from sphrun.solver.integrator import Integrator


# ------------------------------------------------------------------------------------------------
# the wall-velocity equation

def _bisect(M, u_old, b, m):
    """Root of f(u) = M (u − u_old) + Σ m_k max(0, u − b_k) by bisection (independent of the solver)."""
    f = lambda u: M * (u - u_old) + float(np.sum(m * np.maximum(0.0, u - b)))  # noqa: E731
    lo, hi = min(float(b.min()), u_old) - 1.0, u_old
    assert f(lo) < 0.0 <= f(hi)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if f(mid) < 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("ratio", [1e-4, 1.0, 1e4])  # wall mass / contact mass: light, equal, heavy
def test_wall_velocity_is_the_exact_root(ratio):
    rng = np.random.default_rng(7)
    for _ in range(20):
        k = int(rng.integers(1, 40))
        b = rng.uniform(-3.0, 1.0, k)
        m = rng.uniform(0.5, 2.0, k)
        M = ratio * float(m.sum())
        u_old = 0.7
        u = solve_wall_velocity(M, u_old, b, m)
        assert u == pytest.approx(_bisect(M, u_old, b, m), rel=1e-12, abs=1e-12)
        # momentum: what the wall loses the points gain
        assert M * (u_old - u) == pytest.approx(float(np.sum(m * np.maximum(0.0, u - b))), rel=1e-11, abs=1e-12)
    assert solve_wall_velocity(2.0, 0.5, np.array([0.5, 0.9]), np.array([1.0, 1.0])) == 0.5  # nobody in contact


# ------------------------------------------------------------------------------------------------
# one particle on a free wall: the perfectly inelastic point impact

RHO_P, V_P = 7.85e-9, 1.0e5
ONE = """
CONTROL_TERMINATION: {ENDTIM: 2.0e-5}
SECTION_SPH: {SECID: 1, SPHINI: 1.2}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {PID: 1, SECID: 1, MID: 1}
DEFINE_SPH_MESH_BOX: {XMIN: 1.0, YMIN: 0.0, ZMIN: 0.0, XLEN: 1.0, YLEN: 1.0, ZLEN: 1.0, IPID: 1, NX: 1, NY: 1, NZ: 1}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -1.0e5}
RIGIDWALL_PLANAR_MOVING: {XH: 1.0, MASS: %r}
"""


@pytest.mark.parametrize("ratio", [1e-3, 1.0, 1e3])  # M / m
def test_point_impact_on_free_wall_is_perfectly_inelastic(ratio):
    m = RHO_P * 1.0  # one particle of a 1 mm cube
    M = ratio * m
    model = build_model(read_yaml_string(ONE % M))
    assert model.walls[0].moving == (M, 0.0) and model.particles.mass[0] == pytest.approx(m, rel=1e-12)
    run = Integrator(model)
    p0 = -m * V_P
    e0 = 0.5 * m * V_P ** 2
    rec = []

    def obs(st):
        ws = st.walls[0]
        rec.append((run.sph.mass[0] * run.sph.vh[0, 0] + ws.mass * ws.velocity, st.kinetic_energy + st.stonewall_energy,
                    st.x[0, 0] - ws.position, ws.velocity))

    res = run.run(observer=obs)
    assert res.stop_reason == "endtim"
    rec = np.array(rec)
    assert np.abs(rec[:, 0] - p0).max() <= 1e-13 * abs(p0)  # momentum of wall + point, every step
    assert rec[:, 2].min() >= 0.5 * (1 - 1e-9)  # never closer than the contact thickness (half a spacing)
    uc = p0 / (m + M)  # common velocity of the perfectly inelastic impact
    ws = res.state.walls[0]
    assert ws.velocity == pytest.approx(uc, rel=1e-12)
    assert run.sph.vh[0, 0] == pytest.approx(uc, rel=1e-12) and res.state.v[0, 0] == pytest.approx(uc, rel=1e-12)
    assert ws.energy == pytest.approx(0.5 * m * M / (m + M) * V_P ** 2, rel=1e-12)  # dissipated
    assert res.state.kinetic_energy == pytest.approx(0.5 * (m + M) * uc ** 2, rel=1e-12)  # point + wall
    assert np.abs(rec[:, 1] / e0 - 1).max() < 1e-12  # KE (with the wall's) + stonewall energy = initial
    assert res.state.energy_ratio == pytest.approx(1.0, abs=1e-12)
    assert abs(rec[0, 3]) == 0.0 and rec[-1, 2] == pytest.approx(0.5, rel=1e-9)  # at rest before; riding after


# ------------------------------------------------------------------------------------------------
# the elastic bar (decks/elastic_bar.yaml constants, 0.5 mm pitch), 1 x 1 mm cross-section with four
# symmetry planes (uniaxial strain, plane-wave speed), onto a moving wall at x = 0

RHO, E, NU, V0, L, W = 7.87e-9, 2.05e5, 0.29, 1000.0, 50.0, 1.0
K, G = E / (3 * (1 - 2 * NU)), E / (2 * (1 + NU))
C_P = math.sqrt((K + 4 * G / 3) / RHO)
M_BAR = RHO * L * W * W
BAR = """
TITLE: elastic bar on a moving wall
CONTROL_TERMINATION: {ENDTIM: %r}
CONTROL_BULK_VISCOSITY: {Q1: 0.0, Q2: 0.0}
CONTROL_SPH: {NCBS: 1, FORM: 0}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC: {MID: 1, RO: 7.87e-9, E: 2.05e5, PR: 0.29}
PART: {PID: 1, SECID: 1, MID: 1}
DEFINE_SPH_MESH_BOX:
  {XMIN: 0.0, YMIN: -0.5, ZMIN: -0.5, XLEN: 50.0, YLEN: 1.0, ZLEN: 1.0, IPID: 1, NX: 100, NY: 2, NZ: 2}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: %r}
RIGIDWALL_PLANAR_MOVING_ID: {ID: 4, TITLE: moving wall, XH: 1.0, MASS: %r, V0: %r}
BOUNDARY_SPH_SYMMETRY_PLANE:
  - [0.0, -0.5, 0.0, 0.0, 0.5, 0.0]
  - [0.0, 0.5, 0.0, 0.0, -0.5, 0.0]
  - [0.0, 0.0, -0.5, 0.0, 0.0, 0.5]
  - [0.0, 0.0, 0.5, 0.0, 0.0, -0.5]
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]
  - [tail, 50.0, 0.0, 0.0]
DATABASE_GLSTAT: {DT: 2.0e-7}
DATABASE_RWFORC: {DT: 2.0e-7}
DATABASE_NODOUT: {DT: 2.0e-7}
"""


def test_heavy_moving_wall_is_a_piston(tmp_path):
    """MASS = 1e6 m_b at V0 = 1 m/s into the resting bar, to half the transit time L/c."""
    M = 1e6 * M_BAR
    t_end = 0.5 * L / C_P
    deck = tmp_path / "piston.yaml"
    deck.write_text(BAR % (t_end, 0.0, M, V0))
    speeds = []
    res = api.run(deck, tmp_path / "out", fields=False, overwrite=True,
                  observer=lambda st: speeds.append(st.walls[0].velocity))
    assert res.stop_reason == "endtim"
    speeds = np.array(speeds)
    # the bar's momentum after t is at most z V0 t = m_b V0 (c t / L) = m_b V0 / 2: |du| / V0 <= 0.5e-6
    assert np.all(np.abs(speeds / V0 - 1) < 1e-6) and np.all(speeds <= V0)
    out = tmp_path / "out"
    rw = metrics.read_csv(out / "rwforc.csv")
    assert list(rw)[-2:] == ["n-displacement", "n-velocity"]
    assert np.all(np.abs(rw["n-velocity"] / V0 - 1) < 1e-6)
    assert rw["n-displacement"] == pytest.approx(V0 * rw["time"], rel=1e-6, abs=1e-12)
    head = metrics.history(out, "head")
    late = head["time"] > 0.1 * t_end
    assert head["x-vel"][late] == pytest.approx(V0, rel=1e-6)  # the face moves with the wall ...
    assert head["x-disp"] == pytest.approx(V0 * head["time"], rel=1e-6, abs=1e-12)  # ... and stays on it
    tail = metrics.history(out, "tail")
    assert np.abs(tail["x-vel"]).max() < 1e-3 * V0  # the front (at c t = L/2) has not reached the rear
    t, f = metrics.wall_force(out)
    plateau = float(np.median(f[t > 0.2 * t_end]))
    assert plateau == pytest.approx(RHO * C_P * W * W * V0, rel=0.05)  # impedance force, as on the fixed wall
    # the wall lost what the bar gained: M (V0 - u) = m_b v_cm (reported velocities, not half steps: 1 %)
    g = metrics.glstat(out)
    assert M * (V0 - speeds[-1]) == pytest.approx(M_BAR * g["global x velocity"][-1], rel=0.01)


def _record(run):
    rec = []

    def obs(st):
        ws = st.walls[0]
        pm = sum(float((b.mass * b.vh[:, 0]).sum()) for b in run.bodies)  # particles and nodes
        rec.append((st.t, pm + ws.mass * ws.velocity, ws.velocity, ws.normal_force, st.energy_ratio,
                    st.stonewall_energy))

    return rec, obs


def _free_wall_checks(rec, m_b, M, c, tol):
    rec = np.array(rec)
    t, p, u, f, ratio = rec[:, 0], rec[:, 1], rec[:, 2], rec[:, 3], rec[:, 4]
    p0 = -m_b * V0
    assert np.abs(p - p0).max() <= 1e-12 * abs(p0)  # m_b v0 = m_b v_b + M u, to round-off, every step
    theta = M / (m_b * c / L)  # M / z
    tc = 2 * L / c
    for frac in (0.25, 0.5, 1.0):  # U(t) = v0 (1 - exp(-t z / M)) while in contact; the discrete face
        # force needs a few steps to build up, a time lag that shifts U by a fraction of v0 (hence abs=)
        i = int(np.searchsorted(t, frac * tc))
        assert -u[i] == pytest.approx(V0 * (1 - math.exp(-t[i] / theta)), abs=tol * V0)
    last = t[np.nonzero(f > 0)[0][-1]]
    assert last == pytest.approx(tc, rel=tol)  # separation at 2L/c
    u_exact = V0 * (1 - math.exp(-2 * m_b / M))
    assert -u[-1] == pytest.approx(u_exact, rel=tol)  # final wall speed
    assert np.all(u[t > 1.2 * tc] == u[-1])  # no second contact
    assert np.abs(ratio - 1).max() < 0.01
    return rec


@pytest.fixture(scope="module")
def free_bar():
    M = 2 * M_BAR
    model = build_model(read_yaml_string(BAR % (3.0e-5, -V0, M, 0.0)))
    run = Integrator(model)
    rec, obs = _record(run)
    res = run.run(observer=obs)
    return res, rec, M


def test_elastic_bar_on_free_wall_exact_1d(free_bar):
    """SPH at 0.5 mm pitch. Tolerance 3 %: on the fixed wall the same bar and pitch rebound at 0.979 v0
    with a contact time within 3 % of 2L/c (tests/unit/test_solver.py, docs/verification.md); the
    free wall takes its impulse from the same discrete contact. Energy ratio within 1 % as there."""
    res, rec, M = free_bar
    assert res.stop_reason == "endtim"
    rec = _free_wall_checks(rec, M_BAR, M, C_P, 0.03)
    # the only dissipation: the first particle layer (m_b / 100) meets the free wall perfectly
    # inelastically at t = 0 (½ μ v0², μ = m_l M / (m_l + M)); afterwards it rides on the wall
    m_l = M_BAR / 100
    assert rec[-1, 5] == pytest.approx(0.5 * m_l * M / (m_l + M) * V0 ** 2, rel=0.02)


FEM_BAR = """
CONTROL_TERMINATION: {ENDTIM: 3.0e-5}
CONTROL_BULK_VISCOSITY: {Q1: 0.0, Q2: 0.0}
CONTROL_HOURGLASS: {IHQ: 1, QH: 0.1}
SECTION_SOLID: {SECID: 1, ELFORM: 1}
MAT_ELASTIC: {MID: 1, RO: 7.87e-9, E: 2.05e5, PR: 0.0}
PART: {PID: 1, SECID: 1, MID: 1}
SPHRUN_SOLID_CYLINDER:
  {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 2.0, L: 50.0,
   NCORE: 2, MRING: 1, KLAYER: 100, CORE: 1.7}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -1000.0}
RIGIDWALL_PLANAR_MOVING: {XH: 1.0, MASS: %r}
"""


def test_elastic_bar_fem_on_free_wall_exact_1d():
    """FEM nodes (contact thickness 0), nu = 0: uniaxial stress, c = sqrt(E/rho), 1D theory exact for the
    3D bar. Tolerance 2 % as for the FEM bar on the fixed wall (tests/unit/test_fem.py)."""
    c = math.sqrt(E / RHO)
    m_b = RHO * math.pi * 2.0 ** 2 * L
    M = 2 * m_b
    model = build_model(read_yaml_string(FEM_BAR % M))
    run = Integrator(model)
    assert float(run.fem.mass.sum()) == pytest.approx(m_b, rel=1e-12)
    rec, obs = _record(run)
    res = run.run(observer=obs)
    assert res.stop_reason == "endtim"
    _free_wall_checks(rec, m_b, M, c, 0.02)


SIDE_BY_SIDE = """
CONTROL_TERMINATION: {ENDTIM: 1.0e-5}
SECTION_SOLID: {SECID: 1, ELFORM: 1}
SECTION_SPH: {SECID: 2}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART:
  - {PID: 1, SECID: 1, MID: 1}
  - {PID: 2, SECID: 2, MID: 1}
SPHRUN_SOLID_CYLINDER:
  {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 2.0, L: 8.0,
   NCORE: 2, MRING: 1, KLAYER: 8, CORE: 1.7}
DEFINE_SPH_MESH_BOX:
  {XMIN: 0.0, YMIN: 10.0, ZMIN: 0.0, XLEN: 4.0, YLEN: 4.0, ZLEN: 4.0, IPID: 2, NX: 4, NY: 4, NZ: 4}
INITIAL_VELOCITY_GENERATION:
  - {ID: 1, STYP: 2, VX: -2.0e4}
  - {ID: 2, STYP: 2, VX: -1.0e4}
RIGIDWALL_PLANAR_MOVING: {XH: 1.0, MASS: %r}
"""


def test_sph_particles_and_fem_nodes_share_the_wall():
    model = build_model(read_yaml_string(SIDE_BY_SIDE % 1.0e-6))
    run = Integrator(model)
    p0 = float((run.sph.mass * model.particles.v[:, 0]).sum() + (run.fem.mass * model.nodes.v[:, 0]).sum())
    rec, obs = _record(run)
    res = run.run(observer=obs)
    assert res.stop_reason == "endtim"
    rec = np.array(rec)
    assert np.abs(rec[:, 1] - p0).max() <= 1e-12 * abs(p0)  # one wall, one momentum balance
    st = res.state
    ws = st.walls[0]
    assert -2.0e4 < ws.velocity < 0.0 and ws.position < 0.0  # the wall was pushed back
    assert (st.nx[:, 0] - ws.position).min() >= -1e-9  # nodes: contact thickness 0
    assert (st.x[:, 0] - ws.position).min() >= 0.5 * (1 - 1e-9)  # particles: half their 1 mm spacing
    # SPH and solid parts do not interact: each body's momentum changed only through the shared wall
    p_sph = float((run.sph.mass * run.sph.vh[:, 0]).sum())
    p_fem = float((run.fem.mass * run.fem.vh[:, 0]).sum())
    assert p_sph > float((run.sph.mass * model.particles.v[:, 0]).sum()) * 0.99
    assert p_fem > float((run.fem.mass * model.nodes.v[:, 0]).sum()) * 0.99


# ------------------------------------------------------------------------------------------------
# decks: .k and YAML, _FINITE + _MOVING + _FORCES, MASS, rwforc columns

def _k(*fields) -> str:
    return "".join("%10s" % ("" if f is None else f) for f in fields) + "\n"


def _k_deck(mass) -> str:
    wall = ("*RIGIDWALL_PLANAR_FINITE_MOVING_FORCES_ID\n" + "%10d%s\n" % (12, "finite moving wall")
            + _k(0, 0, 0, 0.0, 0.0, 1.0e20, 1.0)
            + _k(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0)
            + _k(0.0, 1.0, 0.0, 5.0, 5.0)
            + _k(mass, 0.0)
            + _k(0, 0))
    return ("*KEYWORD\n*CONTROL_TERMINATION\n" + _k(2.0e-5)
            + "*SECTION_SPH\n" + _k(1, 1.2, 0.2, 2.0, 1.2)
            + "*MAT_ELASTIC\n" + _k(1, 7.85e-9, 2.0e5, 0.3)
            + "*PART\nin\n" + _k(1, 1, 1) + "*PART\nout\n" + _k(2, 1, 1)
            + "*DEFINE_SPH_MESH_BOX\n" + _k(1.0, 2.0, 2.0, 1.0, 1.0, 1.0) + _k(1, 1, 1, 1)
            + "*DEFINE_SPH_MESH_BOX\n" + _k(1.0, 12.0, 2.0, 1.0, 1.0, 1.0) + _k(2, 1, 1, 1)
            + "*INITIAL_VELOCITY_GENERATION\n" + _k(1, 2, 0.0, -1.0e5, 0.0, 0.0) + _k()
            + "*INITIAL_VELOCITY_GENERATION\n" + _k(2, 2, 0.0, -1.0e5, 0.0, 0.0) + _k()
            + wall
            + "*RIGIDWALL_PLANAR_ID\n" + "%10d%s\n" % (9, "fixed far wall") + _k()
            + _k(-100.0, 0.0, 0.0, -99.0, 0.0, 0.0)
            + "*SPHRUN_HISTORY_POINT\n" + "%-10s" % "a" + _k(1.5, 2.5, 2.5)[:30] + "\n"
            + "*DATABASE_RWFORC\n" + _k(1.0e-6) + "*DATABASE_NODOUT\n" + _k(1.0e-6) + "*END\n")


YAML_WALL = """
RIGIDWALL_PLANAR_FINITE_MOVING_FORCES_ID:
  {ID: 12, TITLE: finite moving wall, XHEV: 0.0, YHEV: 1.0, LENL: 5.0, LENM: 5.0, XH: 1.0, MASS: %r, V0: %r}
"""


def test_k_and_yaml_decks_build_the_moving_wall(write):
    m = 7.85e-9
    kd = api.build(write("w.k", _k_deck(m)))[1]
    w = next(w for w in kd.walls if w.wid == 12)
    assert w.moving == (m, 0.0) and w.forces and w.finite is not None and w.title == "finite moving wall"
    assert next(w for w in kd.walls if w.wid == 9).moving is None
    base = ONE.split("RIGIDWALL")[0]
    y = build_model(read_yaml_string(base + YAML_WALL % (m, -250.0)))
    yw = y.walls[0]
    assert yw.moving == (m, -250.0) and yw.forces
    assert (yw.wid, yw.point, yw.normal, yw.finite, yw.title) == (w.wid, w.point, w.normal, w.finite, w.title)
    assert any("RIGIDWALL_PLANAR_MOVING" in s and "MASS" in s for s in y.interpretations)


@pytest.mark.parametrize("mass", ["0.0", "-1.0", None])
def test_moving_wall_mass_must_be_positive(write, mass):
    with pytest.raises(ModelError, match="MASS > 0") as exc:
        api.build(write("w.k", _k_deck(mass)))
    assert exc.value.field == "MASS" and exc.value.keyword.startswith("RIGIDWALL_PLANAR")
    base = ONE.split("RIGIDWALL")[0]
    text = base + ("RIGIDWALL_PLANAR_MOVING: {XH: 1.0}\n" if mass is None
                   else "RIGIDWALL_PLANAR_MOVING: {XH: 1.0, MASS: %s}\n" % mass)
    with pytest.raises(ModelError, match="MASS > 0") as exc:
        build_model(read_yaml_string(text))
    assert exc.value.field == "MASS"


def test_finite_moving_forces_wall_run_and_rwforc(write, tmp_path):
    """Particle a (inside the 5 x 5 rectangle) meets the free wall of its own mass: both go on at
    -v/2; particle b (outside) passes the plane at -v; the fixed far wall writes 0 displacement/velocity."""
    deck = write("w.k", _k_deck(7.85e-9))
    out = tmp_path / "out"
    res = api.run(deck, out, fields=False, overwrite=True)
    assert res.stop_reason == "endtim"
    st = res.state
    model = api.build(deck)[1]
    a = model.parts[0].start
    b = model.parts[1].start
    assert st.v[a, 0] == pytest.approx(-0.5e5, rel=1e-12) and st.v[b, 0] == -1.0e5
    assert st.x[b, 0] < -0.4  # through the plane: outside the finite wall
    rw = metrics.read_csv(out / "rwforc.csv")
    assert list(rw) == ["time", "wall#", "normal-force", "x-force", "y-force", "z-force", "n-displacement",
                        "n-velocity"]
    far = rw["wall#"] == 9
    assert np.all(rw["n-displacement"][far] == 0.0) and np.all(rw["n-velocity"][far] == 0.0)
    mv = rw["wall#"] == 12
    assert rw["n-velocity"][mv][0] == 0.0 and rw["n-velocity"][mv][-1] == pytest.approx(-0.5e5, rel=1e-12)
    node = metrics.history(out, "a")
    # a rides on the wall at the contact distance (half its 1 mm spacing) from the wall's current plane
    assert node["x-coor"][-1] - rw["n-displacement"][mv][-1] == pytest.approx(0.5, rel=1e-9)
    text = (out / "rwforc").read_text()
    assert "n-displacement     n-velocity\n" in text
    rows = [ln for ln in text.splitlines() if len(ln) == 110]
    assert len(rows) == len(rw["time"])  # every record: 6 reference columns + 2 of 15 characters
