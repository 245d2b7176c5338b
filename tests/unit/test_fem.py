"""The FEM reference engine (one-point hexahedra, sphrun.fem) against independent answers.

* patch tests on a distorted mesh: a linear velocity field gives exactly the field's gradient and a
  uniform stress; the exact-volume gradient passes the force patch test; FB hourglass vectors ignore
  linear fields, the "standard" base vectors do not;
* hourglass constants on one cube: viscous decay rate 16 QM c/h, stiffness frequency 4 sqrt(QM) c/h
  (central difference: sin(ω_d Δt/2) = ω Δt/2), energy bookkeeping;
* the elastic bar on the wall: contact time 2L/c, rebound velocity, wall force, impulse (1D theory);
* momentum conservation without walls; SPC; SPH and solid parts side by side;
* the Taylor bar (short run): hourglass energy < 10 % of the internal energy, energy balance;
* thread independence.
Long runs (full 3 ms Taylor bar, mesh convergence) are marked ``validation``.
"""

import json
import math
from pathlib import Path

import numba
import numpy as np
import pytest

from sphrun import api, materials
from sphrun.deck.yamlfile import read_yaml_string
from sphrun.fem import hex8
from sphrun.model.build import build_model
from sphrun.model.generate import hex_corner_jacobians, hex_volumes
from sphrun.post import metrics
from sphrun.solver.integrator import Integrator

ROOT = Path(__file__).resolve().parents[2]
DECKS = ROOT / "decks"


# ------------------------------------------------------------------------------------------------
# a distorted 2 x 2 x 2 block (27 nodes, 8 hexahedra) for the patch tests

def _block(distort: float = 0.18, seed: int = 3):
    g = np.arange(3, dtype=float)
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    x = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)  # node (i, j, k) at i*9 + j*3 + k
    rng = np.random.default_rng(seed)
    x = x + distort * rng.uniform(-1, 1, x.shape)

    def nid(i, j, k):
        return i * 9 + j * 3 + k

    hexes = []
    for i in range(2):
        for j in range(2):
            for k in range(2):
                hexes.append([nid(i, j, k), nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k),
                              nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1), nid(i, j + 1, k + 1)])
    hexes = np.array(hexes, dtype=np.int64)
    assert np.all(hex_corner_jacobians(x, hexes) > 0)
    # the elements really are distorted: not parallelepipeds (the h-vectors see x)
    assert np.abs(np.einsum("ai,eik->eak", hex8.HG, x[hexes])).max() > 0.05
    return x, hexes


A_GRAD = np.array([[0.3, -0.7, 0.2], [0.5, -0.1, 0.4], [-0.6, 0.25, -0.45]])  # a general (non-symmetric) gradient


def _arrays(E):
    return dict(X=np.zeros((E, 8, 3)), B=np.zeros((E, 8, 3)), Gm=np.zeros((E, 4, 8)), L=np.zeros((E, 3, 3)),
                vol=np.zeros(E), qv=np.zeros(E))


