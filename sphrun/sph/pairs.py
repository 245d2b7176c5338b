"""The solver's SPH pair passes: each pair once, both sides updated (half lists, slab colouring).

Same equations as :mod:`sphrun.sph.rates` (its module docstring is the reference for every term;
those gather loops, which visit each pair twice, stay as the independent twin the tests compare
with), organised for speed:

* **Half lists.** :func:`sphrun.sph.neighbours.search` with ``slab`` keeps pair (i, j) once, in the
  row of the particle whose slab (below) comes first (the lower index within one slab). Each pair's
  distance, kernel gradients, viscosity and artificial stress are computed once and added to both
  particles with the exact antisymmetric (momentum) or the mirrored (velocity gradient,
  renormalisation) form, which halves the arithmetic and the memory traffic of the gather form.
  Symmetry ghosts appear only as j of a real i and only i is updated (their own rows do not exist).
* **Slab colouring, no races, no atomics.** At every list build the real particles are binned into
  slabs along the longest axis of the body, one search cell thick (≥ the largest pair distance), so
  a pair joins the same or the next slab. Pass A processes the even slabs in parallel (slab s writes
  only to slabs s and s + 1), pass B the odd ones. The order of the additions to every particle is
  fixed by the lists, so results do not depend on the number of threads.
* **One packed table per pass.** :func:`pack` writes, per particle (real and ghost), the
  coordinates, velocity, σ/ρ² (σ/ρ for the fluid forms), mass (0 = not interacting), 1/ρ, h, 1/h,
  α_d/h⁴, α_d, c and the spacing into one row of a (n, NCOL) array, so a neighbour costs two cache
  lines instead of a dozen scattered loads, and no kernel constant or power is recomputed per pair.
* **Kernel.** dθ/dq of the cubic B-spline in a branch-free form (3 max(1 − q, 0)² − ¾ max(2 − q, 0)²,
  the same polynomial as :func:`sphrun.kernels.dtheta`); the other kernels through
  :func:`sphrun.kernels.dtheta`.

Artificial stress (Monaghan 2000; Gray, Monaghan & Swift 2001; sph-theory §8.2), ``SPHRUN_CONTROL_SPH``
ASEPS = ε > 0, ASN = n: per particle, in the principal frame of σ_i (tension positive),
R'_aa = −ε σ'_aa/ρ_i² where σ'_aa > 0 and 0 otherwise, R_i = Q R' Qᵀ; the momentum equation gets
the central pair term Σ_j m_j f_ijⁿ (R_i + R_j) ḡ_ij x_ij with f_ij = W(r_ij, h̄)/W(Δp̄, h̄)
= θ(r/h̄)/θ(Δp̄/h̄) (h̄, Δp̄ pair means of h and the particle spacing; the constants cancel), so it is
antisymmetric (momentum exact) for every FORM and acts only where the material is in tension. Its
work on each pair, m_i m_j fⁿ ḡ [(R_i + R_j) x_ij]·v_ij, is taken from the internal energy of the two
particles, half each (returned with the viscous heating), so the total energy stays balanced.

XSPH (Monaghan 1989), ``SPHRUN_CONTROL_SPH`` XSPH = ε > 0: particles are moved with
v̂_i = v_i + ε Σ_j (m_j/ρ̄_ij) (v_j − v_i) W̄_ij (W̄ the mean of the two kernels' values), computed
by :func:`xsph` at the positions of the drift; momentum and the energies use v itself.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..kernels import CUBIC, alpha, dtheta, support, theta
from .rates import guarded_inverse

# columns of the packed particle table
CX, CV, CS = 0, 3, 6  # x (3), v (3), S (6: 00 11 22 01 02 12)
CM, CRI, CH, CHI, CGF, CAK, CC, CDP, CK, CRHO, CKAP = 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22
CR = 23  # artificial stress R (6), present when ``ncol`` = NCOL_AS
NCOL = 23
NCOL_AS = 29


@njit(cache=True, inline="never")
def _dth_other(kid, q):
    return dtheta(kid, q, 3)


@njit(cache=True, inline="always")
def _dth(kid, q):
    """dθ/dq of kernel ``kid`` in 3D (0 beyond the support); the other kernels out of line."""
    if kid == CUBIC:
        u = max(2.0 - q, 0.0)
        w = max(1.0 - q, 0.0)
        return 3.0 * w * w - 0.75 * u * u
    return _dth_other(kid, q)


@njit(cache=True, inline="always")
def _outside(P, i, j, r2, symmetric):
    """True when the pair's kernels vanish at r² (beyond max κ_i h_i, κ_j h_j, or max κ · h̄): a cheap
    reject of the skin's extra list entries before the square root (no result changes)."""
    if symmetric:
        rc = max(P[i, CKAP], P[j, CKAP]) * 0.5 * (P[i, CH] + P[j, CH])
    else:
        rc = max(P[i, CKAP] * P[i, CH], P[j, CKAP] * P[j, CH])
    return r2 >= rc * rc


