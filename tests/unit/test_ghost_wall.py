"""``*SPHRUN_RIGIDWALL_GHOST`` (sphrun.contact.ghostwall) against independent answers.

* the ghost set: mirror images computed here by the reflection formula, only of the particles the
  wall tracks, corner images of a symmetry plane and the wall tagged with the wall;
* the contact criterion on hand-made states (touching and pressing, in tension and leaving, the
  compressed neighbours of a touching particle, a compressed particle with no touching neighbour);
* the deck: an unknown wall, a moving wall and FORM 7/8 refused with file, field, exit code 2;
* friction: an oblique elastic bar slides on the wall (kinematic and ghost), so the tangential momentum
  it loses is FRIC times the normal momentum it receives (Coulomb), and the energy it dissipates is
  booked (the ratio converges to 1 with the step);
* the exact elastic bar (uniaxial strain, 1D wave theory, validation-data.md section 2) on a ghost
  wall: contact time, rebound, the impedance force A rho c v, the energy ratio, and momentum: the
  impulse the wall's rwforc force gives (ghost forces and kinematic impulses) equals the momentum the
  bar lost;
* a restored run continues bitwise (the ghosts in contact are part of the saved state).
"""

import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from sphrun.contact.ghostwall import contact_flags, in_contact
from sphrun.contact.symmetry import build_ghosts
from sphrun.solver.integrator import Integrator

DECKS = Path(__file__).resolve().parents[2] / "decks"


def _plane(point, normal):
    n = np.asarray(normal, float)
    return SimpleNamespace(point=tuple(point), normal=tuple(n / np.linalg.norm(n)))


def _mirror(x, point, normal):
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    return x - 2.0 * np.outer((x - np.asarray(point, float)) @ n, n)


def test_ghosts_of_the_tracked_particles_only_with_corner_images_tagged():
    rng = np.random.default_rng(3)
    x = rng.uniform([0.0, 0.0, -1.0], [3.0, 3.0, 1.0], (200, 3))
    use = np.ones(len(x), bool)
    tracked = rng.random(len(x)) < 0.5
    sym, wall = _plane((0, 0, 0), (0, 1, 0)), _plane((0, 0, 0), (1, 0, 0))
    band = 0.8
    src, M, b, tag = build_ghosts(x, use, [sym, wall], band, [None, tracked], [-1, 0])
    gx = np.einsum("gab,gb->ga", M, x[src]) + b
    # expected, by the reflection formula: the symmetry images of every particle within the band of y = 0,
    # then the wall images (x = 0) of the tracked particles and of the symmetry images of tracked ones
    near_y = np.nonzero(x[:, 1] < band)[0]
    exp = [(k, _mirror(x[k:k + 1], (0, 0, 0), (0, 1, 0))[0], -1) for k in near_y]
    exp += [(k, _mirror(x[k:k + 1], (0, 0, 0), (1, 0, 0))[0], 0) for k in np.nonzero(tracked & (x[:, 0] < band))[0]]
    # corner images (both planes): (x, y, z) -> (-x, -y, z), from the symmetry images of tracked particles
    exp += [(k, x[k] * np.array([-1.0, -1.0, 1.0]), 0) for k in near_y if tracked[k] and x[k, 0] < band]
    got = sorted((int(s), tuple(np.round(p, 12)), int(t)) for s, p, t in zip(src, gx, tag))
    want = sorted((int(k), tuple(np.round(p, 12)), int(t)) for k, p, t in exp)
    assert got == want
    assert not (tag[np.isin(src, np.nonzero(~tracked)[0])] >= 0).any()  # untracked particles: symmetry only


def _flags(x, v, sig, p, thick, src, tag, pairs):
    """contact_flags + in_contact for one wall x = 0 (normal +x); pairs: list of (i, j) half-list entries."""
    n = len(x)
    off = np.zeros(n + 1, np.int64)
    rows = [[j for (a, j) in pairs if a == i] for i in range(n)]
    off[1:] = np.cumsum([len(r) for r in rows])
    nb = np.array([j for r in rows for j in r], np.int32)
    z3, z2 = np.zeros((1, 3)), np.zeros((1, 2))
    touch, comp = contact_flags(src, tag, 1, x, v, sig, p, thick, np.array([True]), z3, np.array([[1.0, 0, 0]]),
                                np.array([False]), z3, z3, z2)
    ok = np.empty(len(src), bool)
    in_contact(src, tag, touch, comp, off, nb, ok)
    return ok


