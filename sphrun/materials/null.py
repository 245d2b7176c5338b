r"""*MAT_NULL (MAT_009): the model :data:`MODEL` and its point routine :func:`point` (LS-DYNA keyword
manual ``*MAT_NULL``; lsdyna-keywords §5.4).

Translation (:meth:`Null.resolve`): G = 0, K the EOS's ambient bulk modulus; PC ≤ 0, MU ≥ 0,
TEROD 0 or > 1, CEROD 0 or in (0, 1). No state of its own (pressure and erosion use the solver's
ρ, ρ0, e); the wave speed is the EOS materials' (:func:`sphrun.materials.eos.sound_speeds`).

* No deviatoric strength. With MU > 0 a Newtonian viscous deviator s = 2 MU D′ (MU the dynamic
  viscosity of the card) is returned each step, without memory; otherwise s = 0. (**Choice**: the
  factor 2 of a Newtonian fluid; the manual's printed form is remembered as σ′ = μ ε̇′ and is not
  verified. The viscous limit of the time step, Δt ≲ ρ h²/(2 MU), is not part of the sound speed.)
* Pressure from the part's EOS (:mod:`sphrun.materials.eos`, time-centred energy), then the cutoff
  p ← max(p, PC), PC ≤ 0. PC = 0 (the card default) allows no tensile pressure (LS-DYNA's literal
  reading); set PC < 0 to allow tension.
* Erosion by relative volume V/V0 = ρ0/ρ: TEROD > 0 and V/V0 > TEROD, or CEROD > 0 and V/V0 < CEROD,
  set ``failed[i]``. A failed point keeps s = 0 and no tension, p = max(p_EOS, 0); deactivating it is
  the solver's job (``*CONTROL_SPH`` IEROD).
* ``epsp`` and ``yield_stress`` are 0; ``eps`` integrates D like every kind.
"""

from __future__ import annotations

from numba import njit, prange

from ._tensor import _zero, add_strain, rate_parts
from .base import COMMON_PROPERTY_NAMES, MaterialInputError, fill_common, value
from .eos import EosMaterialModel, implicit_pressure
from .layout import (MAT_NULL, NULL_PROPERTY_NAMES, P_EOS_E0, P_NULL_CEROD, P_NULL_MU, P_NULL_TEROD, P_PC)


@njit(cache=True)
def point(props, dt, L, s, p, eps, yield_stress, failed, rho, rho0, e, i):
    d00, d11, d22, d01, d12, d02, _w1, _w2, _w3 = rate_parts(L, i)
    trd = d00 + d11 + d22
    m = trd / 3.0

    add_strain(eps, i, d00, d11, d22, d01, d12, d02, dt)

    r = rho[i]
    r0 = rho0[i]
    sd_old = (s[i, 0, 0] * d00 + s[i, 1, 1] * d11 + s[i, 2, 2] * d22
              + (s[i, 0, 1] + s[i, 1, 0]) * d01 + (s[i, 1, 2] + s[i, 2, 1]) * d12 + (s[i, 0, 2] + s[i, 2, 0]) * d02)
    mu = props[P_NULL_MU]
    if failed[i] or not mu > 0.0:
        _zero(s, i)
        sd_new = 0.0
    else:
        k = 2.0 * mu
        s[i, 0, 0] = k * (d00 - m)
        s[i, 1, 1] = k * (d11 - m)
        s[i, 2, 2] = k * (d22 - m)
        s[i, 0, 1] = k * d01
        s[i, 1, 0] = k * d01
        s[i, 1, 2] = k * d12
        s[i, 2, 1] = k * d12
        s[i, 0, 2] = k * d02
        s[i, 2, 0] = k * d02
        sd_new = k * ((d00 - m) * d00 + (d11 - m) * d11 + (d22 - m) * d22
                      + 2.0 * (d01 * d01 + d12 * d12 + d02 * d02))
    yield_stress[i] = 0.0
    pn = implicit_pressure(props, r, r0, props[P_EOS_E0] + r0 * e[i], p[i], dt, trd, sd_old, sd_new)
    pc = props[P_PC]
    if pn < pc:
        pn = pc
    if not failed[i]:
        v = r0 / r
        terod = props[P_NULL_TEROD]
        cerod = props[P_NULL_CEROD]
        if (terod > 0.0 and v > terod) or (cerod > 0.0 and v < cerod):
            failed[i] = True
            _zero(s, i)
    if failed[i] and pn < 0.0:
        pn = 0.0
    p[i] = pn


@njit(cache=True, parallel=True)
def update_points(props, dt, L, s, p, eps, yield_stress, failed, rho, rho0, e, start, stop):
    """:func:`point` for ``start <= i < stop``."""
    for i in prange(start, stop):
        point(props, dt, L, s, p, eps, yield_stress, failed, rho, rho0, e, i)


class Null(EosMaterialModel):
    kind = MAT_NULL
    keyword = "MAT_NULL"
    label = "null (MAT_009)"
    property_names = {**COMMON_PROPERTY_NAMES, **NULL_PROPERTY_NAMES}

    def shear_modulus(self, params) -> float:
        return 0.0

    def pack_material(self, props, params, rho, shear_modulus, bulk_modulus) -> None:
        fill_common(props, params, rho, shear_modulus, bulk_modulus)
        pc = value(params, "PC")
        if pc > 0.0:
            raise MaterialInputError(f"MAT_NULL: the pressure cutoff PC = {pc:g} must be <= 0", "PC")
        mu = value(params, "MU")
        if mu < 0.0:
            raise MaterialInputError(f"MAT_NULL: the viscosity MU = {mu:g} must be >= 0", "MU")
        terod, cerod = value(params, "TEROD"), value(params, "CEROD")
        if terod < 0.0 or 0.0 < terod <= 1.0:
            raise MaterialInputError(f"MAT_NULL: TEROD = {terod:g} must be 0 (off) or > 1", "TEROD")
        if cerod < 0.0 or cerod >= 1.0:
            raise MaterialInputError(f"MAT_NULL: CEROD = {cerod:g} must be 0 (off) or in (0, 1)", "CEROD")
        props[P_PC] = pc
        props[P_NULL_MU] = mu
        props[P_NULL_TEROD] = terod
        props[P_NULL_CEROD] = cerod

    def notes(self, params, eos=None):
        mid = params["MID"]
        out = []
        if not params.get("PC"):
            out.append(f"MAT_NULL {mid}: PC = 0 allows no tensile pressure; set PC < 0 to allow tension")
        if (params.get("MU") or 0.0) > 0:
            out.append(f"MAT_NULL {mid}: viscous deviatoric stress 2 MU D' (Newtonian, sphrun's reading of MU)")
        return tuple(out)

    def update(self, props, dt, L, s, p, epsp, back, eps, yield_stress, failed, start, stop,
               rho=None, rho0=None, e=None, temp=None, damage=None) -> None:
        self.check_state(props, rho, rho0, e, temp, damage)
        update_points(props, dt, L, s, p, eps, yield_stress, failed, rho, rho0, e, start, stop)


MODEL = Null()