@pytest.mark.parametrize("exact", [False, True])
def test_patch_linear_field_gives_its_gradient_and_uniform_stress(exact):
    x, hexn = _block()
    E = len(hexn)
    v = x @ A_GRAD.T + np.array([1.0, -2.0, 0.5])  # v = A x + v0
    w = _arrays(E)
    hex8.strain_rates(x, v, 0.0, hexn, np.full(E, exact), np.ones(E, bool), np.ones(E), np.ones(E),
                      np.zeros(E), np.zeros(E), np.zeros((E, 3, 3)), np.zeros(E), w["X"], w["B"], w["L"], w["vol"],
                      w["qv"], np.zeros(E))
    assert np.abs(w["L"] - A_GRAD).max() < 1e-13
    if exact:  # the exact volume is the trilinear volume of the model builder
        assert np.allclose(w["vol"], hex_volumes(x, hexn), rtol=1e-13)
    # the shared material update turns a uniform L into a uniform stress; a few steps (rotation too)
    mat = build_model(read_yaml_string(_ONE_CUBE % dict(ihq=1, qm=0.1, pr=0.3))).parts[0].material
    props = materials.pack(mat)
    s = np.zeros((E, 3, 3))
    p = np.zeros(E)
    z = lambda: np.zeros(E)  # noqa: E731
    back, eps = np.zeros((E, 3, 3)), np.zeros((E, 3, 3))
    ys, failed, epsp = z(), np.zeros(E, bool), z()
    dt = 1e-3
    for _ in range(5):
        materials.update(mat.kind, props, dt, w["L"], s, p, epsp, back, eps, ys, failed, 0, E)
    assert np.abs(s - s[0]).max() <= 1e-12 * np.abs(s[0]).max()
    assert np.abs(p - p[0]).max() <= 1e-12 * abs(p[0])
    # independent value of the first step: s = 2G dt dev(D), p = -K dt tr(D)
    s1, p1 = np.zeros((E, 3, 3)), np.zeros(E)
    materials.update(mat.kind, props, dt, w["L"], s1, p1, z(), np.zeros((E, 3, 3)), np.zeros((E, 3, 3)), z(),
                     np.zeros(E, bool), 0, E)
    D = 0.5 * (A_GRAD + A_GRAD.T)
    Dd = D - np.trace(D) / 3 * np.eye(3)
    assert np.allclose(s1[3], 2 * mat.shear_modulus * dt * Dd, rtol=1e-12, atol=0)
    assert p1[3] == pytest.approx(-mat.bulk_modulus * dt * np.trace(D), rel=1e-12)


def _forces(x, v, hexn, ihq, s, p, qm=0.1):
    E = len(hexn)
    w = _arrays(E)
    fe = np.zeros((E, 8, 3))
    exact = np.full(E, ihq in (3, 5))
    vol0 = np.zeros(E)
    hex8.volumes(x, hexn, exact, w["X"], w["B"], vol0)
    hex8.element_forces(x, v, 0.0, hexn, np.full(E, ihq, dtype=np.int64), np.full(E, qm), np.zeros(E), np.zeros(E),
                        np.ones(E, bool), vol0 * 1.0, np.full(E, 1.0e4), s, p, np.zeros(E), w["L"],
                        np.zeros((E, 4, 3)), w["X"], w["B"], w["Gm"], fe, np.zeros(E), np.zeros(E), np.zeros(E))
    ptr, elem, corner = hex8.incidence(hexn, len(x))
    f = np.zeros((len(x), 3))
    hex8.assemble(ptr, elem, corner, fe, np.ones(len(x)), f)  # unit masses: f = nodal force
    return fe, f


def test_force_patch_exact_gradient_and_momentum():
    x, hexn = _block()
    E = len(hexn)
    sig = np.array([[3.0, 1.0, -0.5], [1.0, -2.0, 0.7], [-0.5, 0.7, 1.5]])
    pr = np.trace(sig) / -3.0
    s = np.repeat((sig + pr * np.eye(3))[None], E, axis=0)  # deviator; sigma = s - p I
    p = np.full(E, pr)
    for ihq in (1, 3):
        fe, f = _forces(x, np.zeros_like(x), hexn, ihq, s, p)
        assert np.abs(fe.sum(axis=1)).max() < 1e-13 * np.abs(fe).max()  # every element in equilibrium
        if ihq == 3:  # uniform gradient: a uniform stress loads no interior node (node (1,1,1) = 13)
            assert np.abs(f[13]).max() < 1e-13 * np.abs(fe).max()
    # and the boundary forces are the tractions: sum over nodes of f x^T = -sigma * V (virial)
    fe, f = _forces(x, np.zeros_like(x), hexn, 3, s, p)
    V = hex_volumes(x, hexn).sum()
    assert np.allclose(-(x.T @ f), sig * V, rtol=0, atol=1e-12 * np.abs(sig).max() * V)


