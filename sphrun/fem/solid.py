r"""The solid (hexahedral) parts of a run: arrays and the stages the leapfrog calls.

:class:`FEMBody` is one body of :class:`sphrun.solver.integrator.Integrator` (the body protocol of
:mod:`sphrun.solver.body`), a peer of :class:`sphrun.sph.body.SPHBody`: the integrator runs the SPH
particles and the FEM nodes/elements in the same cycle with one time step (the minimum of the
bodies' steps, sph-theory §13.1), the same constraints (:mod:`sphrun.contact.constraints`: SPC,
rigid walls), writers, termination and stop reasons. One cycle, for the solid parts (state at n:
x^n, v^(n−½), σ^n, a^n):

1. ``stable_dt``: TSSFAC · min_e Δt_e (:mod:`sphrun.fem.hex8`, from the state at n);
2. ``kick``: v^(n+½) = v^(n−½) + Δt^n a^n (start-up v^(½) = v^0 + ½Δt a^0);
3. constraints on v^(n+½), applied from outside: the fixed dofs of ``*BOUNDARY_SPC`` (``spc_dofs``),
   then every rigid wall on ``wall_points`` (:func:`sphrun.contact.rigidwall.apply_wall` with contact
   thickness 0: nodes are points, the impact-face nodes of the bar lie on the wall plane at t = 0; a
   moving wall solves its velocity with the SPH particles and the nodes it tracks together);
4. ``drift``: x^(n+1) = x^n + Δt v^(n+½);
5. ``rate_pass``: L at x^(n+½) = x^(n+1) − ½Δt v^(n+½), bulk viscosity q^(n+½), σ^(n+1) by the shared
   material update per solid part (the part's model of :mod:`sphrun.materials.registry`, Jaumann rate + return mapping;
   the EOS materials MAT_009/MAT_015 also get ρ^(n+1) = m_e/V(x^(n+1)), ρ0, e^n = E_e/m_e, the
   temperature and the damage, and their current wave speed (its ``sound_speeds``)
   replaces sqrt((K + 4G/3)/ρ) in the bulk viscosity, hourglass and time step as ρc² per element);
   internal energy (mid-point rule)

       E_e ← E_e + Δt V_e^(n+½) [ ½(σ^n + σ^(n+1)) : D − ½(q^(n−½) + q^(n+½)) tr D ];

   elements whose material failed (MAT_003 FS) are eroded;
6. ``force_pass``: corner forces at x^(n+1) from σ^(n+1) − q I and the hourglass control with
   v^(n+½); nodal accelerations a^(n+1) by the gather assembly (the SPC constraint then zeroes the
   fixed dofs); element time steps for the next cycle; hourglass energy;
7. ``output_velocity``: v^(n+1) = v^(n+½) + ½Δt a^(n+1) (State.nv, for kinetic energy and nodout),
   without the acceleration of a node resting on a rigid wall into the wall (the wall cancels it).

Erosion (deactivated elements): MAT_003 failure, and ``*CONTROL_TERMINATION`` DTMIN with
``*CONTROL_TIMESTEP`` ERODE = 1. An eroded element contributes no force, no time step and no internal
energy any more (its internal energy moves to the eroded internal energy); its nodes keep their mass.

Energies (glstat/matsum): kinetic ½ Σ m_k |v_k^n|² over nodes (per part with the part's own share
of the lumped masses, so the part sums add up to the total); internal Σ_e E_e; hourglass Σ_e of the
accumulated hourglass energy, always computed and in the balance.
"""

from __future__ import annotations

import math

import numpy as np

from ..materials import registry
from ..materials.layout import P_G, P_K
from ..contact.rigidwall import wall_point
from ..errors import SolverError
from ..solver.body import NullTimer, restore_arrays, save_arrays
from ..solver.state import StepLimit
from . import hex8

IHQ_NAMES = {1: "standard viscous (base vectors h)", 2: "Flanagan-Belytschko viscous",
             3: "Flanagan-Belytschko viscous, exact volume", 4: "Flanagan-Belytschko stiffness",
             5: "Flanagan-Belytschko stiffness, exact volume"}


