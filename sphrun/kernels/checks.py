r"""Property checks, the delta-property study and the approximation-accuracy study of the kernels.

Everything here measures the jitted functions of :mod:`sphrun.kernels` (the ones the solver's
pair loops call) and returns a measured value with a verdict. The seven properties are those of
the seed paper (Nastasescu & Gavrila 2011, §3, eqs. 12-15):

normalisation
    I_d = S_d alpha_d \int_0^R theta(q) q^(d-1) dq with S_1 = 2, S_2 = 2 pi, S_3 = 4 pi, by
    Gauss-Legendre quadrature (numpy ``leggauss``) split at the kernel's knots (exact for the
    piecewise polynomials; the untruncated Gaussian is integrated to q = 8, tail < e^-64).
    Value max_d |I_d - 1|, ok if < 1e-6.
compact_support
    W and dW/dr sampled at and beyond R (R, the next double above R, and 1000 points up to R + 3)
    must be exactly 0.0. Value: the largest |theta|, |theta'| found there (for the untruncated
    Gaussian, beyond its nominal 3h). ok if the value is exactly 0 and R is finite.
positivity
    min theta(q) on a dense grid of [0, R) plus the knots; ok if >= 0.
monotonic
    max theta'(q) on the same grid (and the largest increase between grid neighbours); ok if <= 0
    (to 1e-12).
evenness
    W(x) - W(-x) and grad W(x) + grad W(-x) for random x in 1D/2D/3D, evaluated as the pair loops do
    (grad_i W_ij = dW/dr x_ij / r_ij). Radial kernels are even by construction; the check guards
    the implementation. ok if the deviation is < 1e-14 (relative).
smoothness
    jumps of theta, theta', theta'' at every knot and at R (one-sided limits by linear
    extrapolation from q -/+ 1e-6, 2e-6), and |theta'(0)| (a non-zero slope at the origin is a cusp
    of W as a function of x). ok if all < 1e-6. The detail also gives the continuity class C^k of
    W (k <= 3; theta''' is estimated by one-sided differences of theta'', tolerance 1e-3, and odd
    derivatives at the origin count as jumps).
delta
    the continuous smoothing error E(h) = max_x |<f>(x) - f(x)|, <f>(x) = \int f(x') W(x - x', h) dx',
    for f(x) = sin(a.x + 0.5) + 0.5 cos(b.x) (a, b fixed vectors; max over 6 fixed points) and
    h = 0.4, 0.2, 0.1, 0.05, 0.025, in 1D, 2D and 3D, with the observed order p from a
    least-squares fit of log E against log h. The convolution is evaluated by quadrature in polar /
    spherical coordinates (Gauss-Legendre in q split at the knots, Gauss-Legendre in cos(polar
    angle), trapezoid in azimuth; the untruncated Gaussian is cut at 6h, e^-36). For any even,
    positive, normalised kernel E = O(h^2). The
    particle (lattice) sum at fixed dx/h is *not* used: it stalls at the kernel's lattice deficit
    (e.g. 8.1e-4 for the cubic at h = 1.2 dx in 3D) and does not converge as h -> 0. ok if E
    decreases monotonically and p >= 1.5.

Lattice neighbour counts (``neighbour_counts``): simple cubic lattice of spacing dx, h = CSLH dx
(LS-DYNA's h0 = CSLH x nearest spacing), neighbours = lattice points with 0 < r < kappa h, points
exactly on r = kappa h reported separately (zero weight), together with the Shepard sum
sum_j V_j W_ij and M_xx = sum_j V_j dW_ij/dx_i (x_j - x_i) (sph-theory.md §2.3).

Approximation accuracy (``accuracy_study``): blocks of n^d particles (spacing dx = 1, V_j = dx^d),
regular or jittered by a uniform random displacement of +-0.2 dx per coordinate (seeded). For a
linear and a quadratic f the study reports the errors of

* ``value``: <f>_i = sum_j V_j f_j W_ij; ``corrected`` = Shepard (zeroth-order) normalisation
  <f>_i / sum_j V_j W_ij;
* ``gradient``: <grad f>_i = sum_j V_j (f_j - f_i) grad_i W_ij (difference form, as used for the
  velocity gradient); ``corrected`` = first-order (Randles-Libersky / Bonet-Lok) correction
  M_i^-1 <grad f>_i, M_i = sum_j V_j grad_i W_ij (x) (x_j - x_i), with the fallback to the
  uncorrected gradient when cond(M_i) > 1e6 or M_i is singular (sph-theory.md §4.1; the number of
  such particles is reported as ``fallbacks``);

for interior particles (whole support inside the block: lattice-index distance to the boundary
>= search window + 1; at most 343 of them, evenly strided) and surface particles (the outermost
layer, faces, edges and corners) separately. Errors are relative to the field's maximum over the
block (max |f| for values, max |grad f| for gradients), as L-infinity (``max_err``) and RMS
(``rms_err``) over the region. The block size is fixed per dimension (large enough for the widest
support in the study), so the normalisations are the same for every kernel and h/dx. The
untruncated Gaussian is cut at 5h in this study (e^-25 of its peak neglected). The Liu-Liu cubic is
left out of the default kernel list (it is the same W as the cubic).

``python -m sphrun.kernels.checks`` prints the tables of ``docs/kernels.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from . import functions as K

NORMALISATION_TOL = 1e-6
SMOOTHNESS_TOL = 1e-6
C3_TOL = 1e-3
GAUSSIAN_PAPER_CUT = 8.0  # q beyond which the untruncated Gaussian is neglected in quadrature (e^-64)
DELTA_H = (0.4, 0.2, 0.1, 0.05, 0.025)
DIMS = (1, 2, 3)
PROPERTY_NAMES = ("normalisation", "compact_support", "positivity", "monotonic", "evenness",
                  "smoothness", "delta")


# ----------------------------------------------------------------------------- helpers
@dataclass
class PropertyResult:
    """A measured value and its verdict; ``detail`` says what was measured (one line)."""

    name: str
    value: float
    ok: bool
    detail: str = ""
    extra: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        v = float(self.value)
        return {"value": v if math.isfinite(v) else None, "ok": bool(self.ok), "detail": self.detail,
                **self.extra}


@njit(cache=True)
def eval_array(kid, q, dim, nder):
    """theta^(nder)(q) for an array of q (nder = 0, 1, 2): the jitted kernel functions, vectorised."""
    out = np.empty(q.shape[0])
    for i in range(q.shape[0]):
        if nder == 0:
            out[i] = K.theta(kid, q[i], dim)
        elif nder == 1:
            out[i] = K.dtheta(kid, q[i], dim)
        else:
            out[i] = K.d2theta(kid, q[i], dim)
    return out


def info(kid: int) -> K.KernelInfo:
    return K.KERNELS[kid]


def effective_support(kid: int, cut: float = GAUSSIAN_PAPER_CUT) -> float:
    """The support radius, or ``cut`` for the untruncated Gaussian."""
    r = info(kid).support
    return r if math.isfinite(r) else cut


def breakpoints(kid: int, cut: float = GAUSSIAN_PAPER_CUT) -> list[float]:
    """0, the knots, R (for the Gaussians also the integers, for accurate quadrature)."""
    r = effective_support(kid, cut)
    pts = {0.0, r, *info(kid).knots}
    if kid in (K.GAUSSIAN, K.GAUSSIAN_PAPER):
        pts.update(float(k) for k in range(1, int(math.ceil(r))))
    return sorted(p for p in pts if p <= r)


def radial_rule(kid: int, n: int = 24, cut: float = GAUSSIAN_PAPER_CUT) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [0, R] split at the knots."""
    x, wt = np.polynomial.legendre.leggauss(n)
    br = breakpoints(kid, cut)
    qs, ws = [], []
    for a, b in zip(br[:-1], br[1:]):
        qs.append(0.5 * (b - a) * x + 0.5 * (a + b))
        ws.append(0.5 * (b - a) * wt)
    return np.concatenate(qs), np.concatenate(ws)