def test_fb_hourglass_ignores_linear_fields_standard_does_not():
    x, hexn = _block()
    E = len(hexn)
    zero_s, zero_p = np.zeros((E, 3, 3)), np.zeros(E)
    v = x @ A_GRAD.T + 3.0
    w = np.array([0.2, -0.4, 0.9])
    rot = np.cross(w, x)  # rigid rotation
    for field in (v, rot):
        for ihq in (2, 3):
            fe, _ = _forces(x, field, hexn, ihq, zero_s, zero_p)
            assert np.abs(fe).max() < 1e-13
        fe, _ = _forces(x, field, hexn, 1, zero_s, zero_p)
        assert np.abs(fe).max() > 1e-4  # IHQ 1 resists linear fields on skewed elements (LS-DYNA's remark)
    # an hourglass velocity pattern is resisted by all of them
    hv = np.zeros_like(x)
    hv[hexn[0], 0] = hex8.HG[0]
    for ihq in (1, 2, 3):
        fe, _ = _forces(x, hv, hexn, ihq, zero_s, zero_p)
        assert np.abs(fe[0]).max() > 1e-3


# ------------------------------------------------------------------------------------------------
# one free cube: hourglass mode decay (viscous) and oscillation (stiffness)

# TSSFAC 0.5: a single free cube's highest mode is volumetric, omega = sqrt(12 K / rho) / h, above the
# 2 c / h that the element step l_e / c is made for (a mesh's checkerboard mode; docs/fem.md)
_ONE_CUBE = """
CONTROL_TERMINATION: {ENDTIM: 1.0}
CONTROL_TIMESTEP: {TSSFAC: 0.5}
CONTROL_BULK_VISCOSITY: {Q1: 0.0, Q2: 0.0}
CONTROL_HOURGLASS: {IHQ: %(ihq)d, QH: %(qm)g}
SECTION_SOLID: {SECID: 1, ELFORM: 1}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: %(pr)g}
PART: {PID: 1, SECID: 1, MID: 1}
NODE:
  - [1, 0.0, 0.0, 0.0]
  - [2, 2.0, 0.0, 0.0]
  - [3, 2.0, 2.0, 0.0]
  - [4, 0.0, 2.0, 0.0]
  - [5, 0.0, 0.0, 2.0]
  - [6, 2.0, 0.0, 2.0]
  - [7, 2.0, 2.0, 2.0]
  - [8, 0.0, 2.0, 2.0]
ELEMENT_SOLID:
  - [1, 1, 1, 2, 3, 4, 5, 6, 7, 8]
"""
RHO, E_MOD, H = 7.85e-9, 2.0e5, 2.0


def _cube_run(ihq, qm, cycles, v0=1.0e-4):  # small: geometric coupling is O(v0 dt / h)
    model = build_model(read_yaml_string(_ONE_CUBE % dict(ihq=ihq, qm=qm, pr=0.25)))
    model.nodes.v[:, 0] = v0 * hex8.HG[0]  # pure x-hourglass mode (eta zeta)
    run = Integrator(model)
    rec = []

    def obs(st):
        rec.append((st.t, st.dt, run.fem.vh[6, 0], st.kinetic_energy, st.hourglass_energy, st.internal_energy))
        if len(rec) >= cycles:
            raise KeyboardInterrupt

    run.run(observer=obs)
    mat = model.parts[0].material
    c = math.sqrt((mat.bulk_modulus + 4 * mat.shear_modulus / 3) / mat.rho)
    return np.array(rec), c, 0.5 * RHO * H ** 3 * v0 ** 2


