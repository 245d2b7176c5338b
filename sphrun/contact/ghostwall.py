r"""``*SPHRUN_RIGIDWALL_GHOST``: a rigid wall with complete kernel support (mirror particles in contact).

A kinematic wall (:mod:`sphrun.contact.rigidwall`) stops the particles that reach it, but the particles
near it see a kernel cut off at the wall: the face layer has no neighbours beyond the plane, so its
stress divergence, its velocity gradient and (for the renormalised forms) its moment matrix are those
of a free surface. With this option the wall also mirrors, like a symmetry plane
(:mod:`sphrun.contact.symmetry`), every particle it tracks that lies within the search reach of its
plane *while that particle is in contact*:

    x' = M x + b,  M = I − 2 n nᵀ,  b = 2 (T·n) n,   v' = M v,   σ' = M σ Mᵀ

(normal velocity mirrored, tangential kept, stress mirrored; mass, density, h, kernel copied). A
bar on a frictionless rigid wall is then exactly one half of two identical bars colliding head on
(the symmetry plane of that collision), as long as it presses on the wall. The kinematic constraint
stays: it still stops a particle that would cross the contact distance.

**In contact** (decided once per cycle, with the neighbour lists, from the source particles' state, so
the rate and force passes of a cycle see the same ghosts): particle k tracked by wall w, inside its
rectangle (``_FINITE``) and the wall alive (BIRTH ≤ t ≤ DEATH), *touches* the wall when

    g_k ≤ TOUCH t_k   and   (σ_nn = n·σ_k·n < 0   or   v_k·n ≤ 0)

(its gap g_k to the contact distance t_k = Δp/2 closed, and pressing or not moving away); a ghost acts
when its source touches, or when its source is compressed (σ_nn < 0) and a neighbour (half lists) of a
touching particle. A face particle in tension that moves off the wall loses its ghost, so it rebounds
freely, and a particle that has left the wall does not get it back from the bar's compressive ringing.
A ghost that does not act is parked far away (:data:`FAR`) in the pair tables, so it drops out of every
pass (support test) without rebuilding the lists. The ghost set itself (who *may* be mirrored: the
tracked particles within reach + skin of the plane) is made with the neighbour lists.

**Wall force** (rwforc): the ghosts' pair forces are forces of the wall on the body. The pair passes
are antisymmetric between real particles, so after the force pass Σ_k m_k a_k over the real particles
is the total force of all ghosts on the body, F_g. With one reflecting plane (this wall alone) the
wall receives −F_g; with symmetry planes or other ghost walls beside it, F_g is split along their unit
normals (least squares on the normals: each plane's ghosts push along its normal when they mirror a
symmetric state; the tangential remainder from particles whose ghosts are switched off is small and
not attributed). The wall's rwforc force is this plus the kinematic impulses −Σ m Δv/Δt of the step.

**Energy**: the ghosts are the other half of a symmetric collision, whose total energy is conserved;
the stress power of the face particles (their velocity gradient includes the ghosts) and their
kinetic energy account for the ghosts' work, so the energy ratio stays a check. The kinematic
impulses still book stonewall energy (RWEN) as before.

**Friction** (FRIC = μ > 0): the mirror gives no shear traction, so :class:`GhostFriction` adds a
Coulomb one. The ghosts' normal force on the body from the last force pass, N_w = F_w·n (this wall's
share of F_g, above; it acts over the next kick), is shared among the particles that touch the wall and
press on it (the touching test above with σ_nn < 0) in proportion to their normal traction times their
area, ω_k = −σ_nn,k (m_k/ρ_k)^(2/3); each such particle's tangential velocity u_t is reduced by at most
μ (N_w ω_k/Σω) Δt / m_k, never reversed (sliding: the full Coulomb impulse; sticking: u_t → 0). The
kinetic energy this removes is booked as the wall's stonewall energy and the tangential impulse in its
rwforc force, as the kinematic wall does with its own impulses (which keep their friction too). Moving
walls and FORM 7/8 stay refused (docs/contact.md).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .rigidwall import _gap
from .symmetry import build_ghosts

FAR = 1.0e30  # where a ghost out of contact is parked in the pair tables (outside every support)
TOUCH = 1e-3  # a particle touches the wall when its gap to the contact distance is at most TOUCH t_k


@njit(cache=True, inline="always")
def _normal_stress(s, p, k, nrm):
    """σ_nn = n·(s_k − p_k I)·n of point k."""
    snn = -p[k]
    for a in range(3):
        for c in range(3):
            snn += nrm[a] * s[k, a, c] * nrm[c]
    return snn


@njit(cache=True)
def contact_flags(src, tag, nw, x, v, s, p, thick, live, points, normals, finite, lvecs, mvecs, lens):
    """(touching, compressed) (nw, n) of the ghosts' sources: touching the wall and pressing on it
    (σ_nn < 0 or not moving away), and σ_nn < 0, each on the wall's rectangle while it is alive."""
    n = x.shape[0]
    touch = np.zeros((nw, n), dtype=np.bool_)
    comp = np.zeros((nw, n), dtype=np.bool_)
    for g in range(src.shape[0]):
        w = tag[g]
        if w < 0 or not live[w]:
            continue
        k = src[g]
        nrm = normals[w]
        on, gap0, vn = _gap(x, v, thick, k, points[w], nrm, finite[w], lvecs[w], mvecs[w], lens[w, 0], lens[w, 1])
        if not on:
            continue
        snn = _normal_stress(s, p, k, nrm)
        comp[w, k] = snn < 0.0
        touch[w, k] = gap0 <= TOUCH * thick[k] and (snn < 0.0 or vn <= 0.0)
    return touch, comp