@njit(cache=True, inline="always")
def _gpair(P, i, j, r, symmetric):
    """(g_i, g_j) = W′/r of the two sides (split form) or the pair kernel at h̄ (symmetric form)."""
    ki = int(P[i, CK])
    kj = int(P[j, CK])
    ir = 1.0 / r
    if symmetric:
        ib = 2.0 / (P[i, CH] + P[j, CH])
        ib2 = ib * ib
        f = ib2 * ib2 * ir
        if ki == kj:
            g = P[i, CAK] * _dth(ki, r * ib) * f
        else:
            g = 0.5 * (P[i, CAK] * _dth(ki, r * ib) + P[j, CAK] * _dth(kj, r * ib)) * f
        return g, g
    return P[i, CGF] * _dth(ki, r * P[i, CHI]) * ir, P[j, CGF] * _dth(kj, r * P[j, CHI]) * ir


@njit(cache=True, inline="always")
def _add_outer(L, r, e0, e1, e2, ex, ey, ez):
    """L[r] += e ⊗ x (one side's velocity-gradient term)."""
    L[r, 0, 0] += e0 * ex
    L[r, 0, 1] += e0 * ey
    L[r, 0, 2] += e0 * ez
    L[r, 1, 0] += e1 * ex
    L[r, 1, 1] += e1 * ey
    L[r, 1, 2] += e1 * ez
    L[r, 2, 0] += e2 * ex
    L[r, 2, 1] += e2 * ey
    L[r, 2, 2] += e2 * ez


@njit(cache=True, inline="always")
def _add_row(L, r, l00, l01, l02, l10, l11, l12, l20, l21, l22):
    """L[r] += the row sums a pass kept in registers."""
    L[r, 0, 0] += l00
    L[r, 0, 1] += l01
    L[r, 0, 2] += l02
    L[r, 1, 0] += l10
    L[r, 1, 1] += l11
    L[r, 1, 2] += l12
    L[r, 2, 0] += l20
    L[r, 2, 1] += l21
    L[r, 2, 2] += l22


@njit(cache=True, parallel=True)
def pack(n, x, v, m, rho, h, kid, s, p, c, inter, spacing, fluid, R, P):
    """Fill the packed table P (n rows) of one pass; R (n, 6) or an empty array."""
    has_r = P.shape[1] > NCOL
    for i in prange(n):
        ri = 1.0 / rho[i]
        f = ri if fluid else ri * ri
        hi = 1.0 / h[i]
        ak = alpha(kid[i], 3)
        P[i, 0] = x[i, 0]
        P[i, 1] = x[i, 1]
        P[i, 2] = x[i, 2]
        P[i, 3] = v[i, 0]
        P[i, 4] = v[i, 1]
        P[i, 5] = v[i, 2]
        P[i, 6] = (s[i, 0, 0] - p[i]) * f
        P[i, 7] = (s[i, 1, 1] - p[i]) * f
        P[i, 8] = (s[i, 2, 2] - p[i]) * f
        P[i, 9] = s[i, 0, 1] * f
        P[i, 10] = s[i, 0, 2] * f
        P[i, 11] = s[i, 1, 2] * f
        P[i, CM] = m[i] if inter[i] else 0.0
        P[i, CRI] = ri
        P[i, CH] = h[i]
        P[i, CHI] = hi
        P[i, CGF] = ak * hi * hi * hi * hi
        P[i, CAK] = ak
        P[i, CC] = c[i]
        P[i, CDP] = spacing[i]
        P[i, CK] = kid[i]
        P[i, CRHO] = rho[i]
        P[i, CKAP] = support(kid[i])
        if has_r:
            for a in range(6):
                P[i, CR + a] = R[i, a]


@njit(cache=True)
def _jacobi_eig3(a00, a11, a22, a01, a02, a12):
    """Eigenvalues (3) and eigenvectors (columns of Q) of a symmetric 3x3 matrix (cyclic Jacobi)."""
    A = np.empty((3, 3))
    A[0, 0] = a00
    A[1, 1] = a11
    A[2, 2] = a22
    A[0, 1] = A[1, 0] = a01
    A[0, 2] = A[2, 0] = a02
    A[1, 2] = A[2, 1] = a12
    Q = np.eye(3)
    scale = abs(a00) + abs(a11) + abs(a22) + abs(a01) + abs(a02) + abs(a12)
    for _ in range(50):
        off = abs(A[0, 1]) + abs(A[0, 2]) + abs(A[1, 2])
        if off <= 1e-15 * scale or off == 0.0:
            break
        for pq in range(3):
            pp = 0 if pq < 2 else 1
            qq = 1 if pq == 0 else 2
            apq = A[pp, qq]
            if apq == 0.0:
                continue
            tau = (A[qq, qq] - A[pp, pp]) / (2.0 * apq)
            t = (1.0 if tau >= 0.0 else -1.0) / (abs(tau) + np.sqrt(1.0 + tau * tau))
            cs = 1.0 / np.sqrt(1.0 + t * t)
            sn = t * cs
            for k in range(3):  # A <- A J
                akp = A[k, pp]
                akq = A[k, qq]
                A[k, pp] = cs * akp - sn * akq
                A[k, qq] = sn * akp + cs * akq
            for k in range(3):  # A <- Jᵀ A
                apk = A[pp, k]
                aqk = A[qq, k]
                A[pp, k] = cs * apk - sn * aqk
                A[qq, k] = sn * apk + cs * aqk
            for k in range(3):
                qkp = Q[k, pp]
                qkq = Q[k, qq]
                Q[k, pp] = cs * qkp - sn * qkq
                Q[k, qq] = sn * qkp + cs * qkq
    return np.array([A[0, 0], A[1, 1], A[2, 2]]), Q


