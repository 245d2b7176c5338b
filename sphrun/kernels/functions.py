r"""Smoothing kernels (smoothing functions) of sphrun, jitted for the solver's pair loops.

Every kernel is written in **h-scaling**::

    W(r, h) = alpha_d * h**(-d) * theta(q),     q = r / h,     W = 0 for q >= kappa
    dW/dr   = alpha_d * h**(-d-1) * theta'(q)
    grad_i W_ij = dW/dr (r_ij) * x_ij / r_ij,   x_ij = x_i - x_j

with ``kappa = support(kid)`` the support radius in units of h and ``alpha(kid, d)`` the
normalisation constant for d = 1, 2, 3 space dimensions (integral of W over R^d equals 1).
The solver calls exactly these functions: a kernel is chosen by an integer id inside jitted code
(``theta(kid, q, dim)`` ...); no function objects are passed into hot loops.

``theta`` and its derivatives take ``dim`` because the Wendland functions are dimension dependent
(Wendland 1995: the 1D functions are different polynomials from the 2D/3D ones); every other
kernel ignores it.

Kernels (id = ``*SECTION_SPH`` SPHKERN code; 0-3 are LS-DYNA's, >= 10 are sphrun extensions)
-------------------------------------------------------------------------------------------
Constants were recomputed symbolically for the project's theory reference
(``sph-theory.md`` §2.1, tag SYM) and are re-verified by independent quadrature in the tests.

====  ===================  ======  =============================================  ======================================
id    name                 kappa   theta(q)                                       alpha_1D, alpha_2D, alpha_3D
====  ===================  ======  =============================================  ======================================
0     cubic_spline (M4)    2       1 - 3/2 q^2 + 3/4 q^3 (q<1); 1/4 (2-q)^3       2/3, 10/(7 pi), 1/pi
1     quintic (M6)         3       (3-q)^5 - 6(2-q)^5 + 15(1-q)^5, brackets >0   1/120, 7/(478 pi), 1/(120 pi)
2     quadratic (JSB)      2       3/16 q^2 - 3/4 q + 3/4                        1, 2/pi, 5/(4 pi)
3     quartic (M5)         2.5     (5/2-q)^4 - 5(3/2-q)^4 + 10(1/2-q)^4, b. >0   1/24, 96/(1199 pi), 1/(20 pi)
10    lucy (R = 2h)        2       (1 + 3s)(1 - s)^3, s = q/2                    5/8, 5/(4 pi), 105/(128 pi)
11    gaussian (cut 3h)    3       exp(-q^2), renormalised for the cut           pi^-1/2/erf 3, ... (see below)
12    wendland_c2 (R=2h)   2       phi_C2(q/2)                                   5/8, 7/(4 pi), 21/(16 pi)
13    wendland_c4 (R=2h)   2       phi_C4(q/2)                                   3/4, 9/(4 pi), 495/(256 pi)
14    wendland_c6 (R=2h)   2       phi_C6(q/2)                                   55/64, 39/(14 pi), 1365/(512 pi)
====  ===================  ======  =============================================  ======================================

Reference definitions (the seed paper's own forms; kept for the property table, never accepted
by the solver, ids >= 100):

====  ===================  ======  =============================================  ======================================
100   lucy_paper           1       (1 + 3q)(1 - q)^3 (Lucy 1977, support h)       5/4, 5/pi, 105/(16 pi)
101   gaussian_paper       inf     exp(-q^2), untruncated (Gingold-Monaghan)      pi^-1/2, 1/pi, pi^-3/2
102   cubic_liu_liu        2       2/3 - q^2 + q^3/2 (q<1); (2-q)^3/6 (eq. 18)    1, 15/(7 pi), 3/(2 pi)
====  ===================  ======  =============================================  ======================================

Wendland functions in their natural variable s = r/H (H = support radius), Wendland (1995),
Dehnen & Aly (2012), Table 1:

* 2D/3D: C2 (1-s)^4 (1+4s); C4 (1-s)^6 (1+6s+35/3 s^2); C6 (1-s)^8 (1+8s+25s^2+32s^3),
  alpha_H = 7/pi, 9/pi, 78/(7 pi) (2D) and 21/(2 pi), 495/(32 pi), 1365/(64 pi) (3D).
* 1D: C2 (1-s)^3 (1+3s); C4 (1-s)^5 (1+5s+8s^2); C6 (1-s)^7 (1+7s+19s^2+21s^3),
  alpha_H = 5/4, 3/2, 55/32.

Sources: Monaghan & Lattanzio (1985) cubic M4; Morris (1996) quintic M6; Johnson, Stryk & Beissel
(1996) quadratic; Schoenberg B-spline M5 (Monaghan 1985/2005 family) quartic; Lucy (1977);
Gingold & Monaghan (1977) Gaussian; Wendland (1995); seed paper Nastasescu & Gavrila (2011) eqs.
16-20. The seed paper prints Lucy as (1+3s)(1-s^2)^3, but its constants belong to (1+3s)(1-s)^3,
which is the form used here. The quintic 3D constant 3/(359 pi) printed in Liu & Liu (2003) is a
typo; the exact value is 1/(120 pi).

Scaling choices (how h is used, decided for sphrun)
---------------------------------------------------
* LS-DYNA's CSLH (h0 = CSLH * particle spacing, default 1.2) is tuned for a 2h support. Kernels
  whose natural variable is r/R (Lucy, Wendland) are therefore used with **R = 2h**: theta(q) =
  phi(q/2) and alpha_h = alpha_H / 2^d (fold the 2^-d into alpha and q/2 into theta).
* Cubic M4: the Monaghan-Lattanzio scaling (theta(0) = 1, alpha_3D = 1/pi). The Liu-Liu scaling of
  the seed paper is the same function times 2/3 with alpha times 3/2; the two are never mixed.
* Quintic M6 keeps its natural **3h** support, as in LS-DYNA ("quintic spline, bigger support").
* **Quartic M5 keeps its natural 2.5h support** (unit knot spacing h, exactly like M4 with 2h and
  M6 with 3h, so h means the knot spacing throughout the B-spline family; sph-theory.md §2.4 and §7
  use kappa = 2.5). With CSLH = 1.2 this puts lattice points exactly on r = R (R = 3 spacings);
  they carry zero weight (theta = theta' = theta'' = 0 there). Rescaling M5 to 2h would make it
  narrower than the cubic (second moment 4/15 h^2 against 1/3 h^2), contrary to LS-DYNA's remark
  "very close to cubic spline".
* Gaussian (id 11) is **truncated at 3h and renormalised**: alpha is divided by the mass inside
  q < 3 (1D erf 3; 2D 1 - e^-9; 3D erf 3 - 6 e^-9/sqrt(pi)), i.e. multiplied by 1.0000221,
  1.0001234, 1.0004400. It is not shifted, so W jumps by alpha e^-9 at 3h (reported by the
  smoothness check). The untruncated Gaussian (id 101) has no compact support.
* The Johnson-Stryk-Beissel quadratic has theta'(0) = -3/4 on purpose (no zero of the gradient
  at short range; against pairing/compressive instability), so W has a cusp at r = 0.

Conventions: ``theta(kid, q, dim) = 0`` for q >= support (so W and grad W are exactly zero at and
beyond R, and the neighbour test is r < kappa h); q is assumed >= 0. An unknown id raises
ValueError inside jitted code.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from numba import njit

from .names import ALIASES

# ----------------------------------------------------------------------------- kernel ids
CUBIC = 0
QUINTIC = 1
QUADRATIC = 2
QUARTIC = 3
LUCY = 10
GAUSSIAN = 11
WENDLAND_C2 = 12
WENDLAND_C4 = 13
WENDLAND_C6 = 14
# reference (paper) definitions, never accepted by the solver
LUCY_PAPER = 100
GAUSSIAN_PAPER = 101
CUBIC_LIULIU = 102

# Gaussian truncated at q = 3: mass of exp(-|x|^2) inside |x| < 3 relative to the full mass.
_E9 = math.exp(-9.0)
_GMASS1 = math.erf(3.0)
_GMASS2 = 1.0 - _E9
_GMASS3 = math.erf(3.0) - 6.0 * _E9 / math.sqrt(math.pi)
_PI = math.pi
_INF = math.inf


# ----------------------------------------------------------------------------- jitted core
@njit(cache=True)
def support(kid):
    """Support radius kappa in units of h (W = 0 for r >= kappa h); inf for the paper Gaussian."""
    if kid == CUBIC or kid == QUADRATIC or kid == CUBIC_LIULIU:
        return 2.0
    if kid == QUINTIC or kid == GAUSSIAN:
        return 3.0
    if kid == QUARTIC:
        return 2.5
    if kid == LUCY or kid == WENDLAND_C2 or kid == WENDLAND_C4 or kid == WENDLAND_C6:
        return 2.0
    if kid == LUCY_PAPER:
        return 1.0
    if kid == GAUSSIAN_PAPER:
        return _INF
    raise ValueError("unknown kernel id")


@njit(cache=True)
def alpha(kid, dim):
    """Normalisation constant alpha_d in h-scaling, W = alpha_d h^-d theta(r/h); dim in 1, 2, 3."""
    if dim < 1 or dim > 3:
        raise ValueError("dim must be 1, 2 or 3")
    if kid == CUBIC:
        if dim == 1:
            return 2.0 / 3.0
        if dim == 2:
            return 10.0 / (7.0 * _PI)
        return 1.0 / _PI
    if kid == QUINTIC:
        if dim == 1:
            return 1.0 / 120.0
        if dim == 2:
            return 7.0 / (478.0 * _PI)
        return 1.0 / (120.0 * _PI)
    if kid == QUADRATIC:
        if dim == 1:
            return 1.0
        if dim == 2:
            return 2.0 / _PI
        return 5.0 / (4.0 * _PI)
    if kid == QUARTIC:
        if dim == 1:
            return 1.0 / 24.0
        if dim == 2:
            return 96.0 / (1199.0 * _PI)
        return 1.0 / (20.0 * _PI)
    if kid == LUCY:  # Lucy with R = 2h: alpha_R / 2^d
        if dim == 1:
            return 5.0 / 8.0
        if dim == 2:
            return 5.0 / (4.0 * _PI)
        return 105.0 / (128.0 * _PI)
    if kid == GAUSSIAN:  # truncated at 3h, renormalised
        if dim == 1:
            return 1.0 / (math.sqrt(_PI) * _GMASS1)
        if dim == 2:
            return 1.0 / (_PI * _GMASS2)
        return 1.0 / (_PI * math.sqrt(_PI) * _GMASS3)
    if kid == WENDLAND_C2:  # R = 2h
        if dim == 1:
            return 5.0 / 8.0
        if dim == 2:
            return 7.0 / (4.0 * _PI)
        return 21.0 / (16.0 * _PI)
    if kid == WENDLAND_C4:
        if dim == 1:
            return 3.0 / 4.0
        if dim == 2:
            return 9.0 / (4.0 * _PI)
        return 495.0 / (256.0 * _PI)
    if kid == WENDLAND_C6:
        if dim == 1:
            return 55.0 / 64.0
        if dim == 2:
            return 39.0 / (14.0 * _PI)
        return 1365.0 / (512.0 * _PI)
    if kid == LUCY_PAPER:
        if dim == 1:
            return 5.0 / 4.0
        if dim == 2:
            return 5.0 / _PI
        return 105.0 / (16.0 * _PI)
    if kid == GAUSSIAN_PAPER:
        if dim == 1:
            return 1.0 / math.sqrt(_PI)
        if dim == 2:
            return 1.0 / _PI
        return 1.0 / (_PI * math.sqrt(_PI))
    if kid == CUBIC_LIULIU:
        if dim == 1:
            return 1.0
        if dim == 2:
            return 15.0 / (7.0 * _PI)
        return 3.0 / (2.0 * _PI)
    raise ValueError("unknown kernel id")


# Wendland functions phi(s), s = r/H in [0, 1), and their s-derivatives. 2D/3D and 1D forms.
@njit(cache=True)
def _wendland(order, s, dim, nder):
    t = 1.0 - s
    if dim == 1:
        if order == 2:
            if nder == 0:
                return t * t * t * (1.0 + 3.0 * s)
            if nder == 1:
                return -12.0 * s * t * t
            return -12.0 * t * (1.0 - 3.0 * s)
        if order == 4:
            t3 = t * t * t
            if nder == 0:
                return t3 * t * t * (1.0 + 5.0 * s + 8.0 * s * s)
            if nder == 1:
                return -14.0 * s * t3 * t * (1.0 + 4.0 * s)
            return -14.0 * t3 * (1.0 + 3.0 * s - 24.0 * s * s)
        t5 = t * t * t * t * t
        if nder == 0:
            return t5 * t * t * (1.0 + s * (7.0 + s * (19.0 + 21.0 * s)))
        if nder == 1:
            return -6.0 * s * t5 * t * (3.0 + s * (18.0 + 35.0 * s))
        return -6.0 * t5 * (3.0 + s * (15.0 + s * (-39.0 - 315.0 * s)))
    if order == 2:
        t2 = t * t
        if nder == 0:
            return t2 * t2 * (1.0 + 4.0 * s)
        if nder == 1:
            return -20.0 * s * t2 * t
        return -20.0 * t2 * (1.0 - 4.0 * s)
    if order == 4:
        t4 = t * t * t * t
        if nder == 0:
            return t4 * t * t * (1.0 + 6.0 * s + (35.0 / 3.0) * s * s)
        if nder == 1:
            return -(56.0 / 3.0) * s * t4 * t * (1.0 + 5.0 * s)
        return -(56.0 / 3.0) * t4 * (1.0 + 4.0 * s - 35.0 * s * s)
    t6 = t * t * t * t * t * t
    if nder == 0:
        return t6 * t * t * (1.0 + s * (8.0 + s * (25.0 + 32.0 * s)))
    if nder == 1:
        return -22.0 * s * t6 * t * (1.0 + s * (7.0 + 16.0 * s))
    return -22.0 * t6 * (1.0 + s * (6.0 + s * (-15.0 - 160.0 * s)))


@njit(cache=True)
def _eval(kid, q, dim, nder):
    """theta^(nder)(q) for nder = 0, 1, 2 (zero at and beyond the support)."""
    if kid == CUBIC:
        if q >= 2.0:
            return 0.0
        if q < 1.0:
            if nder == 0:
                return 1.0 - 1.5 * q * q + 0.75 * q * q * q
            if nder == 1:
                return -3.0 * q + 2.25 * q * q
            return -3.0 + 4.5 * q
        u = 2.0 - q
        if nder == 0:
            return 0.25 * u * u * u
        if nder == 1:
            return -0.75 * u * u
        return 1.5 * u
    if kid == QUINTIC:
        if q >= 3.0:
            return 0.0
        a = 3.0 - q
        b = 2.0 - q
        c = 1.0 - q
        if nder == 0:
            v = a * a * a * a * a
            if b > 0.0:
                v -= 6.0 * b * b * b * b * b
            if c > 0.0:
                v += 15.0 * c * c * c * c * c
            return v
        if nder == 1:
            v = -5.0 * a * a * a * a
            if b > 0.0:
                v += 30.0 * b * b * b * b
            if c > 0.0:
                v -= 75.0 * c * c * c * c
            return v
        v = 20.0 * a * a * a
        if b > 0.0:
            v -= 120.0 * b * b * b
        if c > 0.0:
            v += 300.0 * c * c * c
        return v
    if kid == QUADRATIC:
        if q >= 2.0:
            return 0.0
        if nder == 0:
            return 0.1875 * q * q - 0.75 * q + 0.75
        if nder == 1:
            return 0.375 * q - 0.75
        return 0.375
    if kid == QUARTIC:
        if q >= 2.5:
            return 0.0
        a = 2.5 - q
        b = 1.5 - q
        c = 0.5 - q
        if nder == 0:
            v = a * a * a * a
            if b > 0.0:
                v -= 5.0 * b * b * b * b
            if c > 0.0:
                v += 10.0 * c * c * c * c
            return v
        if nder == 1:
            v = -4.0 * a * a * a
            if b > 0.0:
                v += 20.0 * b * b * b
            if c > 0.0:
                v -= 40.0 * c * c * c
            return v
        v = 12.0 * a * a
        if b > 0.0:
            v -= 60.0 * b * b
        if c > 0.0:
            v += 120.0 * c * c
        return v
    if kid == LUCY or kid == LUCY_PAPER:
        if kid == LUCY:
            s = 0.5 * q
            f = 0.5
        else:
            s = q
            f = 1.0
        if s >= 1.0:
            return 0.0
        t = 1.0 - s
        if nder == 0:
            return (1.0 + 3.0 * s) * t * t * t
        if nder == 1:
            return f * (-12.0 * s * t * t)
        return f * f * (-12.0 * t * (1.0 - 3.0 * s))
    if kid == GAUSSIAN or kid == GAUSSIAN_PAPER:
        if kid == GAUSSIAN and q >= 3.0:
            return 0.0
        e = math.exp(-q * q)
        if nder == 0:
            return e
        if nder == 1:
            return -2.0 * q * e
        return (4.0 * q * q - 2.0) * e
    if kid == WENDLAND_C2 or kid == WENDLAND_C4 or kid == WENDLAND_C6:
        s = 0.5 * q
        if s >= 1.0:
            return 0.0
        order = 2 * (kid - WENDLAND_C2 + 1)
        v = _wendland(order, s, dim, nder)
        if nder == 1:
            return 0.5 * v
        if nder == 2:
            return 0.25 * v
        return v
    if kid == CUBIC_LIULIU:
        if q >= 2.0:
            return 0.0
        if q < 1.0:
            if nder == 0:
                return 2.0 / 3.0 - q * q + 0.5 * q * q * q
            if nder == 1:
                return -2.0 * q + 1.5 * q * q
            return -2.0 + 3.0 * q
        u = 2.0 - q
        if nder == 0:
            return u * u * u / 6.0
        if nder == 1:
            return -0.5 * u * u
        return u
    raise ValueError("unknown kernel id")


@njit(cache=True)
def theta(kid, q, dim):
    """Dimensionless kernel shape theta(q), q = r/h >= 0 (dim matters for Wendland only)."""
    return _eval(kid, q, dim, 0)


@njit(cache=True)
def dtheta(kid, q, dim):
    """d theta / dq."""
    return _eval(kid, q, dim, 1)


@njit(cache=True)
def d2theta(kid, q, dim):
    """d^2 theta / dq^2."""
    return _eval(kid, q, dim, 2)


@njit(cache=True)
def w(kid, r, h, dim):
    """Kernel value W(r, h) = alpha_d h^-d theta(r/h)."""
    return alpha(kid, dim) / h**dim * _eval(kid, r / h, dim, 0)


@njit(cache=True)
def dw(kid, r, h, dim):
    """Radial derivative dW/dr = alpha_d h^(-d-1) theta'(r/h); grad_i W_ij = dw * x_ij / r_ij."""
    return alpha(kid, dim) / h ** (dim + 1) * _eval(kid, r / h, dim, 1)