_SPHERE = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}


def normalisation_integral(kid: int, dim: int, n: int = 24) -> float:
    """I_d = integral of W over R^d by split Gauss-Legendre quadrature (should be 1)."""
    q, wq = radial_rule(kid, n)
    th = eval_array(kid, q, dim, 0)
    return float(_SPHERE[dim] * K.alpha(kid, dim) * np.sum(wq * th * q ** (dim - 1)))


def second_moment(kid: int, dim: int, n: int = 24) -> float:
    """sigma^2 / h^2 with sigma^2 = (1/d) int W |x|^2 dx: the kernel's width per coordinate (in h)."""
    q, wq = radial_rule(kid, n)
    th = eval_array(kid, q, dim, 0)
    return float(_SPHERE[dim] * K.alpha(kid, dim) * np.sum(wq * th * q ** (dim + 1)) / dim)


# ----------------------------------------------------------------------------- the seven checks
def check_normalisation(kid: int) -> PropertyResult:
    errs = [abs(normalisation_integral(kid, d) - 1.0) for d in DIMS]
    v = max(errs)
    return PropertyResult("normalisation", v, v < NORMALISATION_TOL,
                          "max |int W - 1| over 1D/2D/3D: " + ", ".join(f"{e:.1e}" for e in errs))


def check_compact_support(kid: int) -> PropertyResult:
    r = info(kid).support
    finite = math.isfinite(r)
    r0 = r if finite else 3.0
    q = np.concatenate(([r0, np.nextafter(r0, np.inf)], np.linspace(r0, r0 + 3.0, 1000)))
    v = 0.0
    nonzero_w = 0
    for d in DIMS:
        v = max(v, float(np.max(np.abs(eval_array(kid, q, d, 0)))),
                float(np.max(np.abs(eval_array(kid, q, d, 1)))))
        for qq in q[:50]:  # through w/dw with h = 0.5 (r/h exact in binary, so q >= R is tested)
            nonzero_w += int(K.w(kid, qq * 0.5, 0.5, d) != 0.0) + int(K.dw(kid, qq * 0.5, 0.5, d) != 0.0)
    ok = finite and v == 0.0 and nonzero_w == 0
    if finite:
        det = f"max |theta|, |theta'| for q >= R = {r:g}: {v:.3g}"
    else:
        det = f"no compact support: theta(q) > 0 for all q; max |theta|, |theta'| for q >= 3: {v:.3g}"
    return PropertyResult("compact_support", v, ok, det)


