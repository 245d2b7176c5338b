"""Artificial stress and XSPH in full runs: the deck keywords (SPHRUN_CONTROL_SPH ASEPS, ASN, XSPH) reach
the solver and change the motion by exactly the amount their definitions give.

The pair kernels themselves are tested in test_pairs.py (artificial_stress against its definition,
forces with a given R, xsph against a direct sum). Here the run-level wiring is checked: which state
the terms are built from (σ = s − pI of the step, tension positive; ρ, h, x of the step; the deck's
particle spacing; ε and n from the deck), where they enter (the acceleration of the force pass; the
drift at x^n with v^(n+½)) and what they leave alone. The expected values are plain-numpy sums of
the published formulas (Gray, Monaghan & Swift 2001; Monaghan 1989; sph-theory.md §8.2 and §9) with
the cubic B-spline written out here (sph-theory.md §2.1), and the time step of the loop's documented
law Δt = TSSFAC · min h/(c + |v|), c = sqrt((K + 4G/3)/ρ) from the deck's E, ν, ρ.
"""

import math

import numpy as np
import pytest

from sphrun.deck.yamlfile import read_yaml_string
from sphrun.model.build import build_model
from sphrun.solver.integrator import Integrator

RO, E, PR, CSLH, TSSFAC = 7.85e-9, 2.0e5, 0.3, 1.2, 0.9
K_BULK, G_SHEAR = E / (3 * (1 - 2 * PR)), E / (2 * (1 + PR))
C0 = math.sqrt((K_BULK + 4 * G_SHEAR / 3) / RO)  # plane-wave speed of the deck's steel


# ------------------------------------------------------------------ the cubic B-spline, written out here
def theta(q):
    """Cubic B-spline M4 (Monaghan-Lattanzio scaling), sph-theory.md §2.1."""
    q = np.asarray(q, float)
    return np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))


def dtheta(q):
    q = np.asarray(q, float)
    return np.where(q < 1, -3 * q + 2.25 * q**2, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0))


def W(r, h):
    return theta(r / h) / (math.pi * h**3)  # alpha_3D = 1/pi


def dW(r, h):
    return dtheta(r / h) / (math.pi * h**4)


# ------------------------------------------------------------------ decks
HEAD = """
CONTROL_TERMINATION: {ENDTIM: 1.0, ENDCYC: %(cyc)d}
CONTROL_SPH: {FORM: 0}
SECTION_SPH: {SECID: 1, CSLH: %(cslh)r, SPHKERN: %(kern)d}
MAT_ELASTIC: {MID: 1, RO: %(ro)r, E: %(e)r, PR: %(pr)r}
PART: {PID: 1, SECID: 1, MID: 1}
SPHRUN_CONTROL_SPH: {%(ext)s}
"""


def _yaml_rows(rows):
    return "".join("  - [" + ", ".join(repr(float(v)) if i else str(int(v)) for i, v in enumerate(r)) + "]\n"
                   for r in rows)


def _deck(body, cyc=1, kern=0, **ext):
    ext_text = ", ".join(f"{k}: {v!r}" for k, v in ext.items())
    text = HEAD % dict(cyc=cyc, cslh=CSLH, kern=kern, ro=RO, e=E, pr=PR, ext=ext_text) + body
    return build_model(read_yaml_string(text, name="deck.yaml"))


N_AXIS = np.array([1.0, 2.0, 2.0]) / 3.0  # a skew pair axis: the principal frame is not the x, y, z frame


def _pair(u):
    """Two particles of volume 1 mm^3 (spacing 1 mm) 1 mm apart along N_AXIS, moving apart (u > 0) or
    towards each other (u < 0) at speed u each."""
    c = np.array([0.3, -0.2, 0.1])
    x = [c - 0.5 * N_AXIS, c + 0.5 * N_AXIS]
    v = [-u * N_AXIS, u * N_AXIS]
    return ("NODE:\n" + _yaml_rows([[k + 1, *x[k]] for k in range(2)])
            + "ELEMENT_SPH:\n  - [1, 1, -1.0, 2]\n"
            + "INITIAL_VELOCITY_NODE:\n" + _yaml_rows([[k + 1, *v[k]] for k in range(2)]))


PITCH = 1.0


