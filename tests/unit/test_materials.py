"""Single-point material paths of sphrun.materials against closed forms derived here.

Every expected value is derived in this file from the constitutive equations (bilinear uniaxial
curve, reverse yield of mixed hardening, Cowper-Symonds steady flow, uniaxial strain, rigid rotation),
never taken from the code under test.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np
import pytest

import sphrun.materials as mats

E, NU, RHO = 200.0e3, 0.3, 7.85e-9  # MPa, -, t/mm^3
G = E / (2.0 * (1.0 + NU))
K = E / (3.0 * (1.0 - 2.0 * NU))
SIG0 = 250.0


class Card(NamedTuple):
    """A material card (values by LS-DYNA name) with the moduli this file derives for it."""

    kind: int
    params: dict
    G: float
    K: float


def material(kind=3, **kw) -> Card:
    params = dict(MID=1, RO=RHO, E=E, PR=NU, SIGY=SIG0, ETAN=20.0e3, BETA=0.0, SRC=0.0, SRP=0.0, FS=0.0, VP=0.0)
    params.update(kw)
    if kind == 1:
        params = dict(MID=1, RO=RHO, E=params["E"], PR=params["PR"])
    e, nu = params["E"], params["PR"]
    return Card(kind, params, e / (2 * (1 + nu)), e / (3 * (1 - 2 * nu)))


def pack(card: Card) -> np.ndarray:
    """The property vector of ``card`` packed by its material model with the moduli given here."""
    return mats.registry.get(card.kind).pack(card.params, None, RHO, card.G, card.K)


class Point:
    """State arrays of n material points."""

    def __init__(self, kind, props, n=1):
        self.kind, self.props = kind, props
        self.s = np.zeros((n, 3, 3))
        self.p = np.zeros(n)
        self.epsp = np.zeros(n)
        self.back = np.zeros((n, 3, 3))
        self.eps = np.zeros((n, 3, 3))
        self.ys = np.zeros(n)
        self.failed = np.zeros(n, dtype=np.bool_)

    def arrays(self):
        return (self.s, self.p, self.epsp, self.back, self.eps, self.ys, self.failed)

    def copy(self):
        c = Point(self.kind, self.props, len(self.p))
        for a, b in zip(c.arrays(), self.arrays()):
            a[...] = b
        return c

    def step(self, L, dt):
        L = np.ascontiguousarray(np.broadcast_to(L, (len(self.p), 3, 3)), dtype=np.float64)
        mats.update(self.kind, self.props, dt, L, *self.arrays(), 0, len(self.p))

    def sigma(self, i=0):
        return self.s[i] - self.p[i] * np.eye(3)


def von_mises(t):
    d = t - np.trace(t) / 3.0 * np.eye(3)
    return math.sqrt(1.5 * np.sum(d * d))


def uniaxial_stress_step(pt: Point, rate: float, dt: float) -> Point:
    """One step with axial rate ``rate``; the lateral rate is solved (secant) so that σ_yy = σ_zz = 0."""

    def trial(d):
        c = pt.copy()
        c.step(np.diag([rate, d, d]), dt)
        return c, c.sigma()[1, 1]

    d0, d1 = -NU * rate, -0.5 * rate
    c0, f0 = trial(d0)
    c1, f1 = trial(d1)
    for _ in range(50):
        if abs(f1) < 1e-11 * SIG0:
            return c1
        d0, d1, f0 = d1, d1 - f1 * (d1 - d0) / (f1 - f0), f1
        c1, f1 = trial(d1)
    raise AssertionError("lateral-stress iteration did not converge")


# --- closed forms ----------------------------------------------------------------------------------
def bilinear(eps, etan):
    """Monotonic uniaxial stress: σ = E ε before yield, σ0 + E_t (ε − σ0/E) after."""
    return E * eps if E * eps <= SIG0 else SIG0 + etan * (eps - SIG0 / E)


def reversed_path(eps, eps1, etan, beta):
    """Uniaxial stress after reversal at ε1 (> yield strain) of the bilinear mixed-hardening model.

    At reversal: plastic strain ε̄ᵖ1 = (σ1 − σ0)/E_p with E_p = E E_t/(E − E_t); the yield radius has
    grown to R = σ0 + β E_p ε̄ᵖ1 and the centre moved to a = (1 − β) E_p ε̄ᵖ1 (σ1 = a + R). Unloading
    is elastic down to σ_r = a − R, then reverse plastic flow with slope E_t.
    """
    s1 = bilinear(eps1, etan)
    ep_mod = E * etan / (E - etan)
    epbar = (s1 - SIG0) / ep_mod
    radius = SIG0 + beta * ep_mod * epbar
    centre = (1.0 - beta) * ep_mod * epbar
    s_r = centre - radius
    sig = s1 - E * (eps1 - eps)
    if sig >= s_r:
        return sig
    eps_r = eps1 - (s1 - s_r) / E
    return s_r - etan * (eps_r - eps)


# --- tests -----------------------------------------------------------------------------------------
def test_pack_indices_and_sound_speed():
    m = material(ETAN=2000.0, BETA=0.25, SRC=40.4, SRP=5.0, FS=0.3, VP=1.0)
    pr = pack(m)
    assert pr.dtype == np.float64 and pr.shape == (mats.NPROP,)
    assert pr[mats.P_RHO] == RHO and pr[mats.P_G] == pytest.approx(G) and pr[mats.P_K] == pytest.approx(K)
    assert pr[mats.P_SIGY] == SIG0 and pr[mats.P_BETA] == 0.25
    assert pr[mats.P_EP] == pytest.approx(E * 2000.0 / (E - 2000.0), rel=1e-15)
    assert (pr[mats.P_SRC], pr[mats.P_SRP], pr[mats.P_FS], pr[mats.P_VP]) == (40.4, 5.0, 0.3, 1.0)
    assert mats.sound_speed(3, pr, RHO) == pytest.approx(math.sqrt((m.K + 4 * m.G / 3) / RHO), rel=1e-14)
    assert mats.sound_speed(1, pack(material(1)), RHO) == pytest.approx(
        math.sqrt((K + 4 * G / 3) / RHO), rel=1e-14)
    assert mats.IMPLEMENTED == {1, 3, 9, 15}  # MAT_NULL and MAT_JOHNSON_COOK: tests/unit/test_materials_jc.py
    assert mats.P_VP < mats.P_MAT_FIRST < mats.P_EOS_FIRST < mats.NPROP


def test_unimplemented_kind_raises():
    pt = Point(24, np.zeros(mats.NPROP))  # MAT_PIECEWISE_LINEAR_PLASTICITY is not implemented
    with pytest.raises(ValueError, match="not implemented"):
        pt.step(np.zeros((3, 3)), 1e-6)


@pytest.mark.parametrize("beta", [0.0, 0.5, 1.0])
def test_uniaxial_stress_bilinear_and_reversal(beta):
    etan = 20.0e3
    pt = Point(3, pack(material(ETAN=etan, BETA=beta)))
    rate, dt = 100.0, 1.0e-6  # Δε = 1e-4 per step; yield strain 1.25e-3
    n_up = 150  # to ε1 = 1.5 %
    for n in range(1, n_up + 1):
        pt = uniaxial_stress_step(pt, rate, dt)
        eps = n * rate * dt
        sig = pt.sigma()
        assert sig[0, 0] == pytest.approx(bilinear(eps, etan), rel=1e-9, abs=1e-9 * SIG0)
        assert abs(sig[1, 1]) < 1e-9 * SIG0 and abs(sig[2, 2]) < 1e-9 * SIG0
        assert pt.eps[0, 0, 0] == pytest.approx(eps, rel=1e-12)
    eps1 = n_up * rate * dt
    # plastic strain and yield stress of the monotonic branch
    ep_mod = E * etan / (E - etan)
    s1 = bilinear(eps1, etan)
    assert pt.epsp[0] == pytest.approx((s1 - SIG0) / ep_mod, rel=1e-9)
    assert pt.ys[0] == pytest.approx(SIG0 + beta * (s1 - SIG0), rel=1e-9)
    # reversal down to ε = −1.5 %; the reverse yield stress σ_r = σ1 − 2σ0 − 2β(σ1 − σ0)
    s_r_formula = s1 - 2 * SIG0 - 2 * beta * (s1 - SIG0)
    seen_r = None
    for n in range(1, 2 * n_up + 1):
        pt = uniaxial_stress_step(pt, -rate, dt)
        eps = eps1 - n * rate * dt
        sig = pt.sigma()[0, 0]
        assert sig == pytest.approx(reversed_path(eps, eps1, etan, beta), rel=1e-9, abs=1e-9 * SIG0)
        if seen_r is None and pt.epsp[0] > (s1 - SIG0) / ep_mod * (1 + 1e-12):
            seen_r = n
    # the first plastic reverse step lies below σ_r and the last elastic one above it
    assert seen_r is not None
    eps_first = eps1 - seen_r * rate * dt
    assert s1 - E * (eps1 - (eps_first + rate * dt)) >= s_r_formula - 1e-9
    assert s1 - E * (eps1 - eps_first) < s_r_formula


def isochoric_tension(rate):
    """Isochoric uniaxial extension: effective strain rate sqrt(2/3 D':D') equals ``rate``."""
    return np.diag([rate, -0.5 * rate, -0.5 * rate])


def cs_factor(rate, C, P):
    return 1.0 + (rate / C) ** (1.0 / P)


@pytest.mark.parametrize("rate", [100.0, 2000.0])
@pytest.mark.parametrize("beta", [0.0, 0.5, 1.0])
def test_cowper_symonds_scale_yield(rate, beta):
    C, P, etan = 40.4, 5.0, 20.0e3
    ep_mod = E * etan / (E - etan)
    f = cs_factor(rate, C, P)
    pt = Point(3, pack(material(ETAN=etan, BETA=beta, SRC=C, SRP=P, VP=0.0)))
    n_steps, eps_total = 200, 0.05
    dt = eps_total / (n_steps * rate)
    L = isochoric_tension(rate)
    for n in range(1, n_steps + 1):
        pt.step(L, dt)
        eq = n * rate * dt  # equivalent deviatoric strain
        # proportional loading: q(s) = 3G(eq − ε̄ᵖ) = (1−β)E_p ε̄ᵖ + f(σ0 + β E_p ε̄ᵖ)
        if 3 * G * eq <= f * SIG0:
            ep, q = 0.0, 3 * G * eq
        else:
            ep = (3 * G * eq - f * SIG0) / (3 * G + (1 - beta) * ep_mod + f * beta * ep_mod)
            q = 3 * G * (eq - ep)
        assert pt.epsp[0] == pytest.approx(ep, rel=1e-9, abs=1e-15)
        assert von_mises(pt.s[0]) == pytest.approx(q, rel=1e-9)
        assert pt.p[0] == 0.0
    # the flow (yield) stress is f times the static one at the same plastic strain
    assert pt.ys[0] == pytest.approx(f * (SIG0 + beta * ep_mod * pt.epsp[0]), rel=1e-12)
    assert von_mises(pt.s[0] - pt.back[0]) == pytest.approx(pt.ys[0], rel=1e-10)


def test_cowper_symonds_off_unless_both_constants():
    for src, srp in ((0.0, 5.0), (40.4, 0.0), (0.0, 0.0)):
        pt = Point(3, pack(material(ETAN=0.0, SRC=src, SRP=srp)))
        for _ in range(100):
            pt.step(isochoric_tension(1000.0), 1e-6)
        assert von_mises(pt.s[0]) == pytest.approx(SIG0, rel=1e-12)
        assert pt.ys[0] == pytest.approx(SIG0, rel=1e-12)


@pytest.mark.parametrize("rate", [100.0, 2000.0])
def test_cowper_symonds_viscoplastic(rate):
    C, P = 40.4, 5.0
    # perfect plasticity: in steady flow the plastic rate equals the imposed rate, so the von Mises
    # stress tends to σ0 [1 + (rate/C)^(1/P)]
    pt = Point(3, pack(material(ETAN=0.0, SRC=C, SRP=P, VP=1.0)))
    n_steps, eps_total = 400, 0.05
    dt = eps_total / (n_steps * rate)
    for _ in range(n_steps):
        before = pt.epsp[0]
        pt.step(isochoric_tension(rate), dt)
        dep = pt.epsp[0] - before
        if dep > 0:  # every plastic step is consistent with its own plastic rate
            assert pt.ys[0] == pytest.approx(SIG0 * cs_factor(dep / dt, C, P), rel=1e-10)
            assert von_mises(pt.s[0]) == pytest.approx(pt.ys[0], rel=1e-10)
    assert von_mises(pt.s[0]) == pytest.approx(SIG0 * cs_factor(rate, C, P), rel=1e-8)
    assert (pt.epsp[0] - before) / dt == pytest.approx(rate, rel=1e-8)

    # with mixed hardening the consistency f(Δε̄ᵖ/Δt)·(σ0 + β E_p ε̄ᵖ) = q(s − α) holds every step
    etan, beta = 20.0e3, 0.5
    ep_mod = E * etan / (E - etan)
    pt = Point(3, pack(material(ETAN=etan, BETA=beta, SRC=C, SRP=P, VP=1.0)))
    L = isochoric_tension(rate) + np.array([[0.0, 0.3, 0.0], [0.1, 0.0, 0.2], [0.0, 0.0, 0.0]]) * rate
    for _ in range(100):
        before = pt.epsp[0]
        pt.step(L, dt)
        dep = pt.epsp[0] - before
        if dep > 0:
            expect = cs_factor(dep / dt, C, P) * (SIG0 + beta * ep_mod * pt.epsp[0])
            assert pt.ys[0] == pytest.approx(expect, rel=1e-10)
            assert von_mises(pt.s[0] - pt.back[0]) == pytest.approx(expect, rel=1e-10)
    assert pt.epsp[0] > 0.0


@pytest.mark.parametrize("kind", [1, 3])
def test_uniaxial_strain_elastic(kind):
    pt = Point(kind, pack(material(kind, SIGY=1.0e6)))
    rate, dt = -50.0, 1e-6
    for n in range(1, 101):
        pt.step(np.diag([rate, 0.0, 0.0]), dt)
        eps = n * rate * dt
        sig = pt.sigma()
        assert sig[0, 0] == pytest.approx((K + 4 * G / 3) * eps, rel=1e-12)
        assert sig[1, 1] == pytest.approx((K - 2 * G / 3) * eps, rel=1e-12)
        assert sig[2, 2] == pytest.approx((K - 2 * G / 3) * eps, rel=1e-12)
        assert pt.p[0] == pytest.approx(-K * eps, rel=1e-12)
    assert pt.ys[0] == (0.0 if kind == 1 else 1.0e6)
    assert pt.epsp[0] == 0.0


def rodrigues(axis, angle):
    n = np.asarray(axis, float) / np.linalg.norm(axis)
    X = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    return np.eye(3) + math.sin(angle) * X + (1 - math.cos(angle)) * X @ X, X


def test_objectivity_rigid_rotation():
    rng = np.random.default_rng(7)
    s0 = rng.normal(size=(3, 3)) * 100.0
    s0 = 0.5 * (s0 + s0.T)
    s0 -= np.trace(s0) / 3 * np.eye(3)
    a0 = 0.3 * s0[::-1, ::-1].copy()  # a different deviator for the back stress
    a0 = 0.5 * (a0 + a0.T)
    a0 -= np.trace(a0) / 3 * np.eye(3)
    axis, omega, theta = (1.0, -2.0, 0.5), 2.0e3, 1.0  # rad/s, total angle
    R, X = rodrigues(axis, theta)
    errors = []
    for n_steps in (50, 100, 200):
        pt = Point(3, pack(material(SIGY=1.0e5)))
        pt.s[0], pt.back[0], pt.p[0] = s0, a0, 123.0
        dt = theta / omega / n_steps
        L = omega * X  # v = ω × x  →  L = ω [n]×, skew
        vm0, j3 = von_mises(s0), np.linalg.det(s0)
        for _ in range(n_steps):
            pt.step(L, dt)
            assert von_mises(pt.s[0]) == pytest.approx(vm0, rel=1e-10)
            assert np.linalg.det(pt.s[0]) == pytest.approx(j3, rel=1e-9)
            assert pt.p[0] == 123.0
        assert pt.epsp[0] == 0.0 and np.all(pt.eps == 0.0)
        exact = R @ s0 @ R.T
        errors.append(np.linalg.norm(pt.s[0] - exact) / np.linalg.norm(s0))
        assert np.linalg.norm(pt.back[0] - R @ a0 @ R.T) / np.linalg.norm(a0) < 2 * errors[-1] + 1e-14
        assert np.allclose(pt.s[0], pt.s[0].T, rtol=0, atol=1e-12 * vm0)
        assert abs(np.trace(pt.s[0])) < 1e-12 * vm0
    # rotated like R s Rᵀ, error at least first order in dt (it is second order here)
    assert errors[0] < 1e-3
    assert errors[1] < 0.55 * errors[0] and errors[2] < 0.55 * errors[1]


@pytest.mark.parametrize("vp", [0.0, 1.0])
def test_failure_at_fs(vp):
    fs = 0.02
    pt = Point(3, pack(material(ETAN=0.0, FS=fs, VP=vp, SRC=40.4 if vp else 0.0, SRP=5.0 if vp else 0.0)))
    L = isochoric_tension(500.0)
    dt = 2e-6
    failed_at = None
    for n in range(60):
        pt.step(L, dt)
        if failed_at is None:
            if pt.epsp[0] >= fs:
                failed_at = n
                assert pt.failed[0]
                assert np.all(pt.s[0] == 0.0) and np.all(pt.back[0] == 0.0)
                assert pt.ys[0] == 0.0
                ep_fail = pt.epsp[0]
            else:
                assert not pt.failed[0]
                assert von_mises(pt.s[0]) > 0.0
        else:  # stays failed, no deviatoric strength, plastic strain frozen
            assert pt.failed[0] and np.all(pt.s[0] == 0.0) and pt.epsp[0] == ep_fail
    assert failed_at is not None and failed_at > 0


@pytest.mark.parametrize("fs", [0.0, -0.01])
def test_no_failure_for_nonpositive_fs(fs):
    pt = Point(3, pack(material(ETAN=0.0, FS=fs)))
    for _ in range(100):
        pt.step(isochoric_tension(500.0), 2e-6)
    assert pt.epsp[0] > 0.05 and not pt.failed[0]
    assert von_mises(pt.s[0]) == pytest.approx(SIG0, rel=1e-12)


def test_slice_only_and_thread_count_independent():
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs 2 Numba threads")
    rng = np.random.default_rng(3)
    n = 3000
    props = pack(material(ETAN=5.0e3, BETA=0.3, SRC=40.4, SRP=5.0, FS=0.01, VP=1.0))
    Ls = [rng.normal(size=(n, 3, 3)) * 2.0e3 for _ in range(5)]
    results = []
    before = numba.get_num_threads()
    try:
        for threads in (1, 2):
            numba.set_num_threads(threads)
            out = []
            for vp in (0.0, 1.0):
                props[mats.P_VP] = vp
                pt = Point(3, props.copy(), n)
                for L in Ls:
                    prev = pt.epsp.copy()
                    mats.update(3, pt.props, 1e-6, L, *pt.arrays(), 100, n - 100)
                out.append([a.copy() for a in pt.arrays()] + [prev])
            results.append(out)
    finally:
        numba.set_num_threads(before)
    for a, b in zip(results[0], results[1]):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)
    s, p, epsp, back, eps, ys, failed, prev = results[0][1]
    assert np.all(s[:100] == 0) and np.all(p[n - 100:] == 0) and np.all(eps[:100] == 0)
    assert failed[100:n - 100].any() and (~failed[100:n - 100]).any()
    live = ~failed[100:n - 100]
    xi = (s - back)[100:n - 100][live]
    q = np.sqrt(1.5 * np.einsum("kab,kab->k", xi, xi))
    plastic = (epsp > prev)[100:n - 100][live]  # plastic in the last step: on the yield surface
    assert plastic.any() and (~plastic).any()
    assert np.all(q[~plastic] <= ys[100:n - 100][live][~plastic] * (1 + 1e-12))
    np.testing.assert_allclose(q[plastic], ys[100:n - 100][live][plastic], rtol=1e-9)
