"""The particle approximations of ``*CONTROL_SPH`` FORM as a small spec of booleans.

LS-DYNA names FORM 0-6 but does not publish their algorithms (sph-theory §5); every definition
below is sphrun's literature-based reading and is stated in ``sphrun check``, the run log and
docs/formulations.md. A FORM is defined by three switches, resolved once from the FORM number, which
:func:`sphrun.sph.formulation.formulation` turns into the pair terms it names (kernel gradient plain
or symmetric, corrected or not; solid or fluid weights; the stress-divergence term); the composed
traversals of :mod:`sphrun.sph.formulation` never see the switches:

``symmetric_h``  one kernel per pair, ∇W̄_ij = ∇W(x_ij, h_ij), h_ij = (h_i + h_j)/2 (Hernquist &
                 Katz 1989; sph-theory §3.1). Off: the gather/scatter split of FORM 0 (particle i's
                 own kernel W(·, h_i) on the i side, W(·, h_j) on the j side).
``fluid``        "fluid particle approximation" (sphrun's interpretation, sph-theory §5 candidate 1):
                 momentum dv_i/dt = Σ_j m_j (σ_i + σ_j)/(ρ_i ρ_j) · ∇W̄_ij (the alternative
                 momentum form of Liu & Liu 2003, ch. 4) and the fluid continuity equation
                 dρ_i/dt = Σ_j m_j v_ij · ∇W̄_ij (Monaghan 1992), i.e. the velocity gradient weights
                 its neighbours by m_j/ρ_i instead of V_j = m_j/ρ_j. Off: σ_i/ρ_i² + σ_j/ρ_j² and V_j.
                 Both reduce to the symmetric form when ρ_i = ρ_j, which is what the seed paper's
                 Table 2 shows (FORM 5 within 0.05 % of FORM 2).
``renormalise``  first-order kernel-gradient correction ∇̃_iW_ij = B_i ∇_iW_ij,
                 B_i = (Σ_j w_j ∇_iW_ij ⊗ (x_j − x_i))⁻¹ with the form's own gradient and
                 volume weight w_j (Randles & Libersky 1996; Bonet & Lok 1999), so the velocity
                 gradient of a linear field is exact, free surfaces included; the momentum equation
                 uses B_i on the i-side term and B_j on the j-side term, which keeps every pair force
                 antisymmetric (linear momentum conserved). Guarded inverse: see
                 :data:`COND_MAX`, :data:`MIN_NEIGHBOURS`.

FORM 7/8 (total Lagrangian, ``total_lagrangian``) run on the reference-configuration pairs of
:mod:`sphrun.sph.total_lagrangian` (their own body, :mod:`sphrun.sph.tl_body`); ``symmetric_h`` there
means the pair's mean h, ``renormalise`` the reference correction L0⁻¹ (FORM 8).
FORM 4 ("tensor formulation") is refused with an explanation (:data:`REFUSED`); FORM 9, 10, 12, 13, 15, 16 are out of sphrun's
scope (:data:`OUT_OF_SCOPE`). :func:`spec` is the one place that decides: the model builder calls it
once and stores the result as ``Model.formulation`` (refusals become a ModelError at CONTROL_SPH FORM,
exit code 2, so ``sphrun check`` and ``sphrun run`` agree). Everything here is plain Python: the
solver reads the booleans and passes them to the jitted loops.
"""

from __future__ import annotations

from dataclasses import dataclass

# Guard of the renormalisation inverse (documented in docs/formulations.md): particle i keeps the
# uncorrected gradient (B_i = I) when fewer than MIN_NEIGHBOURS neighbours contribute (d + 1 in 3D)
# or when the Frobenius condition number ||M_i||·||M_i⁻¹|| exceeds COND_MAX. M_i is symmetric
# positive semi-definite for radial kernels and dimensionless; interior lattice particles have
# cond = 3 (M ≈ 0.98 I; the Frobenius number of I is 3), faces, edges and corners of the cubic and
# cylindrical lattices stay below 3.7 (cubic, h = 1.2 pitch), so 1e3 only catches degenerate
# (collinear or coplanar) neighbourhoods — isolated or separating particles — where the inverse
# would amplify noise. The status of each particle (0 corrected; 1, 2, 3 fallback for too few
# neighbours, det <= 0, cond > COND_MAX) comes back from sphrun.sph.rates.renormalisation.
COND_MAX = 1.0e3
MIN_NEIGHBOURS = 4

# Default hourglass-control coefficient of FORM 7/8 (SPHRUN_CONTROL_SPH HGTL; docs/formulations.md).
HG_DEFAULT = 1.0
# The hourglass force of yielded pairs per form (SPHRUN_CONTROL_SPH HGTYP 0): 1 stiffness, 2 viscous,
# 3 stiffness yielding at the yield strain (docs/formulations.md, the measurements behind the choice)
HG_TYPE_DEFAULT = {7: 1, 8: 1}


@dataclass(frozen=True)
class FormSpec:
    """One FORM: the three switches the pair loops read, plus its words for the logs."""

    form: int
    symmetric_h: bool
    fluid: bool
    renormalise: bool
    name: str  # LS-DYNA's name
    definition: str  # what sphrun computes, with its reference
    interpretation: bool  # True: LS-DYNA's algorithm is unpublished and this is sphrun's reading
    total_lagrangian: bool = False  # FORM 7/8: reference-configuration pairs (sphrun.sph.total_lagrangian)

    def describe(self) -> str:
        tag = "sphrun's interpretation (LS-DYNA does not publish this algorithm): " if self.interpretation else ""
        return f"{self.name} -- {tag}{self.definition}"