def _grid(kid: int, n: int = 4001) -> np.ndarray:
    r = effective_support(kid, 6.0)
    g = np.linspace(0.0, r, n)[:-1] if math.isfinite(info(kid).support) else np.linspace(0.0, r, n)
    return np.unique(np.concatenate((g, np.array(info(kid).knots))))


def check_positivity(kid: int) -> PropertyResult:
    q = _grid(kid)
    v = min(float(np.min(eval_array(kid, q, d, 0))) for d in DIMS)
    return PropertyResult("positivity", v, v >= 0.0, f"min theta on [0, R): {v:.3g}")


def check_monotonic(kid: int) -> PropertyResult:
    q = _grid(kid)
    v = -math.inf
    inc = 0.0
    for d in DIMS:
        v = max(v, float(np.max(eval_array(kid, q, d, 1))))
        th = eval_array(kid, q, d, 0)
        inc = max(inc, float(np.max(np.diff(th))))
    ok = v <= 1e-12 and inc <= 1e-12
    return PropertyResult("monotonic", v, ok, f"max theta' on [0, R): {v:.3g}; largest increase {inc:.3g}")


def check_evenness(kid: int, n: int = 200, seed: int = 1) -> PropertyResult:
    rng = np.random.default_rng(seed)
    r = effective_support(kid, 3.0)
    h = 0.37
    worst = 0.0
    for d in DIMS:
        scale = K.alpha(kid, d) / h**d
        for _ in range(n):
            x = rng.normal(size=d)
            x *= rng.uniform(0.0, 1.1 * r * h) / np.linalg.norm(x)
            rr = float(np.linalg.norm(x))
            rm = float(np.linalg.norm(-x))
            wp, wm = K.w(kid, rr, h, d), K.w(kid, rm, h, d)
            gp = K.dw(kid, rr, h, d) * x / rr
            gm = K.dw(kid, rm, h, d) * (-x) / rm
            worst = max(worst, abs(wp - wm) / scale, float(np.max(np.abs(gp + gm))) * h / scale)
    return PropertyResult("evenness", worst, worst < 1e-14,
                          f"max |W(x)-W(-x)|, |grad W(x)+grad W(-x)| (relative): {worst:.3g}; radial by construction")


def _one_sided(kid, q0, dim, nder, side, eps=1e-6):
    """Limit of theta^(nder) at q0 from one side by linear extrapolation from two samples."""
    f1 = K.theta(kid, q0 + side * eps, dim) if nder == 0 else (
        K.dtheta(kid, q0 + side * eps, dim) if nder == 1 else K.d2theta(kid, q0 + side * eps, dim))
    f2 = K.theta(kid, q0 + 2 * side * eps, dim) if nder == 0 else (
        K.dtheta(kid, q0 + 2 * side * eps, dim) if nder == 1 else K.d2theta(kid, q0 + 2 * side * eps, dim))
    return 2.0 * f1 - f2


def _third_one_sided(kid, q0, dim, side, eps=1e-4):
    """theta''' at q0 from one side: derivative of the quadratic through theta'' at q0 + side*(1,2,3)eps."""
    t = np.array([1.0, 2.0, 3.0]) * side * eps
    f = np.array([K.d2theta(kid, q0 + ti, dim) for ti in t])
    c = np.polyfit(t, f, 2)
    return float(c[1])