def _cloud(seed, n=3, velocity="affine"):
    """An n^3 box of pitch 1 mm (DEFINE_SPH_MESH_BOX: cell centres, ids by x, then y, then z) with a
    velocity per particle (INITIAL_VELOCITY_NODE): an affine field with stretching along skew axes
    (tension and compression) and a spin, or random velocities."""
    rng = np.random.default_rng(seed)
    g = (np.arange(n) + 0.5) * PITCH
    x = np.array([[a, b, c] for a in g for b in g for c in g])  # generator order: x slowest (conventions)
    if velocity == "affine":
        Q = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        A = Q @ np.diag([900.0, 300.0, -600.0]) @ Q.T + np.array([[0, -200, 100], [200, 0, -50], [-100, 50, 0]])
        v = (x - x.mean(axis=0)) @ A.T
    else:
        v = rng.normal(size=x.shape) * 2000.0
    body = (f"DEFINE_SPH_MESH_BOX: {{XMIN: 0.0, YMIN: 0.0, ZMIN: 0.0, XLEN: {n * PITCH!r}, YLEN: {n * PITCH!r}, "
            f"ZLEN: {n * PITCH!r}, IPID: 1, NX: {n}, NY: {n}, NZ: {n}}}\n"
            + "INITIAL_VELOCITY_NODE:\n" + _yaml_rows([[k + 1, *v[k]] for k in range(len(x))]))
    return body, x, v


def _run(model, observer=None):
    r = Integrator(model)
    res = r.run(observer=observer)
    assert res.stop_reason == "endcyc"  # the deck's ENDCYC ends the run (ENDTIM 1 s is never reached)
    return r.state


# ------------------------------------------------------------------ the artificial stress, by hand
def expected_artificial_acceleration(st, mass, spacing, eps, n, tension_only=True):
    """Σ_j m_j f_ij^n (R_i + R_j) ∇_iW_ij, ∇_iW_ij = ½(W'(r, h_i) + W'(r, h_j)) x_ij / r,
    f_ij = W(r, h̄)/W(Δp̄, h̄), R_i = Q diag(−ε max(σ'_a, 0)/ρ_i²) Qᵀ from σ_i = s_i − p_i I."""
    N = len(mass)
    sig = st.s - st.p[:, None, None] * np.eye(3)
    lam, Q = np.linalg.eigh(sig)
    lam_t = np.maximum(lam, 0.0) if tension_only else lam
    R = np.einsum("kab,kb,kcb->kac", Q, -eps * lam_t / st.rho[:, None] ** 2, Q)
    acc = np.zeros((N, 3))
    for i in range(N):
        for j in range(N):
            if i == j:
                continue
            xij = st.x[i] - st.x[j]
            r = np.linalg.norm(xij)
            hb = 0.5 * (st.h[i] + st.h[j])
            dp = 0.5 * (spacing[i] + spacing[j])
            f = W(r, hb) / W(dp, hb)
            g = 0.5 * (dW(r, st.h[i]) + dW(r, st.h[j])) / r
            acc[i] += mass[j] * f**n * g * (R[i] + R[j]) @ xij
    return acc, R, lam


