r"""Material models shared by the SPH solver and the FEM hexahedron: a registry of plug-in models.

Each material is one module owning one model object (:class:`.base.MaterialModel`): the translation
of its card (LS-DYNA field names end here and in ``sphrun.model.build``), its single validation, its
packed float64 property vector, the per-point state it needs and its jitted ``prange`` update loop
over a part's contiguous slice ``[start, stop)`` of material points (SPH particles or one-point
hexahedra). :mod:`.registry` maps the LS-DYNA material number (``kind``) to the model; the jitted
code sees arrays and scalars only (design.md §3). Python dispatches once per part and step.

Interface
---------
Object style (for the solver; ``m = registry.get(kind)``, a :class:`.base.MaterialModel`):

* ``m.kind``, ``m.keyword`` (e.g. ``"MAT_JOHNSON_COOK"``), ``m.label``, ``m.uses_eos`` (True: the
  update needs ``rho, rho0, e`` and the part an EOS);
* ``m.state_fields``: tuple of :class:`.base.StateField` (``name`` = the ``update`` argument it is
  passed as, ``shape`` per point): MAT_003 ``back`` (3, 3); MAT_015 ``temp``, ``damage``;
  ``m.initial_state(props) -> {name: initial value}`` (MAT_015: temp = TR, damage = 0);
* ``m.resolve(params, eos=None) -> Resolved(rho, shear_modulus, bulk_modulus, props, notes)``: the
  builder's entry (card values by LS-DYNA name; raises :class:`MaterialInputError` naming the field);
  ``m.pack(params, eos, rho, G, K)`` the same for given moduli (single-point tests);
* ``m.update(props, dt, L, s, p, epsp, back, eps, yield_stress, failed, start, stop, rho=None,
  rho0=None, e=None, temp=None, damage=None)`` and ``m.sound_speeds(props, rho, rho0, e, p, c, start,
  stop)``: arguments as :func:`update` and :func:`sound_speeds` below, without ``kind``. ``back`` is
  passed to every kind (the MAT_001/MAT_003 routine takes it; the others leave it untouched).

Module functions (the transition API of the current solver, thin facades over the registry, same
numbers): :func:`pack` ``(material, eos=None)`` returns a copy of the resolved ``Material.props``;
:func:`update`, :func:`sound_speeds`, :func:`initial_temperature`, :data:`IMPLEMENTED`,
:data:`EOS_KINDS`.

Implemented kinds (:data:`IMPLEMENTED`), one module each
--------------------------------------------------------
* ``1`` ``*MAT_ELASTIC`` (MAT_001): isotropic hypo-elastic (:mod:`.elastic`, MAT_003's routine).
* ``3`` ``*MAT_PLASTIC_KINEMATIC`` (MAT_003): bilinear J2 plasticity with mixed (kinematic/isotropic)
  hardening, Cowper–Symonds rate effects and plastic-strain failure (:mod:`.plastic_kinematic`).
* ``9`` ``*MAT_NULL`` (MAT_009): no strength (optional Newtonian viscosity), pressure from the EOS
  with the cutoff PC, erosion by relative volume (:mod:`.null`).
* ``15`` ``*MAT_JOHNSON_COOK`` (MAT_015): Johnson–Cook flow stress (strain, rate, temperature),
  adiabatic heating, tensile cutoff / spall, JC fracture; pressure from the EOS (:mod:`.johnson_cook`).

Equations of state (:mod:`.eos`): ``*EOS_LINEAR_POLYNOMIAL`` and ``*EOS_GRUNEISEN`` for kinds 9 and
15 (:data:`EOS_KINDS`); MAT_001/MAT_003 keep the hypo-elastic pressure and ignore an EOS.

Conventions
-----------
Cauchy stress, tension positive, split as σ = s − p I with the deviator ``s`` (traceless, symmetric)
and the pressure ``p`` (positive in compression). ``L[i]`` is the velocity gradient of point i,
``L_ab = ∂v_a/∂x_b``, evaluated at the mid step (the solver's job); D = ½(L + Lᵀ), W = ½(L − Lᵀ),
D′ = D − ⅓ tr(D) I.

One step, in this order, for every point i (sph-theory.md §3 and §10.1)
-----------------------------------------------------------------------
1. **Objective (Jaumann) rotation** of the deviator and the back stress. The Jaumann rate
   ṡ = s^∇ + W s − s W is integrated with the rotation of the Hughes–Winget (1980) midpoint rule::

       s ← R s Rᵀ,   R = (I − ½Δt W)⁻¹ (I + ½Δt W) = I + 2/(1 + |a|²) (A + A²),   A = ½Δt W,

   where a is the axial vector of A (A v = a × v). To first order R s Rᵀ = s + Δt (W s − s W), i.e.
   exactly the explicit Jaumann update s ← s + Δt (W s − s W), but R is orthogonal to round-off, so
   a rigid rotation leaves every invariant (von Mises stress, J3) unchanged instead of inflating
   them by O(Δt²) per step as the explicit form does. (Choice: the explicit form would violate
   incremental objectivity; the Cayley rotation costs a few flops more.) The same R rotates the
   back stress α (MAT_003). ``eps`` (below) is not rotated. MAT_009 has no deviator to rotate.
2. **Hypo-elastic trial deviator**: s* = s + 2G Δt D′ (MAT_001, 003, 015).
3. **Pressure**. MAT_001/MAT_003 (hypo-elastic, no EOS): p ← p − K tr(D) Δt. Choice (sph-theory
   §10.1 step 6): integrating tr D = d ln J/dt exactly gives p = −K ln J = K ln(ρ/ρ0) (logarithmic
   volumetric strain), which agrees with the linear law p = K(ρ/ρ0 − 1) to first order; not capped in
   tension (MAT_001/MAT_003 have no cutoff). MAT_009/MAT_015: p = p_EOS(ρ, E) at the end of the
   step with the time-centred internal energy, then the material's cutoff/spall rule (after the
   return, since the JC spall and fracture tests need the new deviator).
4. **Total strain**: eps ← eps + D Δt (the integrated rate of deformation, a logarithmic strain for
   coaxial stretching; not rotated — it is an output measure only).
5. **Return to the yield surface** of the material (none for MAT_001 and MAT_009).

The MAT_003 return, rate effects and failure: :mod:`.plastic_kinematic`; MAT_015: :mod:`.johnson_cook`.

State the EOS kinds need (the optional trailing arguments of :func:`update`)
---------------------------------------------------------------------------
``rho`` (N,) current density ρ_(n+1) (the solver updates it before the material), ``rho0`` (N,)
reference density (μ = ρ/ρ0 − 1), ``e`` (N,) specific internal energy e_n (per unit mass, integrated
by the solver from 0 *after* the material update; the EOS uses E = E0 + ρ0 e), ``temp`` (N,)
temperature (MAT_015; initialise with :func:`initial_temperature`, i.e. TR), ``damage`` (N,) JC
damage D (MAT_015; initialise with 0). MAT_001/MAT_003 never read them, and :func:`update` may be
called without them for those kinds (bit-identical results either way).

Parallelism: the point loop is a ``prange``; point i reads and writes only index i, so results do not
depend on the thread count.

Property vector
---------------
``props`` is a float64 vector of length :data:`NPROP` (slots in :mod:`.layout`): 0–15 the common and
MAT_003 block, :data:`P_MAT_FIRST` (16) … 39 the material block (MAT_015, MAT_009; a new material
uses these slots, named in its own module), :data:`P_EOS_FIRST` (40) … 63 the EOS (type, E0, V0,
C0–C6 or C, S1–S3, GAMMA0, A). Unused slots are 0. It is built once, by the model builder
(``Material.props``); settings that are not implemented (MAT_015 RATEOP ≠ 0, DMODEL ≠ 0, A < 0, EOS
V0 ≠ 1 …) raise :class:`MaterialInputError` there and never reach the solver.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import registry
from .base import MaterialInputError, MaterialModel, Resolved, StateField
from .eos import EOS_KEYWORDS, EOS_NAMES, EOS_TYPES
from .layout import (MAT_ELASTIC, MAT_PLASTIC_KINEMATIC, MAT_NULL, MAT_JOHNSON_COOK, EOS_NONE,
                     EOS_LINEAR_POLYNOMIAL, EOS_GRUNEISEN, P_RHO, P_G, P_K, P_E, P_PR, P_SIGY, P_ETAN, P_EP,
                     P_BETA, P_SRC, P_SRP, P_FS, P_VP, P_MAT_FIRST, P_JC_A, P_JC_B, P_JC_N, P_JC_C, P_JC_M,
                     P_JC_TM, P_JC_TR, P_JC_EPSO, P_JC_CP, P_PC, P_JC_SPALL, P_JC_IT, P_JC_D1, P_JC_D2,
                     P_JC_D3, P_JC_D4, P_JC_D5, P_JC_EFMIN, P_JC_EROD, P_JC_CHI, P_JC_FRACTURE, P_NULL_MU,
                     P_NULL_TEROD, P_NULL_CEROD, P_EOS_FIRST, P_EOS_TYPE, P_EOS_E0, P_EOS_V0, P_EOS_C0,
                     P_EOS_C1, P_EOS_C2, P_EOS_C3, P_EOS_C4, P_EOS_C5, P_EOS_C6, P_GR_C, P_GR_S1, P_GR_S2,
                     P_GR_S3, P_GR_GAMMA0, P_GR_A, NPROP, PROPERTY_NAMES, JC_PROPERTY_NAMES,
                     NULL_PROPERTY_NAMES, EOS_PROPERTY_NAMES, TAYLOR_QUINNEY)

#: kinds :func:`update` implements (the registry's); the builder refuses the others.
IMPLEMENTED = registry.kinds()
MATERIAL_KINDS = IMPLEMENTED  # alias
#: kinds whose pressure comes from an EOS: they need the state arrays rho, rho0, e, temp, damage.
EOS_KINDS = frozenset(m.kind for m in registry.models() if m.uses_eos)


def pack(material, eos=None) -> np.ndarray:
    """A copy of the property vector (length :data:`NPROP`) of a resolved ``Material``.

    The vector was built and validated once by the model builder (``Material.props``, with the part's
    EOS packed in); ``eos`` is accepted for the solver's call signature and not read again.
    """
    props = getattr(material, "props", None)
    if props is None:
        raise TypeError("sphrun.materials.pack: a resolved Material (with props) is needed; resolve a card with "
                        "sphrun.materials.registry.get(kind).resolve(params, eos)")
    return np.array(props, dtype=np.float64)


def initial_temperature(kind: int, props: np.ndarray) -> float:
    """The initial value of the ``temp`` array for a part: TR for MAT_015, 0 otherwise."""
    return float(registry.get(kind).initial_state(props).get("temp", 0.0))


@njit(cache=True)
def sound_speed(kind, props, rho):
    """Ambient plane-wave (dilatational) speed sqrt((K + 4G/3)/rho) at density ``rho``.

    Same as ``Material.sound_speed`` at the reference density. For the EOS kinds K is the EOS's
    ambient bulk modulus; the current-state speed of those is :func:`sound_speeds`.
    """
    return math.sqrt((props[P_K] + 4.0 * props[P_G] / 3.0) / rho)


def sound_speeds(kind, props, rho, rho0, e, p, c, start, stop) -> None:
    """c[i] for ``start <= i < stop``: the wave speed the time step and the viscosity use.

    MAT_001/MAT_003: sqrt((K + 4G/3)/ρ) (ρ current; same bits as the NumPy expression). MAT_009/015:
    c² = max(dp/dρ|_s, K/ρ) + 4G/(3ρ) with dp/dρ|_s the isentropic EOS stiffness at the current state
    (ρ, E = E0 + ρ0 e, p) and K the ambient EOS bulk modulus (:func:`sphrun.materials.eos.sound_speeds`).
    """
    registry.get(kind).sound_speeds(props, rho, rho0, e, p, c, start, stop)


def update(kind, props, dt, L, s, p, epsp, back, eps, yield_stress, failed, start, stop,
           rho=None, rho0=None, e=None, temp=None, damage=None) -> None:
    """Advance the stress of points ``start <= i < stop`` over one step ``dt`` (in place).

    Arguments (N = length of the solver's point arrays; only rows [start, stop) are read/written):

    * ``kind`` int, material kind (:data:`IMPLEMENTED`); ``props`` float64 (NPROP,) from :func:`pack`;
    * ``dt`` float, the step; ``L`` float64 (N, 3, 3) velocity gradient L_ab = ∂v_a/∂x_b at mid step;
    * ``s`` float64 (N, 3, 3) deviatoric Cauchy stress (symmetric, traceless), updated;
    * ``p`` float64 (N,) pressure, compression positive, updated;
    * ``epsp`` float64 (N,) effective plastic strain ε̄ᵖ, updated (MAT_003, MAT_015);
    * ``back`` float64 (N, 3, 3) back stress α (deviatoric; MAT_003 only, untouched otherwise);
    * ``eps`` float64 (N, 3, 3) integrated total strain ∫D dt, updated;
    * ``yield_stress`` float64 (N,) current (rate-scaled) yield stress, written (0: elastic/null/failed);
    * ``failed`` bool (N,) set True on failure (MAT_003 FS; MAT_015 fracture or spall; MAT_009
      erosion); a failed point keeps s = α = 0 (and, for the EOS kinds, no tensile pressure);
    * for :data:`EOS_KINDS` only (optional, in this order): ``rho`` (N,) current density, ``rho0``
      (N,) reference density, ``e`` (N,) specific internal energy at the start of the step (read
      only), ``temp`` (N,) temperature (MAT_015, updated), ``damage`` (N,) JC damage (MAT_015, updated).

    Raises ``ValueError`` for a kind that is not implemented, or an EOS kind called without the state
    arrays or with ``props`` packed without an EOS. Plain Python: the registered model runs its own
    jitted loop (``registry.get(kind).update``).
    """
    registry.get(kind).update(props, dt, L, s, p, epsp, back, eps, yield_stress, failed, start, stop,
                              rho, rho0, e, temp, damage)


__all__ = ["registry", "MaterialModel", "Resolved", "StateField", "IMPLEMENTED", "MATERIAL_KINDS", "EOS_KINDS",
           "EOS_TYPES", "EOS_KEYWORDS", "EOS_NAMES", "MaterialInputError", "pack", "update",
           "sound_speed", "sound_speeds", "initial_temperature", "MAT_ELASTIC", "MAT_PLASTIC_KINEMATIC",
           "MAT_NULL", "MAT_JOHNSON_COOK", "EOS_NONE", "EOS_LINEAR_POLYNOMIAL", "EOS_GRUNEISEN", "P_RHO",
           "P_G", "P_K", "P_E", "P_PR", "P_SIGY", "P_ETAN", "P_EP", "P_BETA", "P_SRC", "P_SRP", "P_FS", "P_VP",
           "P_MAT_FIRST", "P_JC_A", "P_JC_B", "P_JC_N", "P_JC_C", "P_JC_M", "P_JC_TM", "P_JC_TR", "P_JC_EPSO",
           "P_JC_CP", "P_PC", "P_JC_SPALL", "P_JC_IT", "P_JC_D1", "P_JC_D2", "P_JC_D3", "P_JC_D4", "P_JC_D5",
           "P_JC_EFMIN", "P_JC_EROD", "P_JC_CHI", "P_JC_FRACTURE", "P_NULL_MU", "P_NULL_TEROD", "P_NULL_CEROD",
           "P_EOS_FIRST", "P_EOS_TYPE", "P_EOS_E0", "P_EOS_V0", "P_EOS_C0", "P_EOS_C1", "P_EOS_C2", "P_EOS_C3",
           "P_EOS_C4", "P_EOS_C5", "P_EOS_C6", "P_GR_C", "P_GR_S1", "P_GR_S2", "P_GR_S3", "P_GR_GAMMA0",
           "P_GR_A", "NPROP", "PROPERTY_NAMES", "JC_PROPERTY_NAMES", "NULL_PROPERTY_NAMES",
           "EOS_PROPERTY_NAMES", "TAYLOR_QUINNEY"]