@njit(cache=True)
def in_contact(src, tag, touch, comp, off, nb, out):
    """out[g]: ghost g acts — no wall in its chain, or its source touches that wall, or is compressed
    and a neighbour of a touching particle (the half lists ``off``/``nb`` over the real particles)."""
    nw, n = touch.shape
    near = touch.copy()
    for i in range(n):
        for q in range(off[i], off[i + 1]):
            j = nb[q]
            if j >= n:
                continue
            for w in range(nw):
                if touch[w, i] and comp[w, j]:
                    near[w, j] = True
                if touch[w, j] and comp[w, i]:
                    near[w, i] = True
    for g in range(src.shape[0]):
        w = tag[g]
        out[g] = True if w < 0 else near[w, src[g]]


@njit(cache=True)
def _uncovered(x, use, covered, points, normals, reach):
    """Any used particle not covered by plane q and within [0, reach) of it (the side build_ghosts mirrors)."""
    for q in range(points.shape[0]):
        p0, p1, p2 = points[q, 0], points[q, 1], points[q, 2]
        n0, n1, n2 = normals[q, 0], normals[q, 1], normals[q, 2]
        for i in range(x.shape[0]):
            if use[i] and not covered[q, i]:
                d = (x[i, 0] - p0) * n0 + (x[i, 1] - p1) * n1 + (x[i, 2] - p2) * n2
                if d >= -1e-12 * reach and d < reach:
                    return True
    return False