def smoothness_jumps(kid: int, dim: int) -> list[tuple[float, int, float]]:
    """(location q, derivative order k, |jump of theta^(k)|) at every knot and at R, k = 0, 1, 2."""
    out = []
    r = info(kid).support
    locs = list(info(kid).knots) + ([r] if math.isfinite(r) else [])
    for q0 in locs:
        for k in range(3):
            left = _one_sided(kid, q0, dim, k, -1.0)
            right = 0.0 if q0 == r else _one_sided(kid, q0, dim, k, +1.0)
            out.append((q0, k, abs(left - right)))
    return out


def continuity_class(kid: int, dim: int) -> int:
    """Largest k <= 3 such that W is C^k (jumps at knots, R and odd derivatives at 0 vanish); -1 if discontinuous."""
    r = info(kid).support
    jumps = smoothness_jumps(kid, dim)
    cls = 3
    for k in range(3):
        if any(j >= SMOOTHNESS_TOL for (_, kk, j) in jumps if kk == k):
            cls = min(cls, k - 1)
    if abs(K.dtheta(kid, 0.0, dim)) >= SMOOTHNESS_TOL:
        cls = min(cls, 0)
    if cls == 3:
        locs = list(info(kid).knots) + ([r] if math.isfinite(r) else [])
        for q0 in locs:
            left = _third_one_sided(kid, q0, dim, -1.0)
            right = 0.0 if q0 == r else _third_one_sided(kid, q0, dim, +1.0)
            if abs(left - right) >= C3_TOL:
                cls = 2
        if abs(_third_one_sided(kid, 0.0, dim, +1.0)) >= C3_TOL:
            cls = 2
    return cls


def check_smoothness(kid: int) -> PropertyResult:
    worst = 0.0
    d0 = 0.0
    classes = []
    by_loc: dict[float, list[float]] = {}
    for d in DIMS:
        for q0, k, j in smoothness_jumps(kid, d):
            worst = max(worst, j)
            by_loc.setdefault(q0, [0.0, 0.0, 0.0])
            by_loc[q0][k] = max(by_loc[q0][k], j)
        d0 = max(d0, abs(K.dtheta(kid, 0.0, d)))
        classes.append(continuity_class(kid, d))
    v = max(worst, d0)
    cls = min(classes)
    cname = "discontinuous" if cls < 0 else ("C3 or better" if cls >= 3 else f"C{cls}, not C{cls + 1}")
    slope0 = K.dtheta(kid, 0.0, 1)
    parts = [f"theta'(0) = {slope0:.3g}" if d0 >= SMOOTHNESS_TOL else "theta'(0) = 0"]
    bad = {q0: js for q0, js in by_loc.items() if max(js) >= SMOOTHNESS_TOL}
    if bad:
        for q0, js in sorted(bad.items()):
            parts.append(f"jumps at q = {q0:g}: theta {js[0]:.3g}, theta' {js[1]:.3g}, theta'' {js[2]:.3g}")
    else:
        parts.append(f"theta, theta', theta'' continuous at knots and R (max jump {worst:.1e})")
    parts.append(f"W is {cname}")
    jumps = [{"q": q0, "theta": js[0], "dtheta": js[1], "d2theta": js[2]} for q0, js in sorted(by_loc.items())]
    return PropertyResult("smoothness", v, v < SMOOTHNESS_TOL, "; ".join(parts),
                          {"continuity_class": cls, "dtheta0": float(slope0), "jumps": jumps})


# ----------------------------------------------------------------------------- delta property
_A = np.array([1.0, 0.6, -0.8])
_B = np.array([0.4, -1.1, 0.7])


def _test_f(x: np.ndarray) -> np.ndarray:
    """Smooth test function f(x) = sin(a.x + 0.5) + 0.5 cos(b.x) (x: (..., d))."""
    d = x.shape[-1]
    return np.sin(x @ _A[:d] + 0.5) + 0.5 * np.cos(x @ _B[:d])


def convolution_rule(kid: int, dim: int, n_rad: int = 16, n_mu: int = 16, n_phi: int = 24):
    """Nodes y (dimensionless, in units of h) and weights c with sum c g(y) ~ int W(y) g(y) dy."""
    cut = 6.0  # untruncated Gaussian: e^-36 neglected
    q, wq = radial_rule(kid, n_rad, cut)
    th = eval_array(kid, q, dim, 0) * K.alpha(kid, dim)
    rad_w = wq * th * q ** (dim - 1)
    if dim == 1:
        dirs = np.array([[1.0], [-1.0]])
        dw_ = np.array([1.0, 1.0])
    elif dim == 2:
        ph = 2.0 * math.pi * np.arange(n_phi) / n_phi
        dirs = np.stack((np.cos(ph), np.sin(ph)), axis=1)
        dw_ = np.full(n_phi, 2.0 * math.pi / n_phi)
    else:
        mu, wmu = np.polynomial.legendre.leggauss(n_mu)
        ph = 2.0 * math.pi * np.arange(n_phi) / n_phi
        M, P = np.meshgrid(mu, ph, indexing="ij")
        s = np.sqrt(1.0 - M**2)
        dirs = np.stack((s * np.cos(P), s * np.sin(P), M), axis=-1).reshape(-1, 3)
        dw_ = (wmu[:, None] * np.full(n_phi, 2.0 * math.pi / n_phi)[None, :]).reshape(-1)
    y = (q[:, None, None] * dirs[None, :, :]).reshape(-1, dim)
    c = (rad_w[:, None] * dw_[None, :]).reshape(-1)
    return y, c


