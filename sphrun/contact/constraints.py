"""Constraints the integrator applies to every body: SPC, rigid walls (fixed and moving), MAXV,
symmetry planes and ghost walls.

Each constraint acts on the bodies of :mod:`sphrun.solver.body` through their protocol only, so a
wall acts on SPH particles and FEM nodes through one path. In a cycle (sphrun.solver.integrator):

* ``velocities(dt, t)`` after the kick, on v^(n+½), in this order: SPC (fixed dofs get zero
  velocity), every rigid wall (:mod:`sphrun.contact.rigidwall`: kinematic contact on each body's
  ``wall_points``; a moving wall solves its own velocity together with all the points it tracks),
  MAXV (``*CONTROL_SPH`` MAXV > 0 deactivates particles faster than MAXV, < 0 caps their speed);
* ``accelerations()`` after the force pass: a fixed dof has zero acceleration (its reaction
  cancels the force), so the reported velocity of a fixed dof is zero too;
* energies: the stonewall energy of the walls and ½ M u² of the moving walls (glstat);
* ``ghosts`` (:class:`sphrun.contact.ghostwall.Reflections`: symmetry planes, :mod:`sphrun.contact.symmetry`,
  and the walls of ``*SPHRUN_RIGIDWALL_GHOST`` while their particles are in contact): reflected rows
  added to an SPH body's neighbour tables; its ``accelerations()`` books the ghost walls' share of the
  force pass in their rwforc force (it acts first, before SPC).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .rigidwall import apply_wall, moving_wall_step, wall_kinetic_energy
from .ghostwall import GhostFriction, Reflections


class SPC:
    """``*BOUNDARY_SPC`` fixed dofs of every body."""

    def __init__(self, bodies):
        self.sets = []
        for b in bodies:
            idx, mask = b.spc_dofs()
            if len(idx):
                self.sets.append((b, idx, mask))

    def velocities(self, dt: float, t: float) -> None:
        for b, idx, mask in self.sets:
            b.vh[idx] = np.where(mask, 0.0, b.vh[idx])

    def accelerations(self) -> None:
        for b, idx, mask in self.sets:
            a = b.acceleration
            a[idx] = np.where(mask, 0.0, a[idx])


class RigidWalls:
    """Every ``*RIGIDWALL_PLANAR`` (fixed, ``_FINITE``, ``_FORCES``, ``_MOVING``) on every body."""

    def __init__(self, model, state, bodies):
        self.walls = model.walls
        self.state = state
        self.bodies = bodies
        self.icont = model.control.icont

    def _sets(self, w) -> list:
        sets = [b.wall_points(w, self.icont) for b in self.bodies]
        return [s for s in sets if s is not None]

    def velocities(self, dt: float, t: float) -> None:
        out = np.zeros(5)
        for w, ws in zip(self.walls, self.state.walls):
            sets = self._sets(w)
            if w.moving is not None:  # RIGIDWALL_PLANAR_MOVING: one wall velocity with all its points
                moving_wall_step(w, ws, dt, t, sets)
                continue
            if not (w.birth <= t <= w.death) or not sets:
                ws.force[:] = 0.0
                ws.normal_force = 0.0
                continue
            n = np.asarray(w.normal, dtype=np.float64)
            if w.finite is not None:
                lvec, mvec, lenl, lenm = np.asarray(w.finite[0]), np.asarray(w.finite[1]), w.finite[2], w.finite[3]
            else:
                lvec, mvec, lenl, lenm = np.zeros(3), np.zeros(3), 0.0, 0.0
            point = np.asarray(w.point, dtype=np.float64)
            total = np.zeros(5)
            for x, v, vold, m, thick, held, idx in sets:
                apply_wall(x, v, vold, m, thick, held, idx, point, n, w.fric, w.finite is not None, lvec, mvec,
                           lenl, lenm, dt, out)
                total += out
            ws.force[:] = total[:3]
            ws.normal_force = float(-(total[:3] @ n))
            ws.energy += float(total[3])

    def accelerations(self) -> None:
        pass

    def stonewall_energy(self) -> float:
        return float(sum(w.energy for w in self.state.walls))

    def kinetic_energy(self) -> float:
        return wall_kinetic_energy(self.walls, self.state.walls)  # moving rigid walls, ½ M u²


class MaxVelocity:
    """``*CONTROL_SPH`` MAXV on the SPH bodies: > 0 deactivates faster particles, < 0 caps the speed."""

    def __init__(self, maxv: float, bodies):
        self.maxv = float(maxv)
        self.bodies = [b for b in bodies if b.kind == "sph"]
        self._over = {}  # per body: the mask max_velocity marks (kept clear between cycles)

    def velocities(self, dt: float, t: float) -> None:
        maxv = self.maxv
        for b in self.bodies:
            over = self._over.get(id(b))
            if over is None or len(over) != len(b.vh):
                over = self._over[id(b)] = np.zeros(len(b.vh), dtype=np.bool_)
            if max_velocity(b.vh, b.state.active, maxv, over):  # none over the limit: nothing more to do
                b.deactivate(over)
                over[:] = False

    def accelerations(self) -> None:
        pass


@njit(cache=True)
def max_velocity(v, active, maxv, over):
    """MAXV on the velocities ``v`` (one compiled pass; the default 1e15 finds nothing): ``maxv`` > 0 marks
    the active particles faster than it in ``over`` and returns their count; < 0 scales those faster than
    −maxv down to that speed in place and returns 0. The speed is sqrt((v0² + v1²) + v2²), as NumPy's."""
    count = 0
    for i in range(v.shape[0]):
        s = np.sqrt((v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1]) + v[i, 2] * v[i, 2])
        if maxv > 0.0:
            if s > maxv and active[i]:
                over[i] = True
                count += 1
        elif s > -maxv:
            f = -maxv / s
            v[i, 0] *= f
            v[i, 1] *= f
            v[i, 2] *= f
    return count


class Constraints:
    """The constraints of one Model, in the order they act."""

    def __init__(self, model, state, bodies):
        self.walls = RigidWalls(model, state, bodies)
        self.items = [SPC(bodies), self.walls]
        if model.control.maxv != 0.0:
            self.items.append(MaxVelocity(model.control.maxv, bodies))
        # the ghost rows of the SPH bodies: symmetry planes and ghost walls (contact.ghostwall); first, so the
        # ghost walls' share of the force pass is taken before SPC zeroes accelerations
        reflect = bool(model.symmetry) or any(w.ghost for w in model.walls)
        self.ghosts = Reflections(model.symmetry, model.walls, state, bodies) if reflect else None
        if self.ghosts is not None:
            self.items.insert(0, self.ghosts)
            if any(w.ghost and w.fric > 0.0 for w in model.walls):  # after the kinematic walls, before MAXV
                self.items.insert(self.items.index(self.walls) + 1, GhostFriction(self.ghosts))

    def velocities(self, dt: float, t: float) -> None:
        for c in self.items:
            c.velocities(dt, t)

    def accelerations(self) -> None:
        for c in self.items:
            c.accelerations()