@njit(cache=True)
def ghost_friction(x, v, m, rho, s, p, thick, active, idx, point, normal, finite, lvec, mvec, lenl, lenm, fric,
                   normal_force, dt, out):
    """The Coulomb friction of a ghost wall on points ``idx`` (:class:`GhostFriction`): out = [fx, fy, fz,
    energy, contacts], the force on the wall (the tangential impulses / dt) and the kinetic energy removed."""
    for a in range(5):
        out[a] = 0.0
    if normal_force <= 0.0 or fric <= 0.0:
        return
    nk = idx.shape[0]
    w = np.zeros(nk)
    total = 0.0
    for t in range(nk):
        k = idx[t]
        if not active[k]:
            continue
        on, gap0, vn = _gap(x, v, thick, k, point, normal, finite, lvec, mvec, lenl, lenm)
        if not on or gap0 > TOUCH * thick[k]:
            continue
        snn = _normal_stress(s, p, k, normal)
        if snn < 0.0 and rho[k] > 0.0:
            w[t] = -snn * (m[k] / rho[k]) ** (2.0 / 3.0)
            total += w[t]
    if total <= 0.0:
        return
    for t in range(nk):
        if w[t] == 0.0:
            continue
        k = idx[t]
        vn = v[k, 0] * normal[0] + v[k, 1] * normal[1] + v[k, 2] * normal[2]
        t0 = v[k, 0] - vn * normal[0]
        t1 = v[k, 1] - vn * normal[1]
        t2 = v[k, 2] - vn * normal[2]
        vt = np.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
        if vt == 0.0:
            continue
        red = min(vt, fric * normal_force * (w[t] / total) * dt / m[k]) / vt
        e0 = v[k, 0] * v[k, 0] + v[k, 1] * v[k, 1] + v[k, 2] * v[k, 2]
        v[k, 0] -= red * t0
        v[k, 1] -= red * t1
        v[k, 2] -= red * t2
        e1 = v[k, 0] * v[k, 0] + v[k, 1] * v[k, 1] + v[k, 2] * v[k, 2]
        out[0] += m[k] * red * t0 / dt
        out[1] += m[k] * red * t1 / dt
        out[2] += m[k] * red * t2 / dt
        out[3] += 0.5 * m[k] * (e0 - e1)
        out[4] += 1.0


class Reflections:
    """The ghost source of the SPH bodies: symmetry planes and ghost walls (planes first, then walls),
    and the ghost walls' share of the force pass in rwforc."""

    def __init__(self, planes, walls, state, bodies):
        self.sym = list(planes)
        self.gwalls = [(j, w) for j, w in enumerate(walls) if w.ghost]
        self.state = state
        self.bodies = [b for b in bodies if b.kind == "sph"]
        n = self.bodies[0].n if self.bodies else 0
        sel = []
        for _, w in self.gwalls:
            m = np.zeros(n, dtype=bool)
            m[w.particles] = True
            sel.append(m)
        self.planes = self.sym + [w for _, w in self.gwalls]
        self.select = [None] * len(self.sym) + sel
        self.tags = [-1] * len(self.sym) + list(range(len(self.gwalls)))
        k = len(self.gwalls)
        self.points = np.array([w.point for _, w in self.gwalls], dtype=np.float64).reshape(k, 3)
        self.normals = np.array([w.normal for _, w in self.gwalls], dtype=np.float64).reshape(k, 3)
        self.finite = np.array([w.finite is not None for _, w in self.gwalls], dtype=np.bool_)
        self.lvecs = np.array([w.finite[0] if w.finite else (0.0, 0.0, 0.0) for _, w in self.gwalls]).reshape(k, 3)
        self.mvecs = np.array([w.finite[1] if w.finite else (0.0, 0.0, 0.0) for _, w in self.gwalls]).reshape(k, 3)
        self.lens = np.array([(w.finite[2], w.finite[3]) if w.finite else (0.0, 0.0) for _, w in self.gwalls],
                             dtype=np.float64).reshape(k, 2)
        # unit normals of every reflecting plane, for the split of the ghosts' force (module docstring)
        self.all_normals = np.array([pl.normal for pl in self.planes], dtype=np.float64).reshape(-1, 3)
        self.plane_points = np.array([pl.point for pl in self.planes], dtype=np.float64).reshape(-1, 3)

    # -- the ghost source of sph.passes.PairPasses ---------------------------------------------------------
    def ghosts(self, x: np.ndarray, use: np.ndarray, band: float):
        """(source, M, b, tag) of the ghosts of the particles within ``band`` of a plane (tag: ghost wall)."""
        return build_ghosts(x, use, self.planes, band, self.select, self.tags)

    def coverage(self, src: np.ndarray, M: np.ndarray, n: int) -> np.ndarray:
        """(planes, n) bool: the real particles that have an image in each plane (the images plane q makes of
        real particles have M exactly I − 2 n nᵀ, and only particles it may mirror, ``select``); made with the
        ghost set, for :meth:`uncovered`. A particle plane q may not mirror counts as covered."""
        out = np.zeros((len(self.planes), n), dtype=np.bool_)
        for q, pl in enumerate(self.planes):
            nq = np.asarray(pl.normal, dtype=np.float64)
            Mp = np.eye(3) - 2.0 * np.outer(nq, nq)
            if len(src):
                out[q, src[(M == Mp).reshape(len(M), 9).all(axis=1)]] = True
            if self.select[q] is not None:
                out[q, ~self.select[q][:n]] = True
        return out

    def uncovered(self, x: np.ndarray, use: np.ndarray, covered: np.ndarray, reach: float) -> bool:
        """True when a particle that has no image in plane q (``covered[q]``, :meth:`coverage`) is now within
        ``reach`` (the largest support radius) of q: the ghost set is out of date (sph.passes.PairPasses
        rebuilds it with the lists). A particle farther than that from every plane that does not mirror it
        has no mirror pair inside a support, since |x_i − x_g| ≥ the source's distance to the plane."""
        return _uncovered(x, use, covered, self.plane_points, self.all_normals, reach)

    def contact(self, src: np.ndarray, tag: np.ndarray, x: np.ndarray, v: np.ndarray, s: np.ndarray,
                p: np.ndarray, thick: np.ndarray, t: float, lists) -> np.ndarray:
        """The ghosts that act (bool per ghost): no ghost wall in the chain, or the source in contact."""
        ok = np.ones(len(src), dtype=np.bool_)
        if not self.gwalls or not len(src):
            return ok
        live = np.array([w.birth <= t <= w.death for _, w in self.gwalls], dtype=np.bool_)
        touch, comp = contact_flags(src, tag, len(self.gwalls), x, v, s, p, thick, live, self.points,
                                    self.normals, self.finite, self.lvecs, self.mvecs, self.lens)
        in_contact(src, tag, touch, comp, lists.off, lists.nb, ok)
        return ok

    # -- constraint protocol ---------------------------------------------------------------------------
    def velocities(self, dt: float, t: float) -> None:
        pass  # the ghosts mirror the real particles when the tables are packed

    def accelerations(self) -> None:
        """Add the ghost walls' share of the ghosts' force (before SPC zeroes any acceleration)."""
        if not self.gwalls:
            return
        F = np.zeros(3)
        for b in self.bodies:
            F += b.mass @ b.acceleration
        if len(self.planes) == 1:
            shares = [F]
        else:
            c = np.linalg.lstsq(self.all_normals.T, F, rcond=None)[0]
            shares = [c[len(self.sym) + q] * self.normals[q] for q in range(len(self.gwalls))]
        for q, ((j, w), f) in enumerate(zip(self.gwalls, shares)):
            ws = self.state.walls[j]
            ws.force[:] -= f
            ws.normal_force = float(-(ws.force @ np.asarray(w.normal, dtype=np.float64)))
            ws.ghost_push = float(f @ self.normals[q])  # the ghosts' push, for GhostFriction (saved state)


