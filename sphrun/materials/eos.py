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

Wave speed of the EOS materials (:func:`sound_speeds`): c² = max(dp/dρ|_s, K/ρ) + 4G/(3ρ), K the
ambient EOS bulk modulus (slot ``P_K``; :func:`ambient_bulk_modulus`). Choice: the larger of the two
stiffnesses, so the step never exceeds the ambient-stiffness estimate (e.g. in expansion or at a
pressure cutoff).

Translation (:func:`pack_eos`, used by the EOS materials' ``resolve``): the EOS card's values fill the
EOS block of the property vector; V0 ≠ 1 (an initially compressed or expanded state) and the
Gruneisen energy-deposition curve LCID are refused there, naming the field.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .base import MaterialInputError, MaterialModel, Resolved, value
from .layout import (EOS_GRUNEISEN, EOS_LINEAR_POLYNOMIAL, EOS_NONE, EOS_PROPERTY_NAMES, P_EOS_C0, P_EOS_C1,
                     P_EOS_C2, P_EOS_C3, P_EOS_C4, P_EOS_C5, P_EOS_C6, P_EOS_E0, P_EOS_TYPE, P_EOS_V0, P_G, P_GR_A,
                     P_GR_C, P_GR_GAMMA0, P_GR_S1, P_GR_S2, P_GR_S3, P_K, NPROP)

#: EOS keywords (deck/keywords/eos.py) and their LS-DYNA EOS numbers; the types the EOS materials accept.
EOS_KEYWORDS = {"EOS_LINEAR_POLYNOMIAL": EOS_LINEAR_POLYNOMIAL, "EOS_GRUNEISEN": EOS_GRUNEISEN}
EOS_TYPES = frozenset(EOS_KEYWORDS.values())
EOS_NAMES = {EOS_NONE: "none", EOS_LINEAR_POLYNOMIAL: "linear polynomial (EOS_001)",
             EOS_GRUNEISEN: "Gruneisen (EOS_004)"}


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


@njit(cache=True, parallel=True)
def sound_speeds(props, rho, rho0, e, p, c, start, stop):
    """c[i], ``start <= i < stop``, of an EOS material at the state (ρ, E = E0 + ρ0 e, p) (module docstring)."""
    K = props[P_K]
    G = props[P_G]
    e0 = props[P_EOS_E0]
    for i in prange(start, stop):
        r = rho[i]
        k = isentropic_dpdrho(props, r, rho0[i], e0 + rho0[i] * e[i], p[i])
        amb = K / r
        c[i] = math.sqrt((k if k > amb else amb) + 4.0 * G / (3.0 * r))


def pack_eos(props, eos, material: str) -> None:
    """Fill the EOS block of ``props`` from the part's EOS (``eosid``, ``kind``, ``params``), validating it.

    ``material`` (the keyword, e.g. "MAT_NULL") words the error when the part has no EOS.
    """
    if eos is None:
        raise MaterialInputError(f"{material} needs an equation of state (EOSID on *PART)", "EOSID", on="part",
                                 expected="EOSID of an *EOS_ keyword")
    if eos.kind not in EOS_TYPES:
        raise MaterialInputError(f"{material}: EOS type {eos.kind} is not implemented "
                                 "(EOS_LINEAR_POLYNOMIAL and EOS_GRUNEISEN are)", "EOSID", on="part")
    ep = eos.params or {}
    props[P_EOS_TYPE] = float(eos.kind)
    props[P_EOS_E0] = value(ep, "E0")
    v0 = value(ep, "V0", 1.0)
    if v0 not in (0.0, 1.0):
        raise MaterialInputError(f"EOS {eos.eosid}: V0 = {v0:g} (an initially compressed/expanded state) "
                                 "is not implemented; only V0 = 1", "V0", on="eos", expected="V0 = 1 (or blank)")
    props[P_EOS_V0] = 1.0
    if eos.kind == EOS_LINEAR_POLYNOMIAL:
        for k in range(7):
            props[P_EOS_C0 + k] = value(ep, f"C{k}")
    else:
        C = value(ep, "C")
        if not C > 0.0:
            raise MaterialInputError(f"EOS {eos.eosid}: the bulk sound speed C must be > 0", "C", on="eos",
                                     expected="C > 0")
        if int(value(ep, "LCID")) != 0:
            raise MaterialInputError(f"EOS {eos.eosid}: the energy-deposition curve LCID is not implemented",
                                     "LCID", on="eos", expected="LCID = 0 (or --lenient to ignore it)", ignore_as=0)
        props[P_GR_C] = C
        props[P_GR_S1] = value(ep, "S1")
        props[P_GR_S2] = value(ep, "S2")
        props[P_GR_S3] = value(ep, "S3")
        props[P_GR_GAMMA0] = value(ep, "GAMMA0")
        props[P_GR_A] = value(ep, "A")


class EosMaterialModel(MaterialModel):
    """Shared part of the materials whose pressure comes from the part's EOS (MAT_009, MAT_015).

    Subclasses implement :meth:`shear_modulus` and :meth:`pack_material` (the common slots and their
    material block, validating the card); the EOS block is :func:`pack_eos`'s.
    """

    uses_eos = True

    def shear_modulus(self, params) -> float:
        raise NotImplementedError

    def pack_material(self, props, params, rho: float, shear_modulus: float, bulk_modulus: float) -> None:
        raise NotImplementedError

    def resolve(self, params, eos=None) -> Resolved:
        """RO, G of the card; K the EOS's ambient bulk modulus (:func:`ambient_bulk_modulus`)."""
        props = np.zeros(NPROP, dtype=np.float64)
        pack_eos(props, eos, self.keyword)
        rho = params["RO"]
        K = ambient_bulk_modulus(eos.kind, eos.params or {}, rho)
        if not K > 0:
            raise MaterialInputError(f"the EOS of this part has no positive ambient bulk modulus (K = {K:g})",
                                     "EOSID", on="part")
        G = self.shear_modulus(params)
        self.pack_material(props, params, rho, G, K)
        return Resolved(rho, G, K, props, self.notes(params, eos))

    def pack(self, params, eos, rho, shear_modulus, bulk_modulus) -> np.ndarray:
        props = np.zeros(NPROP, dtype=np.float64)
        pack_eos(props, eos, self.keyword)
        self.pack_material(props, params, rho, shear_modulus, bulk_modulus)
        return props

    def describe(self, props) -> dict[str, float]:
        """The material's values by name, then the EOS's as ``EOS.<name>`` (JC and Gruneisen both have A, C)."""
        out = super().describe(props)
        for i, name in sorted(EOS_PROPERTY_NAMES.get(int(props[P_EOS_TYPE]), {}).items()):
            out[f"EOS.{name}"] = float(props[i])
        return out

    def check_state(self, props, rho, rho0, e, temp, damage) -> None:
        """The arrays and the packed EOS the update needs (ValueError otherwise)."""
        if rho is None or rho0 is None or e is None or temp is None or damage is None:
            raise ValueError(f"sphrun.materials.update: the EOS materials ({self.keyword}) need rho, rho0, e, temp "
                             "and damage")
        if props[P_EOS_TYPE] not in EOS_TYPES:
            raise ValueError(f"sphrun.materials.update: {self.keyword}: props carry no equation of state "
                             "(pack the material with its EOS)")

    def sound_speeds(self, props, rho, rho0, e, p, c, start, stop) -> None:
        sound_speeds(props, rho, rho0, e, p, c, start, stop)
