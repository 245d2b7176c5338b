"""The solver's half-list pair passes (sphrun.sph.pairs) against the gather loops (sphrun.sph.rates),
which visit every pair twice and define the equations: every FORM, mixed h, ρ, m and kernels,
non-interacting particles, ghost-like neighbours; thread-count independence; the half lists
against brute force; the artificial stress against its definition; XSPH against a direct sum."""

import numba
import numpy as np
import pytest

from sphrun import kernels as K
from sphrun.kernels import CUBIC, QUINTIC, WENDLAND_C2, support
from sphrun.sph import forms, pairs
from sphrun.sph.neighbours import brute_force, half_lists, search
from sphrun.sph.rates import neighbour_counts, pair_forces, pair_velocity_gradient, renormalisation

RUNNING = [0, 1, 2, 3, 5, 6]


def _case(seed=0, n_side=9, ghosts=60, mixed=True, dead=True):
    rng = np.random.default_rng(seed)
    g = np.arange(n_side) + 0.5
    x = np.stack(np.meshgrid(g * 1.3, g, g, indexing="ij"), -1).reshape(-1, 3)  # longest along x
    x = x + rng.uniform(-0.2, 0.2, x.shape)
    N = len(x)
    n = N - ghosts  # the last particles play ghosts: neighbours only, never updated
    h = rng.uniform(1.1, 1.4, N)
    kid = (np.where(rng.random(N) < 0.4, QUINTIC, CUBIC) if mixed else np.full(N, CUBIC)).astype(np.int64)
    if mixed:
        kid[rng.random(N) < 0.1] = WENDLAND_C2
    inter = np.ones(N, dtype=bool)
    if dead:
        inter[rng.choice(N, 25, replace=False)] = False
    m = rng.uniform(0.8, 1.2, N) * 7.85e-9
    rho = rng.uniform(0.9, 1.1, N) * 7.85e-9
    s = rng.normal(size=(N, 3, 3)) * 100.0
    s = 0.5 * (s + s.transpose(0, 2, 1))
    s -= np.eye(3) * np.trace(s, axis1=1, axis2=2)[:, None, None] / 3
    p = rng.normal(size=N) * 50.0
    v = rng.normal(size=(N, 3)) * 1e3
    c = rng.uniform(4e6, 6e6, N)
    reach = np.array([support(k) for k in kid]) * h
    part = np.ones(N, dtype=np.int64)
    full = search(x, reach, part, inter, n, 0, 0.1, 32)
    hl = half_lists(x, reach, part, inter, n, 0, 0.1, 32)
    return dict(n=n, x=x, v=v, m=m, rho=rho, h=h, kid=kid, s=s, p=p, c=c, inter=inter, full=full, hl=hl,
                spacing=np.full(N, 1.0), rng=rng)


def _pack(d, fluid, R=None):
    N = len(d["x"])
    P = np.zeros((N, pairs.NCOL if R is None else pairs.NCOL_AS))
    pairs.pack(N, d["x"], d["v"], d["m"], d["rho"], d["h"], d["kid"], d["s"], d["p"], d["c"], d["inter"],
               d["spacing"], fluid, np.zeros((0, 6)) if R is None else R, P)
    return P


def _B_ref(d, F):
    N = len(d["x"])
    n = d["n"]
    B = np.zeros((N, 3, 3))
    st = np.zeros(n, dtype=np.int64)
    nbr, cnt = d["full"]
    renormalisation(n, d["x"], d["m"], d["rho"], d["h"], d["kid"], d["inter"], nbr, cnt, F.symmetric_h, F.fluid,
                    forms.MIN_NEIGHBOURS, forms.COND_MAX, B, st)
    B[n:] = np.eye(3) + 0.05 * d["rng"].normal(size=(N - n, 3, 3))  # ghost rows: any matrices
    return B, st


def _close(a, b, rel=1e-12):
    scale = np.abs(b).max()
    assert scale > 0
    assert np.abs(a - b).max() <= rel * scale, np.abs(a - b).max() / scale