class GhostFriction:
    """Coulomb friction of the ghost walls with FRIC > 0 (module docstring), on v^(n+½) after the kinematic
    walls (whose rwforc force of the step it adds to), from the ghosts' normal force of the last force pass."""

    def __init__(self, reflections: Reflections):
        self.r = reflections
        self.out = np.zeros(5)

    def velocities(self, dt: float, t: float) -> None:
        r = self.r
        for q, (j, w) in enumerate(r.gwalls):
            if w.fric <= 0.0 or not (w.birth <= t <= w.death) or dt <= 0.0:
                continue
            ws = r.state.walls[j]
            for b in r.bodies:
                pts = b.wall_points(w, b.model.control.icont)  # the points the wall tracks, as the kinematic wall
                if pts is None:
                    continue
                x, v, _vold, m, thick, held, idx = pts
                st = b.state
                ghost_friction(x, v, m, st.rho, st.s, st.p, thick, held, idx, r.points[q], r.normals[q],
                               r.finite[q], r.lvecs[q], r.mvecs[q], r.lens[q, 0], r.lens[q, 1], float(w.fric),
                               ws.ghost_push, dt, self.out)
                ws.force[:] += self.out[:3]
                ws.energy += float(self.out[3])

    def accelerations(self) -> None:
        pass