def test_contact_criterion_on_hand_made_states():
    t = 0.25  # contact distance (half the spacing)
    # 0 touching, compressed, moving away (unloading); 1 touching, in tension, moving away (rebound);
    # 2 touching, in tension, closing; 3 one spacing up, compressed, neighbour of 0;
    # 4 one spacing up, compressed, neighbour only of 1 (not in contact); 5 one spacing up, in tension, neighbour of 0
    x = np.array([[t, 0, 0], [t, 5, 0], [t, 10, 0], [3 * t, 0, 0], [3 * t, 5, 0], [3 * t, 0.5, 0]], float)
    v = np.array([[+1.0, 0, 0], [+1.0, 0, 0], [-1.0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]])
    sig = np.zeros((6, 3, 3))
    sxx = [-10.0, 5.0, 5.0, -3.0, -3.0, 2.0]
    sig[:, 0, 0] = sxx
    p = np.zeros(6)
    thick = np.full(6, t)
    src = np.arange(6, dtype=np.int64)
    tag = np.zeros(6, np.int64)
    ok = _flags(x, v, sig, p, thick, src, tag, [(0, 3), (0, 5), (1, 4)])
    assert list(ok) == [True, False, True, True, False, False]
    # the pressure is part of the normal stress: a deviatoric tension under a larger pressure presses
    p2 = np.array([20.0, 0, 0, 0, 0, 0])
    ok = _flags(x, v, np.where(np.arange(6)[:, None, None] == 0, -sig, sig), p2, thick, src, tag, [])
    assert ok[0]
    # a ghost of a symmetry plane only (tag -1) always acts
    ok = _flags(x, v, sig, p, thick, src, np.full(6, -1, np.int64), [])
    assert ok.all()
    # a touching particle lifted by more than the touching tolerance is out of contact
    x2 = x.copy()
    x2[0, 0] = t * 1.01
    assert not _flags(x2, v, sig, p, thick, src, tag, [(0, 3)])[0]


# --- the deck -------------------------------------------------------------------------------------------
BAR = (DECKS / "elastic_bar.yaml").read_text()


def _sphrun(*args):
    return subprocess.run([sys.executable, "-m", "sphrun", *map(str, args)], capture_output=True, text=True)


@pytest.mark.parametrize("extra,field,words", [
    ("SPHRUN_RIGIDWALL_GHOST: {RWID: 7}", "RWID", "no *RIGIDWALL_PLANAR has ID 7"),
    ("SPHRUN_RIGIDWALL_GHOST: {RWID: 1}\nCONTROL_SPH: {FORM: 8}", "", "total-Lagrangian FORM 8"),
])
def test_bad_ghost_wall_decks_are_refused(tmp_path, extra, field, words):
    deck = tmp_path / "bar.yaml"
    deck.write_text(BAR.replace("CONTROL_SPH: {NCBS: 1, FORM: 0}\n", "") + extra + "\n")
    r = _sphrun("check", deck)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "Traceback" not in r.stderr
    assert "*SPHRUN_RIGIDWALL_GHOST" in r.stderr and words in r.stderr
    if field:
        assert f"field {field}" in r.stderr and "bar.yaml:" in r.stderr


@pytest.mark.parametrize("wall,words", [
    ("RIGIDWALL_PLANAR_MOVING_ID: {ID: 1, XH: 1.0, MASS: 1.0}", "moving wall 1"),
])
def test_ghost_wall_refuses_moving_walls(tmp_path, wall, words):
    text = BAR.replace("RIGIDWALL_PLANAR_ID: {ID: 1, TITLE: rigid wall x = 0, XH: 1.0}", wall)
    deck = tmp_path / "bar.yaml"
    deck.write_text(text + "SPHRUN_RIGIDWALL_GHOST: {RWID: 1}\n")
    r = _sphrun("check", deck)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "Traceback" not in r.stderr and words in r.stderr and "field RWID" in r.stderr