@njit(cache=True, parallel=True)
def artificial_stress(n, s, p, rho, eps, R):
    """R[i] (00 11 22 01 02 12) = Q diag(−ε max(σ'_a, 0)/ρ²) Qᵀ, σ = s − p I (tension positive)."""
    for i in prange(n):
        lam, Q = _jacobi_eig3(s[i, 0, 0] - p[i], s[i, 1, 1] - p[i], s[i, 2, 2] - p[i], s[i, 0, 1], s[i, 0, 2],
                              s[i, 1, 2])
        f = -eps / (rho[i] * rho[i])
        d0 = f * max(lam[0], 0.0)
        d1 = f * max(lam[1], 0.0)
        d2 = f * max(lam[2], 0.0)
        R[i, 0] = d0 * Q[0, 0] * Q[0, 0] + d1 * Q[0, 1] * Q[0, 1] + d2 * Q[0, 2] * Q[0, 2]
        R[i, 1] = d0 * Q[1, 0] * Q[1, 0] + d1 * Q[1, 1] * Q[1, 1] + d2 * Q[1, 2] * Q[1, 2]
        R[i, 2] = d0 * Q[2, 0] * Q[2, 0] + d1 * Q[2, 1] * Q[2, 1] + d2 * Q[2, 2] * Q[2, 2]
        R[i, 3] = d0 * Q[0, 0] * Q[1, 0] + d1 * Q[0, 1] * Q[1, 1] + d2 * Q[0, 2] * Q[1, 2]
        R[i, 4] = d0 * Q[0, 0] * Q[2, 0] + d1 * Q[0, 1] * Q[2, 1] + d2 * Q[0, 2] * Q[2, 2]
        R[i, 5] = d0 * Q[1, 0] * Q[2, 0] + d1 * Q[1, 1] * Q[2, 1] + d2 * Q[1, 2] * Q[2, 2]


@njit(cache=True, inline="always")
def _theta_mean(P, i, j, q_i, q_j):
    """½(θ_i(q_i) + θ_j(q_j)) (one θ when both particles use the same kernel and q)."""
    ki = int(P[i, CK])
    kj = int(P[j, CK])
    if ki == kj and q_i == q_j:
        return theta(ki, q_i, 3)
    return 0.5 * (theta(ki, q_i, 3) + theta(kj, q_j, 3))


