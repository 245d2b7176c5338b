"""SPH pair loops of CONTROL_SPH FORM 0, 1, 2, 3, 5 and 6, gather form (sphrun.sph.forms).

These loops visit every pair twice (each particle gathers over its full list); they define the
equations and are the independent twin the tests compare the solver's half-list passes
(:mod:`sphrun.sph.pairs`, each pair once) with.

Notation (sph-theory §1, §3): x_ij = x_i − x_j, r = |x_ij|, v_ij = v_i − v_j, V_j = m_j/ρ_j; stress
σ = s − p I (tension positive); each particle has its own h and kernel. Every kernel gradient is
radial, ∇_iW_ij = g x_ij with g = (dW/dr)/r ≤ 0. The forms share these loops; they differ only in
three switches (:class:`sphrun.sph.forms.FormSpec`), each visible in a few lines below:

* pair gradient (``symmetric``): split form g_i = W′(r, h_i)/r on the i side, g_j = W′(r, h_j)/r on
  the j side (FORM 0/1, sph-theory §3.1), or one kernel per pair, g_i = g_j = ḡ = W′(r, h_ij)/r with
  h_ij = (h_i + h_j)/2 (FORM 2/3/5/6; two different kernels are averaged at h_ij);
* density weighting (``fluid``): σ_i/ρ_i² + σ_j/ρ_j² in momentum and V_j = m_j/ρ_j in the velocity
  gradient (FORM 0-3), or (σ_i + σ_j)/(ρ_i ρ_j) and m_j/ρ_i (FORM 5/6, sph-theory §5);
* renormalisation (``renormalise``): the gradients are premultiplied by B_i (FORM 1/3/6).

* Momentum (exactly antisymmetric pair terms for every form, so linear momentum is conserved for
  any h_i, h_j, ρ_i, ρ_j):
      dv_i/dt = Σ_j m_j [ S_i · (g_i B_i x_ij) + S_j · (g_j B_j x_ij) − Π_ij ḡ_ij x_ij ],
  S_k = σ_k/ρ_k² (or σ_k/(ρ_i ρ_j) for the fluid form), B = I without renormalisation,
  ḡ_ij = (g_i + g_j)/2. The viscosity term is never renormalised: it stays central (along x_ij)
  and its heating ½ Σ_j m_j Π_ij ḡ v_ij·x_ij ≥ 0, returned per particle for the energy equation.
* Monaghan artificial viscosity (sph-theory §8.1): for v_ij·x_ij < 0,
      Π_ij = (−α c̄ μ + β μ²)/ρ̄,  μ = h̄ v_ij·x_ij / (r² + 0.01 h̄²),
  c̄, ρ̄, h̄ pair averages; α, β from CONTROL_BULK_VISCOSITY Q2, Q1 (or SPHRUN_CONTROL_SPH).
* Velocity gradient (difference form, exact for constant fields; with B exact for linear fields):
      L_i = Σ_j w_j (v_j − v_i) ⊗ (g_i B_i x_ij),   L_ab = ∂v_a/∂x_b,   w_j = m_j/ρ_j (m_j/ρ_i fluid),
  from which the continuity equation dρ_i/dt = −ρ_i tr L_i (the particle-own form of §3; for the
  fluid weights this is dρ_i/dt = Σ_j m_j v_ij·∇_iW_ij), so the DERIV 0 smoothing-length law keeps
  h ∝ ρ^(−1/3).
* Renormalisation (Randles & Libersky 1996; Bonet & Lok 1999; sph-theory §4.1):
      M_i = Σ_j w_j ∇_iW_ij ⊗ (x_j − x_i) = −Σ_j w_j g_i x_ij ⊗ x_ij   (symmetric, positive semi-definite),
      B_i = M_i⁻¹, with the same gradient and weights as L_i, so L_i(A x + b) = A exactly. Guard: B_i = I
  when fewer than ``min_nbr`` neighbours contribute, det M_i ≤ 0 or the Frobenius condition number
  ||M_i||·||M_i⁻¹|| exceeds ``cond_max`` (forms.COND_MAX; status 1, 2, 3 respectively).

Ghost particles of symmetry planes appear only as neighbours j (indices ≥ n_real; the caller
reflects B onto them like the stress). Every loop writes only row i, so the result is independent of
the thread count. With all switches off the loops perform FORM 0's arithmetic operation for
operation, so FORM 0 results are bit-for-bit those of the dedicated FORM 0 loops they replaced.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..kernels import dw, support


@njit(cache=True)
def _pair_g(kid, h, i, j, r, symmetric):
    """(g_i, g_j): radial gradient factors W′/r of the i and j sides of pair (i, j)."""
    if symmetric:
        hb = 0.5 * (h[i] + h[j])
        if kid[i] == kid[j]:
            g = dw(kid[i], r, hb, 3) / r
        else:
            g = 0.5 * (dw(kid[i], r, hb, 3) + dw(kid[j], r, hb, 3)) / r
        return g, g
    return dw(kid[i], r, h[i], 3) / r, dw(kid[j], r, h[j], 3) / r


@njit(cache=True)
def _own_g(kid, h, i, j, r, symmetric):
    """g_i of pair (i, j): the gradient factor particle i uses in its velocity gradient."""
    if symmetric:
        return _pair_g(kid, h, i, j, r, True)[0]
    return dw(kid[i], r, h[i], 3) / r


@njit(cache=True)
def guarded_inverse(m00, m11, m22, m01, m02, m12, nc, min_nbr, cond_max, B, i):
    """B[i] = M⁻¹ of the symmetric M (six components), or I with status 1 (fewer than ``min_nbr``
    contributing neighbours), 2 (det M ≤ 0) or 3 (Frobenius condition number > ``cond_max``)."""
    c00 = m11 * m22 - m12 * m12
    c01 = m02 * m12 - m01 * m22
    c02 = m01 * m12 - m11 * m02
    c11 = m00 * m22 - m02 * m02
    c12 = m01 * m02 - m00 * m12
    c22 = m00 * m11 - m01 * m01
    det = m00 * c00 + m01 * c01 + m02 * c02
    st = 0
    if nc < min_nbr:
        st = 1
    elif not det > 0.0:
        st = 2
    else:
        nm = m00 * m00 + m11 * m11 + m22 * m22 + 2.0 * (m01 * m01 + m02 * m02 + m12 * m12)
        ni = (c00 * c00 + c11 * c11 + c22 * c22 + 2.0 * (c01 * c01 + c02 * c02 + c12 * c12)) / (det * det)
        if not np.sqrt(nm * ni) <= cond_max:
            st = 3
    if st == 0:
        d = 1.0 / det
        B[i, 0, 0] = c00 * d
        B[i, 1, 1] = c11 * d
        B[i, 2, 2] = c22 * d
        B[i, 0, 1] = B[i, 1, 0] = c01 * d
        B[i, 0, 2] = B[i, 2, 0] = c02 * d
        B[i, 1, 2] = B[i, 2, 1] = c12 * d
    else:
        for a in range(3):
            for b in range(3):
                B[i, a, b] = 1.0 if a == b else 0.0
    return st


@njit(cache=True, parallel=True)
def renormalisation(n_real, x, m, rho, h, kid, interact, nbr, cnt, symmetric, fluid, min_nbr, cond_max, B,
                    status):
    """B[i] = M_i⁻¹ (guarded, see the module docstring); status[i] = 0 corrected, 1-3 fallback B = I."""
    for i in prange(n_real):
        m00 = 0.0
        m11 = 0.0
        m22 = 0.0
        m01 = 0.0
        m02 = 0.0
        m12 = 0.0
        nc = 0
        if interact[i]:
            for k in range(cnt[i]):
                j = nbr[i, k]
                if not interact[j]:
                    continue
                dx = x[i, 0] - x[j, 0]
                dy = x[i, 1] - x[j, 1]
                dz = x[i, 2] - x[j, 2]
                r2 = dx * dx + dy * dy + dz * dz
                if r2 == 0.0:
                    continue
                g = _own_g(kid, h, i, j, np.sqrt(r2), symmetric)
                if g == 0.0:
                    continue
                f = m[j] / (rho[i] if fluid else rho[j]) * g
                m00 -= f * dx * dx
                m11 -= f * dy * dy
                m22 -= f * dz * dz
                m01 -= f * dx * dy
                m02 -= f * dx * dz
                m12 -= f * dy * dz
                nc += 1
        status[i] = guarded_inverse(m00, m11, m22, m01, m02, m12, nc, min_nbr, cond_max, B, i)


@njit(cache=True, parallel=True)
def pair_forces(n_real, x, v, m, rho, h, kid, s, p, c, interact, nbr, cnt, av_alpha, av_beta, symmetric, fluid,
                renormalise, B, acc, heat):
    """Accelerations ``acc[i]`` and viscous heating rates ``heat[i]`` (per unit mass) of real particles."""
    for i in prange(n_real):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        q = 0.0
        if interact[i]:
            ri2 = 1.0 / (rho[i] * rho[i])
            si00 = (s[i, 0, 0] - p[i]) * ri2
            si11 = (s[i, 1, 1] - p[i]) * ri2
            si22 = (s[i, 2, 2] - p[i]) * ri2
            si01 = s[i, 0, 1] * ri2
            si02 = s[i, 0, 2] * ri2
            si12 = s[i, 1, 2] * ri2
            for k in range(cnt[i]):
                j = nbr[i, k]
                if not interact[j]:
                    continue
                dx = x[i, 0] - x[j, 0]
                dy = x[i, 1] - x[j, 1]
                dz = x[i, 2] - x[j, 2]
                r2 = dx * dx + dy * dy + dz * dz
                if r2 == 0.0:
                    continue
                r = np.sqrt(r2)
                gi, gj = _pair_g(kid, h, i, j, r, symmetric)
                if gi == 0.0 and gj == 0.0:
                    continue
                if fluid:  # (σ_i + σ_j)/(ρ_i ρ_j)
                    rj2 = 1.0 / (rho[i] * rho[j])
                    si00 = (s[i, 0, 0] - p[i]) * rj2
                    si11 = (s[i, 1, 1] - p[i]) * rj2
                    si22 = (s[i, 2, 2] - p[i]) * rj2
                    si01 = s[i, 0, 1] * rj2
                    si02 = s[i, 0, 2] * rj2
                    si12 = s[i, 1, 2] * rj2
                else:  # σ_i/ρ_i² + σ_j/ρ_j²
                    rj2 = 1.0 / (rho[j] * rho[j])
                sj00 = (s[j, 0, 0] - p[j]) * rj2
                sj11 = (s[j, 1, 1] - p[j]) * rj2
                sj22 = (s[j, 2, 2] - p[j]) * rj2
                sj01 = s[j, 0, 1] * rj2
                sj02 = s[j, 0, 2] * rj2
                sj12 = s[j, 1, 2] * rj2
                vx = v[i, 0] - v[j, 0]
                vy = v[i, 1] - v[j, 1]
                vz = v[i, 2] - v[j, 2]
                vr = vx * dx + vy * dy + vz * dz
                pi_ij = 0.0
                gb = 0.0
                if vr < 0.0:
                    hb = 0.5 * (h[i] + h[j])
                    mu = hb * vr / (r2 + 0.01 * hb * hb)
                    pi_ij = (-av_alpha * 0.5 * (c[i] + c[j]) * mu + av_beta * mu * mu) / (0.5 * (rho[i] + rho[j]))
                    gb = 0.5 * (gi + gj)
                    q += 0.5 * m[j] * pi_ij * gb * vr
                mj = m[j]
                if renormalise:  # S_i·(g_i B_i x_ij) + S_j·(g_j B_j x_ij) − Π ḡ x_ij
                    ei0 = gi * (B[i, 0, 0] * dx + B[i, 0, 1] * dy + B[i, 0, 2] * dz)
                    ei1 = gi * (B[i, 1, 0] * dx + B[i, 1, 1] * dy + B[i, 1, 2] * dz)
                    ei2 = gi * (B[i, 2, 0] * dx + B[i, 2, 1] * dy + B[i, 2, 2] * dz)
                    ej0 = gj * (B[j, 0, 0] * dx + B[j, 0, 1] * dy + B[j, 0, 2] * dz)
                    ej1 = gj * (B[j, 1, 0] * dx + B[j, 1, 1] * dy + B[j, 1, 2] * dz)
                    ej2 = gj * (B[j, 2, 0] * dx + B[j, 2, 1] * dy + B[j, 2, 2] * dz)
                    pg = pi_ij * gb
                    a0 += mj * (si00 * ei0 + si01 * ei1 + si02 * ei2 + sj00 * ej0 + sj01 * ej1 + sj02 * ej2
                                - pg * dx)
                    a1 += mj * (si01 * ei0 + si11 * ei1 + si12 * ei2 + sj01 * ej0 + sj11 * ej1 + sj12 * ej2
                                - pg * dy)
                    a2 += mj * (si02 * ei0 + si12 * ei1 + si22 * ei2 + sj02 * ej0 + sj12 * ej1 + sj22 * ej2
                                - pg * dz)
                else:  # (S_i g_i + S_j g_j − Π ḡ I) · x_ij
                    t00 = si00 * gi + sj00 * gj
                    t11 = si11 * gi + sj11 * gj
                    t22 = si22 * gi + sj22 * gj
                    t01 = si01 * gi + sj01 * gj
                    t02 = si02 * gi + sj02 * gj
                    t12 = si12 * gi + sj12 * gj
                    if vr < 0.0:
                        t00 -= pi_ij * gb
                        t11 -= pi_ij * gb
                        t22 -= pi_ij * gb
                    a0 += mj * (t00 * dx + t01 * dy + t02 * dz)
                    a1 += mj * (t01 * dx + t11 * dy + t12 * dz)
                    a2 += mj * (t02 * dx + t12 * dy + t22 * dz)
        acc[i, 0] = a0
        acc[i, 1] = a1
        acc[i, 2] = a2
        heat[i] = q


@njit(cache=True, parallel=True)
def pair_velocity_gradient(n_real, x, v, m, rho, h, kid, interact, nbr, cnt, symmetric, fluid, renormalise, B, L):
    """L[i] = Σ_j w_j (v_j − v_i) ⊗ (g_i B_i x_ij) for real interacting particles (zero otherwise)."""
    for i in prange(n_real):
        for a in range(3):
            for b in range(3):
                L[i, a, b] = 0.0
        if not interact[i]:
            continue
        for k in range(cnt[i]):
            j = nbr[i, k]
            if not interact[j]:
                continue
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            dz = x[i, 2] - x[j, 2]
            r2 = dx * dx + dy * dy + dz * dz
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            g = _own_g(kid, h, i, j, r, symmetric)
            if g == 0.0:
                continue
            f = m[j] / (rho[i] if fluid else rho[j]) * g
            if renormalise:
                ex = B[i, 0, 0] * dx + B[i, 0, 1] * dy + B[i, 0, 2] * dz
                ey = B[i, 1, 0] * dx + B[i, 1, 1] * dy + B[i, 1, 2] * dz
                ez = B[i, 2, 0] * dx + B[i, 2, 1] * dy + B[i, 2, 2] * dz
            else:
                ex = dx
                ey = dy
                ez = dz
            d0 = (v[j, 0] - v[i, 0]) * f
            d1 = (v[j, 1] - v[i, 1]) * f
            d2 = (v[j, 2] - v[i, 2]) * f
            L[i, 0, 0] += d0 * ex
            L[i, 0, 1] += d0 * ey
            L[i, 0, 2] += d0 * ez
            L[i, 1, 0] += d1 * ex
            L[i, 1, 1] += d1 * ey
            L[i, 1, 2] += d1 * ez
            L[i, 2, 0] += d2 * ex
            L[i, 2, 1] += d2 * ey
            L[i, 2, 2] += d2 * ez


_NO_B = np.zeros((1, 3, 3))


def forces(n_real, x, v, m, rho, h, kid, s, p, c, interact, nbr, cnt, av_alpha, av_beta, acc, heat):
    """FORM 0 accelerations and viscous heating (:func:`pair_forces` with every switch off)."""
    pair_forces(n_real, x, v, m, rho, h, kid, s, p, c, interact, nbr, cnt, av_alpha, av_beta, False, False, False,
                _NO_B, acc, heat)


def velocity_gradient(n_real, x, v, m, rho, h, kid, interact, nbr, cnt, L):
    """FORM 0 velocity gradient L[i] = Σ_j V_j (v_j − v_i) ⊗ ∇_iW_ij (:func:`pair_velocity_gradient`)."""
    pair_velocity_gradient(n_real, x, v, m, rho, h, kid, interact, nbr, cnt, False, False, False, _NO_B, L)


@njit(cache=True)
def neighbour_counts(n_real, x, h, kid, interact, nbr, cnt, out):
    """Number of neighbours inside the particle's own kernel support (for output)."""
    for i in range(n_real):
        c = 0
        if interact[i]:
            rr = support(kid[i]) * h[i]
            for k in range(cnt[i]):
                j = nbr[i, k]
                d0 = x[i, 0] - x[j, 0]
                d1 = x[i, 1] - x[j, 1]
                d2 = x[i, 2] - x[j, 2]
                if d0 * d0 + d1 * d1 + d2 * d2 < rr * rr:
                    c += 1
        out[i] = c