def test_viscous_hourglass_decay_rate():
    qm = 0.1
    rec, c, ke0 = _cube_run(2, qm, 12)
    lam = 16 * qm * c / H  # documented: a_h = QM rho c V^(2/3) / 4, |gamma|^2 = 8, m = rho V / 8
    dt, vh = rec[:, 1], rec[:, 2]
    ratio = vh[1:] / vh[:-1]  # v^(n+3/2) = v^(n+1/2) (1 - lam dt^(n+1))
    assert 0.1 < lam * dt[1] < 1.5
    big = np.abs(vh[:-1]) > 1e-4 * abs(vh[0])  # below that, O(v0 dt / h) coupling and round-off
    assert big.sum() >= 4
    assert np.allclose(ratio[big], (1 - lam * dt[1:])[big], rtol=0, atol=1e-6)
    assert rec[-1, 5] < 1e-9 * ke0  # a pure hourglass mode strains nothing at the centroid
    # the kinetic energy lost is the hourglass energy
    assert rec[-1, 3] + rec[-1, 4] == pytest.approx(ke0, rel=0.02)


def test_stiffness_hourglass_frequency_and_energy():
    qm = 0.05
    rec, c, ke0 = _cube_run(4, qm, 200)
    omega = 4 * math.sqrt(qm) * c / H  # documented: k = QM (K + 4G/3) V^(1/3) / 4
    dt = rec[5, 1]
    assert np.allclose(rec[1:, 1], dt, rtol=1e-6)  # nothing changes the element step
    omega_d = 2 / dt * math.asin(omega * dt / 2)  # central difference on a linear oscillator
    t, vh = rec[:, 0] - 0.5 * rec[:, 1], rec[:, 2]  # vh is v at t - dt/2
    s = np.sign(vh)
    k = np.nonzero(s[1:] != s[:-1])[0]
    tz = t[k] + vh[k] / (vh[k] - vh[k + 1]) * (t[k + 1] - t[k])  # sign changes, interpolated
    period = 2 * np.mean(np.diff(tz))
    assert len(tz) >= 6
    assert period == pytest.approx(2 * math.pi / omega_d, rel=3e-3)
    # stored hourglass energy + kinetic energy is conserved (no dissipation in the stiffness form): it
    # oscillates by O((omega dt)^2 / 4) (the leapfrog's kinetic-energy estimate) and does not drift
    total = rec[:, 3] + rec[:, 4]
    assert np.abs(total / ke0 - 1).max() < (omega * dt) ** 2 / 3
    assert abs(total[-60:].mean() - total[:60].mean()) < 2e-3 * ke0


# ------------------------------------------------------------------------------------------------
# the elastic bar on the wall (decks/elastic_bar_fem.yaml, 1D theory is exact for nu = 0)

EB_RHO, EB_E, EB_V, EB_L, EB_R = 7.87e-9, 2.05e5, 1000.0, 50.0, 5.0
EB_C = math.sqrt(EB_E / EB_RHO)


@pytest.fixture(scope="module")
def elastic_fem(tmp_path_factory):
    out = tmp_path_factory.mktemp("elastic_fem")
    res = api.run(DECKS / "elastic_bar_fem.yaml", out, fields=True, overwrite=True)
    return res, out


def test_elastic_bar_fem_contact_time_and_rebound(elastic_fem):
    res, out = elastic_fem
    assert res.stop_reason == "endtim"
    c = metrics.contact(out)
    assert abs(c["contact_duration"] / (2 * EB_L / EB_C) - 1) < 0.02
    area = math.pi * EB_R ** 2
    assert c["plateau_force"] == pytest.approx(area * EB_RHO * EB_C * EB_V, rel=0.02)
    v = metrics.rebound_velocity(out)
    assert v[0] >= 0.98 * EB_V
    assert abs(v[1]) < 1e-9 * EB_V and abs(v[2]) < 1e-9 * EB_V
    t, f = metrics.wall_force(out)
    mass = EB_RHO * area * EB_L
    assert float(np.sum(f[1:] * np.diff(t))) == pytest.approx(mass * (v[0] + EB_V), rel=0.02)
    e = metrics.energy(out)
    assert abs(e["ratio_max"] - 1) < 0.01 and abs(e["ratio_min"] - 1) < 0.01
    # rear end: +v until L/c, maximum shortening v L / c at L/c (1D theory)
    tail = metrics.history(out, "tail")
    assert -tail["x-disp"].min() == pytest.approx(EB_V * EB_L / EB_C, rel=0.03)