@njit(cache=True, parallel=True)
def forces(n_real, P, order, sstart, off, nb, av_alpha, av_beta, symmetric, fluid, renormalise, B, as_n, acc,
           heat):
    """Accelerations and viscous heating rates (per unit mass) of the real particles."""
    has_r = P.shape[1] > NCOL
    for i in prange(n_real):
        acc[i, 0] = 0.0
        acc[i, 1] = 0.0
        acc[i, 2] = 0.0
        heat[i] = 0.0
    nsl = len(sstart) - 1
    for ph in range(2):
        for sk in prange((nsl - ph + 1) // 2):
            sl = 2 * sk + ph
            for a in range(sstart[sl], sstart[sl + 1]):
                i = order[a]
                mi = P[i, CM]
                if mi == 0.0:
                    continue
                ai0 = 0.0  # row i's own sums stay in registers (j != i always)
                ai1 = 0.0
                ai2 = 0.0
                qi = 0.0
                for k in range(off[i], off[i + 1]):
                    j = nb[k]
                    mj = P[j, CM]
                    if mj == 0.0:
                        continue
                    dx = P[i, 0] - P[j, 0]
                    dy = P[i, 1] - P[j, 1]
                    dz = P[i, 2] - P[j, 2]
                    r2 = dx * dx + dy * dy + dz * dz
                    if r2 == 0.0 or _outside(P, i, j, r2, symmetric):
                        continue
                    r = np.sqrt(r2)
                    gi, gj = _gpair(P, i, j, r, symmetric)
                    if gi == 0.0 and gj == 0.0:
                        continue
                    # fluid forms: P holds σ/ρ and the pair weight is 1/(ρ_i ρ_j); else σ/ρ² (cf = 1)
                    fi = P[j, CRI] if fluid else 1.0
                    fj = P[i, CRI] if fluid else 1.0
                    vx = P[i, 3] - P[j, 3]
                    vy = P[i, 4] - P[j, 4]
                    vz = P[i, 5] - P[j, 5]
                    vr = min(vx * dx + vy * dy + vz * dz, 0.0)  # viscosity only for approaching pairs
                    gb = 0.5 * (gi + gj)
                    hb = 0.5 * (P[i, CH] + P[j, CH])
                    mu = hb * vr / (r2 + 0.01 * hb * hb)
                    pg = (-av_alpha * 0.5 * (P[i, CC] + P[j, CC]) * mu + av_beta * mu * mu) / (
                        0.5 * (P[i, CRHO] + P[j, CRHO])) * gb
                    qh = 0.5 * pg * vr
                    qi += mj * qh
                    if j < n_real:
                        heat[j] += mi * qh
                    a0 = -pg * dx
                    a1 = -pg * dy
                    a2 = -pg * dz
                    if renormalise:
                        ei0 = gi * fi * (B[i, 0, 0] * dx + B[i, 0, 1] * dy + B[i, 0, 2] * dz)
                        ei1 = gi * fi * (B[i, 1, 0] * dx + B[i, 1, 1] * dy + B[i, 1, 2] * dz)
                        ei2 = gi * fi * (B[i, 2, 0] * dx + B[i, 2, 1] * dy + B[i, 2, 2] * dz)
                        ej0 = gj * fj * (B[j, 0, 0] * dx + B[j, 0, 1] * dy + B[j, 0, 2] * dz)
                        ej1 = gj * fj * (B[j, 1, 0] * dx + B[j, 1, 1] * dy + B[j, 1, 2] * dz)
                        ej2 = gj * fj * (B[j, 2, 0] * dx + B[j, 2, 1] * dy + B[j, 2, 2] * dz)
                        a0 += (P[i, 6] * ei0 + P[i, 9] * ei1 + P[i, 10] * ei2
                               + P[j, 6] * ej0 + P[j, 9] * ej1 + P[j, 10] * ej2)
                        a1 += (P[i, 9] * ei0 + P[i, 7] * ei1 + P[i, 11] * ei2
                               + P[j, 9] * ej0 + P[j, 7] * ej1 + P[j, 11] * ej2)
                        a2 += (P[i, 10] * ei0 + P[i, 11] * ei1 + P[i, 8] * ei2
                               + P[j, 10] * ej0 + P[j, 11] * ej1 + P[j, 8] * ej2)
                    else:
                        wi = gi * fi
                        wj = gj * fj
                        t00 = P[i, 6] * wi + P[j, 6] * wj
                        t11 = P[i, 7] * wi + P[j, 7] * wj
                        t22 = P[i, 8] * wi + P[j, 8] * wj
                        t01 = P[i, 9] * wi + P[j, 9] * wj
                        t02 = P[i, 10] * wi + P[j, 10] * wj
                        t12 = P[i, 11] * wi + P[j, 11] * wj
                        a0 += t00 * dx + t01 * dy + t02 * dz
                        a1 += t01 * dx + t11 * dy + t12 * dz
                        a2 += t02 * dx + t12 * dy + t22 * dz
                    if has_r:
                        hb = 0.5 * (P[i, CH] + P[j, CH])
                        dp = 0.5 * (P[i, CDP] + P[j, CDP])
                        w0 = _theta_mean(P, i, j, dp / hb, dp / hb)
                        if w0 > 0.0:
                            fr = (_theta_mean(P, i, j, r / hb, r / hb) / w0) ** as_n * gb
                            r00 = (P[i, CR] + P[j, CR]) * fr
                            r11 = (P[i, CR + 1] + P[j, CR + 1]) * fr
                            r22 = (P[i, CR + 2] + P[j, CR + 2]) * fr
                            r01 = (P[i, CR + 3] + P[j, CR + 3]) * fr
                            r02 = (P[i, CR + 4] + P[j, CR + 4]) * fr
                            r12 = (P[i, CR + 5] + P[j, CR + 5]) * fr
                            b0 = r00 * dx + r01 * dy + r02 * dz
                            b1 = r01 * dx + r11 * dy + r12 * dz
                            b2 = r02 * dx + r12 * dy + r22 * dz
                            a0 += b0
                            a1 += b1
                            a2 += b2
                            # its work on the pair goes to (comes from) internal energy, half each
                            wh = -0.5 * (b0 * vx + b1 * vy + b2 * vz)
                            qi += mj * wh
                            if j < n_real:
                                heat[j] += mi * wh
                    ai0 += mj * a0
                    ai1 += mj * a1
                    ai2 += mj * a2
                    if j < n_real:
                        acc[j, 0] -= mi * a0
                        acc[j, 1] -= mi * a1
                        acc[j, 2] -= mi * a2
                acc[i, 0] += ai0
                acc[i, 1] += ai1
                acc[i, 2] += ai2
                heat[i] += qi


@njit(cache=True, parallel=True)
def moment_matrices(n_real, P, order, sstart, off, nb, symmetric, fluid, M, nc):
    """M[i] (00 11 22 01 02 12) = −Σ_j w_j g_i x_ij ⊗ x_ij and nc[i] = contributing neighbours."""
    for i in prange(n_real):
        for a in range(6):
            M[i, a] = 0.0
        nc[i] = 0
    nsl = len(sstart) - 1
    for ph in range(2):
        for sk in prange((nsl - ph + 1) // 2):
            sl = 2 * sk + ph
            for a in range(sstart[sl], sstart[sl + 1]):
                i = order[a]
                mi = P[i, CM]
                if mi == 0.0:
                    continue
                for k in range(off[i], off[i + 1]):
                    j = nb[k]
                    mj = P[j, CM]
                    if mj == 0.0:
                        continue
                    dx = P[i, 0] - P[j, 0]
                    dy = P[i, 1] - P[j, 1]
                    dz = P[i, 2] - P[j, 2]
                    r2 = dx * dx + dy * dy + dz * dz
                    if r2 == 0.0 or _outside(P, i, j, r2, symmetric):
                        continue
                    gi, gj = _gpair(P, i, j, np.sqrt(r2), symmetric)
                    xx = dx * dx
                    yy = dy * dy
                    zz = dz * dz
                    xy = dx * dy
                    xz = dx * dz
                    yz = dy * dz
                    if gi != 0.0:
                        f = mj * (P[i, CRI] if fluid else P[j, CRI]) * gi
                        M[i, 0] -= f * xx
                        M[i, 1] -= f * yy
                        M[i, 2] -= f * zz
                        M[i, 3] -= f * xy
                        M[i, 4] -= f * xz
                        M[i, 5] -= f * yz
                        nc[i] += 1
                    if gj != 0.0 and j < n_real:
                        f = mi * (P[j, CRI] if fluid else P[i, CRI]) * gj
                        M[j, 0] -= f * xx
                        M[j, 1] -= f * yy
                        M[j, 2] -= f * zz
                        M[j, 3] -= f * xy
                        M[j, 4] -= f * xz
                        M[j, 5] -= f * yz
                        nc[j] += 1


@njit(cache=True, parallel=True)
def velocity_gradient(n_real, P, order, sstart, off, nb, symmetric, fluid, renormalise, B, L):
    """L[i] = Σ_j w_j (v_j − v_i) ⊗ (g_i B_i x_ij) of the real particles (zero if not interacting)."""
    for i in prange(n_real):
        for a in range(3):
            for b in range(3):
                L[i, a, b] = 0.0
    nsl = len(sstart) - 1
    for ph in range(2):
        for sk in prange((nsl - ph + 1) // 2):
            sl = 2 * sk + ph
            for a in range(sstart[sl], sstart[sl + 1]):
                i = order[a]
                mi = P[i, CM]
                if mi == 0.0:
                    continue
                l00 = 0.0  # row i's own sums stay in registers
                l01 = 0.0
                l02 = 0.0
                l10 = 0.0
                l11 = 0.0
                l12 = 0.0
                l20 = 0.0
                l21 = 0.0
                l22 = 0.0
                for k in range(off[i], off[i + 1]):
                    j = nb[k]
                    mj = P[j, CM]
                    if mj == 0.0:
                        continue
                    dx = P[i, 0] - P[j, 0]
                    dy = P[i, 1] - P[j, 1]
                    dz = P[i, 2] - P[j, 2]
                    r2 = dx * dx + dy * dy + dz * dz
                    if r2 == 0.0 or _outside(P, i, j, r2, symmetric):
                        continue
                    gi, gj = _gpair(P, i, j, np.sqrt(r2), symmetric)
                    d0 = P[j, 3] - P[i, 3]
                    d1 = P[j, 4] - P[i, 4]
                    d2 = P[j, 5] - P[i, 5]
                    if gi != 0.0:
                        f = mj * (P[i, CRI] if fluid else P[j, CRI]) * gi
                        if renormalise:
                            ex = B[i, 0, 0] * dx + B[i, 0, 1] * dy + B[i, 0, 2] * dz
                            ey = B[i, 1, 0] * dx + B[i, 1, 1] * dy + B[i, 1, 2] * dz
                            ez = B[i, 2, 0] * dx + B[i, 2, 1] * dy + B[i, 2, 2] * dz
                        else:
                            ex = dx
                            ey = dy
                            ez = dz
                        e0 = d0 * f
                        e1 = d1 * f
                        e2 = d2 * f
                        l00 += e0 * ex
                        l01 += e0 * ey
                        l02 += e0 * ez
                        l10 += e1 * ex
                        l11 += e1 * ey
                        l12 += e1 * ez
                        l20 += e2 * ex
                        l21 += e2 * ey
                        l22 += e2 * ez
                    if gj != 0.0 and j < n_real:
                        f = mi * (P[j, CRI] if fluid else P[i, CRI]) * gj
                        if renormalise:
                            ex = B[j, 0, 0] * dx + B[j, 0, 1] * dy + B[j, 0, 2] * dz
                            ey = B[j, 1, 0] * dx + B[j, 1, 1] * dy + B[j, 1, 2] * dz
                            ez = B[j, 2, 0] * dx + B[j, 2, 1] * dy + B[j, 2, 2] * dz
                        else:
                            ex = dx
                            ey = dy
                            ez = dz
                        e0 = d0 * f
                        e1 = d1 * f
                        e2 = d2 * f
                        _add_outer(L, j, e0, e1, e2, ex, ey, ez)
                _add_row(L, i, l00, l01, l02, l10, l11, l12, l20, l21, l22)


@njit(cache=True, parallel=True)
def xsph(n_real, P, order, sstart, off, nb, eps, dv):
    """dv[i] = ε Σ_j (m_j/ρ̄_ij) (v_j − v_i) W̄_ij (W̄ the mean of the two particles' kernels)."""
    for i in prange(n_real):
        dv[i, 0] = 0.0
        dv[i, 1] = 0.0
        dv[i, 2] = 0.0
    nsl = len(sstart) - 1
    for ph in range(2):
        for sk in prange((nsl - ph + 1) // 2):
            sl = 2 * sk + ph
            for a in range(sstart[sl], sstart[sl + 1]):
                i = order[a]
                mi = P[i, CM]
                if mi == 0.0:
                    continue
                for k in range(off[i], off[i + 1]):
                    j = nb[k]
                    mj = P[j, CM]
                    if mj == 0.0:
                        continue
                    dx = P[i, 0] - P[j, 0]
                    dy = P[i, 1] - P[j, 1]
                    dz = P[i, 2] - P[j, 2]
                    r = np.sqrt(dx * dx + dy * dy + dz * dz)
                    hi = P[i, CHI]
                    hj = P[j, CHI]
                    wb = 0.5 * (P[i, CAK] * hi * hi * hi * theta(int(P[i, CK]), r * hi, 3)
                                + P[j, CAK] * hj * hj * hj * theta(int(P[j, CK]), r * hj, 3))
                    if wb == 0.0:
                        continue
                    f = eps * wb / (0.5 * (P[i, CRHO] + P[j, CRHO]))
                    d0 = (P[j, 3] - P[i, 3]) * f
                    d1 = (P[j, 4] - P[i, 4]) * f
                    d2 = (P[j, 5] - P[i, 5]) * f
                    dv[i, 0] += mj * d0
                    dv[i, 1] += mj * d1
                    dv[i, 2] += mj * d2
                    if j < n_real:
                        dv[j, 0] -= mi * d0
                        dv[j, 1] -= mi * d1
                        dv[j, 2] -= mi * d2


@njit(cache=True, parallel=True)
def neighbour_counts(n_real, P, order, sstart, off, nb, out):
    """Interacting neighbours inside each particle's own kernel support (for output)."""
    for i in prange(n_real):
        out[i] = 0
    nsl = len(sstart) - 1
    for ph in range(2):
        for sk in prange((nsl - ph + 1) // 2):
            sl = 2 * sk + ph
            for a in range(sstart[sl], sstart[sl + 1]):
                i = order[a]
                if P[i, CM] == 0.0:
                    continue
                ri = support(int(P[i, CK])) * P[i, CH]
                for k in range(off[i], off[i + 1]):
                    j = nb[k]
                    if P[j, CM] == 0.0:
                        continue
                    dx = P[i, 0] - P[j, 0]
                    dy = P[i, 1] - P[j, 1]
                    dz = P[i, 2] - P[j, 2]
                    r2 = dx * dx + dy * dy + dz * dz
                    if r2 < ri * ri:
                        out[i] += 1
                    if j < n_real:
                        rj = support(int(P[j, CK])) * P[j, CH]
                        if r2 < rj * rj:
                            out[j] += 1


@njit(cache=True, parallel=True)
def inverse_moments(n_real, M, nc, min_nbr, cond_max, B, status):
    """B[i] = M[i]⁻¹ guarded (:func:`sphrun.sph.rates.guarded_inverse`); status[i] 0 or 1-3."""
    for i in prange(n_real):
        status[i] = guarded_inverse(M[i, 0], M[i, 1], M[i, 2], M[i, 3], M[i, 4], M[i, 5], nc[i], min_nbr, cond_max,
                                    B, i)


# ---------------------------------------------------------------------------------------------------
# Vectorised passes for models whose particles all use the cubic B-spline (the default SPHKERN 0)
# and no artificial stress: per row, a branch-free loop over the neighbours computes every pair term
# into short row buffers (the compiler turns it into SIMD gathers), then a scalar loop adds the j
# sides. Same equations and the same order of additions per particle as the passes above up to the
# fused multiply-adds the SIMD loop may use (round-off; tests/unit/test_pairs.py).


@njit(cache=True, inline="always")
def _dth_cubic(q):
    u = max(2.0 - q, 0.0)
    w = max(1.0 - q, 0.0)
    return 3.0 * w * w - 0.75 * u * u


@njit(cache=True, parallel=True, fastmath={"contract"})
def forces_cubic(n_real, P, order, sstart, off, nb, av_alpha, av_beta, symmetric, fluid, renormalise, B, maxw,
                 acc, heat):
    """:func:`forces` for all-cubic models without artificial stress (``maxw`` ≥ the longest row)."""
    for i in prange(n_real):
        acc[i, 0] = 0.0
        acc[i, 1] = 0.0
        acc[i, 2] = 0.0
        heat[i] = 0.0
    nsl = len(sstart) - 1
    ak = 1.0 / np.pi  # α of the cubic spline in 3D (h-scaling)
    for ph in range(2):
        for sk in prange((nsl - ph + 1) // 2):
            sl = 2 * sk + ph
            b0 = np.empty(maxw)
            b1 = np.empty(maxw)
            b2 = np.empty(maxw)
            bq = np.empty(maxw)
            for a in range(sstart[sl], sstart[sl + 1]):
                i = order[a]
                mi = P[i, CM]
                if mi == 0.0:
                    continue
                o = off[i]
                cnt = off[i + 1] - o
                xi0 = P[i, 0]
                xi1 = P[i, 1]
                xi2 = P[i, 2]
                vi0 = P[i, 3]
                vi1 = P[i, 4]
                vi2 = P[i, 5]
                si0 = P[i, 6]
                si1 = P[i, 7]
                si2 = P[i, 8]
                si3 = P[i, 9]
                si4 = P[i, 10]
                si5 = P[i, 11]
                hi = P[i, CH]
                hii = P[i, CHI]
                gfi = P[i, CGF]
                ci = P[i, CC]
                rhoi = P[i, CRHO]
                rii = P[i, CRI]
                for k in range(cnt):  # branch free: SIMD
                    j = nb[o + k]
                    dx = xi0 - P[j, 0]
                    dy = xi1 - P[j, 1]
                    dz = xi2 - P[j, 2]
                    r2 = dx * dx + dy * dy + dz * dz
                    hj = P[j, CH]
                    hb = 0.5 * (hi + hj)
                    rc = 2.0 * (hb if symmetric else max(hi, hj))
                    live = 1.0 if (r2 < rc * rc and r2 > 0.0 and P[j, CM] != 0.0) else 0.0
                    r = np.sqrt(r2)
                    ir = live / max(r, 1e-300)
                    if symmetric:
                        ib = 1.0 / hb
                        ib2 = ib * ib
                        gi = ak * ib2 * ib2 * _dth_cubic(r * ib) * ir
                        gj = gi
                    else:
                        gi = gfi * _dth_cubic(r * hii) * ir
                        gj = P[j, CGF] * _dth_cubic(r * P[j, CHI]) * ir
                    fi = P[j, CRI] if fluid else 1.0
                    fj = rii if fluid else 1.0
                    vx = vi0 - P[j, 3]
                    vy = vi1 - P[j, 4]
                    vz = vi2 - P[j, 5]
                    vr = min(vx * dx + vy * dy + vz * dz, 0.0)
                    gb = 0.5 * (gi + gj)
                    mu = hb * vr / (r2 + 0.01 * hb * hb)
                    pg = (-av_alpha * 0.5 * (ci + P[j, CC]) * mu + av_beta * mu * mu) / (0.5 * (rhoi + P[j, CRHO])) * gb
                    bq[k] = 0.5 * pg * vr
                    if renormalise:
                        wi = gi * fi
                        wj = gj * fj
                        ei0 = wi * (B[i, 0, 0] * dx + B[i, 0, 1] * dy + B[i, 0, 2] * dz)
                        ei1 = wi * (B[i, 1, 0] * dx + B[i, 1, 1] * dy + B[i, 1, 2] * dz)
                        ei2 = wi * (B[i, 2, 0] * dx + B[i, 2, 1] * dy + B[i, 2, 2] * dz)
                        ej0 = wj * (B[j, 0, 0] * dx + B[j, 0, 1] * dy + B[j, 0, 2] * dz)
                        ej1 = wj * (B[j, 1, 0] * dx + B[j, 1, 1] * dy + B[j, 1, 2] * dz)
                        ej2 = wj * (B[j, 2, 0] * dx + B[j, 2, 1] * dy + B[j, 2, 2] * dz)
                        b0[k] = (-pg * dx + si0 * ei0 + si3 * ei1 + si4 * ei2
                                 + P[j, 6] * ej0 + P[j, 9] * ej1 + P[j, 10] * ej2)
                        b1[k] = (-pg * dy + si3 * ei0 + si1 * ei1 + si5 * ei2
                                 + P[j, 9] * ej0 + P[j, 7] * ej1 + P[j, 11] * ej2)
                        b2[k] = (-pg * dz + si4 * ei0 + si5 * ei1 + si2 * ei2
                                 + P[j, 10] * ej0 + P[j, 11] * ej1 + P[j, 8] * ej2)
                    else:
                        wi = gi * fi
                        wj = gj * fj
                        t00 = si0 * wi + P[j, 6] * wj
                        t11 = si1 * wi + P[j, 7] * wj
                        t22 = si2 * wi + P[j, 8] * wj
                        t01 = si3 * wi + P[j, 9] * wj
                        t02 = si4 * wi + P[j, 10] * wj
                        t12 = si5 * wi + P[j, 11] * wj
                        b0[k] = -pg * dx + (t00 * dx + t01 * dy + t02 * dz)
                        b1[k] = -pg * dy + (t01 * dx + t11 * dy + t12 * dz)
                        b2[k] = -pg * dz + (t02 * dx + t12 * dy + t22 * dz)
                ai0 = 0.0
                ai1 = 0.0
                ai2 = 0.0
                qi = 0.0
                for k in range(cnt):
                    j = nb[o + k]
                    mj = P[j, CM]
                    ai0 += mj * b0[k]
                    ai1 += mj * b1[k]
                    ai2 += mj * b2[k]
                    qi += mj * bq[k]
                    if j < n_real:
                        acc[j, 0] -= mi * b0[k]
                        acc[j, 1] -= mi * b1[k]
                        acc[j, 2] -= mi * b2[k]
                        heat[j] += mi * bq[k]
                acc[i, 0] += ai0
                acc[i, 1] += ai1
                acc[i, 2] += ai2
                heat[i] += qi


@njit(cache=True, parallel=True, fastmath={"contract"})
def velocity_gradient_cubic(n_real, P, order, sstart, off, nb, symmetric, fluid, renormalise, B, maxw, L):
    """:func:`velocity_gradient` for all-cubic models (``maxw`` ≥ the longest row)."""
    for i in prange(n_real):
        for a in range(3):
            for b in range(3):
                L[i, a, b] = 0.0
    nsl = len(sstart) - 1
    ak = 1.0 / np.pi
    for ph in range(2):
        for sk in prange((nsl - ph + 1) // 2):
            sl = 2 * sk + ph
            dxb = np.empty(maxw)
            dyb = np.empty(maxw)
            dzb = np.empty(maxw)
            fib = np.empty(maxw)
            fjb = np.empty(maxw)
            for a in range(sstart[sl], sstart[sl + 1]):
                i = order[a]
                mi = P[i, CM]
                if mi == 0.0:
                    continue
                o = off[i]
                cnt = off[i + 1] - o
                xi0 = P[i, 0]
                xi1 = P[i, 1]
                xi2 = P[i, 2]
                hi = P[i, CH]
                hii = P[i, CHI]
                gfi = P[i, CGF]
                rii = P[i, CRI]
                for k in range(cnt):  # branch free, no reductions: SIMD
                    j = nb[o + k]
                    dx = xi0 - P[j, 0]
                    dy = xi1 - P[j, 1]
                    dz = xi2 - P[j, 2]
                    r2 = dx * dx + dy * dy + dz * dz
                    hj = P[j, CH]
                    hb = 0.5 * (hi + hj)
                    rc = 2.0 * (hb if symmetric else max(hi, hj))
                    mj = P[j, CM]
                    live = 1.0 if (r2 < rc * rc and r2 > 0.0 and mj != 0.0) else 0.0
                    r = np.sqrt(r2)
                    ir = live / max(r, 1e-300)
                    if symmetric:
                        ib = 1.0 / hb
                        ib2 = ib * ib
                        gi = ak * ib2 * ib2 * _dth_cubic(r * ib) * ir
                        gj = gi
                    else:
                        gi = gfi * _dth_cubic(r * hii) * ir
                        gj = P[j, CGF] * _dth_cubic(r * P[j, CHI]) * ir
                    fib[k] = mj * (rii if fluid else P[j, CRI]) * gi
                    fjb[k] = mi * (P[j, CRI] if fluid else rii) * gj
                    dxb[k] = dx
                    dyb[k] = dy
                    dzb[k] = dz
                vi0 = P[i, 3]
                vi1 = P[i, 4]
                vi2 = P[i, 5]
                l00 = 0.0
                l01 = 0.0
                l02 = 0.0
                l10 = 0.0
                l11 = 0.0
                l12 = 0.0
                l20 = 0.0
                l21 = 0.0
                l22 = 0.0
                for k in range(cnt):
                    j = nb[o + k]
                    dx = dxb[k]
                    dy = dyb[k]
                    dz = dzb[k]
                    d0 = P[j, 3] - vi0
                    d1 = P[j, 4] - vi1
                    d2 = P[j, 5] - vi2
                    if renormalise:
                        ex = B[i, 0, 0] * dx + B[i, 0, 1] * dy + B[i, 0, 2] * dz
                        ey = B[i, 1, 0] * dx + B[i, 1, 1] * dy + B[i, 1, 2] * dz
                        ez = B[i, 2, 0] * dx + B[i, 2, 1] * dy + B[i, 2, 2] * dz
                    else:
                        ex = dx
                        ey = dy
                        ez = dz
                    f = fib[k]
                    e0 = d0 * f
                    e1 = d1 * f
                    e2 = d2 * f
                    l00 += e0 * ex
                    l01 += e0 * ey
                    l02 += e0 * ez
                    l10 += e1 * ex
                    l11 += e1 * ey
                    l12 += e1 * ez
                    l20 += e2 * ex
                    l21 += e2 * ey
                    l22 += e2 * ez
                    if j < n_real:
                        if renormalise:
                            ex = B[j, 0, 0] * dx + B[j, 0, 1] * dy + B[j, 0, 2] * dz
                            ey = B[j, 1, 0] * dx + B[j, 1, 1] * dy + B[j, 1, 2] * dz
                            ez = B[j, 2, 0] * dx + B[j, 2, 1] * dy + B[j, 2, 2] * dz
                        f = fjb[k]
                        e0 = d0 * f
                        e1 = d1 * f
                        e2 = d2 * f
                        _add_outer(L, j, e0, e1, e2, ex, ey, ez)
                _add_row(L, i, l00, l01, l02, l10, l11, l12, l20, l21, l22)