@dataclass
class DeltaStudy:
    kernel: int
    dim: int
    h: tuple[float, ...]
    errors: tuple[float, ...]
    order: float

    def to_dict(self) -> dict:
        return {"dim": self.dim, "h": list(self.h), "errors": list(self.errors), "order": self.order}


def delta_study(kid: int, dim: int, hs=DELTA_H) -> DeltaStudy:
    """Continuous smoothing error max_x |<f>(x) - f(x)| for h in ``hs`` and its observed order."""
    y, c = convolution_rule(kid, dim)
    rng = np.random.default_rng(7)
    x0 = rng.uniform(-2.0, 2.0, size=(6, dim))
    errs = []
    for h in hs:
        pts = x0[:, None, :] + h * y[None, :, :]
        conv = _test_f(pts) @ c
        errs.append(float(np.max(np.abs(conv - _test_f(x0)))))
    p = float(np.polyfit(np.log(hs), np.log(errs), 1)[0])
    return DeltaStudy(kid, dim, tuple(hs), tuple(errs), p)


def check_delta(kid: int) -> PropertyResult:
    studies = [delta_study(kid, d) for d in DIMS]
    order = min(s.order for s in studies)
    mono = all(all(b < a for a, b in zip(s.errors[:-1], s.errors[1:])) for s in studies)
    ok = mono and order >= 1.5
    det = ("continuous smoothing error ||<f> - f|| ~ h^p as h -> 0, p (1D/2D/3D) = "
           + ", ".join(f"{s.order:.2f}" for s in studies)
           + f"; E(h={studies[2].h[-1]:g}, 3D) = {studies[2].errors[-1]:.2e}")
    return PropertyResult("delta", order, ok, det, {"studies": [s.to_dict() for s in studies]})


def check_properties(kid: int) -> dict[str, PropertyResult]:
    """All seven property checks of one kernel, keyed by property name."""
    return {
        "normalisation": check_normalisation(kid),
        "compact_support": check_compact_support(kid),
        "positivity": check_positivity(kid),
        "monotonic": check_monotonic(kid),
        "evenness": check_evenness(kid),
        "smoothness": check_smoothness(kid),
        "delta": check_delta(kid),
    }


# ----------------------------------------------------------------------------- lattice sums
@njit(cache=True)
def _lattice_sums(kid, dim, h, rcut, m):
    """Neighbour count (0 < r < rcut), count with |r - rcut| < 1e-9, Shepard sum and M_xx on a unit cubic lattice."""
    count = 0
    on = 0
    shep = 0.0
    mxx = 0.0
    m1 = m if dim >= 2 else 0
    m2 = m if dim >= 3 else 0
    for i in range(-m, m + 1):
        for j in range(-m1, m1 + 1):
            for k in range(-m2, m2 + 1):
                r = math.sqrt(float(i * i + j * j + k * k))
                if r == 0.0:
                    shep += K.w(kid, 0.0, h, dim)
                    continue
                if abs(r - rcut) < 1e-9:
                    on += 1
                elif r < rcut:
                    count += 1
                if r < rcut:
                    shep += K.w(kid, r, h, dim)
                    # x_ij = x_i - x_j = -(i, j, k); dW/dx_i = dw * x_ij / r; (x_j - x_i)_x = i
                    mxx += K.dw(kid, r, h, dim) * (-i) / r * i
    return count, on, shep, mxx


@dataclass
class LatticeSums:
    dim: int
    h_over_dx: float
    neighbours: int | None  # lattice points with 0 < r < R (None: no compact support)
    on_support: int  # points exactly at r = R (zero weight)
    shepard: float
    mxx: float

    def to_dict(self) -> dict:
        return {"dim": self.dim, "h_over_dx": self.h_over_dx, "neighbours": self.neighbours,
                "on_support": self.on_support, "shepard": self.shepard, "mxx": self.mxx}


