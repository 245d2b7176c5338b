r"""*MAT_PLASTIC_KINEMATIC (MAT_003): the model :data:`MODEL`, its point routine :func:`point` and the
hypo-elastic pieces MAT_001 (:mod:`.elastic`) shares.

Steps 1–5 of the update (rotation, hypo-elastic trial deviator, hypo-elastic pressure, total strain,
return) are described in :mod:`sphrun.materials`; this module holds the MAT_003 return. MAT_001 runs
the same routine with ``kind = 1`` (no back stress, no return, no failure).

Translation (:meth:`PlasticKinematic.resolve`): G = E/(2(1+ν)), K = E/(3(1−2ν)) with −1 < ν < 0.5 and
E > 0 (:func:`hypoelastic_moduli`); 0 ≤ ETAN < E, BETA ≤ 1, SRC and SRP both > 0 or both 0. State: the
back stress ``back`` (deviatoric, (3, 3) per point, initially 0). Wave speed (:func:`sound_speeds`):
the plane-wave speed sqrt((K + 4G/3)/ρ) at the current density.

MAT_003 return (sph-theory §10, §10.1; Krieg & Key 1976; LS-DYNA/DYNA3D material 3)
-----------------------------------------------------------------------------------
Constants: G = E/(2(1+ν)), K = E/(3(1−2ν)) (resolved by the builder); plastic hardening modulus
E_p = E·E_t/(E − E_t) (so the uniaxial post-yield slope is E_t; E_t = 0 gives perfect plasticity).

* Yield function (mixed hardening): φ = q(ξ) − σ_y, ξ = s − α, q(ξ) = sqrt(3/2 ξ:ξ),
  σ_y = f · (σ0 + β E_p ε̄ᵖ), σ0 = SIGY, β = BETA (0 kinematic, 1 isotropic).
* Back stress: α̇ = (1 − β)(2/3) E_p ε̇ᵖ (ε̇ᵖ the tensor plastic strain rate).
* Radial return: ξ* = s* − α_n, q* = q(ξ*). If q* ≤ σ_y (with ε̄ᵖ_n): elastic, s = s*. Otherwise the
  plastic increment Δ = Δε̄ᵖ solves the consistency condition::

       q* − (3G + (1 − β) E_p) Δ = f · (σ0 + β E_p (ε̄ᵖ_n + Δ)),

  and n̂ = ξ*/q*, α ← α_n + (1 − β) E_p Δ n̂, ξ ← ξ* (1 − (3G + (1 − β)E_p) Δ / q*), s ← α + ξ,
  ε̄ᵖ ← ε̄ᵖ_n + Δ. The return is exact (step-size independent) for proportional loading.
* Rate factor f (Cowper & Symonds 1957) = 1 + (ε̇/C)^(1/P), C = SRC, P = SRP, **only when SRC > 0 and
  SRP > 0**; otherwise f = 1.

  - VP = 0 ("scale the yield stress"): ε̇ is the effective total strain rate of the step,
    ε̇ = sqrt(2/3 D′:D′). Choice: LS-DYNA's measure is not verified (sph-theory §10, §17 item 6;
    the manual is remembered as sqrt(ε̇_ij ε̇_ij)). The von Mises-equivalent deviatoric rate is
    frame- and volume-change-independent and equals the axial rate in isochoric uniaxial flow. f is
    constant within the step, so Δ = (q* − σ_y,n)/(3G + (1 − β)E_p + f β E_p). For f = 1 this is
    sph-theory's (q* − σ_y,n)/(3G + E_p); with f ≠ 1 the isotropic term is scaled by f as well, so
    the returned state lies exactly on the rate-scaled surface (choice: consistent return).
  - VP = 1 ("viscoplastic"): ε̇ = Δ/Δt, the effective plastic strain rate of the step, inside the
    consistency condition (sph-theory §10.1 step 5). The elastic check uses f = 1 (no plastic rate);
    g(Δ) = q* − (3G + (1−β)E_p)Δ − [1 + (Δ/(Δt C))^(1/P)](σ0 + β E_p (ε̄ᵖ_n + Δ)) decreases
    monotonically from g(0) > 0 and is ≤ 0 at the rate-independent increment
    Δ₀ = g(0)/(3G + E_p), so the root is bracketed in (0, Δ₀] and found by Newton's method safeguarded
    by bisection (relative tolerance 1e-14 on Δ, at most 200 iterations). With Δt ≤ 0 the
    rate-independent increment is used.

* ``yield_stress[i]`` ← the current (rate-scaled) yield stress f·(σ0 + β E_p ε̄ᵖ) after the step
  (f = 1 on elastic steps with VP = 1); 0 for MAT_001 and for failed points.
* Failure: if FS > 0 and ε̄ᵖ ≥ FS, ``failed[i]`` becomes True and the deviator and the back stress
  are zeroed. FS ≤ 0 means "no failure" (LS-DYNA defines FS = 0 as "not used" and gives no meaning to
  FS < 0 for MAT_003). A failed point keeps no deviatoric strength in later steps (s = α = 0,
  ε̄ᵖ frozen, yield stress 0) while its pressure and total strain keep evolving hypo-elastically.
  Deactivating or eroding the point (``*CONTROL_SPH`` IEROD, ``*CONTROL_TIMESTEP`` ERODE for solids)
  is the solver's job, not this module's.
"""