def test_half_lists_hold_each_pair_once_and_match_brute_force():
    d = _case(seed=4)
    n, x, h, kid, inter = d["n"], d["x"], d["h"], d["kid"], d["inter"]
    reach = np.array([support(k) for k in kid]) * h
    ref = brute_force(x, reach, np.ones(len(x), dtype=np.int64), inter, n, 0, 0.1)
    hl = d["hl"]
    got = [set() for _ in range(n)]
    rows = hl.rows()
    for i in range(n):
        for j in rows[i]:
            j = int(j)
            got[i].add(j)
            if j < n:
                assert i not in got[j] or j == i
                got[j].add(i)
    for i in range(n):
        assert got[i] == set(ref[i]), i
    # the colouring: a real pair joins the same or the next slab, in list order
    slab = np.empty(n, dtype=np.int64)
    for s in range(len(hl.sstart) - 1):
        slab[hl.order[hl.sstart[s]:hl.sstart[s + 1]]] = s
    for i in range(n):
        for j in rows[i]:
            if j < n:
                assert slab[j] - slab[i] in (0, 1)


@pytest.mark.parametrize("form", RUNNING)
def test_passes_equal_the_gather_loops(form):
    F = forms.spec(form)
    d = _case(seed=form)
    n, hl = d["n"], d["hl"]
    nbr, cnt = d["full"]
    B, st_ref = _B_ref(d, F) if F.renormalise else (np.zeros((1, 3, 3)), None)
    P = _pack(d, F.fluid)
    args = (d["x"], d["v"], d["m"], d["rho"], d["h"], d["kid"])
    if F.renormalise:  # moment matrices and their guarded inverse
        M = np.zeros((n, 6))
        nc = np.zeros(n, dtype=np.int64)
        pairs.moment_matrices(n, P, hl.order, hl.sstart, hl.off, hl.nb, F.symmetric_h, F.fluid, M, nc)
        B2 = B.copy()
        st = np.zeros(n, dtype=np.int64)
        pairs.inverse_moments(n, M, nc, forms.MIN_NEIGHBOURS, forms.COND_MAX, B2, st)
        assert np.array_equal(st, st_ref)
        _close(B2[:n], B[:n], 1e-10)
    L_ref = np.zeros((n, 3, 3))
    pair_velocity_gradient(n, *args, d["inter"], nbr, cnt, F.symmetric_h, F.fluid, F.renormalise, B, L_ref)
    L = np.zeros((n, 3, 3))
    pairs.velocity_gradient(n, P, hl.order, hl.sstart, hl.off, hl.nb, F.symmetric_h, F.fluid, F.renormalise, B, L)
    _close(L, L_ref)
    a_ref, q_ref = np.zeros((n, 3)), np.zeros(n)
    pair_forces(n, *args, d["s"], d["p"], d["c"], d["inter"], nbr, cnt, 1.0, 2.0, F.symmetric_h, F.fluid,
                F.renormalise, B, a_ref, q_ref)
    a, q = np.zeros((n, 3)), np.zeros(n)
    pairs.forces(n, P, hl.order, hl.sstart, hl.off, hl.nb, 1.0, 2.0, F.symmetric_h, F.fluid, F.renormalise, B,
                 4.0, a, q)
    _close(a, a_ref)
    _close(q, q_ref)
    cnt_ref = np.zeros(n, dtype=np.int64)
    d2 = dict(d)
    neighbour_counts(n, d["x"], d["h"], d["kid"], d["inter"], nbr, cnt, cnt_ref)
    got = np.zeros(n, dtype=np.int64)
    pairs.neighbour_counts(n, P, hl.order, hl.sstart, hl.off, hl.nb, got)
    # the gather count also counts neighbours deactivated since the build; the pair pass does not
    dead_nb = np.array([sum(1 for j in nbr[i, :cnt[i]] if not d2["inter"][j]
                            and np.linalg.norm(d["x"][i] - d["x"][j]) < support(d["kid"][i]) * d["h"][i])
                        for i in range(n)])
    assert np.array_equal(got, np.where(d["inter"][:n], cnt_ref - dead_nb, 0))


