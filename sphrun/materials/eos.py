r"""Equations of state for MAT_NULL (9) and MAT_JOHNSON_COOK (15): pressure and isentropic stiffness.

Both forms are written p = A(μ) + B(μ) E, with μ = ρ/ρ0 − 1 and E the internal energy per unit
**reference** volume (sph-theory §12; LS-DYNA keyword manual, ``*EOS_LINEAR_POLYNOMIAL`` (EOS 1) and
``*EOS_GRUNEISEN`` (EOS 4)). In sphrun E = E0 + ρ0 e, where e is the specific internal energy the
solver integrates from zero (so E0 of the EOS card is the initial value of E; the solver must not
add it to e as well).

``*EOS_LINEAR_POLYNOMIAL``::

    p = C0 + C1 μ + C2 μ² + C3 μ³ + (C4 + C5 μ + C6 μ²) E,

with C2 μ² and C6 μ² set to zero in expansion (μ < 0), as LS-DYNA does (sph-theory §12; the keyword
manual: "in expanded elements C2 and C6 are set to zero"). A(μ) = C0 + C1 μ + C2 μ² + C3 μ³,
B(μ) = C4 + C5 μ + C6 μ².

``*EOS_GRUNEISEN`` (Mie–Grüneisen with a cubic us–up fit; formula checked against sph-theory §12,
which gives the standard LS-DYNA form)::

    compression (μ > 0):  p = ρ0 C² μ [1 + (1 − γ0/2) μ − (a/2) μ²]
                              / [1 − (S1 − 1) μ − S2 μ²/(μ + 1) − S3 μ³/(μ + 1)²]²  + (γ0 + a μ) E
    expansion  (μ ≤ 0):   p = ρ0 C² μ + (γ0 + a μ) E

A(μ) is the first term, B(μ) = γ0 + a μ. For small μ, p → ρ0 C² μ + γ0 E (the compression branch is
ρ0 C² μ [1 + (2 S1 − 1 − γ0/2) μ + O(μ²)]). The two branches and their first derivatives agree at μ = 0.
The energy-deposition curve LCID is not implemented (the builder refuses it).

Isentropic stiffness (sound speed, :func:`isentropic_dpdrho`): along an isentrope dE = −p dV with
the relative volume V = ρ0/ρ, i.e. dE/dρ = p ρ0/ρ², hence

    c_EOS² = dp/dρ|_s = (A′(μ) + B′(μ) E)/ρ0 + B(μ) p ρ0/ρ²     (sph-theory §12).

Energy coupling in the material update (:func:`implicit_pressure`): the solver advances e after the
material with the mid-point stress power de = Δt ½(w_n + w_(n+1))/ρ_(n+1), w = s:D − p tr D
(sphrun.sph.body). The material predicts the same end-of-step energy, with its own new deviator
s_(n+1) and the unknown p_(n+1)::

    E_(n+1) = Ê − c p_(n+1),   Ê = E0 + ρ0 e_n + (ρ0 Δt / 2ρ)(s_n:D + s_(n+1):D) − c p_n,
    c = ρ0 Δt tr D / (2ρ),

and, since p is linear in E, solves p_(n+1) = A + B E_(n+1) exactly: p_(n+1) = (A + B Ê)/(1 + B c)
(LS-DYNA's time-centred energy/pressure update for EOS materials). The artificial-viscosity heating
the solver adds to e in the same step enters E one step later. If 1 + Bc ≤ 0 (only for absurd steps),
the explicit p = A + B (E0 + ρ0 e_n) is used.
"""

from __future__ import annotations

from numba import njit

from .layout import (EOS_GRUNEISEN, EOS_LINEAR_POLYNOMIAL, P_EOS_C0, P_EOS_C1, P_EOS_C2, P_EOS_C3, P_EOS_C4,
                     P_EOS_C5, P_EOS_C6, P_EOS_TYPE, P_GR_A, P_GR_C, P_GR_GAMMA0, P_GR_S1, P_GR_S2, P_GR_S3)