def test_elastic_bar_fem_outputs_as_for_sph(elastic_fem):
    res, out = elastic_fem
    for name in ("glstat", "glstat.csv", "nodout", "nodout.csv", "rwforc", "rwforc.csv", "matsum", "matsum.csv",
                 "run.json", "run.log", "fields.pvd"):
        assert (out / name).exists(), name
    meta = json.loads((out / "run.json").read_text())
    assert meta["stop_reason"] == "endtim" and meta["particles"] == 0 and meta["elements"] == 6400
    head = metrics.history(out, "head")
    assert head["x-vel"][0] == -EB_V and head["x-coor"][0] == 0.0
    assert head["x-coor"].min() >= -1e-12  # nodes never cross the wall
    ms = metrics.read_csv(out / "matsum.csv")
    assert np.all(ms["hgeng"] >= 0) and ms["mass"][0] == pytest.approx(EB_RHO * math.pi * EB_R ** 2 * EB_L, rel=1e-12)
    import meshio

    mesh = meshio.read(out / "fields" / "state_0000.vtu")
    assert [c.type for c in mesh.cells] == ["hexahedron"] and len(mesh.cells[0].data) == 6400
    assert set(mesh.cell_data) >= {"pressure", "von_mises", "plastic_strain", "density"}
    log = (out / "run.log").read_text()
    assert "one-point hexahedron" in log and "hourglass energy is always computed" in log


# ------------------------------------------------------------------------------------------------
# conservation and constraints

_SPIN = """
CONTROL_TERMINATION: {ENDTIM: 2.0e-5}
SECTION_SOLID: {SECID: 1, ELFORM: 1}
SECTION_SPH: {SECID: 2}
MAT_PLASTIC_KINEMATIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3, SIGY: 300.0, ETAN: 1000.0}
PART:
  - {PID: 1, SECID: 1, MID: 1}
  - {PID: 2, SECID: 2, MID: 1}
SPHRUN_SOLID_CYLINDER:
  {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.2, AZ: 0.0, R: 3.0, L: 12.0,
   NCORE: 2, MRING: 1, KLAYER: 8, CORE: 2.4}
DEFINE_SPH_MESH_BOX:
  {XMIN: 0.0, YMIN: 10.0, ZMIN: 0.0, XLEN: 4.0, YLEN: 4.0, ZLEN: 4.0, IPID: 2, NX: 4, NY: 4, NZ: 4}
INITIAL_VELOCITY_GENERATION:
  - {ID: 1, STYP: 2, OMEGA: 3.0e4, VX: 1.0e4, VY: -5.0e3, XC: 0.0, YC: 0.0, ZC: 0.0, NX: 0.0, NY: 0.3, NZ: 1.0}
  - {ID: 2, STYP: 2, OMEGA: 2.0e4, VX: -2.0e4, XC: 2.0, YC: 12.0, ZC: 2.0, NX: 1.0, NY: 0.0, NZ: 0.0}
"""