def test_results_do_not_depend_on_the_thread_count():
    F = forms.spec(1)
    d = _case(seed=11)
    n, hl = d["n"], d["hl"]
    B = _B_ref(d, F)[0]
    P = _pack(d, F.fluid)
    old = numba.get_num_threads()
    out = []
    try:
        for t in (1, numba.config.NUMBA_NUM_THREADS):
            numba.set_num_threads(t)
            a, q, L = np.zeros((n, 3)), np.zeros(n), np.zeros((n, 3, 3))
            pairs.forces(n, P, hl.order, hl.sstart, hl.off, hl.nb, 1.0, 2.0, False, False, True, B, 4.0, a, q)
            pairs.velocity_gradient(n, P, hl.order, hl.sstart, hl.off, hl.nb, False, False, True, B, L)
            out.append((a, q, L))
    finally:
        numba.set_num_threads(old)
    for u, w in zip(*out):
        assert np.array_equal(u, w)


def test_cubic_branch_free_derivative_is_the_kernel_derivative():
    q = np.linspace(0.0, 2.5, 2001)
    got = np.array([pairs._dth(CUBIC, float(v)) for v in q])
    ref = np.array([K.dtheta(CUBIC, float(v), 3) for v in q])
    assert np.abs(got - ref).max() <= 1e-14


def test_jacobi_eigen_decomposition():
    rng = np.random.default_rng(2)
    for _ in range(200):
        A = rng.normal(size=(3, 3))
        A = A + A.T
        if rng.random() < 0.2:
            A = np.diag(rng.normal(size=3))  # already diagonal
        lam, Q = pairs._jacobi_eig3(A[0, 0], A[1, 1], A[2, 2], A[0, 1], A[0, 2], A[1, 2])
        assert np.allclose(np.sort(lam), np.linalg.eigvalsh(A), atol=1e-12 * np.abs(A).max())
        assert np.allclose(Q @ np.diag(lam) @ Q.T, A, atol=1e-12 * np.abs(A).max())
        assert np.allclose(Q.T @ Q, np.eye(3), atol=1e-13)


def test_artificial_stress_acts_only_on_tensile_principal_stresses():
    rng = np.random.default_rng(5)
    n = 50
    Q = np.linalg.qr(rng.normal(size=(n, 3, 3)))[0]
    lam = rng.normal(size=(n, 3)) * 100.0
    sig = np.einsum("kab,kb,kcb->kac", Q, lam, Q)
    p = -np.trace(sig, axis1=1, axis2=2) / 3.0
    s = sig + p[:, None, None] * np.eye(3)
    rho = rng.uniform(1.0, 2.0, n)
    R = np.zeros((n, 6))
    pairs.artificial_stress(n, s, p, rho, 0.3, R)
    ref = np.einsum("kab,kb,kcb->kac", Q, -0.3 * np.maximum(lam, 0.0) / rho[:, None] ** 2, Q)
    got = np.stack([R[:, 0], R[:, 3], R[:, 4], R[:, 3], R[:, 1], R[:, 5], R[:, 4], R[:, 5], R[:, 2]], 1).reshape(n, 3, 3)
    assert np.allclose(got, ref, atol=1e-12 * np.abs(ref).max())
    # pure compression: no artificial stress
    pairs.artificial_stress(1, np.zeros((1, 3, 3)), np.array([10.0]), np.ones(1), 0.3, R)
    assert np.all(R[0] == 0.0)