@njit(cache=True)
def d2w(kid, r, h, dim):
    """Second radial derivative d^2W/dr^2 = alpha_d h^(-d-2) theta''(r/h)."""
    return alpha(kid, dim) / h ** (dim + 2) * _eval(kid, r / h, dim, 2)


# ----------------------------------------------------------------------------- registry
@dataclass(frozen=True)
class KernelInfo:
    """Plain-Python description of a kernel (never passed into jitted code; use ``kid``)."""

    kid: int
    name: str
    support: float  # kappa, in units of h (math.inf: no compact support)
    solver_allowed: bool
    knots: tuple[float, ...]  # interior break points of theta, in units of h
    label: str  # human-readable name for tables and plots
    description: str  # one line, with its reference

    @property
    def code(self) -> int:
        """SPHKERN code (LS-DYNA 0-3, sphrun extension 10-14) or sphrun's reference id (>= 100)."""
        return self.kid


KERNELS: dict[int, KernelInfo] = {
    k.kid: k
    for k in (
        KernelInfo(CUBIC, "cubic_spline", 2.0, True, (1.0,), "cubic B-spline M4",
                   "cubic B-spline M4, Monaghan & Lattanzio (1985) scaling; LS-DYNA SPHKERN 0 (default)"),
        KernelInfo(QUINTIC, "quintic", 3.0, True, (1.0, 2.0), "quintic spline M6",
                   "quintic B-spline M6, Morris (1996), support 3h; LS-DYNA SPHKERN 1"),
        KernelInfo(QUADRATIC, "quadratic", 2.0, True, (), "quadratic (JSB)",
                   "quadratic of Johnson, Stryk & Beissel (1996), theta'(0) = -3/4; LS-DYNA SPHKERN 2"),
        KernelInfo(QUARTIC, "quartic", 2.5, True, (0.5, 1.5), "quartic spline M5",
                   "quartic B-spline M5 (Schoenberg), natural support 2.5h; LS-DYNA SPHKERN 3"),
        KernelInfo(LUCY, "lucy", 2.0, True, (), "Lucy (R = 2h)",
                   "Lucy (1977) quartic (1+3s)(1-s)^3 used with R = 2h; sphrun SPHKERN 10"),
        KernelInfo(GAUSSIAN, "gaussian", 3.0, True, (), "Gaussian (cut 3h)",
                   "Gaussian, Gingold & Monaghan (1977), truncated at 3h and renormalised; sphrun SPHKERN 11"),
        KernelInfo(WENDLAND_C2, "wendland_c2", 2.0, True, (), "Wendland C2 (R = 2h)",
                   "Wendland (1995) C2, Dehnen & Aly (2012) Table 1, R = 2h; sphrun SPHKERN 12"),
        KernelInfo(WENDLAND_C4, "wendland_c4", 2.0, True, (), "Wendland C4 (R = 2h)",
                   "Wendland (1995) C4, Dehnen & Aly (2012) Table 1, R = 2h; sphrun SPHKERN 13"),
        KernelInfo(WENDLAND_C6, "wendland_c6", 2.0, True, (), "Wendland C6 (R = 2h)",
                   "Wendland (1995) C6, Dehnen & Aly (2012) Table 1, R = 2h; sphrun SPHKERN 14"),
        KernelInfo(LUCY_PAPER, "lucy_paper", 1.0, False, (), "Lucy (paper, R = h)",
                   "Lucy (1977) as in the seed paper eq. 16 (constants' form), support h; reference only"),
        KernelInfo(GAUSSIAN_PAPER, "gaussian_paper", math.inf, False, (), "Gaussian (paper, untruncated)",
                   "Gaussian as in the seed paper eq. 17, untruncated (no compact support); reference only"),
        KernelInfo(CUBIC_LIULIU, "cubic_liu_liu", 2.0, False, (1.0,), "cubic M4 (paper, Liu-Liu scaling)",
                   "cubic B-spline in the Liu & Liu scaling of the seed paper eq. 18 (same W); reference only"),
    )
}