_REN = ("first-order kernel-gradient correction B_i = (sum_j w_j grad_i W_ij (x) (x_j - x_i))^-1 in the "
        "velocity gradient and both sides of the momentum equation (Randles & Libersky 1996; Bonet & Lok "
        f"1999), identity where fewer than {MIN_NEIGHBOURS} neighbours or cond > {COND_MAX:g}")
_SYM = "one kernel per pair with h_ij = (h_i + h_j)/2 (Hernquist & Katz 1989)"
_FLU = ("momentum sum_j m_j (sigma_i + sigma_j)/(rho_i rho_j) grad W (Liu & Liu 2003, ch. 4), continuity "
        "drho_i/dt = sum_j m_j v_ij . grad W (Monaghan 1992), pairs symmetrised as FORM 2 "
        "(sph-theory section 5, candidate 1)")
_DEF = ("continuity density, momentum sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2) grad W with the "
        "gather/scatter split of per-particle h (Libersky & Petschek 1991; Libersky et al. 1993)")

SPECS: dict[int, FormSpec] = {
    0: FormSpec(0, False, False, False, "default formulation", _DEF, False),
    1: FormSpec(1, False, False, True, "renormalisation approximation", "FORM 0 + " + _REN, False),
    2: FormSpec(2, True, False, False, "symmetric formulation", "FORM 0 with " + _SYM, False),
    3: FormSpec(3, True, False, True, "symmetric renormalised approximation", "FORM 2 + " + _REN, False),
    5: FormSpec(5, True, True, False, "fluid particle approximation", _FLU, True),
    6: FormSpec(6, True, True, True, "fluid particle approximation with renormalisation",
                "FORM 5 + " + _REN, True),
}

_TL = ("total Lagrangian (Bonet & Kulasegaram 2000; Vignjevic, Reveles & Campbell 2006): neighbours, h and kernel "
       "gradients fixed in the reference configuration, F = I + sum_j V0_j (u_j - u_i) (x) grad0 W_ij, rho = rho0/J, "
       "P = J sigma F^-T, momentum sum_j V0_i V0_j (P_i + P_j) grad0 W_ij, hourglass control after Ganzenmueller "
       "(2015) (sph-theory section 4.2, docs/formulations.md)")
SPECS[7] = FormSpec(7, True, False, False, "total Lagrangian formulation", _TL, False, True)
SPECS[8] = FormSpec(8, True, False, True, "total Lagrangian formulation with renormalisation",
                    _TL + " + the reference correction B_i = L0_i^-1 (computed once per reference configuration)",
                    False, True)

REFUSED = {
    4: ("FORM 4 (tensor formulation) is not supported: LS-DYNA does not publish its algorithm and the seed "
        "paper reports no FORM 4 result, so nothing could verify an implementation; the only literature "
        "reading (an anisotropic smoothing-length tensor initialised from *SECTION_SPH_ELLIPSE) is "
        "identical to FORM 0 for an isotropic deck, and sphrun will not run FORM 0 under another name "
        "(docs/formulations.md)"),
}

LATER: dict[int, str] = {}
OUT_OF_SCOPE = {9: "adaptive SPH (ASPH)", 10: "renormalised ASPH", 12: "moving-least-squares (MPP only)",
                13: "implicit incompressible (MPP only)", 15: "enhanced fluid", 16: "enhanced fluid renormalised"}

#: the FORMs that run, and the words of a refusal's "expected"
RUNNING = tuple(SPECS)
EXPECTED = "FORM " + ", ".join(str(f) for f in RUNNING[:-1]) + f" or {RUNNING[-1]}"

# Words of ``sphrun check`` for every FORM sphrun knows (model/build.py FORM_NAMES).
FORM_NAMES = {n: s.describe() for n, s in SPECS.items()}
FORM_NAMES[4] = ("tensor formulation -- not supported: LS-DYNA does not publish the algorithm and no result "
                 "could verify one (docs/formulations.md)")
FORM_NAMES.update({n: f"{t} (not implemented in this version)" for n, t in LATER.items()})

# SECTION_SPH SPHKERN remarks of the LS-DYNA keyword reference (lsdyna-keywords.md §4): the FORMs
# each LS-DYNA kernel may be used with. Other combinations are warned about and run.
KERNEL_FORMS = {1: ("quintic spline", (0, 1, 9, 10)), 2: ("quadratic spline", (0, 1, 5, 6)),
                3: ("quartic spline", (0, 1, 5, 6))}


def spec(form: int) -> FormSpec:
    """The FormSpec of FORM ``form``; ValueError (with the reason) for a FORM the solver cannot run."""
    if form in SPECS:
        return SPECS[form]
    if form in REFUSED:
        raise ValueError(REFUSED[form])
    if form in LATER:
        raise ValueError(f"CONTROL_SPH FORM {form} ({LATER[form]}) is not implemented yet; {EXPECTED} run in "
                         "this version")
    if form in OUT_OF_SCOPE:
        raise ValueError(f"FORM {form} ({OUT_OF_SCOPE[form]}) is out of sphrun's scope; {EXPECTED} run in this "
                         "version")
    raise ValueError(f"CONTROL_SPH FORM {form} is not supported; {EXPECTED} run in this version")


def kernel_conflict(form: int, sphkern: int) -> str | None:
    """The LS-DYNA remark a SPHKERN/FORM combination violates, or None."""
    if sphkern in KERNEL_FORMS:
        name, ok = KERNEL_FORMS[sphkern]
        if form not in ok:
            allowed = "/".join(str(f) for f in ok)
            return (f"SPHKERN {sphkern} ({name}) with FORM {form}: the LS-DYNA keyword reference allows this "
                    f"kernel with FORM {allowed} only; sphrun runs the combination anyway")
    return None
