"""The explicit time loop for SPH parts (central difference / leapfrog, sph-theory §13.2).

State at cycle n: x^n, v^(n−½), σ^n, ρ^n, h^n, e^n. One cycle:

1. Δt^(n+½) = TSSFAC · min_i h_i / (c_i + |v_i|) over interacting particles (c the plane-wave
   speed sqrt((K + 4G/3)/ρ), sph-theory §13.1);
2. kick  v^(n+½) = v^(n−½) + Δt^n a^n, Δt^n = ½(Δt^(n−½) + Δt^(n+½)) (start-up v^(½) = v^0 + ½Δt a^0);
3. constraints on v^(n+½): SPC, rigid walls (kinematic, contact thickness half a spacing), MAXV;
4. drift x^(n+1) = x^n + Δt^(n+½) v^(n+½); neighbour lists rebuilt when due (NCBS / skin);
5. rate pass at x^(n+1) with v^(n+½): velocity gradient L; ρ^(n+1) = ρ^n exp(−Δt tr L);
   σ^(n+1) by the material (Jaumann rate, hypo-elastic trial, return mapping);
   e^(n+1) = e^n + Δt [ ½(σ^n + σ^(n+1)) : D / ρ + q ] (stress power, mid-point rule, plus the
   artificial-viscosity heating q of the force pass);
   h^(n+1): DERIV 0 dh/dt = h ∇·v/3 (integrated exactly: h ← h exp(Δt tr L / 3)); DERIV 1 the
   printed law dh/dt = h (∇·v)^(1/3)/3 with a sign-preserving cube root (dimensionally inconsistent;
   implemented as printed and flagged in the run log); clamped to [HMIN·h0, HMAX·h0];
6. force pass at x^(n+1): a^(n+1), q^(n+1);
7. output velocity v^(n+1) = v^(n+½) + ½Δt^(n+½) a^(n+1); kinetic energy from it.

Solid parts (hexahedra, :mod:`sphrun.fem`) run in the same cycle: the step is the minimum of the SPH
and the element steps; the nodes are kicked, constrained (SPC, the same rigid walls with contact
thickness 0) and drifted with the particles; their rate pass takes the strain rate at
x^(n+½) = x^(n+1) − ½Δt v^(n+½) and the same material update; their force pass gives a^(n+1); the
energies, State, writers, termination and stop reasons are shared (:mod:`sphrun.fem.solid`).
SPH–solid contact is not computed: particles and elements of one deck do not interact.

Termination (run.json stop_reason): ``endtim``, ``endcyc``; ``dtmin`` (Δt < DTMIN·Δt0, unless
ERODE = 1, which deactivates those particles instead), ``energy`` (ENDENG: |ratio − 1| above ENDENG
percent), ``nonfinite`` (NaN/inf in positions or velocities), ``interrupted`` (Ctrl-C), ``error``.
The loop never writes files or prints: the writers and an optional observer are passed in.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .. import kernels, materials
from ..contact.rigidwall import apply_wall, moving_wall_step, rest_velocity, wall_kinetic_energy, wall_point
from ..contact.symmetry import build_ghosts, refresh_ghosts
from ..errors import SolverError
from ..model.model import SOLID, SPH, Model
from ..sph.neighbours import NeighbourCache, half_lists
from ..sph import forms, pairs
from . import steps
from .state import PartSums, State, WallState

_NO_B = np.zeros((1, 3, 3))  # placeholder B of the forms without renormalisation (never read)
STOP_EXIT = {"endtim": 0, "endcyc": 0, "dtmin": 3, "nonfinite": 3, "energy": 3, "error": 3, "interrupted": 130}


@dataclass
class RunResult:
    stop_reason: str
    message: str
    state: State
    cycles: int
    wall_s: float
    particle_steps_per_s: float
    neighbour_builds: int


class SPHRun:
    """Arrays and stages of one SPH run (CONTROL_SPH FORM 0, 1, 2, 3, 5, 6: sphrun.sph.forms)."""

    def __init__(self, model: Model):
        try:  # the FORM is resolved once into three switches the pair loops read
            self.form = forms.spec(model.control.form)
        except ValueError as exc:
            raise SolverError(str(exc)) from None
        self._B = None  # renormalisation matrices of real + ghost particles (renormalised forms)
        self._B_inter = None
        self.renorm_stats = {"passes": 0, "fallbacks": 0, "max_fallbacks": 0}
        self.model = model
        c = model.control
        P = model.particles
        n = len(P)
        self.n = n
        self.mass = P.mass.copy()
        self.rho0 = P.rho0.copy()
        self.h0 = P.h0.copy()
        self.kid = np.zeros(n, dtype=np.int64)
        self.hmin = np.zeros(n)
        self.hmax = np.zeros(n)
        self.start_t = np.zeros(n)
        self.death_t = np.full(n, np.inf)
        self.part_ids = np.zeros(n, dtype=np.int64)
        self.props = []
        for p in model.sph_parts:
            sl = slice(p.start, p.stop)
            if p.material.kind not in materials.IMPLEMENTED:
                raise SolverError(f"part {p.pid}: {p.material.name} is not implemented in the solver yet")
            self.kid[sl] = p.section.kernel
            self.hmin[sl] = p.section.hmin * p.h0
            self.hmax[sl] = p.section.hmax * p.h0
            self.start_t[sl] = max(p.section.start, c.sph_start)
            self.death_t[sl] = min(p.section.death, c.sph_death)
            self.part_ids[sl] = p.pid
            self.props.append((p, materials.pack(p.material, p.eos)))
        self.all_cubic = bool(n) and bool(np.all(self.kid == kernels.CUBIC))  # vectorised passes
        self.kappa = np.array([kernels.support(int(k)) for k in self.kid]) if n else np.zeros(0)
        self.thick = 0.5 * P.spacing  # contact thickness: half the particle spacing (generator pitch)
        st = State()
        st.x = P.x.copy()
        st.x0 = P.x.copy()
        st.v = P.v.copy()
        st.a = np.zeros((n, 3))
        st.rho = P.rho0.copy()
        st.h = P.h0.copy()
        st.s = np.zeros((n, 3, 3))
        st.p = np.zeros(n)
        st.epsp = np.zeros(n)
        st.eps = np.zeros((n, 3, 3))
        st.e = np.zeros(n)
        st.yield_stress = np.zeros(n)
        st.nneigh = np.zeros(n, dtype=np.int64)
        st.active = np.ones(n, dtype=bool)
        st.walls = [WallState(w.wid) for w in model.walls]
        st.parts = [PartSums(p.pid) for p in model.parts]
        st.endtim = c.endtim
        self.state = st
        self.vh = P.v.copy()  # v^(n-1/2)
        self.back = np.zeros((n, 3, 3))
        self.failed = np.zeros(n, dtype=bool)
        self.temp = np.zeros(n)  # temperature (MAT_015 with CP > 0; TR initially)
        self.damage = np.zeros(n)  # Johnson-Cook damage
        for p, props in self.props:
            self.temp[p.start:p.stop] = materials.initial_temperature(p.material.kind, props)
        self.L = np.zeros((n, 3, 3))
        self.heat = np.zeros(n)
        self._w_old = np.zeros(n)
        self._sums = np.zeros(6)
        self._tables: dict[int, np.ndarray] = {}  # packed tables of the pair passes, by width
        self.c = np.zeros(n)
        h_ref = float(self.h0[self.h0 > 0].min()) if n and (self.h0 > 0).any() else 1.0
        # Verlet skin (see NeighbourCache): exact lists, fewer rebuilds. 0.3 h: the pair passes reject the
        # extra entries before the square root, so halving the builds of 0.15 h (Taylor bar: 50 -> 26 in
        # 400 cycles) costs little (bench/README.md)
        self.skin = 0.3 * h_ref
        self.cache = NeighbourCache(c.ncbs, self.skin)
        self.width = max(int(c.nmneigh), 8)
        self.lists = None  # sph.neighbours.HalfLists (each pair once, slab colouring)
        self.spacing = P.spacing.copy()
        self._R = np.zeros((n, 6)) if c.as_eps > 0 else np.zeros((0, 6))  # artificial stress R (+ ghosts)
        self._M = np.zeros((n, 6)) if forms.spec(c.form).renormalise else np.zeros((0, 6))
        self._nc = np.zeros(n, dtype=np.int64)
        self.xsph_dv = np.zeros((n, 3)) if c.xsph > 0 else np.zeros((0, 3))
        self.ghost_src = np.zeros(0, dtype=np.int64)
        self.ghost_M = np.zeros((0, 3, 3))
        self.ghost_b = np.zeros((0, 3))
        self.notes: list[str] = []
        if c.deriv == 1:
            self.notes.append("DERIV = 1: dh/dt = h (div v)^(1/3) / 3 as printed in the seed paper; the law is "
                              "dimensionally inconsistent, LS-DYNA's exact form is unpublished (unverified)")
        spc = model.spc
        self.spc_idx = spc.particles
        self.spc_mask = spc.particle_dofs
        # solid parts (FEM reference engine): same cycle, walls, writers; see sphrun.fem.solid
        self.fem = None
        if len(model.hexes):
            from ..fem.solid import SolidParts

            self.fem = SolidParts(model, st)
            self.notes += self.fem.notes
            if n:
                self.notes.append("SPH parts and solid parts run side by side in one time loop; SPH-solid "
                                  "contact is not computed (the particles and the elements do not interact)")
            for line in self.notes:  # echoed in run.log (interpretations)
                if line not in model.interpretations:
                    model.interpretations.append(line)

    # -- helpers ----------------------------------------------------------------------------------
    def interacting(self, t: float) -> np.ndarray:
        st = self.state
        return st.active & (t >= self.start_t) & (t <= self.death_t)

    def sound_speed(self) -> None:
        st = self.state
        for p, props in self.props:
            # plane-wave speed (or the EOS speed) at the current state, per part
            materials.sound_speeds(p.material.kind, props, st.rho, self.rho0, st.e, st.p, self.c, p.start, p.stop)

    def ext(self, inter: np.ndarray):
        """Arrays over real + ghost particles for the pair loops (no copy without symmetry planes)."""
        st = self.state
        g = len(self.ghost_src)
        if g == 0:
            return (st.x, self.vh, self.mass, st.rho, st.h, self.kid, st.s, st.p, self.c, inter,
                    self.part_ids)
        src = self.ghost_src
        n = self.n
        x = np.empty((n + g, 3))
        v = np.empty((n + g, 3))
        s = np.empty((n + g, 3, 3))
        x[:n] = st.x
        v[:n] = self.vh
        s[:n] = st.s
        refresh_ghosts(n, src, self.ghost_M, self.ghost_b, x, v, s)

        def cat(a):
            return np.concatenate([a, a[src]])

        return (x, v, cat(self.mass), cat(st.rho), cat(st.h), cat(self.kid), s, cat(st.p), cat(self.c),
                cat(inter), cat(self.part_ids))

    def table(self, inter: np.ndarray, fluid: bool, stress: bool) -> np.ndarray:
        """The packed particle table of one pair pass (sph.pairs.pack), real rows then ghost rows."""
        x, v, m, rho, h, kid, s, p, c, it, _ = self.ext(inter)
        g = len(self.ghost_src)
        sp = self.spacing if not g else np.concatenate([self.spacing, self.spacing[self.ghost_src]])
        on = self.model.control.as_eps > 0
        R = self._R
        if stress and on:
            if len(R) != len(x):  # real + ghost rows
                R = self._R = np.empty((len(x), 6))
            pairs.artificial_stress(len(x), s, p, rho, self.model.control.as_eps, R)
        ncol = pairs.NCOL_AS if stress and on else pairs.NCOL
        P = self._tables.get(ncol)
        if P is None or P.shape[0] != len(x):  # kept between passes (no fresh pages every pass)
            P = self._tables[ncol] = np.empty((len(x), ncol))
        pairs.pack(len(x), x, v, m, rho, h, kid, s, p, c, it, sp, fluid, R, P)
        return P

    def neighbours(self, inter: np.ndarray, force: bool = False) -> None:
        st = self.state
        reach = self.kappa * st.h
        if not force and not self.cache.needs_rebuild(st.x, reach):
            self.cache.tick()
            return
        planes = self.model.symmetry
        if planes:
            band = float(reach[inter].max() if inter.any() else 0.0) + self.skin
            self.ghost_src, self.ghost_M, self.ghost_b = build_ghosts(st.x, inter, planes, band)
        src = self.ghost_src
        x = st.x if not len(src) else np.concatenate([st.x, np.einsum("gab,gb->ga", self.ghost_M, st.x[src])
                                                      + self.ghost_b])
        rr = reach if not len(src) else np.concatenate([reach, reach[src]])
        use = inter if not len(src) else np.concatenate([inter, inter[src]])
        part = self.part_ids if not len(src) else np.concatenate([self.part_ids, self.part_ids[src]])
        self.lists = half_lists(x, rr, part, use, self.n, self.model.control.cont, self.skin, self.width)
        self.width = self.lists.width
        self.cache.built(st.x, reach)

    def force_pass(self, t: float) -> None:
        st = self.state
        inter = self.interacting(t)
        self.sound_speed()
        ctl = self.model.control
        F = self.form
        P = self.table(inter, F.fluid, True)
        # B of the rate pass at these positions is reused (h and rho moved by one step's O(dt) change)
        B = self.renorm_matrices(inter, P, reuse=True) if F.renormalise else _NO_B
        hl = self.lists
        if self.all_cubic and not ctl.as_eps > 0:  # the vectorised pass (same equations)
            pairs.forces_cubic(self.n, P, hl.order, hl.sstart, hl.off, hl.nb, ctl.av_alpha, ctl.av_beta,
                               F.symmetric_h, F.fluid, F.renormalise, B, max(hl.maxrow, 1), st.a, self.heat)
        else:
            pairs.forces(self.n, P, hl.order, hl.sstart, hl.off, hl.nb, ctl.av_alpha, ctl.av_beta, F.symmetric_h,
                         F.fluid, F.renormalise, B, ctl.as_n, st.a, self.heat)
        st.a[~inter] = 0.0
        self.heat[~inter] = 0.0

    def renorm_matrices(self, inter, P, reuse: bool) -> np.ndarray:
        """B_i = M_i^-1 (guarded, sph.pairs.moment_matrices / inverse_moments) of real particles, reflected
        onto the ghosts like the stress (B' = M B M^T); computed once per cycle in the rate pass."""
        if reuse and self._B is not None and len(self._B) == len(P) and np.array_equal(self._B_inter, inter):
            return self._B
        n = self.n
        B = np.empty((len(P), 3, 3))
        status = np.zeros(n, dtype=np.int64)
        hl = self.lists
        pairs.moment_matrices(n, P, hl.order, hl.sstart, hl.off, hl.nb, self.form.symmetric_h, self.form.fluid,
                              self._M, self._nc)
        pairs.inverse_moments(n, self._M, self._nc, forms.MIN_NEIGHBOURS, forms.COND_MAX, B, status)
        if len(P) > n:
            src, Mg = self.ghost_src, self.ghost_M
            B[n:] = np.einsum("gab,gbc,gdc->gad", Mg, B[src], Mg)
        nf = int(np.count_nonzero(status[inter]))
        rs = self.renorm_stats
        rs["passes"] += 1
        rs["fallbacks"] += nf
        rs["max_fallbacks"] = max(rs["max_fallbacks"], nf)
        self._B, self._B_inter = B, inter.copy()
        return B

    def rate_pass(self, t: float, dt: float) -> None:
        st = self.state
        inter = self.interacting(t)
        F = self.form
        P = self.table(inter, F.fluid, False)
        B = self.renorm_matrices(inter, P, reuse=False) if F.renormalise else _NO_B
        hl = self.lists
        if self.all_cubic:
            pairs.velocity_gradient_cubic(self.n, P, hl.order, hl.sstart, hl.off, hl.nb, F.symmetric_h, F.fluid,
                                          F.renormalise, B, max(hl.maxrow, 1), self.L)
        else:
            pairs.velocity_gradient(self.n, P, hl.order, hl.sstart, hl.off, hl.nb, F.symmetric_h, F.fluid,
                                    F.renormalise, B, self.L)
        L = self.L
        n = self.n
        w_old = self._w_old
        steps.stress_power(n, st.s, st.p, L, w_old)
        steps.advance_density(n, inter, L, dt, st.rho)
        for part, props in self.props:
            materials.update(part.material.kind, props, dt, L, st.s, st.p, st.epsp, self.back, st.eps,
                             st.yield_stress, self.failed, part.start, part.stop, st.rho, self.rho0, st.e,
                             self.temp, self.damage)
        deriv0 = self.model.control.deriv == 0
        if not deriv0:  # DERIV 1 (before the clamp in advance_energy_and_h)
            trL = L[:, 0, 0] + L[:, 1, 1] + L[:, 2, 2]
            st.h[inter] += dt * st.h[inter] * np.cbrt(trL[inter]) / 3.0
        steps.advance_energy_and_h(n, inter, L, st.s, st.p, st.rho, self.heat, w_old, dt, deriv0, self.hmin,
                                   self.hmax, st.e, st.h)
        # failure -> deactivation per CONTROL_SPH IEROD (0: particles stay active, deviator zeroed)
        if self.model.control.ierod in (1, 2, 3) and self.failed.any():
            newly = self.failed & st.active
            if newly.any():
                self.deactivate(newly)

    def deactivate(self, mask: np.ndarray) -> None:
        st = self.state
        st.eroded_kinetic_energy += float(0.5 * (self.mass[mask] * (st.v[mask] ** 2).sum(axis=1)).sum())
        st.eroded_internal_energy += float((self.mass[mask] * st.e[mask]).sum())
        st.active[mask] = False
        st.s[mask] = 0.0
        st.p[mask] = 0.0

    def stable_dt(self, t: float) -> tuple[float, str]:
        """One step for the whole model: the smaller of the SPH and the element steps (sph-theory §13.1)."""
        dt, what = self._sph_stable_dt(t)
        if self.fem is not None:
            dt_e, what_e = self.fem.stable_dt(self.model.control.tssfac)
            if dt_e < dt:
                return dt_e, what_e
        return dt, what

    def _sph_stable_dt(self, t: float) -> tuple[float, str]:
        st = self.state
        inter = self.interacting(t)
        # the sound speeds of this state were set by the force pass that produced it
        dt_i, k = steps.sph_time_step(self.n, inter, self.c, self.vh, st.h)
        if k < 0:
            return math.inf, "none"
        pid = int(self.part_ids[k])
        return self.model.control.tssfac * float(dt_i), f"sph {int(self.model.particles.ids[k])} of part {pid}"

    def wall_output_velocity(self, dt: float) -> None:
        """A particle resting on a wall does not accelerate into it: drop that part of ½Δt a from st.v."""
        st = self.state
        for j, w in enumerate(self.model.walls):
            k = w.particles
            if not len(k) or not (w.birth <= st.t <= w.death):
                continue
            rest_velocity(st.x, st.a, st.v, self.thick, st.active, k, np.asarray(wall_point(w, st.walls[j]), float),
                          np.asarray(w.normal, float), dt)

    def fix_spc_acceleration(self) -> None:
        """Constrained dofs have zero acceleration (so the reported velocity is zero too)."""
        if len(self.spc_idx):
            a = self.state.a
            a[self.spc_idx] = np.where(self.spc_mask, 0.0, a[self.spc_idx])

    def constraints(self, dt: float, vold: np.ndarray) -> None:
        st = self.state
        v = self.vh
        if len(self.spc_idx):
            v[self.spc_idx] = np.where(self.spc_mask, 0.0, v[self.spc_idx])
        fem = self.fem
        if fem is not None:
            fem.spc()
        out = np.zeros(5)
        for w, ws in zip(self.model.walls, st.walls):
            on_nodes = fem is not None and len(w.nodes) > 0
            if w.moving is not None:  # RIGIDWALL_PLANAR_MOVING: one wall velocity with all its points
                held = st.active if self.model.control.icont == 1 else np.ones(self.n, dtype=bool)
                sets = [(st.x, v, vold, self.mass, self.thick, held, w.particles)] if len(w.particles) else []
                moving_wall_step(w, ws, dt, st.t, sets + ([fem.wall_points(w)] if on_nodes else []))
                continue
            if not (w.birth <= st.t <= w.death) or not (len(w.particles) or on_nodes):
                ws.force[:] = 0.0
                ws.normal_force = 0.0
                continue
            n = np.asarray(w.normal)
            if w.finite is not None:
                lvec, mvec, lenl, lenm = np.asarray(w.finite[0]), np.asarray(w.finite[1]), w.finite[2], w.finite[3]
            else:
                lvec, mvec, lenl, lenm = np.zeros(3), np.zeros(3), 0.0, 0.0
            total = np.zeros(5)
            if len(w.particles):
                # CONTROL_SPH ICONT = 0 (default): the wall still acts on deactivated particles
                held = st.active if self.model.control.icont == 1 else np.ones(self.n, dtype=bool)
                apply_wall(st.x, v, vold, self.mass, self.thick, held, w.particles, np.asarray(w.point), n,
                           w.fric, w.finite is not None, lvec, mvec, lenl, lenm, dt, out)
                total += out
            if on_nodes:  # FEM nodes: contact thickness 0
                fem.wall(w, n, lvec, mvec, lenl, lenm, dt, out)
                total += out
            ws.force[:] = total[:3]
            ws.normal_force = float(-(total[:3] @ n))
            ws.energy += float(total[3])
        maxv = self.model.control.maxv
        if maxv != 0.0:
            speed = np.sqrt((v ** 2).sum(axis=1))
            if maxv > 0:
                over = (speed > maxv) & st.active
                if over.any():
                    self.deactivate(over)
            else:
                over = speed > -maxv
                v[over] *= (-maxv / speed[over])[:, None]

    def sums(self) -> None:
        st = self.state
        act = st.active
        out = self._sums
        ke = ie = mt = 0.0
        mom = np.zeros(3)
        for ps, part in zip(st.parts, self.model.parts):  # the SPH particles are stored part by part
            if part.kind != SPH:
                continue
            steps.slice_sums(part.start, part.stop, self.mass, st.v, st.e, act, out)
            ps.kinetic_energy = float(out[0])
            ps.internal_energy = float(out[1])
            ps.momentum = out[2:5].copy()
            ps.mass = float(out[5])
            ps.rigid_body_velocity = ps.momentum / ps.mass if ps.mass > 0 else np.zeros(3)
            ke += ps.kinetic_energy
            ie += ps.internal_energy
            mom += ps.momentum
            mt += ps.mass
        st.kinetic_energy = ke
        st.internal_energy = ie
        st.stonewall_energy = float(sum(w.energy for w in st.walls))
        if self.fem is not None:  # nodes and hexahedra (also fills the solid parts' PartSums)
            ke_f, ie_f, hg_f, mom_f, m_f = self.fem.sums()
            st.kinetic_energy += ke_f
            st.internal_energy += ie_f
            st.hourglass_energy = hg_f
            mom = mom + mom_f
            mt += m_f
        st.kinetic_energy += wall_kinetic_energy(self.model.walls, st.walls)  # moving rigid walls, ½ M u²
        st.global_velocity = mom / mt if mt > 0 else np.zeros(3)

    # -- the loop ------------------------------------------------------------------------------------
    def run(self, writers=None, observer=None) -> RunResult:
        ctl = self.model.control
        st = self.state
        t_wall = time.perf_counter()
        reason, message = "error", ""
        try:
            inter = self.interacting(0.0)
            if self.n:
                self.neighbours(inter, force=True)
                self.force_pass(0.0)
                self.count_neighbours()
            if self.fem is not None:
                self.fem.force_pass(0.0)
            self.sums()
            st.initial_energy = st.kinetic_energy + st.internal_energy
            dt_half, st.dt_controlled_by = self.stable_dt(0.0)
            if ctl.dtinit > 0:
                dt_half = min(dt_half, ctl.dtinit)
            if not math.isfinite(dt_half):
                raise SolverError("no interacting SPH particle or active element: the stable time step is "
                                  "undefined")
            dt0 = dt_half
            st.dt = dt_half
            if writers is not None:
                writers.start(st)
            dt_prev = None
            while True:
                if st.t >= ctl.endtim * (1 - 1e-12):
                    reason, message = "endtim", f"reached ENDTIM {ctl.endtim:g}"
                    break
                if ctl.endcyc and st.cycle >= ctl.endcyc:
                    reason, message = "endcyc", f"reached ENDCYC {ctl.endcyc}"
                    break
                dt_half, st.dt_controlled_by = self.stable_dt(st.t)
                dt_half = min(dt_half, ctl.endtim - st.t) if ctl.endtim - st.t > 0.01 * dt_half else dt_half
                if ctl.dtmin > 0 and dt_half < ctl.dtmin * dt0:
                    if ctl.erode == 1:
                        self.erode_small_dt(ctl.dtmin * dt0)
                        dt_half, st.dt_controlled_by = self.stable_dt(st.t)
                    else:
                        reason = "dtmin"
                        message = (f"time step {dt_half:.3e} below DTMIN x initial step {ctl.dtmin * dt0:.3e} "
                                   f"at t = {st.t:.6e} ({st.dt_controlled_by})")
                        break
                kick = 0.5 * dt_half if dt_prev is None else 0.5 * (dt_prev + dt_half)
                vold = self.vh.copy() if self.model.walls else self.vh
                self.vh += kick * st.a
                if self.fem is not None:
                    self.fem.kick(kick, bool(self.model.walls))
                self.constraints(dt_half, vold)
                if len(self.xsph_dv):
                    self.xsph_drift(st.t)
                st.x += dt_half * self.vh
                if len(self.xsph_dv):
                    st.x += dt_half * self.xsph_dv
                if self.fem is not None:
                    self.fem.drift(dt_half)
                t_new = st.t + dt_half
                if self.n and not (np.isfinite(st.x).all() and np.isfinite(st.h).all()):  # before the lists are built
                    reason, message = "nonfinite", self._nonfinite_message(t_new, st.cycle + 1)
                    break
                if self.n:
                    inter = self.interacting(t_new)
                    self.neighbours(inter)
                    self.rate_pass(t_new, dt_half)
                if self.fem is not None:
                    self.fem.rate_pass(dt_half)
                st.t = t_new
                st.cycle += 1
                st.dt = dt_half
                dt_prev = dt_half
                if self.n:
                    self.force_pass(st.t)
                    self.fix_spc_acceleration()
                st.v = self.vh + 0.5 * dt_half * st.a
                self.wall_output_velocity(dt_half)
                if self.fem is not None:
                    self.fem.force_pass(dt_half)
                    self.fem.output_velocity(dt_half)
                self.sums()
                if self.fem is not None and not self.fem.finite():
                    reason = "nonfinite"
                    message = (f"non-finite nodal position or velocity at t = {st.t:.6e}, cycle {st.cycle}, "
                               f"nodes {self.fem.bad_nodes()}")
                    break
                if not (np.isfinite(st.x).all() and np.isfinite(self.vh).all()):
                    reason, message = "nonfinite", self._nonfinite_message(st.t, st.cycle)
                    break
                if writers is not None:
                    if self.n and writers.needs_neighbour_counts(st.t):  # fields, sphout: current counts
                        self.count_neighbours()
                    writers.step(st)
                if ctl.endeng > 0 and abs(st.energy_ratio - 1.0) * 100.0 > ctl.endeng:
                    reason = "energy"
                    message = f"energy ratio {st.energy_ratio:.4f} changed by more than ENDENG {ctl.endeng:g} %"
                    break
                if observer is not None:
                    observer(st)
        except KeyboardInterrupt:
            reason, message = "interrupted", f"interrupted at t = {st.t:.6e}, cycle {st.cycle}"
        except SolverError as exc:
            reason, message = "error", str(exc)
        except Exception as exc:  # a bug: still close the outputs, then re-raise
            reason, message = "error", f"{type(exc).__name__}: {exc}"
            if writers is not None:
                writers.close(st, reason, message)
            raise
        wall = time.perf_counter() - t_wall
        if writers is not None:
            if self.n:
                self.count_neighbours()
            writers.close(st, reason, message)
        n_points = self.n + (self.fem.E if self.fem is not None else 0)  # particles + hexahedra
        rate = n_points * st.cycle / wall if wall > 0 else 0.0
        return RunResult(reason, message, st, st.cycle, wall, rate, self.cache.builds)

    def xsph_drift(self, t: float) -> None:
        """XSPH correction of the drift velocity at x^n with v^(n+1/2) (sph.pairs.xsph); none on SPC dofs."""
        inter = self.interacting(t)
        P = self.table(inter, False, False)
        hl = self.lists
        pairs.xsph(self.n, P, hl.order, hl.sstart, hl.off, hl.nb, self.model.control.xsph, self.xsph_dv)
        self.xsph_dv[~inter] = 0.0
        if len(self.spc_idx):
            self.xsph_dv[self.spc_idx] = np.where(self.spc_mask, 0.0, self.xsph_dv[self.spc_idx])

    def _nonfinite_message(self, t: float, cycle: int) -> str:
        st = self.state
        bad = np.nonzero(~(np.isfinite(st.x).all(axis=1) & np.isfinite(self.vh).all(axis=1)
                           & np.isfinite(st.h)))[0]
        ids = [int(i) for i in self.model.particles.ids[bad[:5]]]
        return f"non-finite position, velocity or smoothing length at t = {t:.6e}, cycle {cycle}, particles {ids}"

    def count_neighbours(self) -> None:
        st = self.state
        inter = self.interacting(st.t)
        P = self.table(inter, False, False)
        hl = self.lists
        pairs.neighbour_counts(self.n, P, hl.order, hl.sstart, hl.off, hl.nb, st.nneigh)

    def erode_small_dt(self, dt_limit: float) -> None:
        st = self.state
        speed = self.c + np.sqrt((self.vh ** 2).sum(axis=1))
        dt_i = self.model.control.tssfac * st.h / np.where(speed > 0, speed, 1e-300)
        small = (dt_i < dt_limit) & st.active
        if small.any():
            self.deactivate(small)
        if self.fem is not None:  # ERODE = 1 also erodes the solid elements below the limit
            self.fem.erode_small_dt(dt_limit, self.model.control.tssfac)


def run_model(model: Model, writers=None, observer=None, threads: int | None = None) -> RunResult:
    """Run a Model to its termination; see :class:`SPHRun`."""
    if threads:
        import numba

        numba.set_num_threads(int(threads))
    if not len(model.particles) and not len(model.hexes):
        raise SolverError("the model has no SPH particles and no solid elements to run")
    return SPHRun(model).run(writers, observer)


SOLID_KIND = SOLID
