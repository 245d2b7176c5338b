"""MAT_JOHNSON_COOK (15), MAT_NULL (9) and their equations of state on single material points.

Every expected value is derived in this file from the constitutive equations (Johnson-Cook flow stress
on a proportional path, an ODE for adiabatic heating, Miner's sum of the JC failure strain, the EOS
closed forms of sph-theory §12, uniaxial-strain elasticity), never read from the code under test.
The point driver mimics the solver's order (sphrun.sph.body.SPHBody.rate_pass): density update
ρ ← ρ exp(−Δt tr L), material update, then e ← e + Δt ½(w_n + w_(n+1))/ρ with w = s:D − p tr D.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pytest

import sphrun.materials as mats
from sphrun.deck.yamlfile import read_yaml_string
from sphrun.errors import ModelError
from sphrun.model.build import build_model
from sphrun.model.model import Eos

# copper of the Taylor benchmark (validation-data §4.1), mm-s-t-MPa
E_CU, NU_CU, RHO = 117.0e3, 0.35, 8.93e-9
G = E_CU / (2.0 * (1.0 + NU_CU))
K = E_CU / (3.0 * (1.0 - 2.0 * NU_CU))
# OFHC-like Johnson-Cook constants (Johnson & Cook 1983), used as plain numbers here
A_JC, B_JC, N_JC, C_JC, M_JC, TM, TR = 90.0, 292.0, 0.31, 0.025, 1.09, 1356.0, 294.0
CP_CU = 3.83e8  # 383 J/(kg K) in mm^2/(s^2 K)
CHI = 0.9


class Card(NamedTuple):
    """A material card (values by LS-DYNA name) with the moduli this file gives it."""

    kind: int
    params: dict
    G: float
    K: float


def pack(card: Card, eos: Eos | None = None) -> np.ndarray:
    """The property vector of ``card`` (and ``eos``) packed by its material model with the moduli given here."""
    return mats.registry.get(card.kind).pack(card.params, eos, RHO, card.G, card.K)


def jc(**kw) -> Card:
    params = dict(MID=1, RO=RHO, G=G, E=None, PR=None, VP=0.0, RATEOP=0.0, A=A_JC, B=B_JC, N=N_JC, C=C_JC, M=M_JC,
                  TM=TM, TR=TR, EPSO=1.0, CP=None, PC=-1.0e20, SPALL=1.0, IT=0.0, D1=0.0, D2=0.0, D3=0.0,
                  D4=0.0, D5=0.0, EFMIN=1.0e-6, EROD=0.0, DMODEL=0.0)
    params.update(kw)
    return Card(15, params, G, K)


def null(**kw) -> Card:
    params = dict(MID=2, RO=RHO, PC=-1.0e20, MU=0.0, TEROD=0.0, CEROD=0.0)
    params.update(kw)
    return Card(9, params, 0.0, K)


def linear(**kw) -> Eos:
    params = dict(C0=0.0, C1=K, C2=0.0, C3=0.0, C4=0.0, C5=0.0, C6=0.0, E0=0.0, V0=1.0)
    params.update(kw)
    return Eos(1, 1, params)


GR = dict(C=3.94e6, S1=1.49, S2=0.3, S3=0.1, GAMMA0=2.02, A=0.47, E0=0.0, V0=1.0, LCID=0)


def gruneisen(**kw) -> Eos:
    params = dict(GR)
    params.update(kw)
    return Eos(2, 4, params)


class Pt:
    """State arrays of n material points, stepped like the solver does."""

    def __init__(self, kind, props, n=1):
        self.kind, self.props, self.n = kind, props, n
        self.s = np.zeros((n, 3, 3))
        self.p = np.zeros(n)
        self.epsp = np.zeros(n)
        self.back = np.zeros((n, 3, 3))
        self.eps = np.zeros((n, 3, 3))
        self.ys = np.zeros(n)
        self.failed = np.zeros(n, dtype=np.bool_)
        self.rho0 = np.full(n, RHO)
        self.rho = self.rho0.copy()
        self.e = np.zeros(n)
        self.temp = np.full(n, mats.initial_temperature(kind, props))
        self.damage = np.zeros(n)

    NAMES = ("s", "p", "epsp", "back", "eps", "ys", "failed", "rho", "rho0", "e", "temp", "damage")

    def copy(self):
        c = Pt(self.kind, self.props, self.n)
        for k in self.NAMES:
            getattr(c, k)[...] = getattr(self, k)
        return c

    def step(self, L, dt):
        L = np.array(np.broadcast_to(L, (self.n, 3, 3)), dtype=np.float64)  # writable, like the solver's
        D = 0.5 * (L + L.transpose(0, 2, 1))
        tr = np.trace(L, axis1=1, axis2=2)
        w_old = np.einsum("kab,kab->k", self.s, D) - self.p * tr
        self.rho *= np.exp(-dt * tr)
        mats.update(self.kind, self.props, dt, L, self.s, self.p, self.epsp, self.back, self.eps, self.ys,
                    self.failed, 0, self.n, self.rho, self.rho0, self.e, self.temp, self.damage)
        w_new = np.einsum("kab,kab->k", self.s, D) - self.p * tr
        self.e += dt * 0.5 * (w_old + w_new) / self.rho
        self.L = L[0].copy()

    def sigma(self, i=0):
        return self.s[i] - self.p[i] * np.eye(3)


def von_mises(t):
    d = t - np.trace(t) / 3.0 * np.eye(3)
    return math.sqrt(1.5 * np.sum(d * d))


def eff_rate(L):
    """sqrt(2/3 D':D') of a velocity gradient."""
    D = 0.5 * (L + L.T)
    Dd = D - np.trace(D) / 3.0 * np.eye(3)
    return math.sqrt(2.0 / 3.0 * np.sum(Dd * Dd))


def isochoric(rate):
    return np.diag([rate, -0.5 * rate, -0.5 * rate])


def uniaxial_stress_step(pt: Pt, rate: float, dt: float) -> Pt:
    """One step with axial rate ``rate``; the lateral rate is solved (secant) so that σ_yy = σ_zz = 0."""

    def trial(d):
        c = pt.copy()
        c.step(np.diag([rate, d, d]), dt)
        return c, c.sigma()[1, 1]

    d0, d1 = -0.3 * rate, -0.5 * rate
    c0, f0 = trial(d0)
    c1, f1 = trial(d1)
    for _ in range(60):
        if abs(f1) < 1e-10 or f1 == f0:
            return c1
        d0, d1, f0 = d1, d1 - f1 * (d1 - d0) / (f1 - f0), f1
        c1, f1 = trial(d1)
    raise AssertionError("lateral-stress iteration did not converge")


# --- closed forms derived here ----------------------------------------------------------------------
def jc_flow(ep, rate, T, A=A_JC, B=B_JC, N=N_JC, C=C_JC, M=M_JC, epso=1.0):
    ts = min(max((T - TR) / (TM - TR), 0.0), 1.0)
    rfac = 1.0 + C * math.log(max(rate / epso, 1.0))
    return (A + B * ep ** N) * rfac * (1.0 - ts ** M if ts > 0 else 1.0)


def proportional_epsp(eq, rate, T, **kw):
    """Isochoric proportional loading: 3G(eq − ε̄ᵖ) = σ_y(ε̄ᵖ) (exact for radial return); bisection."""
    if 3 * G * eq <= jc_flow(0.0, rate, T, **kw):
        return 0.0
    lo, hi = 0.0, eq
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if 3 * G * (eq - mid) - jc_flow(mid, rate, T, **kw) > 0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def lin_p(mu, E, C0=0.0, C1=K, C2=0.0, C3=0.0, C4=0.0, C5=0.0, C6=0.0):
    c2 = C2 if mu >= 0 else 0.0
    c6 = C6 if mu >= 0 else 0.0
    return C0 + C1 * mu + c2 * mu**2 + C3 * mu**3 + (C4 + C5 * mu + c6 * mu**2) * E


def gr_p(mu, E, rho0=RHO, C=GR["C"], S1=GR["S1"], S2=GR["S2"], S3=GR["S3"], g0=GR["GAMMA0"], a=GR["A"]):
    if mu > 0:
        num = rho0 * C**2 * mu * (1 + (1 - g0 / 2) * mu - a / 2 * mu**2)
        den = (1 - (S1 - 1) * mu - S2 * mu**2 / (mu + 1) - S3 * mu**3 / (mu + 1) ** 2) ** 2
        return num / den + (g0 + a * mu) * E
    return rho0 * C**2 * mu + (g0 + a * mu) * E


# --- packing and refusals ------------------------------------------------------------------------------
def test_pack_slots_and_refusals():
    assert mats.IMPLEMENTED == {1, 3, 9, 15} and mats.EOS_KINDS == {9, 15}
    # the public MAT_003 indices keep their values
    assert (mats.P_RHO, mats.P_G, mats.P_K, mats.P_E, mats.P_PR, mats.P_SIGY, mats.P_ETAN, mats.P_EP,
            mats.P_BETA, mats.P_SRC, mats.P_SRP, mats.P_FS, mats.P_VP) == tuple(range(13))
    assert (mats.P_MAT_FIRST, mats.P_EOS_FIRST, mats.NPROP) == (16, 40, 64)
    pr = pack(jc(CP=CP_CU, D1=0.54, D2=4.89, D3=-3.03, SPALL=0.0, EPSO=0.0, VP=1.0), linear(E0=5.0))
    assert pr[mats.P_G] == G and pr[mats.P_K] == K and pr[mats.P_RHO] == RHO
    assert (pr[mats.P_JC_A], pr[mats.P_JC_B], pr[mats.P_JC_N], pr[mats.P_JC_C], pr[mats.P_JC_M]) == \
        (A_JC, B_JC, N_JC, C_JC, M_JC)
    assert (pr[mats.P_JC_TM], pr[mats.P_JC_TR], pr[mats.P_JC_CP]) == (TM, TR, CP_CU)
    assert pr[mats.P_JC_SPALL] == 2.0 and pr[mats.P_JC_EPSO] == 1.0 and pr[mats.P_VP] == 1.0
    assert pr[mats.P_JC_FRACTURE] == 1.0 and pr[mats.P_JC_CHI] == CHI and pr[mats.P_JC_D3] == -3.03
    assert pr[mats.P_EOS_TYPE] == 1 and pr[mats.P_EOS_E0] == 5.0 and pr[mats.P_EOS_C1] == K
    assert mats.initial_temperature(15, pr) == TR and mats.initial_temperature(3, pr) == 0.0
    assert pack(jc(), linear())[mats.P_JC_FRACTURE] == 0.0
    with pytest.raises(ValueError, match="RATEOP") as e:
        pack(jc(RATEOP=3.0), linear())
    assert e.value.field == "RATEOP"
    for bad, field in ((dict(DMODEL=1.0), "DMODEL"), (dict(A=-1.0), "A"), (dict(B=-5.0), "B"),
                       (dict(PC=10.0), "PC"), (dict(CP=CP_CU, TM=200.0), "TM"), (dict(CP=CP_CU, M=0.0), "M")):
        with pytest.raises(mats.MaterialInputError) as e:
            pack(jc(**bad), linear())
        assert e.value.field == field
    with pytest.raises(ValueError, match="equation of state") as e:
        pack(jc())
    assert e.value.field == "EOSID"
    with pytest.raises(ValueError, match="V0"):
        pack(null(), linear(V0=0.9))
    with pytest.raises(ValueError, match="LCID"):
        pack(null(), gruneisen(LCID=3))


def test_eos_kinds_need_state_and_eos():
    pr = pack(jc(), linear())
    a = [np.zeros((1, 3, 3)), np.zeros(1), np.zeros(1), np.zeros((1, 3, 3)), np.zeros((1, 3, 3)), np.zeros(1),
         np.zeros(1, dtype=np.bool_)]
    with pytest.raises(ValueError, match="need rho"):
        mats.update(15, pr, 1e-7, np.zeros((1, 3, 3)), *a, 0, 1)
    no_eos = pr.copy()
    no_eos[mats.P_EOS_TYPE] = 0.0
    with pytest.raises(ValueError, match="equation of state"):
        mats.update(15, no_eos, 1e-7, np.zeros((1, 3, 3)), *a, 0, 1, *[np.ones(1)] * 5)


# --- EOS -----------------------------------------------------------------------------------------------
MUS = (-0.3, -0.05, -1e-3, 0.0, 1e-3, 0.05, 0.2, 0.4)


@pytest.mark.parametrize("kind", [9, 15])
def test_linear_polynomial_pressure(kind):
    coef = dict(C0=7.0, C1=K, C2=2.0 * K, C3=-0.5 * K, C4=0.4, C5=0.3, C6=0.2)
    E0, e_spec = 50.0, 2.0e9  # E0 per reference volume (MPa), e per mass (mm^2/s^2)
    mat = jc(A=1.0e6) if kind == 15 else null()
    pr = pack(mat, linear(E0=E0, **coef))
    for mu in MUS:
        pt = Pt(kind, pr)
        pt.rho[0] = RHO * (1 + mu)
        pt.e[0] = e_spec
        pt.step(np.zeros((3, 3)), 1e-7)  # no deformation: p = p(mu, E0 + rho0 e)
        E = E0 + RHO * e_spec
        assert pt.p[0] == pytest.approx(lin_p(mu, E, **coef), rel=1e-13, abs=1e-9)
    # expansion drops C2 mu^2 and C6 mu^2 (LS-DYNA): the value differs from the full polynomial
    assert lin_p(-0.3, 1.0, **coef) != pytest.approx(7.0 - 0.3 * K + 2 * K * 0.09 + 0.5 * K * 0.027)


@pytest.mark.parametrize("kind", [9, 15])
def test_gruneisen_pressure(kind):
    E0, e_spec = 30.0, 1.5e9
    mat = jc(A=1.0e6) if kind == 15 else null()
    pr = pack(mat, gruneisen(E0=E0))
    for mu in MUS:
        pt = Pt(kind, pr)
        pt.rho[0] = RHO * (1 + mu)
        pt.e[0] = e_spec
        pt.step(np.zeros((3, 3)), 1e-7)
        assert pt.p[0] == pytest.approx(gr_p(mu, E0 + RHO * e_spec), rel=1e-13, abs=1e-9)
    # E = 0: exactly rho0 C^2 mu in expansion, rho0 C^2 mu (1 + O(mu)) in compression
    k0 = RHO * GR["C"] ** 2
    for mu in (-1e-2, -1e-4, 1e-6, 1e-4, 1e-3, 1e-2):
        pt = Pt(kind, pack(mat, gruneisen()))
        pt.rho[0] = RHO * (1 + mu)
        pt.step(np.zeros((3, 3)), 1e-7)
        ratio = pt.p[0] / (k0 * mu)
        if mu < 0:
            assert ratio == pytest.approx(1.0, rel=1e-14)
        else:  # first-order coefficient 2 S1 - 1 - gamma0/2 (expansion of the closed form)
            assert ratio - 1.0 == pytest.approx((2 * GR["S1"] - 1 - GR["GAMMA0"] / 2) * mu, rel=0.05, abs=1e-12)


def test_energy_coupled_pressure_is_time_centred():
    """With p = A(mu) + B(mu) E the pressure after each step is the EOS at the energy the solver then holds."""
    for eos, pfun in ((linear(C4=1.8, C5=0.5, E0=20.0), lambda mu, E: lin_p(mu, E, C4=1.8, C5=0.5)),
                      (gruneisen(E0=20.0), gr_p)):
        for mat, kind in ((null(MU=2.0e-3), 9), (jc(), 15)):
            pt = Pt(kind, pack(mat, eos))
            L = np.diag([-3000.0, -1000.0, -2000.0]) + np.array([[0, 400.0, 0], [0, 0, 0], [0, -200.0, 0]])
            for n in range(60):
                pt.step(L if n < 40 else -0.5 * L, 2e-7)
                mu = pt.rho[0] / RHO - 1
                assert pt.p[0] == pytest.approx(pfun(mu, 20.0 + RHO * pt.e[0]), rel=1e-12)
            assert pt.e[0] > 0 and pt.p[0] > 0


def test_sound_speeds():
    n = 4
    rho = RHO * np.array([1.0, 1.05, 1.2, 0.9])
    e = np.array([0.0, 1e9, 3e9, 1e9])
    for eos, pfun in ((linear(C2=3 * K, C4=1.5, E0=10.0), lambda mu, E: lin_p(mu, E, C2=3 * K, C4=1.5)),
                      (gruneisen(E0=10.0), gr_p)):
        pr = pack(jc(), eos)
        E = 10.0 + RHO * e
        p = np.array([pfun(r / RHO - 1, x) for r, x in zip(rho, E)])
        c = np.zeros(n)
        mats.sound_speeds(15, pr, rho, np.full(n, RHO), e, p, c, 0, n)
        for i in range(n):
            h = 1e-6 * rho[i]  # isentrope: dE = p rho0 / rho^2 drho
            dE = p[i] * RHO / rho[i] ** 2 * h
            dpdrho = (pfun((rho[i] + h) / RHO - 1, E[i] + dE) - pfun((rho[i] - h) / RHO - 1, E[i] - dE)) / (2 * h)
            expect = math.sqrt(max(dpdrho, K / rho[i]) + 4 * G / (3 * rho[i]))
            assert c[i] == pytest.approx(expect, rel=1e-6)
        assert c[2] > math.sqrt((K + 4 * G / 3) / rho[2])  # stiffer in compression
        assert c[3] == pytest.approx(math.sqrt((K + 4 * G / 3) / rho[3]), rel=1e-12)  # ambient floor
    # MAT_003: the plane-wave speed, same bits as the NumPy expression of the solver
    m3 = Card(3, dict(E=E_CU, PR=NU_CU, SIGY=400.0, ETAN=0.0), G, K)
    pr3 = pack(m3)
    c = np.zeros(n)
    mats.sound_speeds(3, pr3, rho, rho, e, e, c, 0, n)
    assert np.array_equal(c, np.sqrt((pr3[mats.P_K] + 4.0 * pr3[mats.P_G] / 3.0) / rho))
    assert mats.sound_speed(15, pr, RHO) == pytest.approx(math.sqrt((K + 4 * G / 3) / RHO), rel=1e-14)


# --- Johnson-Cook flow stress --------------------------------------------------------------------------
@pytest.mark.parametrize("rate,T", [(1.0e3, TR), (0.5, TR), (2.0e4, TR + 0.3 * (TM - TR)), (1.0e3, 2000.0)])
def test_flow_stress_proportional_path(rate, T):
    """Isochoric extension: q = 3G(eq − ε̄ᵖ) = σ_y(ε̄ᵖ, ε̇, T) with ε̇ = rate, T fixed (CP blank)."""
    pt = Pt(15, pack(jc(), linear()))
    pt.temp[0] = T
    n_steps, eq_total = 150, 0.15
    dt = eq_total / (n_steps * rate)
    for n in range(1, n_steps + 1):
        pt.step(isochoric(rate), dt)
        eq = n * rate * dt
        ep = proportional_epsp(eq, rate, T)
        assert pt.epsp[0] == pytest.approx(ep, rel=1e-9, abs=1e-14)
        assert von_mises(pt.s[0]) == pytest.approx(3 * G * (eq - ep), rel=1e-9, abs=1e-9)
        assert pt.p[0] == 0.0 and pt.temp[0] == T
    assert pt.ys[0] == pytest.approx(jc_flow(pt.epsp[0], rate, T), rel=1e-12)
    if T >= TM:  # molten: no deviatoric strength at all
        assert pt.ys[0] == 0.0 and von_mises(pt.s[0]) < 1e-9


def test_strain_rate_term_uniaxial_stress():
    """Uniaxial stress: σ_xx / (A + B ε̄ᵖ^N) = 1 + C ln max(ε̇_eff/EPSO, 1), at several rates and EPSO."""
    for rate, epso in ((1.0e3, 1.0), (1.0e5, 1.0), (1.0e3, 100.0), (50.0, 100.0)):
        pt = Pt(15, pack(jc(EPSO=epso), linear()))
        dt = 2.0e-3 / rate
        for n in range(30):
            pt = uniaxial_stress_step(pt, rate, dt)
        sig = pt.sigma()
        assert abs(sig[1, 1]) < 1e-8 and abs(sig[2, 2]) < 1e-8
        r = eff_rate(pt.L)
        assert r == pytest.approx(rate, rel=0.02)  # nearly isochoric plastic flow
        static = A_JC + B_JC * pt.epsp[0] ** N_JC
        assert sig[0, 0] / static == pytest.approx(1 + C_JC * math.log(max(r / epso, 1.0)), rel=1e-9)
        assert pt.ys[0] == pytest.approx(sig[0, 0], rel=1e-9)
        # plastic strain against the small-strain uniaxial curve ε = σ/E + ε̄ᵖ (log strain, EOS p = K μ)
        assert pt.epsp[0] == pytest.approx(pt.eps[0, 0, 0] - sig[0, 0] / E_CU, rel=2e-3)


def test_viscoplastic_rate():
    """VP = 1: every plastic step is consistent with its own plastic rate Δε̄ᵖ/Δt; steady flow at the imposed rate."""
    rate = 1.0e4
    pt = Pt(15, pack(jc(VP=1.0, B=0.0), linear()))  # perfectly plastic: steady plastic rate = rate
    dt = 1e-3 / rate
    for _ in range(200):
        before = pt.epsp[0]
        pt.step(isochoric(rate), dt)
        dep = pt.epsp[0] - before
        if dep > 0:
            expect = A_JC * (1 + C_JC * math.log(max(dep / dt, 1.0)))
            assert von_mises(pt.s[0]) == pytest.approx(expect, rel=1e-10)
            assert pt.ys[0] == pytest.approx(expect, rel=1e-10)
    assert dep / dt == pytest.approx(rate, rel=1e-8)
    assert von_mises(pt.s[0]) == pytest.approx(A_JC * (1 + C_JC * math.log(rate)), rel=1e-9)


def test_adiabatic_heating_and_thermal_softening():
    """T − TR = χ ∫σ dε̄ᵖ/(ρ CP); against the ODE dT/dε̄ᵖ = χ σ_y(ε̄ᵖ, T)/(ρ CP) integrated here (RK4)."""
    rate = 1.0e3
    pt = Pt(15, pack(jc(CP=CP_CU, C=0.0), linear()))
    dt = 2.0e-3 / rate
    hist_ep, hist_q = [0.0], [0.0]
    for _ in range(500):
        T0, ep0 = pt.temp[0], pt.epsp[0]
        pt.step(isochoric(rate), dt)
        q = von_mises(pt.s[0])
        # the rule of each step: the plastic work of the step heats the point
        assert pt.temp[0] - T0 == pytest.approx(CHI * q * (pt.epsp[0] - ep0) / (RHO * CP_CU), rel=1e-12, abs=1e-300)
        hist_ep.append(pt.epsp[0])
        hist_q.append(q)
    ep_end, dT = pt.epsp[0], pt.temp[0] - TR
    assert pt.rho[0] == RHO and ep_end > 0.9
    ep, q = np.array(hist_ep), np.array(hist_q)
    work = float(np.sum(0.5 * (q[1:] + q[:-1]) * np.diff(ep)))  # ∫σ dε̄ᵖ from the stress history
    assert dT == pytest.approx(CHI * work / (RHO * CP_CU), rel=5e-3)

    def f(x, T):
        return CHI * jc_flow(x, rate, T, C=0.0) / (RHO * CP_CU)

    x, T, n = 0.0, TR, 4000
    h = ep_end / n
    for _ in range(n):  # x = ε̄ᵖ from 0 (the first yield is at ε̄ᵖ = 0, T = TR)
        k1 = f(x, T)
        k2 = f(x + h / 2, T + h / 2 * k1)
        k3 = f(x + h / 2, T + h / 2 * k2)
        k4 = f(x + h, T + h * k3)
        x, T = x + h, T + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert dT > 50.0  # a real softening test: T* ≈ 0.07
    assert dT == pytest.approx(T - TR, rel=5e-3)
    assert von_mises(pt.s[0]) == pytest.approx(jc_flow(ep_end, rate, T, C=0.0), rel=1e-3)
    assert von_mises(pt.s[0]) < 0.96 * jc_flow(ep_end, rate, TR, C=0.0)  # softened
    # CP blank: no heating at all
    cold = Pt(15, pack(jc(C=0.0), linear()))
    for _ in range(50):
        cold.step(isochoric(rate), dt)
    assert cold.temp[0] == TR and cold.epsp[0] > 0


# --- damage and failure ---------------------------------------------------------------------------------
DMG = dict(D1=0.05, D2=0.1, D3=-1.5, D4=0.02, D5=0.0)


def eps_f(sstar, rate, D1=0.05, D2=0.1, D3=-1.5, D4=0.02, D5=0.0, efmin=1e-6, tstar=0.0):
    return max(efmin, (D1 + D2 * math.exp(D3 * sstar)) * (1 + D4 * math.log(max(rate, 1.0))) * (1 + D5 * tstar))


def test_damage_isochoric_zero_triaxiality():
    rate = 1.0e3
    ef = eps_f(0.0, rate)  # p = 0 on the isochoric path: σ* = 0
    pt = Pt(15, pack(jc(C=0.0, **DMG), linear()))
    dt = 2.0e-3 / rate
    failed_at = None
    for n in range(120):
        pt.step(isochoric(rate), dt)
        if failed_at is None:
            if pt.epsp[0] / ef >= 1.0 - 1e-12:
                failed_at, ep_fail = n, pt.epsp[0]
                assert pt.failed[0] and np.all(pt.s[0] == 0.0) and pt.ys[0] == 0.0
            else:
                assert not pt.failed[0]
                assert pt.damage[0] == pytest.approx(pt.epsp[0] / ef, rel=1e-12)
        else:
            assert pt.failed[0] and np.all(pt.s[0] == 0.0) and pt.epsp[0] == ep_fail
    assert failed_at is not None and pt.damage[0] >= 1.0
    # a failed point carries no tension, compression comes from the EOS
    pt.step(np.diag([500.0, 0, 0]), 1e-5)
    assert pt.p[0] == 0.0 and np.all(pt.s[0] == 0.0)
    for _ in range(3):
        pt.step(np.diag([-500.0, 0, 0]), 1e-5)
    assert pt.p[0] == pytest.approx(K * (pt.rho[0] / RHO - 1), rel=1e-12) and pt.p[0] > 0


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_damage_uniaxial_stress_triaxiality(sign):
    """Uniaxial tension (σ* = +1/3) / compression (σ* = −1/3): D = Σ Δε̄ᵖ/ε_f(σ*, ε̇), failure at D = 1."""
    rate = sign * 1.0e3
    pt = Pt(15, pack(jc(C=0.0, **DMG), linear()))
    dt = 4.0e-3 / abs(rate)
    miner, failed_at = 0.0, None
    for n in range(200):
        ep0 = pt.epsp[0]
        pt = uniaxial_stress_step(pt, rate, dt)
        if pt.failed[0]:
            failed_at = n
            break
        sig = pt.sigma()
        sstar = np.trace(sig) / 3 / von_mises(sig)
        assert sstar == pytest.approx(sign / 3.0, rel=1e-8)
        miner += (pt.epsp[0] - ep0) / eps_f(sstar, eff_rate(pt.L))
        assert pt.damage[0] == pytest.approx(miner, rel=1e-10)
        assert miner < 1.0
    assert failed_at is not None
    ef = eps_f(sign / 3.0, abs(rate))
    assert pt.epsp[0] == pytest.approx(ef, abs=0.05 * ef)  # within a few steps' Δε̄ᵖ
    assert pt.damage[0] >= 1.0 and np.all(pt.s[0] == 0.0) and pt.ys[0] == 0.0 and pt.p[0] >= 0.0


def test_failure_strain_floor_and_fracture_off():
    rate = 1.0e3
    pt = Pt(15, pack(jc(C=0.0, D1=1e-9, EFMIN=0.02), linear()))
    off = Pt(15, pack(jc(C=0.0), linear()))
    for _ in range(40):
        pt.step(isochoric(rate), 1e-6)
        off.step(isochoric(rate), 1e-6)
        if not pt.failed[0]:
            assert pt.damage[0] == pytest.approx(pt.epsp[0] / 0.02, rel=1e-12)
    assert pt.failed[0] and 0.02 <= pt.epsp[0] < 0.02 + 1.01e-3
    assert not off.failed[0] and off.damage[0] == 0.0 and off.epsp[0] > 0.03


# --- tensile cutoff and spall ---------------------------------------------------------------------------
def uniaxial_strain_closed_form(eps):
    """Elastic uniaxial strain with log strain ε: ρ = ρ0 e^(−ε), p = K μ, s_xx = (4/3) G ε."""
    mu = math.exp(-eps) - 1.0
    return K * mu, 4.0 * G * eps / 3.0


def test_tensile_cutoff_spall_1():
    pc = -200.0
    for kind, mat in ((15, jc(A=1.0e6, PC=pc, SPALL=1.0)), (9, null(PC=pc))):
        pt = Pt(kind, pack(mat, linear()))
        rate, dt = 100.0, 1e-6
        cut = 0
        for n in range(1, 41):
            pt.step(np.diag([rate, 0.0, 0.0]), dt)
            p_eos, sxx = uniaxial_strain_closed_form(n * rate * dt)
            assert pt.p[0] == pytest.approx(max(p_eos, pc), rel=1e-9)
            cut += p_eos < pc
            assert pt.s[0, 0, 0] == pytest.approx(sxx if kind == 15 else 0.0, rel=1e-9, abs=1e-12)
            assert not pt.failed[0]
        assert cut > 10
    # PC = 0: no tensile pressure at all
    pt = Pt(15, pack(jc(A=1.0e6, PC=0.0, SPALL=1.0), linear()))
    for _ in range(5):
        pt.step(np.diag([100.0, 0.0, 0.0]), 1e-6)
    assert pt.p[0] == 0.0 and pt.s[0, 0, 0] > 0


@pytest.mark.parametrize("spall", [2.0, 3.0])
def test_spall_2_and_3(spall):
    pc = -300.0
    pt = Pt(15, pack(jc(A=1.0e6, PC=pc, SPALL=spall), linear()))
    rate, dt = 100.0, 1e-6
    expected = None
    for n in range(1, 60):
        p_eos, sxx = uniaxial_strain_closed_form(n * rate * dt)
        spalls = (sxx - p_eos >= -pc) if spall == 2.0 else (p_eos < pc)
        if expected is None and spalls:
            expected = n
        pt.step(np.diag([rate, 0.0, 0.0]), dt)
        if expected is None:
            assert not pt.failed[0] and pt.p[0] == pytest.approx(p_eos, rel=1e-9)
        else:
            assert pt.failed[0] and np.all(pt.s[0] == 0.0) and pt.p[0] == 0.0
    assert expected is not None and 5 < expected < 50
    for _ in range(80):  # recompression: pressure from the EOS again, no strength
        pt.step(np.diag([-rate, 0.0, 0.0]), dt)
    mu = pt.rho[0] / RHO - 1
    assert mu > 0 and pt.p[0] == pytest.approx(K * mu, rel=1e-9) and np.all(pt.s[0] == 0.0)


# --- MAT_NULL ---------------------------------------------------------------------------------------------
def test_null_no_deviator_viscosity_and_erosion():
    L = np.array([[-800.0, 300.0, 0.0], [100.0, -200.0, 50.0], [0.0, -70.0, 400.0]])
    pt = Pt(9, pack(null(), gruneisen()))
    for _ in range(20):
        pt.step(L, 1e-6)
        assert np.all(pt.s[0] == 0.0) and pt.ys[0] == 0.0 and pt.epsp[0] == 0.0
    assert pt.p[0] == pytest.approx(gr_p(pt.rho[0] / RHO - 1, RHO * pt.e[0]), rel=1e-12)
    assert np.allclose(pt.eps[0], 20 * 1e-6 * 0.5 * (L + L.T), rtol=1e-12, atol=0)
    visc = Pt(9, pack(null(MU=1.0e-3), linear()))
    visc.step(L, 1e-6)
    D = 0.5 * (L + L.T)
    assert np.allclose(visc.s[0], 2.0e-3 * (D - np.trace(D) / 3 * np.eye(3)), rtol=1e-14, atol=0)
    # erosion in tension at V/V0 > TEROD
    er = Pt(9, pack(null(TEROD=1.01), linear()))
    for n in range(1, 30):
        er.step(np.diag([1000.0, 0.0, 0.0]), 1e-6)
        assert er.failed[0] == (math.exp(n * 1e-3) > 1.01)
    assert er.failed[0] and er.p[0] == 0.0


# --- unchanged MAT_001 / MAT_003, slices -------------------------------------------------------------------
def test_mat003_same_bits_with_or_without_eos_state():
    rng = np.random.default_rng(11)
    n = 40
    m3 = Card(3, dict(E=E_CU, PR=NU_CU, SIGY=400.0, ETAN=1000.0, BETA=0.5, SRC=40.0, SRP=5.0, FS=0.04, VP=1.0),
              G, K)
    m1 = Card(1, dict(E=E_CU, PR=NU_CU), G, K)
    for kind, m in ((3, m3), (1, m1)):
        pr = pack(m, linear())  # an EOS is ignored by MAT_001/MAT_003
        a, b = Pt(kind, pr, n), Pt(kind, pr, n)
        for _ in range(30):
            L = rng.normal(size=(n, 3, 3)) * 3000.0
            mats.update(kind, pr, 1e-6, L, a.s, a.p, a.epsp, a.back, a.eps, a.ys, a.failed, 2, n - 2)
            mats.update(kind, pr, 1e-6, L, b.s, b.p, b.epsp, b.back, b.eps, b.ys, b.failed, 2, n - 2,
                        b.rho, b.rho0, b.e, b.temp, b.damage)
        for k in ("s", "p", "epsp", "back", "eps", "ys", "failed"):
            assert np.array_equal(getattr(a, k), getattr(b, k))
        assert np.all(b.rho == RHO) and np.all(b.e == 0) and np.all(b.damage == 0)
        if kind == 3:
            assert a.failed.any() and a.epsp.max() > 0


def test_jc_slice_only():
    rng = np.random.default_rng(5)
    n = 50
    pt = Pt(15, pack(jc(CP=CP_CU, **DMG), gruneisen()), n)
    scale = np.linspace(1.0e3, 1.5e4, n)[:, None, None]  # some points fail, some do not
    for _ in range(20):
        L = rng.normal(size=(n, 3, 3)) * scale
        mats.update(15, pt.props, 1e-6, L, pt.s, pt.p, pt.epsp, pt.back, pt.eps, pt.ys, pt.failed, 10, n - 10,
                    pt.rho, pt.rho0, pt.e, pt.temp, pt.damage)
    out = np.r_[0:10, n - 10:n]
    assert np.all(pt.s[out] == 0) and np.all(pt.p[out] == 0) and np.all(pt.temp[out] == TR)
    assert np.all(pt.back == 0)  # JC has no back stress
    live = ~pt.failed[10:n - 10]
    assert live.any() and (~live).any() and (pt.temp[10:n - 10] > TR).any()
    q = np.sqrt(1.5 * np.einsum("kab,kab->k", pt.s, pt.s))[10:n - 10][live]
    assert np.all(q <= pt.ys[10:n - 10][live] * (1 + 1e-9))


# --- builder ----------------------------------------------------------------------------------------------
BASE = """
CONTROL_TERMINATION: {ENDTIM: 1.0e-5}
SECTION_SPH: {SECID: 1}
EOS_LINEAR_POLYNOMIAL: {EOSID: 1, C1: 1.3e5}
PART: {PID: 1, SECID: 1, MID: 1, EOSID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, R: 1.0, L: 2.0, PITCH: 0.5}
"""


def _build(mat: str, extra: str = ""):
    return build_model(read_yaml_string(BASE + mat + extra, name="m.yaml"))


def test_builder_resolves_and_refuses():
    jc_card = "MAT_JOHNSON_COOK: {MID: 1, RO: 8.93e-9, G: 4.3e4, A: 400.0, B: 100.0, N: 1.0, PC: -1.0e20, SPALL: 1.0"
    model = _build(jc_card + "}\n")
    mat = model.parts[0].material
    assert mat.kind == 15 and mat.shear_modulus == 4.3e4 and mat.bulk_modulus == 1.3e5
    assert any("fracture off" in t for t in model.interpretations)
    with pytest.raises(ModelError) as e:
        _build(jc_card + ", RATEOP: 1.0}\n")
    assert e.value.field == "RATEOP" and "RATEOP" in e.value.message
    with pytest.raises(ModelError) as e:
        _build(jc_card + ", DMODEL: 1.0}\n")
    assert e.value.field == "DMODEL"
    # ambient modulus with E0 (linear polynomial): C1 + C5 E0 + C4 (C0 + C4 E0)
    deck = BASE.replace("C1: 1.3e5}", "C0: 2.0, C1: 1.3e5, C4: 0.5, C5: 0.2, E0: 10.0}")
    model = build_model(read_yaml_string(deck + "MAT_NULL: {MID: 1, RO: 1.0e-9, PC: -10.0}\n", name="m.yaml"))
    assert model.parts[0].material.bulk_modulus == pytest.approx(1.3e5 + 0.2 * 10 + 0.5 * (2 + 0.5 * 10))


def test_builder_refuses_eos_v0():
    deck = BASE.replace("EOS_LINEAR_POLYNOMIAL: {EOSID: 1, C1: 1.3e5}", "EOS_GRUNEISEN: {EOSID: 1, C: 3.94e6, V0: 0.9}")
    with pytest.raises(ModelError) as e:
        build_model(read_yaml_string(deck + "MAT_NULL: {MID: 1, RO: 8.93e-9}\n", name="m.yaml"))
    assert e.value.field == "V0"


def test_copper_taylor_deck_builds():
    from pathlib import Path

    from sphrun.deck import load_deck

    model = build_model(load_deck(Path(__file__).resolve().parents[2] / "decks" / "taylor_bar_copper_jc.yaml"))
    (part,) = model.parts
    mat = part.material
    assert mat.kind == 15 and part.eos is not None and part.eos.kind == 1 and part.count == 3800
    # validation-data §4.1 constants as Johnson-Cook: G = E/(2(1+nu)), K = E/(3(1-2nu)), A = 400, B = 100, N = 1
    assert mat.shear_modulus == pytest.approx(G, rel=1e-7) and mat.bulk_modulus == pytest.approx(K, rel=1e-12)
    assert (mat.props[mats.P_JC_A], mat.props[mats.P_JC_B], mat.props[mats.P_JC_N], mat.props[mats.P_JC_C]) == \
        (400.0, 100.0, 1.0, 0.0)
    assert part.mass == pytest.approx(RHO * math.pi * 3.2**2 * 32.4, rel=1e-12)
    assert np.allclose(model.particles.v, [-2.27e5, 0.0, 0.0]) and model.control.endtim == 8.0e-5
    pr = mats.pack(mat, part.eos)
    assert pr[mats.P_PC] == -1.0e20 and pr[mats.P_JC_SPALL] == 1.0 and pr[mats.P_JC_FRACTURE] == 0.0