def _part_note(part, ihq: int) -> str:
    """The run-log words of one solid part's element, hourglass and bulk viscosity choices."""
    form = "stiffness k = QM (K + 4G/3) V^(1/3)/4" if ihq >= 4 else "viscous a_h = QM rho c V^(2/3)/4"
    return (f"solid part {part.pid}: ELFORM 1 one-point hexahedron "
            f"({'exact-volume uniform gradient' if ihq in (3, 5) else 'centroid gradient, V = 8 det J(0)'}), "
            f"hourglass IHQ {ihq} ({IHQ_NAMES[ihq]}, {form}), QM {part.hourglass[1]:g}; bulk viscosity "
            f"q = rho l (Q1 l tr(D)^2 - Q2 c tr(D)) for tr(D) < 0, l = V^(1/3), Q1 {part.bulk_viscosity[0]:g}, "
            f"Q2 {part.bulk_viscosity[1]:g}; element step l_e/(Q + sqrt(Q^2 + c^2)), l_e = V/max face area")


def _init_state(st, nodes, rho0, M: int, E: int) -> None:
    """The solid parts' arrays of the State the writers read, at t = 0."""
    st.nx = np.array(nodes.x, dtype=np.float64)
    st.nx0 = np.array(nodes.x, dtype=np.float64)
    st.nv = np.array(nodes.v, dtype=np.float64)
    st.na = np.zeros((M, 3))
    st.hs = np.zeros((E, 3, 3))
    st.hp = np.zeros(E)
    st.hepsp = np.zeros(E)
    st.hrho = rho0.copy()
    st.hactive = np.ones(E, dtype=bool)