@pytest.mark.parametrize("eps, n", [(0.3, 4.0), (0.5, 2.0)])
def test_pair_in_tension_gets_the_gray_monaghan_swift_acceleration(eps, n):
    """Two particles moving apart along a skew axis: after one cycle the pair is in uniaxial-strain
    tension; the run with ASEPS = ε, ASN = n differs from the run without only by Σ m f^n (R_i + R_j) ∇W
    in the acceleration of that force pass, and by ½Δt times it in the output velocity."""
    off = _deck(_pair(1000.0))
    on = _deck(_pair(1000.0), ASEPS=eps, ASN=n)
    assert on.control.as_eps == eps and on.control.as_n == n  # the deck's values reach the model
    a, b = _run(off), _run(on)
    # the step's positions, stresses, densities and h are those of the run without: the stress was zero
    # at t = 0, so the artificial stress had nothing to act on before this force pass
    for name in ("x", "s", "p", "rho", "h"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name  # the same step in both runs
    acc, R, lam = expected_artificial_acceleration(b, on.particles.mass, on.particles.spacing, eps, n)
    for i in range(2):
        # uniaxial strain along the pair axis (an isotropic elastic step): principal axis N_AXIS, and
        # lateral / axial principal stress = λ/(λ + 2G) = ν/(1 − ν), both tensile
        sig = b.s[i] - b.p[i] * np.eye(3)
        axial = N_AXIS @ sig @ N_AXIS
        # σ n = σ_nn n: the pair axis is a principal axis
        assert np.allclose(sig @ N_AXIS, axial * N_AXIS, rtol=0, atol=1e-12 * axial)
        assert lam[i][0] == pytest.approx(PR / (1 - PR) * axial, rel=1e-9) and axial > 1.0  # MPa
        # R: -ε σ'/ρ² on every tensile principal stress, rotated back (off-axis: non-zero off-diagonals)
        ref = -eps / b.rho[i] ** 2 * (lam[i][0] * (np.eye(3) - np.outer(N_AXIS, N_AXIS))
                                      + axial * np.outer(N_AXIS, N_AXIS))
        # R = -ε σ'/ρ² per tensile principal stress, rotated back (sph-theory §9)
        assert np.allclose(R[i], ref, rtol=0, atol=1e-12 * np.abs(ref).max())
        assert abs(R[i][0, 1]) > 0.1 * np.abs(R[i]).max()  # skew axis: the rotation back to x, y, z matters
    da = b.a - a.a
    # the extra acceleration is the hand sum (1e-10: the two runs' force loops add in another order,
    # 1e-12 of the stress term, architecture.md)
    assert np.abs(da - acc).max() <= 1e-10 * np.abs(acc).max()
    assert np.abs(acc).max() > 1e-3 * np.abs(a.a).max()  # the term is far above the round-off bound used
    # a short-range repulsion against the tension's pull (Monaghan 2000: it counters the clumping of the
    # tensile instability): particle 2 (at +N_AXIS) is pushed along +N_AXIS, while the stress term pulls back
    assert acc[0] @ N_AXIS < 0 < acc[1] @ N_AXIS and a.a[1] @ N_AXIS < 0
    # and it reaches the motion: v^1 = v^(1/2) + ½Δt a^1, the same Δt in both runs
    dt = TSSFAC * CSLH * 1.0 / (C0 + 1000.0)  # h0 = CSLH x nearest distance (1 mm); |v| = 1000
    assert b.dt == pytest.approx(dt, rel=1e-14) and a.dt == b.dt
    # v^1 = v^(1/2) + ½Δt a^1 (solver/integrator.py step 7)
    assert np.abs((b.v - a.v) - 0.5 * dt * acc).max() <= 1e-10 * np.abs(0.5 * dt * acc).max()
    # the pair term is antisymmetric: no net force, so both runs keep the same momentum (round-off)
    m = on.particles.mass[:, None]
    # antisymmetric pair term: no net force
    assert np.abs((m * b.v).sum(axis=0) - (m * a.v).sum(axis=0)).max() <= 1e-12 * (m * np.abs(a.v)).sum()


def test_pair_in_compression_gets_no_artificial_stress():
    """Uniaxial-strain compression: every principal stress is negative, so R = 0 and the run is the run
    without artificial stress bit for bit (quintic kernel: both runs take the same general force loop)."""
    a = _run(_deck(_pair(-1000.0), kern=1))
    b = _run(_deck(_pair(-1000.0), kern=1, ASEPS=0.5, ASN=4.0))
    lam = np.linalg.eigvalsh(b.s - b.p[:, None, None] * np.eye(3))
    assert lam.max() < -1.0  # MPa: compressive in every direction (ν/(1-ν) > 0 of the axial stress)
    assert np.abs(a.a).max() > 0  # the pair does push itself apart
    for name in ("x", "v", "a", "s", "p", "e"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name  # bit for bit: R = 0 adds exact zeros


def test_cloud_with_tension_and_compression_gets_the_hand_sum():
    """27 particles under an affine velocity field (stretching and compression along skew axes, plus a
    spin; the surface particles' FORM 0 gradients make the stresses uneven): the acceleration added by
    ASEPS/ASN after one cycle equals the direct sum over all pairs, with R from each particle's own
    principal stresses (tensile ones only) and f with the generator pitch as Δp."""
    body, _, _ = _cloud(3)
    off = _deck(body)
    on = _deck(body, ASEPS=0.3, ASN=4.0)
    assert np.all(on.particles.spacing == PITCH)  # the particle spacing of a generated box is its pitch
    a, b = _run(off), _run(on)
    for name in ("x", "s", "p", "rho", "h"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name  # the same step in both runs
    acc, R, lam = expected_artificial_acceleration(b, on.particles.mass, on.particles.spacing, 0.3, 4.0)
    # mixed states: some principal stresses tensile, some compressive (R acts only on the former)
    assert (lam > 1.0).any() and (lam < -1.0).any()
    da = b.a - a.a
    assert np.abs(da - acc).max() <= 1e-10 * np.abs(acc).max()  # summation order, see above
    # an R built from every principal stress (compressive ones too) would be measurably different
    acc_all = expected_artificial_acceleration(b, on.particles.mass, on.particles.spacing, 0.3, 4.0, False)[0]
    # tension-only R is distinguishable from an all-stress R
    assert np.abs(acc_all - acc).max() > 1e-3 * np.abs(acc).max()
    assert np.abs(acc).max() > 1e-3 * np.abs(a.a).max()  # the term is far above the round-off bound used
    # antisymmetric pair terms: the artificial stress adds no net force (momentum exact, round-off)
    m = on.particles.mass
    # antisymmetric pair terms: Σ m Δa = 0
    assert np.abs((m[:, None] * da).sum(axis=0)).max() <= 1e-12 * (m[:, None] * np.abs(da)).sum()


# ------------------------------------------------------------------ XSPH, by hand
def expected_xsph(x, v, mass, rho, h, eps):
    """Δv_i = ε Σ_j (m_j/ρ̄_ij) (v_j − v_i) W̄_ij, W̄ = ½(W(r, h_i) + W(r, h_j)), ρ̄ = ½(ρ_i + ρ_j)."""
    d = x[:, None, :] - x[None, :, :]
    r = np.sqrt((d**2).sum(axis=2))
    wb = 0.5 * (W(r, h[:, None]) + W(r, h[None, :]))
    np.fill_diagonal(wb, 0.0)
    w = eps * mass[None, :] / (0.5 * (rho[:, None] + rho[None, :])) * wb
    return (w[:, :, None] * (v[None, :, :] - v[:, None, :])).sum(axis=1)


def test_xsph_first_drift_is_the_smoothed_velocity():
    """Stress-free start and no artificial viscosity (SPHRUN_CONTROL_SPH ALPHA = BETA = 0), so a^0 = 0
    and v^(1/2) = v^0: x^1 = x^0 + Δt (v^0 + Δv), Δv the XSPH sum at x^0 with the deck's mass
    (RO × box volume / N), density RO and h0 = CSLH × pitch; Δt from the deck's constants."""
    body, x0, v0 = _cloud(11, velocity="random")
    model = _deck(body, ALPHA=0.0, BETA=0.0, XSPH=0.5)
    N = len(x0)
    mass = np.full(N, RO * (3 * PITCH) ** 3 / N)  # conventions: particle mass = ρ × volume / N
    assert np.allclose(model.particles.mass, mass, rtol=1e-15, atol=0)
    st = _run(model)
    h0 = CSLH * PITCH  # LS-DYNA's h0: CSLH × the largest nearest-neighbour distance (the pitch)
    dt = TSSFAC * h0 / (C0 + np.linalg.norm(v0, axis=1).max())
    assert st.dt == pytest.approx(dt, rel=1e-14)  # Δt = TSSFAC h0/(c0 + max|v0|), deck constants
    dv = expected_xsph(x0, v0, mass, np.full(N, RO), np.full(N, h0), 0.5)
    disp = st.x - x0
    ref = dt * (v0 + dv)
    # positions to round-off (x ~ 3 mm carries 1e-15 mm; the step ~1e-4 mm: 1e-10 of it is 1e4 ulps spare)
    assert np.abs(disp - ref).max() <= 1e-10 * np.abs(ref).max()
    assert np.abs(dt * dv).max() > 1e3 * 1e-10 * np.abs(ref).max()  # XSPH's share is far above that bound
    # the XSPH drift conserves linear momentum: Σ m Δv = 0, so the centre of mass moves with P/M
    assert np.abs((mass[:, None] * dv).sum(axis=0)).max() <= 1e-13 * (mass[:, None] * np.abs(dv)).sum()
    com = (mass[:, None] * disp).sum(axis=0) / mass.sum()
    # Σ m Δv = 0: the centre of mass moves with P/M
    assert np.abs(com - dt * (mass[:, None] * v0).sum(axis=0) / mass.sum()).max() <= 1e-10 * np.abs(ref).max()
    # momentum and kinetic energy use v itself, not the smoothed velocity: v^1 = v^(1/2) + ½Δt a^1
    assert np.array_equal(st.v, v0 + 0.5 * st.dt * st.a)


def test_xsph_second_drift_uses_x1_and_v_three_halves():
    """Cycle 2 drifts with the XSPH sum at x^1 with v^(3/2) = v^(1/2) + ½(Δt1 + Δt2) a^1 (the kicked
    velocity, not the output velocity v^1), and Δt2 = TSSFAC · min h^1/(c^1 + |v^(1/2)|) with
    c^1 = sqrt((K + 4G/3)/ρ^1)."""
    body, x0, v0 = _cloud(12, velocity="random")
    model = _deck(body, cyc=2, ALPHA=0.0, BETA=0.0, XSPH=0.5)
    seen = {}

    def grab(st):
        if st.cycle == 1:
            seen.update(x=st.x.copy(), a=st.a.copy(), rho=st.rho.copy(), h=st.h.copy(), dt=st.dt, v=st.v.copy())

    st = _run(model, grab)
    mass = model.particles.mass
    c1 = np.sqrt((K_BULK + 4 * G_SHEAR / 3) / seen["rho"])
    dt2 = TSSFAC * (seen["h"] / (c1 + np.linalg.norm(v0, axis=1))).min()  # v^(1/2) = v^0 (a^0 = 0)
    assert st.dt == pytest.approx(dt2, rel=1e-14)
    v32 = v0 + 0.5 * (seen["dt"] + dt2) * seen["a"]
    dv = expected_xsph(seen["x"], v32, mass, seen["rho"], seen["h"], 0.5)
    ref = dt2 * (v32 + dv)
    # x^2 = x^1 + Δt2 (v^(3/2) + Δv(x^1, v^(3/2)))
    assert np.abs((st.x - seen["x"]) - ref).max() <= 1e-10 * np.abs(ref).max()
    # the alternative wirings are measurably different: with v^1 instead of v^(3/2) ...
    wrong = dt2 * (v32 + expected_xsph(seen["x"], seen["v"], mass, seen["rho"], seen["h"], 0.5))
    # v^1 in place of v^(3/2) would miss the bound by far
    assert np.abs(wrong - ref).max() > 1e2 * 1e-10 * np.abs(ref).max()


def test_xsph_leaves_spc_dofs_alone():
    """A particle fixed in x by BOUNDARY_SPC_NODE gets no XSPH correction in x (its x stays exactly
    x^0); its y and z, and every other particle, drift by Δt (v + Δv) with the constrained v_x = 0."""
    body, x0, v0 = _cloud(13, velocity="random")
    model = _deck(body + "BOUNDARY_SPC_NODE: [[1, 0, 1, 0, 0]]\n", ALPHA=0.0, BETA=0.0, XSPH=0.5)
    st = _run(model)
    vh = v0.copy()
    vh[0, 0] = 0.0  # the SPC acts on v^(1/2) before the drift
    N = len(x0)
    dv = expected_xsph(x0, vh, model.particles.mass, np.full(N, RO), np.full(N, CSLH * PITCH), 0.5)
    dv[0, 0] = 0.0  # SPC dofs get no correction (architecture.md)
    ref = st.dt * (vh + dv)
    assert st.x[0, 0] == x0[0, 0]  # DOFX fixed: neither v_x nor the XSPH correction moves it
    assert np.abs((st.x - x0) - ref).max() <= 1e-10 * np.abs(ref).max()  # x^1 = x^0 + Δt (v + Δv), hand sums above


def test_xsph_off_is_the_plain_drift():
    """XSPH = 0 (the default): x^1 = x^0 + Δt v^0 to round-off, for the same cloud."""
    body, x0, v0 = _cloud(11, velocity="random")
    st = _run(_deck(body, ALPHA=0.0, BETA=0.0))
    ref = st.dt * v0
    assert np.abs((st.x - x0) - ref).max() <= 1e-10 * np.abs(ref).max()  # x^1 = x^0 + Δt (v + Δv), hand sums above


# ------------------------------------------------------------------ longer runs: conservation laws
BLOCK = """
CONTROL_TERMINATION: {ENDTIM: 1.0, ENDCYC: %(cyc)d}
CONTROL_SPH: {FORM: %(form)d}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {PID: 1, SECID: 1, MID: 1}
DEFINE_SPH_MESH_BOX: {XMIN: -4.0, YMIN: -4.0, ZMIN: -2.0, XLEN: 8.0, YLEN: 8.0, ZLEN: 4.0, IPID: 1, NX: 8, NY: 8, NZ: 4}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, OMEGA: %(omega)g, VX: 3000.0, VY: -1000.0, NZ: 1.0}
SPHRUN_CONTROL_SPH: {ASEPS: %(aseps)g, ASN: 4, XSPH: %(xsph)g}
"""


def _block(cyc=150, form=0, omega=5.0e3, aseps=0.3, xsph=0.0):
    m = build_model(read_yaml_string(BLOCK % dict(cyc=cyc, form=form, omega=omega, aseps=aseps, xsph=xsph),
                                     name="block.yaml"))
    r = Integrator(m)
    res = r.run()
    assert res.stop_reason == "endcyc"  # the deck's ENDCYC ends the run (ENDTIM 1 s is never reached)
    return m, r


@pytest.mark.parametrize("form", [0, 1])
def test_free_spinning_block_keeps_its_momentum_with_artificial_stress_and_xsph(form):
    """No wall, no constraint: the total momentum stays m v0 (VX, VY; the spin adds none about the
    block's centre) to round-off with both switched on, while the spin puts the block in tension."""
    m, r = _block(form=form, aseps=0.3, xsph=0.5, cyc=300)
    st = r.state
    mass = m.particles.mass
    M = 7.85e-9 * 8.0 * 8.0 * 4.0  # ρ × box volume (conventions: mass = ρ × true volume)
    assert mass.sum() == pytest.approx(M, rel=1e-14)
    p0 = np.array([3000.0, -1000.0, 0.0]) * M  # the spin about the centre carries no momentum
    p1 = (mass[:, None] * st.v).sum(axis=0)
    scale = (mass[:, None] * np.abs(st.v)).sum(axis=0).max()
    assert np.abs(p1 - p0).max() <= 1e-12 * scale  # no external force: momentum M V conserved to round-off
    # the spin put the block in tension: the artificial stress was active somewhere
    sig = st.s - st.p[:, None, None] * np.eye(3)
    assert np.linalg.eigvalsh(sig).max() > 1.0  # MPa
    assert np.isfinite(st.x).all()


def test_artificial_stress_keeps_the_energy_balance():
    """Its work is booked as internal energy (sph.pairs; exact per pass, test_pairs). Over a run the
    heating lags by half a step (it uses v^(n+1/2), as the viscous heating), so the energy ratio
    drifts: measured -0.33 % over 300 cycles of this FORM 0 block, whose uncorrected free-surface
    gradients turn the spin into strong spurious deformation and tension (KE 274 -> 221, IE up to
    250); without artificial stress the same run keeps 1.0001. Bound: 1 %, the level at which an
    analyst would distrust a run's energy balance. The energies are summed here from the state
    (½ m v², m e) against the initial ½ M (|V|² + ω² (a² + b²)/12) of the deck's spinning block."""
    M = 7.85e-9 * 8.0 * 8.0 * 4.0
    # ½ M |V|² + ½ I ω², I = M (a² + b²)/12 about z for the 8 x 8 lattice of cell centres: a² → 8² − 1
    # (the discrete second moment of 8 cell centres of pitch 1 is (8² − 1)/12)
    e0 = 0.5 * M * (3000.0**2 + 1000.0**2) + 0.5 * (5.0e3) ** 2 * M * (63.0 + 63.0) / 12.0
    for aseps, bound in ((0.0, 1e-3), (0.3, 1e-2)):
        m, r = _block(form=0, aseps=aseps, cyc=300)
        st, mass = r.state, m.particles.mass
        ke = 0.5 * (mass * (st.v**2).sum(axis=1)).sum()
        ie = (mass * st.e).sum()
        assert (ke + ie) / e0 == pytest.approx(1.0, abs=bound), aseps  # energy conservation against the hand e0
        if aseps == 0.0:
            assert ie > 0.1 * ke  # the FORM 0 block is strongly deformed


def test_renormalised_form_spins_rigidly():
    """FORM 1 (linear-exact gradients) turns a rigid spin into no spurious deformation: no internal
    energy, and the kinetic energy stays the initial ½ M |V|² + ½ I ω² (I of the lattice, as above)."""
    m, r = _block(form=1, aseps=0.3, cyc=300)
    st = r.state
    M = 7.85e-9 * 8.0 * 8.0 * 4.0
    e0 = 0.5 * M * (3000.0**2 + 1000.0**2) + 0.5 * (5.0e3) ** 2 * M * (63.0 + 63.0) / 12.0
    assert abs(st.internal_energy) < 1e-4 * st.kinetic_energy  # a rigid spin strains nothing
    assert st.kinetic_energy / e0 == pytest.approx(1.0, abs=1e-3)  # ½ M |V|² + ½ I ω² of the deck, by hand