from __future__ import annotations

import math

from numba import njit, prange

from ._tensor import _zero, add_strain, jaumann_rotate, rate_parts
from .base import MaterialInputError, MaterialModel, StateField, common_props, value
from .layout import (MAT_PLASTIC_KINEMATIC, P_BETA, P_E, P_EP, P_ETAN, P_FS, P_G, P_K, P_SIGY, P_SRC, P_SRP, P_VP,
                     PROPERTY_NAMES)

_NEWTON_MAXIT = 200
_NEWTON_RTOL = 1.0e-14


@njit(cache=True)
def _viscoplastic_increment(qt, a, Y0, bEp, C, P, dt, d0):
    """Root Δ in (0, d0] of g(Δ) = qt − aΔ − [1 + (Δ/(dt C))^(1/P)] (Y0 + bEp Δ) (g decreasing).

    Newton from the upper end of the bracket, bisection whenever a Newton step leaves it.
    """
    lo = 0.0
    hi = d0
    x = d0
    rc = 1.0 / (dt * C)
    ip = 1.0 / P
    for _ in range(_NEWTON_MAXIT):
        u = x * rc
        r = u ** ip if u > 0.0 else 0.0
        Y = Y0 + bEp * x
        g = qt - a * x - (1.0 + r) * Y
        if g > 0.0:
            lo = x
        else:
            hi = x
        if g == 0.0 or hi - lo <= _NEWTON_RTOL * hi:
            return x
        dg = -a - (1.0 + r) * bEp
        if u > 0.0:
            dg -= ip * r / x * Y
        xn = x - g / dg if dg < 0.0 else 0.5 * (lo + hi)
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= _NEWTON_RTOL * hi:
            return xn
        x = xn
    return x