def test_momentum_conserved_without_walls_and_side_by_side_sph():
    model = build_model(read_yaml_string(_SPIN))
    run = Integrator(model)
    fem_m = run.fem.mass
    p_fem0 = (fem_m[:, None] * model.nodes.v).sum(axis=0)
    pm = model.particles.mass
    p_sph0 = (pm[:, None] * model.particles.v).sum(axis=0)
    res = run.run()
    st = res.state
    assert res.stop_reason == "endtim" and res.cycles > 50
    assert st.hepsp.max() > 0  # the spinning bar yields: strongly non-uniform forces
    scale = float((fem_m[:, None] * np.abs(model.nodes.v)).sum())
    assert np.abs((fem_m[:, None] * st.nv).sum(axis=0) - p_fem0).max() < 1e-12 * scale
    assert np.abs((pm[:, None] * st.v).sum(axis=0) - p_sph0).max() < 1e-12 * float((pm[:, None] * np.abs(model.particles.v)).sum())
    # the part sums (matsum) partition the totals
    ps = {p.pid: p for p in st.parts}
    assert ps[1].mass == pytest.approx(fem_m.sum(), rel=1e-14)
    assert ps[1].momentum == pytest.approx((fem_m[:, None] * st.nv).sum(axis=0), rel=1e-12, abs=1e-12 * scale)
    assert abs(st.energy_ratio - 1) < 0.01
    # the solver reports what it noticed in the result; it does not write into the Model
    assert any("SPH-solid contact is not computed" in s for s in res.notes)
    assert not any("SPH-solid contact is not computed" in s for s in model.interpretations)


_SPC = """
CONTROL_TERMINATION: {ENDTIM: 1.0e-5}
SECTION_SOLID: {SECID: 1, ELFORM: 1}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {PID: 1, SECID: 1, MID: 1}
SPHRUN_SOLID_CYLINDER:
  {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 3.0, L: 12.0,
   NCORE: 2, MRING: 1, KLAYER: 8, CORE: 2.4}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -1.0e3, VZ: 500.0}
SET_NODE_LIST: {SID: 1, IDS: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17]}
BOUNDARY_SPC_SET:
  - {NSID: 1, DOFX: 1, DOFY: 1}
"""


def test_spc_fixes_node_dofs():
    model = build_model(read_yaml_string(_SPC))
    assert len(model.spc.nodes) == 17  # the first section of the (2, 1) butterfly mesh
    res = Integrator(model).run()
    st = res.state
    idx = model.spc.nodes
    assert np.array_equal(st.nx[idx, :2], st.nx0[idx, :2]) and np.all(st.nv[idx, :2] == 0.0)
    assert np.all(st.nx[idx, 2] > st.nx0[idx, 2])  # z is free: it moved with VZ
    free = np.setdiff1d(np.arange(len(st.nx)), idx)
    assert st.nx[free, 0].max() < model.nodes.x[free, 0].max()  # the rest moved towards -x


# ------------------------------------------------------------------------------------------------
# the Taylor bar (paper's FEM model), short run

def test_taylor_bar_fem_short_hourglass_and_energy():
    model = api.build(DECKS / "taylor_bar_fem.yaml", ["CONTROL_TERMINATION.ENDTIM=1.0e-4"])[1]
    assert (len(model.nodes), len(model.hexes)) == (2993, 2560)
    run = Integrator(model)
    res = run.run()
    st = res.state
    assert res.stop_reason == "endtim"
    assert st.hourglass_energy > 0 and st.hourglass_energy < 0.10 * st.internal_energy
    assert abs(st.energy_ratio - 1) < 0.01
    assert st.hepsp.max() > 0.3  # the impact face flows plastically
    assert st.nx[:, 0].min() >= -1e-9  # no node behind the wall
    assert st.kinetic_energy < 0.05 * st.initial_energy  # the bar has been stopped (and rebounds elastically)
    assert st.nx[:, 0].max() < 50.0 - 1.0  # it got shorter
    assert st.dt_controlled_by.kind == "solid"


def test_threads_1_and_2_agree_fem():
    def go(nt, sets):
        numba.set_num_threads(nt)
        model = api.build(DECKS / "taylor_bar_fem.yaml", ["CONTROL_TERMINATION.ENDCYC=25"] + sets)[1]
        return Integrator(model).run().state

    old = numba.get_num_threads()
    try:
        for sets in ([], ["CONTROL_HOURGLASS.IHQ=5", "CONTROL_HOURGLASS.QH=0.05"]):
            a = go(1, sets)
            b = go(min(2, numba.config.NUMBA_NUM_THREADS), sets)
            assert a.cycle == b.cycle == 25
            for k in ("nx", "nv", "na", "hs", "hp", "hepsp"):
                assert np.array_equal(getattr(a, k), getattr(b, k)), k
            assert a.hourglass_energy == b.hourglass_energy and a.internal_energy == b.internal_energy
    finally:
        numba.set_num_threads(old)