class FEMBody:
    """Nodes and hexahedra of every solid part of a Model, in the Model's order (the body protocol)."""

    kind = "solid"
    neighbour_builds = 0

    def __init__(self, model, state):
        nodes, hexes = model.nodes, model.hexes
        self.model = model
        self.timer = NullTimer()
        self.tssfac = model.control.tssfac
        self.M = M = len(nodes)
        self.E = E = len(hexes)
        self.hexn = np.ascontiguousarray(hexes.nodes, dtype=np.int64)
        self.ihq = np.ones(E, dtype=np.int64)
        self.qm = np.zeros(E)
        self.q1 = np.zeros(E)
        self.q2 = np.zeros(E)
        self.modulus = np.zeros(E)  # K + 4G/3 = rho c^2
        rho0 = np.zeros(E)
        self.part_of = np.zeros(E, dtype=np.int64)  # pid per element
        self.props = []
        self.notes: list[str] = []
        for part in model.solid_parts:
            sl = slice(part.start, part.stop)
            mat = part.material
            ihq = int(part.hourglass[0]) or 1
            if ihq not in hex8.IHQ_IMPLEMENTED:
                raise SolverError(f"part {part.pid}: hourglass type IHQ {ihq} is not implemented "
                                  "(sphrun has IHQ 1-5)")
            self.ihq[sl] = ihq
            self.qm[sl] = part.hourglass[1]
            self.q1[sl] = part.bulk_viscosity[0]
            self.q2[sl] = part.bulk_viscosity[1]
            model_ = registry.get(mat.kind)
            props = np.array(mat.props, dtype=np.float64)  # writable copy of what the builder packed
            self.modulus[sl] = props[P_K] + 4.0 * props[P_G] / 3.0
            rho0[sl] = mat.rho
            self.part_of[sl] = part.pid
            self.props.append((part, model_, props))
            self.notes.append(_part_note(part, ihq))
        self.exact = (self.ihq == 3) | (self.ihq == 5)
        self.notes.append("solid parts: hourglass energy is always computed and kept in the energy balance "
                          "(CONTROL_ENERGY HGEN has no effect); nodes touch rigid walls as points (contact "
                          "thickness 0)")
        # scratch arrays (each element writes only its own rows)
        self.X = np.zeros((E, 8, 3))
        self.B = np.zeros((E, 8, 3))
        self.G = np.zeros((E, 4, 8))
        self.fe = np.zeros((E, 8, 3))
        self.L = np.zeros((E, 3, 3))
        self.vol = np.zeros(E)
        self.qv = np.zeros(E)
        self.qv_old = np.zeros(E)
        self.w_old = np.zeros(E)
        self.dte = np.full(E, np.inf)
        self.hg_inc = np.zeros(E)
        # element state
        self.ie = np.zeros(E)  # internal energy per element (energy units)
        self.hge = np.zeros(E)  # accumulated hourglass energy per element
        self.hgd = np.zeros((E, 4, 3))  # hourglass displacements (IHQ 4, 5)
        self.back = np.zeros((E, 3, 3))
        self.eps = np.zeros((E, 3, 3))
        self.yield_stress = np.zeros(E)
        self.failed = np.zeros(E, dtype=bool)
        # state of the EOS materials (MAT_009, MAT_015): density at n+1, specific internal energy,
        # temperature, damage, wave speed (as the SPH loop passes them to sphrun.materials.update)
        self.rho0 = rho0
        self.e_spec = np.zeros(E)
        self.temp = np.zeros(E)
        self.damage = np.zeros(E)
        self.cbuf = np.zeros(E)
        self.vol_end = np.zeros(E)
        self.eos_parts = [item for item in self.props if item[1].uses_eos]
        for part, mat, props in self.props:  # the material's own state arrays (back stress, temperature, damage)
            for name, value in mat.initial_state(props).items():
                getattr(self, name)[part.start:part.stop] = value
        # masses: lumped from the exact initial volumes; the density uses the element's own volume measure
        x0 = np.ascontiguousarray(nodes.x, dtype=np.float64)
        v0m = np.zeros(E)
        if E:
            hex8.volumes(x0, self.hexn, self.exact, self.X, self.B, v0m)
        self.rhov0 = rho0 * v0m  # rho = rhov0 / V (rho0 at t = 0 for either measure)
        element_mass = rho0 * np.asarray(hexes.volume, dtype=np.float64)
        self.mass = hex8.lumped_masses(self.hexn, element_mass, M)
        self.ptr, self.elem, self.corner = hex8.incidence(self.hexn, M)
        self.all_nodes = np.arange(M, dtype=np.int64)
        self.part_nodes = []  # (part, node indices, the part's share of their lumped masses)
        for part in model.solid_parts:
            sl = slice(part.start, part.stop)
            used = np.unique(self.hexn[sl].ravel()).astype(np.int64)
            pm = hex8.lumped_masses(self.hexn[sl], element_mass[sl], M)[used]
            self.part_nodes.append((part, used, pm))
        # one solid part owning every node: its sums are the totals
        self.single = (len(self.part_nodes) == 1 and len(self.part_nodes[0][1]) == M
                       and np.array_equal(self.part_nodes[0][2], self.mass))
        self._sum = np.zeros(5)
        self.thick = np.zeros(M)
        # "on the wall": within 1e-9 of the element size (kinematic contact puts nodes on the plane)
        self.gap_tol = 1e-9 * float(np.cbrt(np.mean(hexes.volume))) if E else 0.0
        self.node_active = np.ones(M, dtype=bool)
        self.spc_idx = model.spc.nodes
        self.spc_mask = model.spc.node_dofs
        _init_state(state, nodes, rho0, M, E)
        st = state
        self.state = st
        self.vh = np.array(nodes.v, dtype=np.float64)  # v^(n-1/2)
        self.vold = self.vh

    # -- the body protocol (sphrun.solver.body) --------------------------------------------------------
    @property
    def points(self) -> int:
        return self.E

    @property
    def acceleration(self) -> np.ndarray:
        return self.state.na

    def start(self) -> None:
        self.force_pass(0.0, 0.0)

    def spc_dofs(self) -> tuple[np.ndarray, np.ndarray]:
        return self.spc_idx, self.spc_mask

    def force_pass(self, t: float, dt: float) -> None:
        """Forces at x^(n+1) with σ^(n+1), q^(n+½) and hourglass rates from v^(n+½); a^(n+1)."""
        st = self.state
        if self.E:
            hex8.element_forces(st.nx, self.vh, float(dt), self.hexn, self.ihq, self.qm, self.q1, self.q2,
                                st.hactive, self.rhov0, self.modulus, st.hs, st.hp, self.qv, self.L, self.hgd,
                                self.X, self.B, self.G, self.fe, st.hrho, self.dte, self.hg_inc)
            self.hge += self.hg_inc
        hex8.assemble(self.ptr, self.elem, self.corner, self.fe, self.mass, st.na)
        self.timer.mark("forces")

    def rate_pass(self, t: float, dt: float) -> None:
        """Strain rates at x^(n+½), bulk viscosity, material update and internal energy."""
        st = self.state
        if not self.E:
            return
        act = st.hactive
        hex8.strain_rates(st.nx, self.vh, float(dt), self.hexn, self.exact, act, self.rhov0, self.modulus,
                          self.q1, self.q2, st.hs, st.hp, self.X, self.B, self.L, self.vol, self.qv, self.w_old)
        if self.eos_parts:  # the EOS needs rho^(n+1) (element volume at x^(n+1)) and e^n per unit mass
            hex8.volumes(st.nx, self.hexn, self.exact, self.X, self.B, self.vol_end)
            np.divide(self.rhov0, self.vol_end, out=st.hrho, where=act)
            np.divide(self.ie, self.rhov0, out=self.e_spec)
        for part, mat, props in self.props:
            mat.update(props, float(dt), self.L, st.hs, st.hp, st.hepsp, self.back, self.eps, self.yield_stress,
                       self.failed, part.start, part.stop, st.hrho, self.rho0, self.e_spec, self.temp, self.damage)
        hex8.internal_energy(float(dt), self.vol, self.w_old, st.hs, st.hp, self.qv_old, self.qv, self.L, act,
                             self.ie)
        for part, mat, props in self.eos_parts:  # the current-state wave speed, carried as rho c^2 per element
            sl = slice(part.start, part.stop)
            np.divide(self.ie[sl], self.rhov0[sl], out=self.e_spec[sl])
            mat.sound_speeds(props, st.hrho, self.rho0, self.e_spec, st.hp, self.cbuf, part.start, part.stop)
            self.modulus[sl] = st.hrho[sl] * self.cbuf[sl] ** 2
        newly = self.failed & act
        if newly.any():
            self.deactivate(newly)
        self.timer.mark("rates")

    def deactivate(self, mask: np.ndarray) -> None:
        st = self.state
        st.eroded_internal_energy += float(self.ie[mask].sum())
        for ps in st.parts:
            sel = mask & (self.part_of == ps.pid)
            if sel.any():
                ps.eroded_internal_energy += float(self.ie[sel].sum())
        self.ie[mask] = 0.0  # moved to the eroded internal energy
        st.hactive[mask] = False
        st.hs[mask] = 0.0
        st.hp[mask] = 0.0
        self.qv[mask] = 0.0
        self.qv_old[mask] = 0.0
        self.dte[mask] = np.inf

    def stable_dt(self, t: float) -> tuple[float, StepLimit]:
        act = self.state.hactive
        tssfac = self.tssfac
        if not self.E or not act.any():
            return math.inf, StepLimit()
        d = np.where(act, self.dte, np.inf)
        k = int(np.argmin(d))
        if not d[k] > 0.0:  # V <= 0 at x^(n+1): LS-DYNA's "negative volume" error termination
            raise SolverError(f"solid element {int(self.model.hexes.ids[k])} of part {int(self.part_of[k])} "
                              f"inverted (non-positive volume) at t = {self.state.t:.6e}")
        return tssfac * float(d[k]), StepLimit("solid", int(self.model.hexes.ids[k]), int(self.part_of[k]))

    def erode_small_dt(self, dt_limit: float) -> None:
        small = (self.tssfac * self.dte < dt_limit) & self.state.hactive
        if small.any():
            self.deactivate(small)

    def kick(self, k: float, keep_old: bool) -> None:
        self.vold = self.vh.copy() if keep_old else self.vh
        self.vh += k * self.state.na

    def wall_points(self, w, icont: int):
        """The tracked nodes of ``w`` as a point set of :mod:`sphrun.contact.rigidwall` (contact thickness
        0), or None when the wall tracks no node."""
        if not len(w.nodes):
            return None
        return (self.state.nx, self.vh, self.vold, self.mass, self.thick, self.node_active, w.nodes)

    def drift(self, dt: float, t: float) -> None:
        self.state.nx += dt * self.vh

    def output_velocity(self, dt: float) -> None:
        """v^(n+1) = v^(n+½) + ½Δt a^(n+1), except that a node resting on a rigid wall does not accelerate
        into it (the wall cancels that part in the next step; the same rule as for SPH particles)."""
        st = self.state
        np.add(self.vh, 0.5 * dt * st.na, out=st.nv)
        for j, w in enumerate(self.model.walls):
            k = w.nodes
            if not len(k) or not (w.birth <= st.t <= w.death):
                continue
            n = np.asarray(w.normal, dtype=np.float64)
            gap = (st.nx[k] - wall_point(w, st.walls[j])) @ n  # the current plane of a moving wall
            an = st.na[k] @ n
            sel = (gap <= self.gap_tol) & (an < 0.0)
            if sel.any():
                st.nv[k[sel]] -= 0.5 * dt * an[sel, None] * n

    def nonfinite(self, t: float, cycle: int, after_drift: bool) -> str | None:
        """A message naming the nodes with a non-finite position or velocity (checked at the end of a
        cycle); None when all are finite."""
        st = self.state
        if after_drift or (np.isfinite(st.nx).all() and np.isfinite(self.vh).all()):
            return None
        bad = np.nonzero(~(np.isfinite(st.nx).all(axis=1) & np.isfinite(self.vh).all(axis=1)))[0]
        ids = [int(i) for i in self.model.nodes.ids[bad[:5]]]
        return f"non-finite nodal position or velocity at t = {t:.6e}, cycle {cycle}, nodes {ids}"

    def before_output(self) -> None:
        pass

    _STATE = ("nx", "nx0", "nv", "na", "hs", "hp", "hepsp", "hrho", "hactive")
    _OWN = ("vh", "modulus", "qv", "qv_old", "w_old", "dte", "ie", "hge", "hgd", "back", "eps", "yield_stress",
            "failed", "e_spec", "temp", "damage", "node_active", "L")

    def save(self) -> dict:
        """Everything the next cycle reads (a restored run continues bitwise)."""
        return save_arrays(self, self._STATE, self._OWN)

    def restore(self, saved: dict) -> None:
        restore_arrays(self, saved)

    def sums(self) -> tuple[float, float, float, np.ndarray, float]:
        """(kinetic, internal, hourglass energy, momentum, mass) of the solid parts; fills their PartSums."""
        st = self.state
        out = self._sum
        hex8.node_sums(st.nv, self.mass, self.all_nodes, out)
        ke, mom, mt = float(out[0]), out[1:4].copy(), float(out[4])
        ie = float(self.ie.sum())  # eroded elements hold 0
        hg = float(self.hge.sum())
        by_pid = {ps.pid: ps for ps in st.parts}
        for part, used, pm in self.part_nodes:
            ps = by_pid.get(part.pid)
            if ps is None:
                continue
            if not self.single:
                hex8.node_sums(st.nv, pm, used, out)
            sl = slice(part.start, part.stop)
            ps.kinetic_energy = float(out[0])
            ps.momentum = out[1:4].copy()
            ps.mass = float(out[4])
            ps.internal_energy = float(self.ie[sl].sum())
            ps.hourglass_energy = float(self.hge[sl].sum())
            ps.rigid_body_velocity = ps.momentum / ps.mass if ps.mass > 0 else np.zeros(3)
        return ke, ie, hg, mom, mt