@njit(cache=True)
def point(kind, props, dt, L, s, p, epsp, back, eps, yield_stress, failed, i):
    G = props[P_G]
    K = props[P_K]
    # D = sym L, W = skew L (W v = w × v with w = axial vector)
    d00, d11, d22, d01, d12, d02, w1, w2, w3 = rate_parts(L, i)
    trd = d00 + d11 + d22
    m = trd / 3.0
    e00 = d00 - m
    e11 = d11 - m
    e22 = d22 - m

    # 3.-4. pressure and total strain (every point, failed or not)
    p[i] -= K * trd * dt
    add_strain(eps, i, d00, d11, d22, d01, d12, d02, dt)

    if failed[i]:
        _zero(s, i)
        _zero(back, i)
        yield_stress[i] = 0.0
        return

    # 1. Jaumann rotation, Hughes-Winget (Cayley) form: R = I + c (A + A²), A = ½ dt W
    jaumann_rotate(s, i, dt, w1, w2, w3)
    if kind == MAT_PLASTIC_KINEMATIC:
        jaumann_rotate(back, i, dt, w1, w2, w3)

    # 2. hypo-elastic trial deviator s* = s + 2G dt D'
    g2 = 2.0 * G * dt
    s00 = s[i, 0, 0] + g2 * e00
    s11 = s[i, 1, 1] + g2 * e11
    s22 = s[i, 2, 2] + g2 * e22
    s01 = 0.5 * (s[i, 0, 1] + s[i, 1, 0]) + g2 * d01
    s12 = 0.5 * (s[i, 1, 2] + s[i, 2, 1]) + g2 * d12
    s02 = 0.5 * (s[i, 0, 2] + s[i, 2, 0]) + g2 * d02

    if kind == MAT_PLASTIC_KINEMATIC:
        sigy = props[P_SIGY]
        Ep = props[P_EP]
        beta = props[P_BETA]
        C = props[P_SRC]
        P = props[P_SRP]
        rate = C > 0.0 and P > 0.0
        visco = props[P_VP] > 0.5
        a00 = back[i, 0, 0]
        a11 = back[i, 1, 1]
        a22 = back[i, 2, 2]
        a01 = 0.5 * (back[i, 0, 1] + back[i, 1, 0])
        a12 = 0.5 * (back[i, 1, 2] + back[i, 2, 1])
        a02 = 0.5 * (back[i, 0, 2] + back[i, 2, 0])
        x00 = s00 - a00
        x11 = s11 - a11
        x22 = s22 - a22
        x01 = s01 - a01
        x12 = s12 - a12
        x02 = s02 - a02
        qt = math.sqrt(1.5 * (x00 * x00 + x11 * x11 + x22 * x22
                              + 2.0 * (x01 * x01 + x12 * x12 + x02 * x02)))
        Y0 = sigy + beta * Ep * epsp[i]  # static yield stress at ε̄ᵖ_n
        f = 1.0
        if rate and not visco:
            edot = math.sqrt(2.0 / 3.0 * (e00 * e00 + e11 * e11 + e22 * e22
                                          + 2.0 * (d01 * d01 + d12 * d12 + d02 * d02)))
            if edot > 0.0:
                f = 1.0 + (edot / C) ** (1.0 / P)
        akin = 3.0 * G + (1.0 - beta) * Ep
        if qt > f * Y0:
            if rate and visco and dt > 0.0:
                d0 = (qt - Y0) / (3.0 * G + Ep)
                dep = _viscoplastic_increment(qt, akin, Y0, beta * Ep, C, P, dt, d0)
                f = 1.0 + (dep / (dt * C)) ** (1.0 / P) if dep > 0.0 else 1.0
            else:
                dep = (qt - f * Y0) / (akin + f * beta * Ep)
            # n̂ = ξ*/q*; α += (1−β) E_p Δ n̂; ξ = ξ* (1 − akin Δ/q*); s = α + ξ
            ka = (1.0 - beta) * Ep * dep / qt
            kx = 1.0 - akin * dep / qt
            a00 += ka * x00
            a11 += ka * x11
            a22 += ka * x22
            a01 += ka * x01
            a12 += ka * x12
            a02 += ka * x02
            s00 = a00 + kx * x00
            s11 = a11 + kx * x11
            s22 = a22 + kx * x22
            s01 = a01 + kx * x01
            s12 = a12 + kx * x12
            s02 = a02 + kx * x02
            epsp[i] += dep
            back[i, 0, 0] = a00
            back[i, 1, 1] = a11
            back[i, 2, 2] = a22
            back[i, 0, 1] = a01
            back[i, 1, 0] = a01
            back[i, 1, 2] = a12
            back[i, 2, 1] = a12
            back[i, 0, 2] = a02
            back[i, 2, 0] = a02
        elif visco:
            f = 1.0  # no plastic rate on an elastic step
        yield_stress[i] = f * (sigy + beta * Ep * epsp[i])
    else:
        yield_stress[i] = 0.0

    s[i, 0, 0] = s00
    s[i, 1, 1] = s11
    s[i, 2, 2] = s22
    s[i, 0, 1] = s01
    s[i, 1, 0] = s01
    s[i, 1, 2] = s12
    s[i, 2, 1] = s12
    s[i, 0, 2] = s02
    s[i, 2, 0] = s02

    if kind == MAT_PLASTIC_KINEMATIC:
        fs = props[P_FS]
        if fs > 0.0 and epsp[i] >= fs:
            failed[i] = True
            _zero(s, i)
            _zero(back, i)
            yield_stress[i] = 0.0