def test_artificial_stress_term_against_a_direct_pair_sum():
    """Gray et al. (2001): the extra acceleration and its work, summed directly over all pairs (numpy)."""
    d = _case(seed=8, ghosts=0, mixed=False, dead=False)
    n, x, m, h = d["n"], d["x"], d["m"], d["h"]
    rng = d["rng"]
    R6 = rng.normal(size=(n, 6)) * 1e18  # comparable with σ/ρ² of the case
    P0 = _pack(d, False)
    P1 = _pack(d, False, R6)
    hl = d["hl"]
    a0, q0, a1, q1 = np.zeros((n, 3)), np.zeros(n), np.zeros((n, 3)), np.zeros(n)
    B = np.zeros((1, 3, 3))
    pairs.forces(n, P0, hl.order, hl.sstart, hl.off, hl.nb, 1.0, 2.0, False, False, False, B, 4.0, a0, q0)
    pairs.forces(n, P1, hl.order, hl.sstart, hl.off, hl.nb, 1.0, 2.0, False, False, False, B, 4.0, a1, q1)
    R = np.stack([R6[:, 0], R6[:, 3], R6[:, 4], R6[:, 3], R6[:, 1], R6[:, 5], R6[:, 4], R6[:, 5], R6[:, 2]],
                 1).reshape(n, 3, 3)
    ref = np.zeros((n, 3))
    qref = np.zeros(n)
    v = d["v"]
    for i in range(n):
        xij = x[i] - x
        r = np.linalg.norm(xij, axis=1)
        ok = (r > 0) & (r < 2.0 * np.maximum(h[i], h))
        for j in np.nonzero(ok)[0]:
            gi = K.dw(CUBIC, r[j], h[i], 3) / r[j]
            gj = K.dw(CUBIC, r[j], h[j], 3) / r[j]
            hb = 0.5 * (h[i] + h[j])
            f = K.w(CUBIC, r[j], hb, 3) / K.w(CUBIC, 1.0, hb, 3)
            b = f ** 4 * 0.5 * (gi + gj) * (R[i] + R[j]) @ xij[j]
            ref[i] += m[j] * b
            qref[i] -= 0.5 * m[j] * b @ (v[i] - v[j])
    _close(a1 - a0, ref, 1e-10)
    _close(q1 - q0, qref, 1e-9)
    # energy balance of the artificial stress: the kinetic power it delivers is taken from heat
    assert abs((m[:, None] * (a1 - a0) * v).sum() + (m * (q1 - q0)).sum()) <= 1e-12 * (
        m[:, None] * np.abs((a1 - a0) * v)).sum()
    tot = (m[:, None] * (a1 - a0)).sum(axis=0)
    assert np.all(np.abs(tot) <= 1e-12 * (m[:, None] * np.abs(a1 - a0)).sum(axis=0))


def test_xsph_against_a_direct_sum():
    d = _case(seed=9, ghosts=0, mixed=True, dead=False)
    n, x, v, m, rho, h, kid = d["n"], d["x"], d["v"], d["m"], d["rho"], d["h"], d["kid"]
    P = _pack(d, False)
    hl = d["hl"]
    dv = np.zeros((n, 3))
    pairs.xsph(n, P, hl.order, hl.sstart, hl.off, hl.nb, 0.5, dv)
    ref = np.zeros((n, 3))
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            r = np.linalg.norm(x[i] - x[j])
            wb = 0.5 * (K.w(int(kid[i]), r, h[i], 3) + K.w(int(kid[j]), r, h[j], 3))
            ref[i] += 0.5 * m[j] / (0.5 * (rho[i] + rho[j])) * wb * (v[j] - v[i])
    _close(dv, ref, 1e-11)
    assert np.all(np.abs((m[:, None] * dv).sum(axis=0)) <= 1e-12 * (m[:, None] * np.abs(dv)).sum(axis=0))


@pytest.mark.parametrize("form", RUNNING)
def test_vectorised_cubic_passes_equal_the_general_passes(form):
    """The SIMD passes for all-cubic models (pairs.forces_cubic / velocity_gradient_cubic) against the
    general passes, every FORM, with non-interacting particles and ghost-like neighbours."""
    F = forms.spec(form)
    d = _case(seed=20 + form, mixed=False)
    n, hl = d["n"], d["hl"]
    B = _B_ref(d, F)[0] if F.renormalise else np.zeros((1, 3, 3))
    P = _pack(d, F.fluid)
    maxw = int(np.diff(hl.off).max())
    assert hl.maxrow == maxw
    L, L2 = np.zeros((n, 3, 3)), np.zeros((n, 3, 3))
    pairs.velocity_gradient(n, P, hl.order, hl.sstart, hl.off, hl.nb, F.symmetric_h, F.fluid, F.renormalise, B, L)
    pairs.velocity_gradient_cubic(n, P, hl.order, hl.sstart, hl.off, hl.nb, F.symmetric_h, F.fluid, F.renormalise,
                                  B, maxw, L2)
    _close(L2, L)
    a, q, a2, q2 = np.zeros((n, 3)), np.zeros(n), np.zeros((n, 3)), np.zeros(n)
    pairs.forces(n, P, hl.order, hl.sstart, hl.off, hl.nb, 1.0, 2.0, F.symmetric_h, F.fluid, F.renormalise, B, 4.0,
                 a, q)
    pairs.forces_cubic(n, P, hl.order, hl.sstart, hl.off, hl.nb, 1.0, 2.0, F.symmetric_h, F.fluid, F.renormalise, B,
                       maxw, a2, q2)
    _close(a2, a)
    _close(q2, q)