# ------------------------------------------------------------------------------------------------
# validation: the full 3 ms and the mesh convergence study (docs/fem.md)

@pytest.mark.validation
def test_taylor_bar_fem_full_hourglass(tmp_path):
    res = api.run(DECKS / "taylor_bar_fem.yaml", tmp_path, fields=False, overwrite=True)
    assert res.stop_reason == "endtim"
    g = metrics.glstat(tmp_path)
    assert np.all(g["hourglass energy"] < 0.10 * np.maximum(g["internal energy"], 1e-300) + 1e-9 * g["kinetic energy"][0])
    assert abs(g["total energy / initial energy"][-1] - 1) < 0.02


def observed_order(f, h):
    """Observed order p of three results f on meshes of sizes h (any two ratios), from
    (f1 - f2)/(f2 - f3) = (h1^p - h2^p)/(h2^p - h3^p), solved by bisection."""
    r = (f[0] - f[1]) / (f[1] - f[2])

    def g(p):
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - r

    lo, hi = 0.05, 8.0
    if g(lo) * g(hi) > 0:
        return float("nan")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


CONVERGENCE_MESHES = ((2, 2, 20), (4, 3, 40), (8, 6, 80))  # (NCORE, MRING, KLAYER), CORE 4.308 (side ratio kept)


def final_length(run_dir, t0=1.0e-4):
    """Length on the axis after the impact, tail minus head, averaged over t >= t0: the plastic
    deformation is over by about 60 us, then the free bar rings axially (+-0.07 mm, period about
    18 us); on the 3 ms run the mean over 0.1-0.2 ms equals the mean over 0.2-3 ms to 1e-4 mm."""
    tail = metrics.history(run_dir, "tail")
    head = metrics.history(run_dir, "head")
    sel = tail["time"] >= t0
    return float(np.mean(tail["x-coor"][sel] - head["x-coor"][sel]))


@pytest.mark.validation
def test_taylor_bar_fem_mesh_convergence(tmp_path):
    lengths, sizes = [], []
    for n, m, k in CONVERGENCE_MESHES:
        out = tmp_path / f"mesh_{n}_{m}_{k}"
        res = api.run(DECKS / "taylor_bar_fem.yaml", out,
                      [f"SPHRUN_SOLID_CYLINDER.NCORE={n}", f"SPHRUN_SOLID_CYLINDER.MRING={m}",
                       f"SPHRUN_SOLID_CYLINDER.KLAYER={k}", "CONTROL_TERMINATION.ENDTIM=2.0e-4"],
                      fields=False, overwrite=True)
        assert res.stop_reason == "endtim"
        lengths.append(final_length(out))
        sizes.append(50.0 / k)
    d1, d2 = lengths[0] - lengths[1], lengths[1] - lengths[2]
    assert abs(d2) < abs(d1)  # the changes shrink: the final length converges
    p = observed_order(lengths, sizes)
    print(f"final lengths {lengths} mm, observed order {p:.2f}")
    assert p > 0.5


def test_inverted_element_stops_with_error():
    # the energy guard band off: this crush blows the energy ratio up before the element inverts, and
    # the inversion check is what is tested here (the guard: tests/unit/test_guards.py)
    deck = _ONE_CUBE % dict(ihq=1, qm=0.1, pr=0.25) + "SPHRUN_CONTROL_GUARDS: {ERMIN: 0.0, ERMAX: 0.0}\n"
    model = build_model(read_yaml_string(deck))
    model.nodes.v[4:, 2] = -4.0e6  # the top face crushes through the bottom one within a few steps
    res = Integrator(model).run()
    assert res.stop_reason == "error" and "inverted" in res.message