@njit(cache=True, parallel=True)
def update_points(kind, props, dt, L, s, p, epsp, back, eps, yield_stress, failed, start, stop):
    """:func:`point` for ``start <= i < stop`` (kind MAT_001 or MAT_003)."""
    for i in prange(start, stop):
        point(kind, props, dt, L, s, p, epsp, back, eps, yield_stress, failed, i)


@njit(cache=True, parallel=True)
def sound_speeds(props, rho, c, start, stop):
    """c[i] = sqrt((K + 4G/3)/ρ_i) (ρ current; same bits as the NumPy expression)."""
    K = props[P_K]
    G = props[P_G]
    m = K + 4.0 * G / 3.0
    for i in prange(start, stop):
        c[i] = math.sqrt(m / rho[i])


def hypoelastic_moduli(params) -> tuple[float, float, float]:
    """(RO, G, K) of an isotropic hypo-elastic card from E and PR (MAT_001, MAT_003)."""
    if not -1.0 < params["PR"] < 0.5:
        raise MaterialInputError(f"Poisson's ratio {params['PR']:g} is outside (-1, 0.5)", "PR")
    if not params["E"] > 0:
        raise MaterialInputError("Young's modulus must be > 0", "E")
    G = params["E"] / (2.0 * (1.0 + params["PR"]))
    K = params["E"] / (3.0 * (1.0 - 2.0 * params["PR"]))
    return params["RO"], G, K


class Hypoelastic(MaterialModel):
    """The update and wave speed MAT_001 and MAT_003 share (:func:`update_points`, :func:`sound_speeds`)."""

    def moduli(self, params, eos=None):
        return hypoelastic_moduli(params)

    def update(self, props, dt, L, s, p, epsp, back, eps, yield_stress, failed, start, stop,
               rho=None, rho0=None, e=None, temp=None, damage=None) -> None:
        update_points(self.kind, props, dt, L, s, p, epsp, back, eps, yield_stress, failed, start, stop)

    def sound_speeds(self, props, rho, rho0, e, p, c, start, stop) -> None:
        sound_speeds(props, rho, c, start, stop)


class PlasticKinematic(Hypoelastic):
    kind = MAT_PLASTIC_KINEMATIC
    keyword = "MAT_PLASTIC_KINEMATIC"
    label = "plastic kinematic (MAT_003)"
    state_fields = (StateField("back", (3, 3), "back stress (deviatoric), kinematic hardening"),)
    property_names = PROPERTY_NAMES

    def moduli(self, params, eos=None):
        rho, G, K = hypoelastic_moduli(params)
        if params["BETA"] > 1.0:
            raise MaterialInputError("BETA must lie in [0, 1]", "BETA")
        if (params["SRC"] > 0) != (params["SRP"] > 0):
            raise MaterialInputError("Cowper-Symonds rate effects need both SRC and SRP > 0", "SRP")
        return rho, G, K

    def pack(self, params, eos, rho, shear_modulus, bulk_modulus):
        props = common_props(params, rho, shear_modulus, bulk_modulus)
        E = props[P_E]
        etan = value(params, "ETAN")
        props[P_SIGY] = value(params, "SIGY")
        props[P_ETAN] = etan
        if not 0.0 <= etan < E:
            raise MaterialInputError(f"MAT_003: ETAN = {etan:g} must lie in [0, E = {E:g})", "ETAN")
        props[P_EP] = E * etan / (E - etan)
        props[P_BETA] = value(params, "BETA")
        props[P_SRC] = value(params, "SRC")
        props[P_SRP] = value(params, "SRP")
        props[P_FS] = value(params, "FS")
        props[P_VP] = value(params, "VP")
        return props

    def notes(self, params, eos=None):
        if params.get("VP") == 1.0:
            return (f"MAT_003 {params['MID']}: VP = 1 (viscoplastic rate formulation)",)
        return ()


MODEL = PlasticKinematic()