@njit(cache=True)
def eos_terms(props, mu, rho0):
    """(A, B, dA/dμ, dB/dμ) of p = A(μ) + B(μ) E for the EOS packed in ``props``; ρ0 the reference density."""
    t = props[P_EOS_TYPE]
    if t == EOS_LINEAR_POLYNOMIAL:
        c0 = props[P_EOS_C0]
        c1 = props[P_EOS_C1]
        c2 = props[P_EOS_C2] if mu >= 0.0 else 0.0
        c3 = props[P_EOS_C3]
        c4 = props[P_EOS_C4]
        c5 = props[P_EOS_C5]
        c6 = props[P_EOS_C6] if mu >= 0.0 else 0.0
        a = c0 + mu * (c1 + mu * (c2 + mu * c3))
        da = c1 + mu * (2.0 * c2 + 3.0 * c3 * mu)
        b = c4 + mu * (c5 + mu * c6)
        db = c5 + 2.0 * c6 * mu
        return a, b, da, db
    if t == EOS_GRUNEISEN:
        C = props[P_GR_C]
        g0 = props[P_GR_GAMMA0]
        aa = props[P_GR_A]
        k = rho0 * C * C
        b = g0 + aa * mu
        if mu > 0.0:
            s1 = props[P_GR_S1]
            s2 = props[P_GR_S2]
            s3 = props[P_GR_S3]
            m1 = mu + 1.0
            num = 1.0 + (1.0 - 0.5 * g0) * mu - 0.5 * aa * mu * mu
            dnum = (1.0 - 0.5 * g0) - aa * mu
            den = 1.0 - (s1 - 1.0) * mu - s2 * mu * mu / m1 - s3 * mu * mu * mu / (m1 * m1)
            dden = -(s1 - 1.0) - s2 * mu * (mu + 2.0) / (m1 * m1) - s3 * mu * mu * (mu + 3.0) / (m1 * m1 * m1)
            a = k * mu * num / (den * den)
            da = k * ((num + mu * dnum) / (den * den) - 2.0 * mu * num * dden / (den * den * den))
            return a, b, da, aa
        return k * mu, b, k, aa
    return 0.0, 0.0, 0.0, 0.0


@njit(cache=True)
def pressure(props, rho, rho0, E):
    """p(ρ, E) of the packed EOS, E per unit reference volume."""
    a, b, _, _ = eos_terms(props, rho / rho0 - 1.0, rho0)
    return a + b * E


@njit(cache=True)
def isentropic_dpdrho(props, rho, rho0, E, p):
    """dp/dρ at constant entropy, (A′ + B′E)/ρ0 + B p ρ0/ρ², at the state (ρ, E, p)."""
    _, b, da, db = eos_terms(props, rho / rho0 - 1.0, rho0)
    return (da + db * E) / rho0 + b * p * rho0 / (rho * rho)


@njit(cache=True)
def implicit_pressure(props, rho, rho0, E_n, p_n, dt, trd, sd_old, sd_new):
    """p_(n+1) with the time-centred energy (module docstring); E_n = E0 + ρ0 e_n."""
    a, b, _, _ = eos_terms(props, rho / rho0 - 1.0, rho0)
    c = 0.5 * rho0 * dt * trd / rho
    e_hat = E_n + 0.5 * rho0 * dt * (sd_old + sd_new) / rho - c * p_n
    den = 1.0 + b * c
    if den > 0.0:
        return (a + b * e_hat) / den
    return a + b * E_n


def ambient_bulk_modulus(kind: int, params: dict, rho0: float) -> float:
    """ρ0 c0² of the EOS at the initial state (μ = 0, E = E0, p0 = A(0) + B(0) E0): A′ + B′E0 + B p0.

    Linear polynomial: C1 + C5 E0 + C4 (C0 + C4 E0); Gruneisen: ρ0 C² + (A + γ0²) E0. With E0 = 0 and
    C0 = 0 these are C1 and ρ0 C², the ambient bulk moduli the builder uses for the time-step estimate.
    """
    def v(name):
        x = params.get(name)
        return 0.0 if x is None else float(x)

    e0 = v("E0")
    if kind == EOS_LINEAR_POLYNOMIAL:
        return v("C1") + v("C5") * e0 + v("C4") * (v("C0") + v("C4") * e0)
    if kind == EOS_GRUNEISEN:
        return rho0 * v("C") ** 2 + (v("A") + v("GAMMA0") ** 2) * e0
    raise ValueError(f"unknown EOS type {kind}")