SOLVER_KERNELS: tuple[int, ...] = tuple(k for k, v in KERNELS.items() if v.solver_allowed)
REFERENCE_KERNELS: tuple[int, ...] = tuple(k for k, v in KERNELS.items() if not v.solver_allowed)

def kernel_id(name_or_code: int | str, allow_reference: bool = False) -> int:
    """Map a YAML kernel name (``"cubic_spline"``, ``"wendland_c4"`` ...) or a SPHKERN code to its id.

    Names are case-insensitive; ``-`` and spaces count as ``_``; an integer-valued string is a code.
    Reference definitions (ids >= 100) are accepted only with ``allow_reference=True``.
    Raises ValueError naming the accepted values.
    """
    kid: int | None = None
    if isinstance(name_or_code, bool):
        kid = None
    elif isinstance(name_or_code, numbers.Integral):
        kid = int(name_or_code)
    elif isinstance(name_or_code, numbers.Real) and float(name_or_code).is_integer():
        kid = int(name_or_code)
    elif isinstance(name_or_code, str):
        key = name_or_code.strip().lower().replace("-", "_").replace(" ", "_")
        try:
            kid = int(key)
        except ValueError:
            kid = ALIASES.get(key)
    if kid is not None and kid in KERNELS and (allow_reference or KERNELS[kid].solver_allowed):
        return kid
    allowed = [k for k in KERNELS if allow_reference or KERNELS[k].solver_allowed]
    names = ", ".join(f"{KERNELS[k].name} ({k})" for k in allowed)
    raise ValueError(f"unknown SPH kernel {name_or_code!r}; expected one of {names}")
