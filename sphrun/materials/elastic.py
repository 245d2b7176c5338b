r"""*MAT_ELASTIC (MAT_001): isotropic hypo-elastic material, the model :data:`MODEL`.

Steps 1–4 of the update of :mod:`sphrun.materials` (Jaumann rotation, s ← s + 2G Δt D′,
p ← p − K tr(D) Δt, total strain) and no return: MAT_003's point routine
(:func:`sphrun.materials.plastic_kinematic.point`) with ``kind = 1``. Translation: G = E/(2(1+ν)),
K = E/(3(1−2ν)) (:func:`~sphrun.materials.plastic_kinematic.hypoelastic_moduli`); E < 0 (a modulus
curve) is refused. No state of its own; the wave speed is the plane-wave speed sqrt((K + 4G/3)/ρ).
"""

from __future__ import annotations

from .base import MaterialInputError, common_props
from .layout import MAT_ELASTIC
from .plastic_kinematic import Hypoelastic, hypoelastic_moduli


class Elastic(Hypoelastic):
    kind = MAT_ELASTIC
    keyword = "MAT_ELASTIC"
    label = "elastic (MAT_001)"

    def moduli(self, params, eos=None):
        if params["E"] < 0:
            raise MaterialInputError("MAT_ELASTIC with E < 0 (modulus curve) is not implemented in sphrun", "E",
                                     expected="a supported setting")
        return hypoelastic_moduli(params)

    def pack(self, params, eos, rho, shear_modulus, bulk_modulus):
        return common_props(params, rho, shear_modulus, bulk_modulus)


MODEL = Elastic()
