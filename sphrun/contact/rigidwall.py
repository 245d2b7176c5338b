"""``*RIGIDWALL_PLANAR`` as a kinematic constraint (sph-theory §14; conventions "Units and the paper's bar").

After the velocity update, every tracked active point k whose predicted gap
g_k = (x_k + Δt v_k − T)·n − t_k is negative (t_k the contact thickness, inside the finite
rectangle for ``_FINITE``) gets the normal velocity that puts it exactly at the contact distance:

    v_n,new = −((x_k − T)·n − t_k)/Δt ,  Δv_n = v_n,new − v_n ≥ 0.

The contact thickness is half the particle spacing, t_k = Δp_k/2 (the generator's pitch, else V_k^(1/3); a particle touches the wall
when its centre is within half its spacing of the plane, so the SPH and FEM bars both touch at
t = 0); FEM nodes have t_k = 0. Friction: FRIC = 0 leaves the tangential velocity; 0 < FRIC < 1
(Coulomb) reduces |v_t| by min(|v_t|, FRIC·Δv_n). The point may leave the wall whenever its
velocity points away (no adhesion).

Per step the wall receives F = −Σ_k m_k Δv_k / Δt (the force the structure exerts on the wall;
its normal component F·(−n) ≥ 0 when pushed), and the stonewall energy
Σ_k ½ m_k (|v_k^(n−½)|² − |v_k^(n+½)|²) of the constrained points is accumulated (RWEN = 2): the
kinetic energy a point loses between the half steps around the impulse. A point resting on the
wall is pushed towards it by its neighbours every step and stopped again; it does not move, so
neither the wall nor the stresses do work on it, and this measure gives it no energy (the
difference of the kicked and constrained velocities would count ½m(aΔt)² every step and grow
with the contact time). A point arriving at speed v loses ½mv², the energy of a perfectly
inelastic point impact. With friction the tangential part is booked from the kicked velocity instead,
½ m_k (|v_t,kicked|² − |v_t,new|²), the energy the friction takes (as for the moving wall): a point
dragged along the wall by its neighbours is kicked forward and slowed again every step, and the
half-step measure missed what the friction took back of each kick (an oblique elastic bar at FRIC 0.2
lost 20 % of its energy from the balance, 0.80; with this booking, docs/contact.md).

Reported velocities: the loop reports v^(n+1) = v^(n+½) + ½Δt a^(n+1); for a point sitting at the
contact distance the normal part of a^(n+1) towards the wall is dropped from that estimate (the
wall will cancel it), so a point resting on the wall reports zero normal velocity (on a moving
wall: the wall's velocity u^(n+½); the plane used is the wall's current one, :func:`wall_point`).

``*RIGIDWALL_PLANAR_MOVING`` (MASS M, V0): the wall is a rigid body of mass M that moves along its
normal only (sph-theory §14 "apply the same constraint in the wall frame"). Its plane passes through
T(t) = T0 + d(t) n; u is its velocity along n (u > 0: along n, towards the tracked body), u = V0 at
t = 0. It is integrated in the same half-step form as the points: u^(n+½) is constant over a step,
d^(n+1) = d^n + Δt u^(n+½). With BIRTH/DEATH it keeps moving at its velocity (a free body) and
only stops acting on points. In the constraint step (:func:`moving_wall_step`):

* relative to the moving wall, a point whose predicted gap at the end of the step is negative,
  (x_k − T^n)·n − t_k + Δt (v_n,k − u^(n+½)) < 0, gets the normal velocity that puts it at the
  contact distance of the wall's end-of-step plane: v_n,new = u^(n+½) − g_k/Δt, g_k = (x_k − T^n)·n − t_k;
* the impulse the points receive is taken from the wall: M (u^(n+½) − u^(n−½)) = −Σ_k m_k Δv_n,k.
  Both equations together: with b_k = g_k/Δt + v_n,k (the point is in contact iff b_k < u),
      f(u) = M (u − u^(n−½)) + Σ_k m_k max(0, u − b_k) = 0,
  f is piecewise linear and strictly increasing, so the root is unique and is found *exactly*
  (:func:`solve_wall_velocity`): sort the b_k below u^(n−½), add the points one at a time, each time
  u = (M u^(n−½) + Σ m_k b_k)/(M + Σ m_k), until u ≤ the next b_k. Chosen over a fixed-point iteration
  u ← u^(n−½) − J(u)/M, which diverges when the contact mass exceeds M (a light wall: slope Σm/M > 1),
  and over Newton, which needs a tolerance; sorting is exact, finite and costs K log K for the K
  points near the wall. The wall velocity kept is then u^(n+½) = u^(n−½) − J/M with J the impulse the
  points actually received, so the momentum of wall + points along n is conserved to round-off;
* friction (FRIC) as for the fixed wall, on the tangential velocity only (the wall moves along n
  only; the tangential friction impulse is taken by the wall's guidance, as for a fixed wall).
* A point whose velocity along n exceeds the wall's leaves it (no adhesion); SPH particles and FEM
  nodes tracked by the same wall share one wall velocity (one equation for all of them).

Energy of a moving wall: its kinetic energy ½ M u^(n+½)² is added to the glstat kinetic energy
(and so to the initial and the total energy); u^(n+½) is the velocity consistent with the reported
velocity of the points resting on it. Its stonewall energy is the energy the contact *dissipates*:
per step, the drop of the kinetic energy of the relative motion of the wall and the contacting
points in their centre-of-mass frame,
    E_rel = ½ Σ m_k w_k² − ½ (Σ m_k w_k)² / (M + Σ m_k),  w_k = v_n,k − u  (relative normal velocity),
before the step (v^(n−½), u^(n−½); as for the fixed wall the kick of a point already resting on the
wall is not counted) minus after it (v^(n+½), u^(n+½)), plus the tangential energy the friction
removes, ½ m_k (|v_t,kicked|² − |v_t,new|²). For a point resting on the wall w = 0 before and after:
no energy; a point of mass m arriving at relative speed w loses ½ m M/(m + M) w² over its impact,
the energy of a perfectly inelastic impact on a free mass; for M → ∞ E_rel is ½ Σ m w², the normal
part of the fixed wall's measure (which also counts the change of the tangential velocity between
v^(n−½) and v^(n+½), i.e. the tangential kick of a point sliding on it, even with FRIC = 0).
rwforc reports for a moving wall also its displacement d along n and its velocity u^(n+½)
(:mod:`sphrun.output.history`).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def _off_rectangle(d0, d1, d2, lvec, mvec, lenl, lenm):
    """True when the point at offset d from the wall's tail lies outside a _FINITE wall's rectangle."""
    sl = d0 * lvec[0] + d1 * lvec[1] + d2 * lvec[2]
    sm = d0 * mvec[0] + d1 * mvec[1] + d2 * mvec[2]
    return (lenl > 0.0 and (sl < 0.0 or sl > lenl)) or (lenm > 0.0 and (sm < 0.0 or sm > lenm))


@njit(cache=True, inline="always")
def _gap(x, v, thick, k, point, normal, finite, lvec, mvec, lenl, lenm):
    """(on the wall's rectangle, gap (x_k − T)·n − t_k, normal velocity v_k·n) of point k."""
    d0 = x[k, 0] - point[0]
    d1 = x[k, 1] - point[1]
    d2 = x[k, 2] - point[2]
    if finite and _off_rectangle(d0, d1, d2, lvec, mvec, lenl, lenm):
        return False, 0.0, 0.0
    gap0 = d0 * normal[0] + d1 * normal[1] + d2 * normal[2] - thick[k]
    vn = v[k, 0] * normal[0] + v[k, 1] * normal[1] + v[k, 2] * normal[2]
    return True, gap0, vn


@njit(cache=True)
def apply_wall(x, v, vold, m, thick, active, idx, point, normal, fric, finite, lvec, mvec, lenl, lenm, dt, out):
    """Constrain points ``idx``; out = [fx, fy, fz, energy, contacts] of this step. The loop is compiled
    twice, with ``finite`` a constant in each: with the rectangle test merely present in the loop the
    loop over 4000 points that are off the wall took 146 µs, without it 16 µs (measured)."""
    if finite:
        _apply_wall(x, v, vold, m, thick, active, idx, point, normal, fric, True, lvec, mvec, lenl, lenm, dt, out)
    else:
        _apply_wall(x, v, vold, m, thick, active, idx, point, normal, fric, False, lvec, mvec, lenl, lenm, dt, out)


@njit(cache=True, inline="always")
def _apply_wall(x, v, vold, m, thick, active, idx, point, normal, fric, finite, lvec, mvec, lenl, lenm, dt, out):
    fx = 0.0
    fy = 0.0
    fz = 0.0
    en = 0.0
    nc = 0
    for t in range(idx.shape[0]):
        k = idx[t]
        if not active[k]:
            continue
        on, gap0, vn = _gap(x, v, thick, k, point, normal, finite, lvec, mvec, lenl, lenm)
        if not on:
            continue
        if gap0 + dt * vn >= 0.0:
            continue
        vnew = -gap0 / dt
        dvn = vnew - vn
        if dvn <= 0.0:
            continue
        e0 = vold[k, 0] * vold[k, 0] + vold[k, 1] * vold[k, 1] + vold[k, 2] * vold[k, 2]
        dv0 = dvn * normal[0]
        dv1 = dvn * normal[1]
        dv2 = dvn * normal[2]
        kick_t = 0.0  # with friction: the tangential kick of the step, which the friction may take back
        if fric > 0.0:
            t0 = v[k, 0] - vn * normal[0]
            t1 = v[k, 1] - vn * normal[1]
            t2 = v[k, 2] - vn * normal[2]
            vt = np.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
            von = vold[k, 0] * normal[0] + vold[k, 1] * normal[1] + vold[k, 2] * normal[2]
            kick_t = vt * vt - (e0 - von * von)
            if vt > 0.0:
                red = min(vt, fric * dvn) / vt
                dv0 -= red * t0
                dv1 -= red * t1
                dv2 -= red * t2
        v[k, 0] += dv0
        v[k, 1] += dv1
        v[k, 2] += dv2
        e1 = v[k, 0] * v[k, 0] + v[k, 1] * v[k, 1] + v[k, 2] * v[k, 2]
        en += 0.5 * m[k] * (e0 - e1 + kick_t)
        fx -= m[k] * dv0 / dt
        fy -= m[k] * dv1 / dt
        fz -= m[k] * dv2 / dt
        nc += 1
    out[0] = fx
    out[1] = fy
    out[2] = fz
    out[3] = en
    out[4] = nc


# --------------------------------------------------------------------------------------------------
# RIGIDWALL_PLANAR_MOVING
# --------------------------------------------------------------------------------------------------
@njit(cache=True)
def wall_breakpoints(x, v, m, thick, active, idx, point, normal, finite, lvec, mvec, lenl, lenm, dt, u_old):
    """(b_k, m_k) of the tracked active points that are in contact for some u < u_old:
    b_k = g_k/Δt + v_n,k < u_old (g_k the gap to the wall's plane through ``point``). Compiled per value
    of ``finite``, as :func:`apply_wall` (the same loop was 9× slower with the rectangle test in it)."""
    if finite:
        return _wall_breakpoints(x, v, m, thick, active, idx, point, normal, True, lvec, mvec, lenl, lenm, dt, u_old)
    return _wall_breakpoints(x, v, m, thick, active, idx, point, normal, False, lvec, mvec, lenl, lenm, dt, u_old)


@njit(cache=True, inline="always")
def _wall_breakpoints(x, v, m, thick, active, idx, point, normal, finite, lvec, mvec, lenl, lenm, dt, u_old):
    nb = 0
    b = np.empty(idx.shape[0])
    mb = np.empty(idx.shape[0])
    for t in range(idx.shape[0]):
        k = idx[t]
        if not active[k]:
            continue
        on, gap0, vn = _gap(x, v, thick, k, point, normal, finite, lvec, mvec, lenl, lenm)
        if not on:
            continue
        bk = gap0 / dt + vn
        if bk < u_old:
            b[nb] = bk
            mb[nb] = m[k]
            nb += 1
    return b[:nb], mb[:nb]


@njit(cache=True)
def solve_wall_velocity(mass, u_old, b, mb):
    """The root of f(u) = M (u − u_old) + Σ_k m_k max(0, u − b_k) (piecewise linear, strictly
    increasing): exact, by adding the points in increasing b_k (see the module docstring)."""
    order = np.argsort(b)
    sm = 0.0
    smb = 0.0
    u = u_old
    for j in range(order.shape[0]):
        k = order[j]
        if u <= b[k]:
            break
        sm += mb[k]
        smb += mb[k] * b[k]
        u = (mass * u_old + smb) / (mass + sm)
    return u


@njit(cache=True)
def apply_moving_wall(x, v, vold, m, thick, active, idx, point, normal, fric, finite, lvec, mvec, lenl, lenm, dt,
                      u_old, u_new, out):
    """Constrain points ``idx`` against the wall through ``point`` moving at ``u_new`` during the step.

    Adds to out = [fx, fy, fz, contacts, J (impulse on the points along n), Σm, Σm w, Σm w², Σm w',
    Σm w'², friction energy] (w, w' relative normal velocities before / after, see the module).
    Compiled per value of ``finite``, as :func:`apply_wall`."""
    if finite:
        _apply_moving_wall(x, v, vold, m, thick, active, idx, point, normal, fric, True, lvec, mvec, lenl, lenm, dt,
                           u_old, u_new, out)
    else:
        _apply_moving_wall(x, v, vold, m, thick, active, idx, point, normal, fric, False, lvec, mvec, lenl, lenm, dt,
                           u_old, u_new, out)


@njit(cache=True, inline="always")
def _apply_moving_wall(x, v, vold, m, thick, active, idx, point, normal, fric, finite, lvec, mvec, lenl, lenm, dt,
                       u_old, u_new, out):
    for t in range(idx.shape[0]):
        k = idx[t]
        if not active[k]:
            continue
        on, gap0, vn = _gap(x, v, thick, k, point, normal, finite, lvec, mvec, lenl, lenm)
        if not on:
            continue
        if not (gap0 / dt + vn < u_new):  # the same test as in wall_breakpoints
            continue
        vnew = u_new - gap0 / dt
        dvn = vnew - vn
        if dvn <= 0.0:
            continue
        wold = vold[k, 0] * normal[0] + vold[k, 1] * normal[1] + vold[k, 2] * normal[2] - u_old
        t0 = v[k, 0] - vn * normal[0]
        t1 = v[k, 1] - vn * normal[1]
        t2 = v[k, 2] - vn * normal[2]
        et0 = t0 * t0 + t1 * t1 + t2 * t2
        dv0 = dvn * normal[0]
        dv1 = dvn * normal[1]
        dv2 = dvn * normal[2]
        red = 0.0
        if fric > 0.0:
            vt = np.sqrt(et0)
            if vt > 0.0:
                red = min(vt, fric * dvn) / vt
                dv0 -= red * t0
                dv1 -= red * t1
                dv2 -= red * t2
        v[k, 0] += dv0
        v[k, 1] += dv1
        v[k, 2] += dv2
        mk = m[k]
        wnew = v[k, 0] * normal[0] + v[k, 1] * normal[1] + v[k, 2] * normal[2] - u_new
        out[0] -= mk * dv0 / dt
        out[1] -= mk * dv1 / dt
        out[2] -= mk * dv2 / dt
        out[3] += 1.0
        out[4] += mk * dvn
        out[5] += mk
        out[6] += mk * wold
        out[7] += mk * wold * wold
        out[8] += mk * wnew
        out[9] += mk * wnew * wnew
        out[10] += 0.5 * mk * et0 * (1.0 - (1.0 - red) * (1.0 - red))


def wall_start(w, ws) -> None:
    """Initial state of a moving wall (idempotent): mass M, velocity V0, displacement 0."""
    if w.moving is not None and ws.mass == 0.0:
        ws.mass = float(w.moving[0])
        ws.velocity = float(w.moving[1])
        ws.position = 0.0
        ws.kinetic_energy = 0.5 * ws.mass * ws.velocity ** 2


def wall_point(w, ws) -> np.ndarray:
    """A point on the wall's current plane: T0 (fixed wall), T0 + d n (moving wall)."""
    p = np.asarray(w.point, dtype=np.float64)
    if w.moving is None:
        return p
    return p + ws.position * np.asarray(w.normal, dtype=np.float64)


def wall_kinetic_energy(walls, states) -> float:
    """Σ ½ M u² of the moving walls (0.0 without one); starts walls not started yet."""
    e = 0.0
    for w, ws in zip(walls, states):
        if w.moving is not None:
            wall_start(w, ws)
            e += ws.kinetic_energy
    return e


def moving_wall_step(w, ws, dt: float, t: float, point_sets) -> None:
    """One constraint step of the moving wall ``w`` (state ``ws``): solve its velocity u^(n+½) together
    with the tracked points, constrain them, advance its plane by Δt u^(n+½), update force, energies.

    ``point_sets``: (x, v^(n+½) kicked (changed in place), v^(n−½), m, contact thickness, active, tracked
    indices) for the SPH particles and the FEM nodes the wall tracks."""
    wall_start(w, ws)
    u_old = ws.velocity
    acting = w.birth <= t <= w.death and len(point_sets) > 0
    ws.force[:] = 0.0
    ws.normal_force = 0.0
    if acting:
        n = np.asarray(w.normal, dtype=np.float64)
        point = wall_point(w, ws)
        if w.finite is not None:
            lvec, mvec = np.asarray(w.finite[0], dtype=np.float64), np.asarray(w.finite[1], dtype=np.float64)
            lenl, lenm = float(w.finite[2]), float(w.finite[3])
        else:
            lvec, mvec, lenl, lenm = np.zeros(3), np.zeros(3), 0.0, 0.0
        fin = w.finite is not None
        bs, ms = [], []
        for x, v, vold, m, thick, active, idx in point_sets:
            b, mb = wall_breakpoints(x, v, m, thick, active, idx, point, n, fin, lvec, mvec, lenl, lenm, dt, u_old)
            bs.append(b)
            ms.append(mb)
        b, mb = np.concatenate(bs), np.concatenate(ms)
        if len(b):
            u_new = solve_wall_velocity(ws.mass, u_old, b, mb)
            out = np.zeros(11)
            for x, v, vold, m, thick, active, idx in point_sets:
                apply_moving_wall(x, v, vold, m, thick, active, idx, point, n, float(w.fric), fin, lvec, mvec, lenl,
                                  lenm, dt, u_old, u_new, out)
            u_final = u_old - out[4] / ws.mass  # the impulse the points received, taken from the wall
            ws.force[:] = out[:3]
            ws.normal_force = float(-(out[:3] @ n))
            tot = ws.mass + out[5]
            e_before = 0.5 * (out[7] - out[6] ** 2 / tot) if out[5] > 0.0 else 0.0
            e_after = 0.5 * (out[9] - out[8] ** 2 / tot) if out[5] > 0.0 else 0.0
            ws.energy += float(e_before - e_after + out[10])
            ws.velocity = float(u_final)
    ws.position += dt * ws.velocity
    ws.kinetic_energy = 0.5 * ws.mass * ws.velocity ** 2


@njit(cache=True)
def rest_velocity(x, a, v, thick, active, idx, point, normal, dt):
    """Reported velocity of points resting on a wall: an active point at the contact distance
    (gap ≤ 1e-9 t_k) whose acceleration points into the wall drops that part of ½Δt a from v."""
    for q in range(len(idx)):
        k = idx[q]
        if not active[k]:
            continue
        gap = ((x[k, 0] - point[0]) * normal[0] + (x[k, 1] - point[1]) * normal[1]
               + (x[k, 2] - point[2]) * normal[2]) - thick[k]
        an = a[k, 0] * normal[0] + a[k, 1] * normal[1] + a[k, 2] * normal[2]
        if gap <= 1e-9 * thick[k] and an < 0.0:
            f = 0.5 * dt * an
            v[k, 0] -= f * normal[0]
            v[k, 1] -= f * normal[1]
            v[k, 2] -= f * normal[2]