# ------------------------------------------------------------------------------------------------
# MAT_JOHNSON_COOK + EOS on hexahedra: the copper Taylor bar (decks/materials/copper_jc.k is the
# bilinear benchmark law written as Johnson-Cook; MAT_003 with SIGY 400, ETAN 99.91, BETA 1 is the
# same law with the hypo-elastic pressure)

_COPPER_FEM = """
TITLE: copper Taylor bar, FEM
%(material)s
CONTROL_TERMINATION: {ENDTIM: %(endtim)g}
CONTROL_BULK_VISCOSITY: {Q1: 1.5, Q2: 0.06}
SECTION_SOLID: {SECID: 1, ELFORM: 1}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1%(eosid)s}
SPHRUN_SOLID_CYLINDER:
  {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 3.2, L: 32.4,
   NCORE: %(n)d, MRING: %(m)d, KLAYER: %(k)d, CORE: 2.757}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -2.27e5}
RIGIDWALL_PLANAR_ID: {ID: 1, TITLE: wall, XH: 1.0}
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]
  - [tail, 32.4, 0.0, 0.0]
DATABASE_GLSTAT: {DT: 1.0e-6}
DATABASE_NODOUT: {DT: 1.0e-6}
"""


def _copper(tmp_path, jc: bool, endtim: float, mesh=(2, 1, 10)):
    material = (f"INCLUDE: [{(DECKS / 'materials' / 'copper_jc.k').as_posix()}]" if jc else
                "MAT_PLASTIC_KINEMATIC: {MID: 1, RO: 8.93e-9, E: 1.17e5, PR: 0.35, SIGY: 400.0, ETAN: 99.91, BETA: 1.0}")
    deck = tmp_path / f"copper_{'jc' if jc else 'pk'}.yaml"
    deck.write_text(_COPPER_FEM % dict(material=material, endtim=endtim, eosid=", EOSID: 1" if jc else "",
                                       n=mesh[0], m=mesh[1], k=mesh[2]))
    return api.build(deck)[1]


def test_johnson_cook_eos_hexahedra_match_the_equivalent_mat003(tmp_path):
    states = []
    for jc in (True, False):
        model = _copper(tmp_path, jc, 2.0e-5)
        res = Integrator(model).run()
        assert res.stop_reason == "endtim"
        states.append(res.state)
    a, b = states
    disp = np.abs(b.nx - b.nx0).max()
    assert disp > 1.0  # the impact end has flowed
    assert np.abs(a.nx - b.nx).max() < 2e-3 * disp  # same law; only the pressure integration differs
    assert a.hepsp.max() == pytest.approx(b.hepsp.max(), rel=2e-2)
    assert abs(a.energy_ratio - 1) < 0.02


@pytest.mark.validation
def test_copper_taylor_bar_fem_final_length(tmp_path):
    lf = []
    for jc in (True, False):
        out = tmp_path / f"out_{jc}"
        model_deck = _copper(tmp_path, jc, 8.0e-5, mesh=(4, 3, 40))  # writes the deck file
        deck = tmp_path / f"copper_{'jc' if jc else 'pk'}.yaml"
        res = api.run(deck, out, fields=False, overwrite=True)
        assert res.stop_reason == "endtim" and len(model_deck.hexes) == 2560
        h, t = metrics.history(out, "head"), metrics.history(out, "tail")
        lf.append(float(t["x-coor"][-1] - h["x-coor"][-1]))
        g = metrics.glstat(out)
        assert g["kinetic energy"][-1] < 0.01 * g["kinetic energy"][0]
        assert g["hourglass energy"][-1] < 0.10 * g["internal energy"][-1]
    # validation-data.md sections 4.3 and 9: 21.0-23.0 mm (remembered FEM values 21.4-21.7 mm)
    assert 21.0 < lf[0] < 23.0
    assert lf[0] == pytest.approx(lf[1], rel=1e-3)