def lattice_sums(kid: int, dim: int, h_over_dx: float = 1.2) -> LatticeSums:
    """Neighbours, Shepard sum and M_xx of an interior particle of a cubic lattice of unit spacing."""
    finite = math.isfinite(info(kid).support)
    rcut = K.support(kid) * h_over_dx if finite else 6.0 * h_over_dx
    m = int(math.ceil(rcut)) + 1
    n, on, s, mxx = _lattice_sums(kid, dim, float(h_over_dx), float(rcut), m)
    return LatticeSums(dim, h_over_dx, int(n) if finite else None, int(on) if finite else 0, float(s), float(mxx))


def neighbour_counts(kid: int, cslh: float = 1.2) -> dict[int, LatticeSums]:
    """Lattice sums at h = CSLH x spacing in 1D, 2D, 3D."""
    return {d: lattice_sums(kid, d, cslh) for d in DIMS}


# ----------------------------------------------------------------------------- accuracy study
STUDY_H = (1.0, 1.2, 1.3, 1.5, 2.0)
JITTER = 0.2
COND_MAX = 1e6  # first-order correction falls back to the plain gradient beyond this cond(M)
GAUSSIAN_PAPER_STUDY_CUT = 5.0  # e^-25 ~ 1e-11 of the peak neglected
_LIN = np.array([0.8, -0.5, 0.3])
_QUAD = np.array([[1.0, 0.3, -0.2], [0.3, -0.6, 0.25], [-0.2, 0.25, 0.5]])


@njit(cache=True)
def _particle_sums(kid, dim, pos, n, eval_ids, h, vol, rcut, window, f):
    """Per evaluation particle: sum V W, sum V f W, sum V (f_j - f_i) grad_i W, M = sum V grad_i W (x) (x_j - x_i).

    pos: (n^dim, 3) positions (unused coordinates 0), particle (i0, i1, i2) at i0 + n (i1 + n i2).
    f: (n^dim, nf) field values. Neighbours are searched in the lattice-index window +- window.
    """
    m = eval_ids.shape[0]
    nf = f.shape[1]
    s0 = np.zeros(m)
    sf = np.zeros((m, nf))
    g = np.zeros((m, nf, 3))
    mm = np.zeros((m, 3, 3))
    n1 = n if dim >= 2 else 1
    for e in range(m):
        i = eval_ids[e]
        a0 = i % n
        a1 = (i // n) % n1
        a2 = i // (n * n1) if dim >= 3 else 0
        lo0, hi0 = max(0, a0 - window), min(n - 1, a0 + window)
        lo1, hi1 = (max(0, a1 - window), min(n - 1, a1 + window)) if dim >= 2 else (0, 0)
        lo2, hi2 = (max(0, a2 - window), min(n - 1, a2 + window)) if dim >= 3 else (0, 0)
        for b2 in range(lo2, hi2 + 1):
            for b1 in range(lo1, hi1 + 1):
                for b0 in range(lo0, hi0 + 1):
                    j = b0 + n * (b1 + n1 * b2)
                    dx0 = pos[i, 0] - pos[j, 0]
                    dx1 = pos[i, 1] - pos[j, 1]
                    dx2 = pos[i, 2] - pos[j, 2]
                    r = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2)
                    if r >= rcut:
                        continue
                    wij = K.w(kid, r, h, dim)
                    s0[e] += vol * wij
                    for c in range(nf):
                        sf[e, c] += vol * f[j, c] * wij
                    if r > 0.0:
                        dwr = K.dw(kid, r, h, dim) / r
                        gx = (dwr * dx0, dwr * dx1, dwr * dx2)  # grad_i W_ij
                        xji = (-dx0, -dx1, -dx2)
                        for a in range(3):
                            for c in range(nf):
                                g[e, c, a] += vol * (f[j, c] - f[i, c]) * gx[a]
                            for b in range(3):
                                mm[e, a, b] += vol * gx[a] * xji[b]
    return s0, sf, g, mm


def _block(dim: int, n: int, jitter: float, seed: int):
    idx = np.indices((n,) * dim).reshape(dim, -1)[::-1].T  # column k = lattice index along x_k (x fastest)
    pos = np.zeros((idx.shape[0], 3))
    pos[:, :dim] = idx
    if jitter > 0.0:
        rng = np.random.default_rng(seed)
        pos[:, :dim] += rng.uniform(-jitter, jitter, size=(idx.shape[0], dim))
    return idx, pos


def _fields(pos: np.ndarray, dim: int, n: int):
    """Linear and quadratic f, and their exact gradients, on the block (coordinates about its centre)."""
    L = 0.5 * (n - 1)
    y = pos[:, :dim] - L
    a = _LIN[:dim] / L
    C = _QUAD[:dim, :dim] / L**2
    flin = 1.0 + y @ a
    fquad = flin + 0.5 * np.einsum("ia,ab,ib->i", y, C, y)
    glin = np.broadcast_to(a, y.shape)
    gquad = a + y @ C.T
    return np.stack((flin, fquad), axis=1), np.stack((glin, gquad), axis=1)