# --- the exact elastic bar on a ghost wall ----------------------------------------------------------------
RHO, E, NU, V0, L, W = 7.87e-9, 2.05e5, 0.29, 1000.0, 50.0, 4.0
C_P = np.sqrt(E * (1 - NU) / ((1 + NU) * (1 - 2 * NU)) / RHO)  # plane-wave speed (uniaxial strain)
GHOST_BAR = BAR + "CONTROL_BULK_VISCOSITY: {Q1: 0.0, Q2: 0.0}\nSPHRUN_RIGIDWALL_GHOST: {RWID: 1}\n"


def _build(text):
    from sphrun.deck.yamlfile import read_yaml_string
    from sphrun.model.build import build_model

    return build_model(read_yaml_string(text, name="bar.yaml"))


@pytest.fixture(scope="module")
def ghost_bar():
    model = _build(GHOST_BAR)
    run = Integrator(model)
    b = run.bodies[0]
    rec = []

    def obs(st):
        ws = st.walls[0]
        rec.append((st.t, st.dt, ws.force[0], ws.normal_force, float(b.mass @ b.vh[:, 0]), st.energy_ratio,
                    int(b.passes.ghost_on[b.passes.ghost_tag >= 0].sum())))

    res = run.run(observer=obs)
    return res, np.array(rec), float(b.mass.sum())


def test_elastic_bar_on_a_ghost_wall_exact_1d(ghost_bar):
    """Contact time 2L/c, rebound v0 and the impedance force A rho c v0 (validation-data.md section 2), each
    within 3 % (the issue's tolerance for the elastic bar); the energy ratio within 0.2 % all the time."""
    res, rec, m = ghost_bar
    assert res.stop_reason == "endtim"
    t, f = rec[:, 0], rec[:, 3]
    pos = f > 0
    plateau = float(np.median(f[pos]))
    assert plateau == pytest.approx(W * W * RHO * C_P * V0, rel=0.03)
    start = t[np.nonzero(pos)[0][0] - 1] if np.nonzero(pos)[0][0] > 0 else 0.0
    after = np.nonzero((t > start + L / C_P) & (f < 0.5 * plateau))[0][0]  # the force falls to half the plateau
    assert t[after] - start == pytest.approx(2 * L / C_P, rel=0.03)
    assert rec[-1, 4] / m == pytest.approx(V0, rel=0.03)  # the bar's mean velocity after separation
    assert np.abs(rec[:, 5] - 1.0).max() < 2e-3
    assert rec[-1, 6] == 0  # no ghost acts after separation
    assert rec[len(rec) // 4, 6] > 0  # and some did during the contact


def test_wall_force_and_momentum_agree_on_a_ghost_wall(ghost_bar):
    """The impulse of the wall's rwforc force (the ghosts' share of the force pass plus the kinematic
    impulses) is the momentum the bar lost: Σ F Δt = −Δp, within 1 % of 2 m v0 (the ghost force of a cycle
    acts in the next kick, a shift of one step at the start and the end of the contact)."""
    res, rec, m = ghost_bar
    impulse = float((rec[:, 2] * rec[:, 1]).sum())  # x-force on the wall (pointing into the wall: negative)
    dp = rec[-1, 4] - (-m * V0)
    assert dp == pytest.approx(-impulse, rel=0.01)
    assert dp == pytest.approx(2 * m * V0, rel=0.03)


def test_ghosts_out_of_contact_change_nothing():
    """A bar 0.5 mm off the wall (no contact within 40 cycles): the run with the ghost wall equals the run
    without it bit for bit — ghosts not in contact are parked outside every support."""
    moved = BAR.replace("XMIN: 0.0", "XMIN: 0.5") + "CONTROL_TERMINATION: {ENDTIM: 3.0e-5, ENDCYC: 40}\n"
    moved = moved.replace("CONTROL_TERMINATION: {ENDTIM: 3.0e-5}\n", "")
    a = Integrator(_build(moved)).run().state
    run_b = Integrator(_build(moved + "SPHRUN_RIGIDWALL_GHOST: {RWID: 1}\n"))
    b = run_b.run().state
    assert len(run_b.bodies[0].passes.ghost_src) > 0 and not run_b.bodies[0].passes.ghost_on[
        run_b.bodies[0].passes.ghost_tag >= 0].any()
    for k in ("x", "v", "a", "rho", "s", "p", "e", "h"):
        assert np.array_equal(getattr(a, k), getattr(b, k)), k


@pytest.mark.parametrize("fric", [False, True])
def test_a_restored_ghost_wall_run_continues_bitwise(fric):
    """Also with friction: the ghosts' normal force of the last force pass, which the next cycle's friction
    uses, is part of the saved state (the wall's)."""
    text = GHOST_BAR.replace("CONTROL_TERMINATION: {ENDTIM: 3.0e-5}\n", "CONTROL_TERMINATION: {ENDTIM: 3.0e-5, "
                                                                         "ENDCYC: 50}\n")
    if fric:
        text = OBLIQUE + "SPHRUN_RIGIDWALL_GHOST: {RWID: 1}\nCONTROL_TERMINATION: {ENDTIM: 1.2e-5, ENDCYC: 50}\n"
        text = text.replace("CONTROL_TERMINATION: {ENDTIM: 1.2e-5}\n", "", 1)
    ref = Integrator(_build(text)).run().state
    first = Integrator(_build(text))
    saved = {}

    def grab(st):
        if st.cycle == 25:
            saved["s"] = first.save()

    first.run(observer=grab)
    second = Integrator(_build(text))
    second.restore(saved["s"])
    st = second.run(resume=True).state
    for k in ("x", "v", "a", "rho", "s", "p", "e", "h"):
        assert np.array_equal(getattr(ref, k), getattr(st, k)), k
    assert ref.walls[0].force.tolist() == st.walls[0].force.tolist()


def test_set_creates_the_ghost_wall_card(tmp_path):
    """--set SPHRUN_RIGIDWALL_GHOST.RWID=1 on a deck without the card creates it (its one required field is the
    one set); a created keyword with another required field missing is still refused."""
    from sphrun import api

    model = api.build(DECKS / "elastic_bar.yaml", ["SPHRUN_RIGIDWALL_GHOST.RWID=1"])[1]
    assert [w.ghost for w in model.walls] == [True]
    r = _sphrun("check", DECKS / "elastic_bar.yaml", "--set", "SPHRUN_SPH_CYLINDER.R=3")
    assert r.returncode == 2 and "field PID is required" in r.stderr and "Traceback" not in r.stderr


# --- the lists keep every mirror pair: a bar flying at a ghost wall across a gap --------------------------
GAP_BAR = """TITLE: bar crossing a gap to a ghost wall
CONTROL_TERMINATION: {ENDTIM: 1.2e-5}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC: {MID: 1, RO: 7.87e-9, E: 2.05e5, PR: 0.29}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1}
DEFINE_SPH_MESH_BOX: {XMIN: 1.0, YMIN: -1.0, ZMIN: -1.0, XLEN: 4.0, YLEN: 2.0, ZLEN: 2.0, IPID: 1, NX: 8, NY: 4, NZ: 4}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -2.0e5}
RIGIDWALL_PLANAR_ID: {ID: 1, XH: 1.0}
SPHRUN_RIGIDWALL_GHOST: {RWID: 1}
"""


def _missing_mirror_pairs(pp, inter):
    """Mirror pairs inside a support at the current positions (by the reflection formula, every particle the
    wall tracks) that the lists lack: a missing ghost or a missing entry."""
    from sphrun.sph.neighbours import brute_force

    b = pp.body
    x, n = b.state.x, b.n
    reach = pp.kappa * b.state.h
    wall = pp.ghost_source.planes[0]
    img = _mirror(x, wall.point, wall.normal)
    near = inter & ((x - np.asarray(wall.point)) @ np.asarray(wall.normal) < reach.max())
    X = np.concatenate([x, img[near]])
    R = np.concatenate([reach, reach[near]])
    use = np.concatenate([inter, inter[near]])
    want = brute_force(X, R, np.ones(len(X), dtype=np.int64), use, n, 0)
    src_of = np.nonzero(near)[0]
    g_of = {int(s): g for g, s in enumerate(pp.ghost_src)}
    listed = {(i, int(j)) for i in range(n) for j in pp.lists.nb[pp.lists.off[i]:pp.lists.off[i + 1]] if j >= n}
    miss = 0
    for i in range(n):
        for j in want[i]:
            if j >= n:
                g = g_of.get(int(src_of[j - n]))
                miss += g is None or (i, n + g) not in listed
    return miss


def test_the_lists_keep_every_mirror_pair_while_a_bar_crosses_a_gap_to_a_ghost_wall():
    """The bar translates rigidly (no real pair distance changes) until it reaches the wall 1 mm away, while
    it and its images approach at twice its speed: the lists must get the ghosts as the particles come
    within a support radius of the wall, not only after the impact has deformed the bar."""
    from sphrun.sph import passes as ps

    model = _build(GAP_BAR)
    run = Integrator(model)
    seen = {"checks": 0, "missing": 0, "near": 0, "xmin": np.inf}
    orig = ps.PairPasses.neighbours

    def checked(self, inter, force=False):
        orig(self, inter, force)
        seen["checks"] += 1
        seen["missing"] += _missing_mirror_pairs(self, inter)
        seen["near"] += int(len(self.ghost_src) > 0)
        seen["xmin"] = min(seen["xmin"], float(self.body.state.x[:, 0].min()))

    ps.PairPasses.neighbours = checked
    try:
        res = run.run()
    finally:
        ps.PairPasses.neighbours = orig
    assert res.stop_reason == "endtim"
    assert seen["xmin"] < 0.3 and float(run.bodies[0].vh[:, 0].min()) > 0.0  # it struck the wall and rebounded
    assert seen["near"] > 10 and seen["missing"] == 0, seen


# --- friction: Coulomb on an oblique elastic bar -----------------------------------------------------------
OBLIQUE = """\
TITLE: oblique elastic bar on a wall with friction
CONTROL_TERMINATION: {ENDTIM: 1.2e-5}
CONTROL_SPH: {NCBS: 1, FORM: 1}
CONTROL_BULK_VISCOSITY: {Q1: 0.0, Q2: 0.0}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC: {MID: 1, RO: 7.87e-9, E: 2.05e5, PR: 0.0}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, R: 3.0, L: 20.0, PITCH: 1.0}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -1000.0, VY: 2000.0}
RIGIDWALL_PLANAR_ID: {ID: 1, XH: 1.0, FRIC: 0.2}
"""


def _oblique(ghost, tssfac=0.9):
    text = OBLIQUE + f"CONTROL_TIMESTEP: {{TSSFAC: {tssfac}}}\n" + ("SPHRUN_RIGIDWALL_GHOST: {RWID: 1}\n" if ghost else "")
    run = Integrator(_build(text))
    st = run.run().state
    m = run.sph.mass
    p0 = (m[:, None] * run.model.particles.v).sum(axis=0)
    p1 = (m[:, None] * st.v).sum(axis=0)
    return run, p0, p1


@pytest.mark.parametrize("ghost", [False, True])
def test_friction_takes_fric_times_the_normal_impulse_from_a_sliding_bar(ghost):
    """1 m/s into the wall, 2 m/s along it, FRIC 0.2: the bar rebounds (normal impulse about 2 m v_n) and
    slides throughout (0.2 of that is 0.4 m/s of its 2 m/s), so Coulomb's law gives the tangential
    momentum lost as exactly FRIC times the normal momentum gained, whichever force carries the contact
    (the kinematic impulses, or on the ghost wall mostly the ghosts)."""
    run, p0, p1 = _oblique(ghost)
    dn, dt_ = p1[0] - p0[0], p0[1] - p1[1]
    assert dn > 1.8 * abs(p0[0]) and p1[1] > 0.5 * p0[1]  # rebounded, still sliding
    assert dt_ / dn == pytest.approx(0.2, rel=0.01)
    assert abs(p1[2] - p0[2]) < 1e-6 * abs(p0[1])  # no sideways drift
    notes = " ".join(run.model.interpretations)
    assert ("FRIC 0.2: the mirror gives no shear traction" in notes) == ghost


@pytest.mark.parametrize("ghost", [False, True])
def test_friction_energy_is_booked_to_first_order_in_the_step(ghost):
    """The energy the friction takes is booked as stonewall energy (from the kicked tangential velocity):
    the energy ratio's error halves with the step (before, the half-step measure lost 20 % of the energy
    of this bar from the balance whatever the step: ratio 0.80)."""
    r = {}
    for ts in (0.9, 0.45):
        run, _, _ = _oblique(ghost, ts)
        r[ts] = run.state.energy_ratio
    e9, e45 = abs(r[0.9] - 1.0), abs(r[0.45] - 1.0)
    assert e9 < 0.03 and e45 < 0.6 * e9