def study_block_size(dim: int, kids, hs=STUDY_H) -> int:
    rmax = max(_study_cut(k) * h for k in kids for h in hs)
    return 2 * (int(math.ceil(rmax + 2 * JITTER)) + 1) + 3


def _study_cut(kid: int) -> float:
    return effective_support(kid, GAUSSIAN_PAPER_STUDY_CUT)


STUDY_KERNELS = tuple(k for k in K.KERNELS if k != K.CUBIC_LIULIU)  # Liu-Liu cubic is the same W


def accuracy_study(kids=STUDY_KERNELS, dims=DIMS, hs=STUDY_H, lattices=("regular", "jittered"),
                   seed: int = 3, max_interior: int = 343, block: dict[int, int] | None = None) -> list[dict]:
    """Errors of <f> and <grad f> (linear and quadratic f) versus h/dx; one record per combination.

    Record keys: kernel (name), code, dim, lattice, h_over_dx, function ('linear'|'quadratic'),
    quantity ('value'|'gradient'), corrected (bool), region ('interior'|'surface'), max_err, rms_err,
    n_eval, fallbacks (particles where the first-order correction fell back, gradient only).
    """
    recs: list[dict] = []
    for dim in dims:
        n = block[dim] if block and dim in block else study_block_size(dim, kids, hs)
        for lattice in lattices:
            idx, pos = _block(dim, n, JITTER if lattice == "jittered" else 0.0, seed + dim)
            f, gexact = _fields(pos, dim, n)
            fscale = np.max(np.abs(f), axis=0)
            gscale = np.max(np.linalg.norm(gexact, axis=2), axis=0)
            dist = np.min(np.minimum(idx, n - 1 - idx), axis=1)
            surface = np.nonzero(dist == 0)[0]
            for kid in kids:
                for h in hs:
                    rcut = _study_cut(kid) * h
                    window = int(math.ceil(rcut + 2 * JITTER))
                    interior = np.nonzero(dist >= window + 1)[0]
                    if interior.size > max_interior:
                        interior = interior[np.linspace(0, interior.size - 1, max_interior).round().astype(int)]
                    for region, ids in (("interior", interior), ("surface", surface)):
                        if ids.size == 0:
                            continue
                        s0, sf, g, mm = _particle_sums(kid, dim, pos, n, ids.astype(np.int64), float(h),
                                                       1.0, float(rcut), window, f)
                        recs.extend(_errors(kid, dim, lattice, h, region, ids, s0, sf, g, mm, f, gexact,
                                            fscale, gscale))
    return recs


def _errors(kid, dim, lattice, h, region, ids, s0, sf, g, mm, f, gexact, fscale, gscale) -> list[dict]:
    out = []
    g = g[:, :, :dim]
    mm = mm[:, :dim, :dim]
    with np.errstate(all="ignore"):
        cond = np.linalg.cond(mm)
    good = np.isfinite(cond) & (cond < COND_MAX)
    minv = np.zeros_like(mm)
    minv[good] = np.linalg.inv(mm[good])
    minv[~good] = np.eye(dim)
    base = {"kernel": info(kid).name, "code": kid, "dim": dim, "lattice": lattice, "h_over_dx": float(h),
            "region": region, "n_eval": int(ids.size)}
    for c, fname in enumerate(("linear", "quadratic")):
        fv = f[ids, c]
        for corrected, approx in ((False, sf[:, c]), (True, np.divide(sf[:, c], s0, out=np.zeros_like(s0),
                                                                       where=s0 > 0))):
            e = np.abs(approx - fv) / fscale[c]
            out.append({**base, "function": fname, "quantity": "value", "corrected": corrected,
                        "max_err": float(e.max()), "rms_err": float(np.sqrt(np.mean(e**2))), "fallbacks": 0})
        ge = gexact[ids, c, :]
        for corrected in (False, True):
            approx = np.einsum("iab,ib->ia", minv, g[:, c, :]) if corrected else g[:, c, :]
            e = np.linalg.norm(approx - ge, axis=1) / gscale[c]
            out.append({**base, "function": fname, "quantity": "gradient", "corrected": corrected,
                        "max_err": float(e.max()), "rms_err": float(np.sqrt(np.mean(e**2))),
                        "fallbacks": int(np.count_nonzero(~good)) if corrected else 0})
    return out


def select(recs: list[dict], **kw) -> list[dict]:
    """Records matching every key=value given."""
    return [r for r in recs if all(r[k] == v for k, v in kw.items())]


# ----------------------------------------------------------------------------- the kernel table
def kernel_report(kid: int, cslh: float = 1.2) -> dict:
    """One kernel's JSON object: name, code, support, alpha (1D, 2D, 3D), properties, neighbours."""
    inf_ = info(kid)
    props = check_properties(kid)
    nb = neighbour_counts(kid, cslh)
    return {
        "name": inf_.name,
        "label": inf_.label,
        "code": kid,
        "solver_allowed": inf_.solver_allowed,
        "support": inf_.support if math.isfinite(inf_.support) else None,
        "alpha": [float(K.alpha(kid, d)) for d in DIMS],
        "description": inf_.description,
        "sigma_over_h": [math.sqrt(second_moment(kid, d)) for d in DIMS],
        "properties": {k: v.to_dict() for k, v in props.items()},
        "neighbours": {"cslh": cslh, **{f"{d}d": nb[d].neighbours for d in DIMS},
                       "on_support_3d": nb[3].on_support, "shepard_3d": nb[3].shepard, "mxx_3d": nb[3].mxx},
    }


def kernel_table(kids=None, cslh: float = 1.2) -> list[dict]:
    """The report of every registered kernel (solver kernels first, then the reference definitions)."""
    kids = list(K.KERNELS) if kids is None else list(kids)
    return [kernel_report(k, cslh) for k in kids]


# ----------------------------------------------------------------------------- markdown (docs/kernels.md)
_ACC_COLUMNS = (
    ("regular", "interior", "linear", "value", False, "reg. int. <f> lin"),
    ("regular", "interior", "linear", "gradient", False, "reg. int. <∇f> lin"),
    ("regular", "surface", "linear", "value", False, "reg. surf. <f> lin"),
    ("regular", "surface", "linear", "gradient", False, "reg. surf. <∇f> lin"),
    ("regular", "surface", "quadratic", "gradient", True, "reg. surf. <∇f> quad corr."),
    ("jittered", "interior", "linear", "gradient", False, "jit. int. <∇f> lin"),
    ("jittered", "interior", "quadratic", "gradient", True, "jit. int. <∇f> quad corr."),
    ("jittered", "surface", "quadratic", "gradient", True, "jit. surf. <∇f> quad corr."),
)


def markdown_report(records: list[dict] | None = None, h_over_dx: float = 1.2) -> str:
    """The property table, neighbour counts and accuracy summary as markdown (for docs/kernels.md)."""
    table = kernel_table()
    out = ["| kernel | code | R/h | α_1D | α_2D | α_3D | σ/h (3D) | " + " | ".join(PROPERTY_NAMES) + " |",
           "|---|---|---|---|---|---|---|" + "---|" * len(PROPERTY_NAMES)]
    for k in table:
        cells = [k["name"], str(k["code"]), "∞" if k["support"] is None else f"{k['support']:g}",
                 *(f"{a:.6g}" for a in k["alpha"]), f"{k['sigma_over_h'][2]:.4f}"]
        for name in PROPERTY_NAMES:
            p = k["properties"][name]
            v = p["value"]
            txt = (f"{v:.2f}" if name == "delta" else ("0" if v == 0 else f"{v:.2g}")) if v is not None else "–"
            cells.append(f"{txt} {'ok' if p['ok'] else '**FAIL**'}")
        out.append("| " + " | ".join(cells) + " |")
    out += ["", "| kernel | 1D | 2D | 3D | on r = R (3D) | Σ V W (3D) | M_xx (3D) |", "|---|---|---|---|---|---|---|"]
    for k in table:
        nb = k["neighbours"]
        c = ["all" if nb[f"{d}d"] is None else str(nb[f"{d}d"]) for d in DIMS]
        out.append(f"| {k['name']} | " + " | ".join(c) + f" | {nb['on_support_3d']} | {nb['shepard_3d']:.5f} | "
                   f"{nb['mxx_3d']:.5f} |")
    if records is None:
        records = accuracy_study()
    for dim in sorted({r["dim"] for r in records}, reverse=True):
        out += ["", f"{dim}D, h/dx = {h_over_dx:g} (max relative error):", "",
                "| kernel | " + " | ".join(c[-1] for c in _ACC_COLUMNS) + " |",
                "|---|" + "---|" * len(_ACC_COLUMNS)]
        names = []
        for r in records:
            if r["kernel"] not in names:
                names.append(r["kernel"])
        for name in names:
            cells = []
            for lattice, region, fname, quantity, corrected, _ in _ACC_COLUMNS:
                sel = select(records, kernel=name, dim=dim, lattice=lattice, region=region, function=fname,
                             quantity=quantity, corrected=corrected, h_over_dx=h_over_dx)
                cells.append(f"{sel[0]['max_err']:.2g}" if sel else "–")
            out.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(out)


if __name__ == "__main__":  # python -m sphrun.kernels.checks
    print(markdown_report())
