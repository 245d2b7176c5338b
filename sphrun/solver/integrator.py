"""The explicit time integrator (central difference / leapfrog, sph-theory §13.2) over a Model's bodies.

The integrator owns time, cycles, stop reasons, observers and stage timing, nothing else: the
physics is in the bodies (:mod:`sphrun.solver.body`: :class:`sphrun.sph.body.SPHBody`,
:class:`sphrun.fem.solid.FEMBody`) and the constraints (:mod:`sphrun.contact.constraints`). State at
cycle n: x^n, v^(n−½), σ^n, a^n of every body. One cycle:

1. Δt^(n+½) = the smallest stable step of the bodies (each TSSFAC · its own CFL estimate), cut to
   reach ENDTIM exactly (a last step shorter than the stable one is always stable);
2. kick  v^(n+½) = v^(n−½) + Δt^n a^n, Δt^n = ½(Δt^(n−½) + Δt^(n+½)) (start-up v^(½) = v^0 + ½Δt a^0);
3. constraints on v^(n+½): SPC, rigid walls (kinematic; a moving wall solves its velocity with all
   the points it tracks), MAXV;
4. drift x^(n+1) = x^n + Δt^(n+½) v^(n+½);
5. rate pass of every body at x^(n+1) with v^(n+½): velocity gradient, density, stress by the
   material, internal energy, smoothing length (SPH) or strain rates at x^(n+½) (hexahedra);
6. force pass at x^(n+1): a^(n+1); constraints on a^(n+1) (SPC);
7. output velocity v^(n+1) = v^(n+½) + ½Δt^(n+½) a^(n+1); energies and momentum from it.

Termination (run.json stop_reason; docs/stops.md): ``endtim``, ``endcyc``; ``dtmin`` (Δt < DTMIN·Δt0,
unless ERODE = 1, which deactivates those particles and elements instead; or the guard MAXCYC: ENDTIM
would need more cycles than that at the current step), ``energy`` (ENDENG: |ratio − 1| above ENDENG
percent; or the guard band: ratio outside [ERMIN, ERMAX], default [0.5, 2]), ``nonfinite`` (NaN/inf in
positions or velocities), ``interrupted`` (Ctrl-C), ``error``. The integrator never writes files or prints: the writers and an optional observer are
passed in; what the setup noticed comes back in :attr:`RunResult.notes` (the Model is not changed).

:meth:`Integrator.save` / :meth:`Integrator.restore` take and put back the full state between two
cycles (every body's arrays, the walls, the time-step history); a restored run continues bitwise.
"""

from __future__ import annotations

import copy
import math
import time
from dataclasses import dataclass, field

import numpy as np

from .. import signals as _signals
from ..contact.constraints import Constraints
from ..errors import SolverError
from ..model.model import Model
from .body import NullTimer
from .state import PartSums, State, WallState

DUMP_AT_STOP = ("interrupted", "energy", "dtmin")  # stops that always leave a restart dump
STOP_EXIT = {"endtim": 0, "endcyc": 0, "dtmin": 3, "nonfinite": 3, "energy": 3, "error": 3, "interrupted": 130}
_SIDE_BY_SIDE = ("SPH parts and solid parts run side by side in one time loop; SPH-solid contact is not computed "
                 "(the particles and the elements do not interact)")


@dataclass
class RunResult:
    stop_reason: str
    message: str
    state: State
    cycles: int
    wall_s: float
    particle_steps_per_s: float
    neighbour_builds: int
    notes: list[str] = field(default_factory=list)  # the solver's interpretations (run log)


class Integrator:
    """Leapfrog over the bodies of one Model (see the module docstring)."""

    def __init__(self, model: Model, timer=None):
        self.model = model
        c = model.control
        st = State()
        st.walls = [WallState(w.wid) for w in model.walls]
        st.parts = [PartSums(p.pid) for p in model.parts]
        st.endtim = c.endtim
        self.state = st
        self.bodies = []
        if len(model.particles):  # the formulation was resolved (or refused) once, by model.build
            from ..sph.body import SPHBody
            from ..sph.tl_body import TLSPHBody

            cls = TLSPHBody if model.formulation.total_lagrangian else SPHBody
            self.bodies.append(cls(model, st, model.formulation))
        if len(model.hexes):
            from ..fem.solid import FEMBody

            self.bodies.append(FEMBody(model, st))
        self.constraints = Constraints(model, st, self.bodies)
        for b in self.bodies:
            if b.kind == "sph":
                b.passes.ghost_source = self.constraints.ghosts
        self.timer = timer if timer is not None else NullTimer()
        for b in self.bodies:
            b.timer = self.timer
        self.notes: list[str] = [line for b in self.bodies for line in b.notes]
        if len(self.bodies) > 1:
            self.notes.append(_SIDE_BY_SIDE)
        self.dt0 = None  # the first step (DTMIN refers to it)
        self.dt_prev = None  # Δt^(n-1/2)
        self._started = False  # the state at t = 0 is complete (a dump may be taken)
        self._mid_cycle = False  # a cycle is under way (its state is not one to dump)

    def body(self, kind: str):
        """The body of ``kind`` ("sph" or "solid"), or None."""
        return next((b for b in self.bodies if b.kind == kind), None)

    @property
    def sph(self):
        return self.body("sph")

    @property
    def fem(self):
        return self.body("solid")

    # -- stages ---------------------------------------------------------------------------------------
    def stable_dt(self, t: float):
        """One step for the whole model: the smallest of the bodies' steps (sph-theory §13.1)."""
        best = (math.inf, None)
        for b in self.bodies:
            dt, what = b.stable_dt(t)
            if best[1] is None or dt < best[0]:
                best = (dt, what)
        return best

    def sums(self) -> None:
        st = self.state
        ke = ie = hg = mt = 0.0
        mom = np.zeros(3)
        for b in self.bodies:
            k, i, h, m, w = b.sums()
            ke += k
            ie += i
            hg += h
            mom = mom + m
            mt += w
        st.kinetic_energy = ke + self.constraints.walls.kinetic_energy()
        st.internal_energy = ie
        st.hourglass_energy = hg
        st.stonewall_energy = self.constraints.walls.stonewall_energy()
        st.global_velocity = mom / mt if mt > 0 else np.zeros(3)

    def erode_small_dt(self, dt_limit: float) -> None:
        for b in self.bodies:  # ERODE = 1: particles and elements below the limit
            b.erode_small_dt(dt_limit)

    def _nonfinite(self, t: float, cycle: int, after_drift: bool):
        for b in self.bodies:
            msg = b.nonfinite(t, cycle, after_drift)
            if msg:
                return "nonfinite", msg
        return None

    def start(self, writers=None) -> None:
        """The state at t = 0: a^0, the energies, the first step."""
        st = self.state
        ctl = self.model.control
        for b in self.bodies:
            b.start()
        self.constraints.accelerations()
        self.sums()
        st.initial_energy = st.kinetic_energy + st.internal_energy
        dt_half, st.dt_controlled_by = self.stable_dt(0.0)
        if ctl.dtinit > 0:
            dt_half = min(dt_half, ctl.dtinit)
        if not math.isfinite(dt_half):
            raise SolverError("no interacting SPH particle or active element: the stable time step is undefined")
        self.dt0 = dt_half
        st.dt = dt_half
        if writers is not None:
            writers.start(st, self.notes)

    def cycle(self, writers=None):
        """One cycle n -> n+1; returns (stop reason, message) when the run must stop, else None."""
        ctl = self.model.control
        st = self.state
        tm = self.timer
        if st.t >= ctl.endtim * (1 - 1e-12):
            return "endtim", f"reached ENDTIM {ctl.endtim:g}"
        if ctl.endcyc and st.cycle >= ctl.endcyc:
            return "endcyc", f"reached ENDCYC {ctl.endcyc}"
        dt_half, st.dt_controlled_by = self.stable_dt(st.t)
        # the guards judge the stable step, not the last step cut to reach ENDTIM exactly
        stop = self._collapsed(dt_half)
        if stop:
            return stop
        if ctl.dtmin > 0 and dt_half < ctl.dtmin * self.dt0:
            if ctl.erode != 1:
                return "dtmin", (f"time step {dt_half:.3e} below DTMIN x initial step {ctl.dtmin * self.dt0:.3e} "
                                 f"at t = {st.t:.6e} ({st.dt_controlled_by})")
            self.erode_small_dt(ctl.dtmin * self.dt0)
            dt_half, st.dt_controlled_by = self.stable_dt(st.t)
        dt_half = min(dt_half, ctl.endtim - st.t)
        kick = 0.5 * dt_half if self.dt_prev is None else 0.5 * (self.dt_prev + dt_half)
        keep_old = bool(self.model.walls)
        for b in self.bodies:
            b.kick(kick, keep_old)
        tm.mark("integration")
        self.constraints.velocities(dt_half, st.t)
        tm.mark("constraints")
        for b in self.bodies:
            b.drift(dt_half, st.t)
        t_new = st.t + dt_half
        stop = self._nonfinite(t_new, st.cycle + 1, True)  # before the lists are built from them
        if stop:
            return stop
        tm.mark("integration")
        for b in self.bodies:
            b.rate_pass(t_new, dt_half)
        st.t = t_new
        st.cycle += 1
        st.dt = dt_half
        self.dt_prev = dt_half
        for b in self.bodies:
            b.force_pass(st.t, dt_half)
        self.constraints.accelerations()
        tm.mark("constraints")
        for b in self.bodies:
            b.output_velocity(dt_half)
        self.sums()
        stop = self._nonfinite(st.t, st.cycle, False)
        if stop:
            return stop
        tm.mark("integration")
        if writers is not None:
            if writers.needs_neighbour_counts(st.t):  # fields, sphout: current counts
                for b in self.bodies:
                    b.before_output()
            writers.step(st)
            tm.mark("output")
            asked = self._requests(writers)
            if asked:
                return asked
        if ctl.endeng > 0 and abs(st.energy_ratio - 1.0) * 100.0 > ctl.endeng:
            return "energy", f"energy ratio {st.energy_ratio:.4f} changed by more than ENDENG {ctl.endeng:g} %"
        return self._out_of_band()

    # -- restart dumps, sense switches (sphrun.output.d3dump, .switches) -----------------------------
    def _before_output(self) -> None:
        for b in self.bodies:
            b.before_output()

    def _requests(self, writers):
        ask = getattr(writers, "requests", None)
        msg = ask(self.state, self.save, self._before_output) if ask is not None else None
        return ("interrupted", msg) if msg else None

    def _final_dump(self, writers, reason: str) -> None:
        """The dump at a stop: always after a signal, sw1 or a guard (the state between two cycles), at
        ENDTIM/ENDCYC when D3DUMP asks for dumps; never of a non-finite or failed state."""
        if writers is None or not hasattr(writers, "dump") or self._mid_cycle or not self._started:
            return
        if reason in DUMP_AT_STOP or (reason in ("endtim", "endcyc") and writers.dumps.every > 0):
            if not writers.dumped(self.state.cycle):
                writers.dump(self.state, self.save(), f"final dump: {reason}", final=True)

    # -- guards (SPHRUN_CONTROL_GUARDS, docs/stops.md) -----------------------------------------------
    def _out_of_band(self):
        """Stop 'energy' when the energy ratio leaves [ERMIN, ERMAX] (a blown-up run, e.g. TSSFAC > 1)."""
        ctl, st = self.model.control, self.state
        r = st.energy_ratio
        lo, hi = ctl.er_min, ctl.er_max
        if (lo > 0 and r < lo) or (hi > 0 and r > hi) or not math.isfinite(r):
            return "energy", (f"energy ratio {r:.4g} left the guard band [{lo:g}, {hi:g}] at t = {st.t:.6e}, "
                              f"cycle {st.cycle}: the run is unstable or loses energy (check TSSFAC, the material "
                              "and the contact; SPHRUN_CONTROL_GUARDS ERMIN/ERMAX set the band, 0 = no bound)")
        return None

    def _collapsed(self, dt: float):
        """Stop 'dtmin' when reaching ENDTIM would take more than MAXCYC cycles at this step."""
        ctl, st = self.model.control, self.state
        limit = ctl.max_cycles
        if not limit > 0 or (ctl.endcyc and ctl.endcyc <= limit):
            return None
        need = (ctl.endtim - st.t) / dt if dt > 0 else math.inf
        if st.cycle + need > limit:
            return "dtmin", (f"time step {dt:.3e} ({st.dt_controlled_by}) collapsed at t = {st.t:.6e}: ENDTIM "
                             f"{ctl.endtim:g} would need {need:.3g} more cycles, more than MAXCYC {limit:g} "
                             "(SPHRUN_CONTROL_GUARDS MAXCYC; 0 = off)")
        return None

    # -- the loop -------------------------------------------------------------------------------------
    def run(self, writers=None, observer=None, resume: bool = False) -> RunResult:
        """Run to termination (``resume``: from the restored state, without a new start)."""
        st = self.state
        t_wall = time.perf_counter()
        reason, message = "error", ""
        try:
            if not resume:
                self.start(writers)
            elif writers is not None:
                writers.start(st, self.notes)
            self._started = True
            self.timer.mark("integration")
            while True:
                with _signals.critical():  # a signal stops the run between two cycles (a state to dump)
                    self._mid_cycle = True
                    stop = self.cycle(writers)
                    self._mid_cycle = False
                _signals.check()  # one whose KeyboardInterrupt a callback swallowed
                if stop is not None:
                    reason, message = stop
                    break
                if observer is not None:
                    observer(st)
        except KeyboardInterrupt:
            reason, message = "interrupted", f"interrupted at t = {st.t:.6e}, cycle {st.cycle}"
        except SolverError as exc:
            reason, message = "error", str(exc)
        except OSError as exc:  # writing the outputs failed (a full disk, a read-only folder)
            name = f" {exc.filename}" if getattr(exc, "filename", None) else ""
            reason, message = "error", (f"writing the outputs failed at t = {st.t:.6e}, cycle {st.cycle}:{name} "
                                        f"{exc.strerror or exc}")
        except Exception as exc:  # a bug: still close the outputs, then re-raise
            reason, message = "error", f"{type(exc).__name__}: {exc}"
            if writers is not None:
                writers.close(st, reason, message)
            raise
        wall = time.perf_counter() - t_wall
        if writers is not None:
            try:
                self._final_dump(writers, reason)
            except OSError as exc:  # a full disk: the outputs still close
                message += f" (the final restart dump failed: {exc.strerror or exc})"
            for b in self.bodies:
                b.before_output()
            writers.close(st, reason, message)
        n_points = sum(b.points for b in self.bodies)  # particles + hexahedra
        rate = n_points * st.cycle / wall if wall > 0 else 0.0
        builds = sum(b.neighbour_builds for b in self.bodies)
        return RunResult(reason, message, st, st.cycle, wall, rate, builds, list(self.notes))

    # -- full state -----------------------------------------------------------------------------------
    _SCALARS = ("t", "cycle", "dt", "dt_controlled_by", "kinetic_energy", "internal_energy", "hourglass_energy",
                "stonewall_energy", "external_work", "eroded_kinetic_energy", "eroded_internal_energy",
                "initial_energy", "global_velocity")

    def save(self) -> dict:
        """The full state between two cycles (a deep copy; :meth:`restore` puts it back)."""
        st = self.state
        return {"scalars": {k: copy.deepcopy(getattr(st, k)) for k in self._SCALARS},
                "walls": copy.deepcopy(st.walls), "parts": copy.deepcopy(st.parts),
                "dt0": self.dt0, "dt_prev": self.dt_prev, "bodies": [b.save() for b in self.bodies]}

    def restore(self, saved: dict) -> None:
        st = self.state
        for k, v in saved["scalars"].items():
            setattr(st, k, copy.deepcopy(v))
        st.walls[:] = copy.deepcopy(saved["walls"])
        st.parts[:] = copy.deepcopy(saved["parts"])
        self.dt0, self.dt_prev = saved["dt0"], saved["dt_prev"]
        for b, s in zip(self.bodies, saved["bodies"]):
            b.restore(s)


def run_model(model: Model, writers=None, observer=None, threads: int | None = None,
              saved: dict | None = None) -> RunResult:
    """Run a Model to its termination; see :class:`Integrator`. ``saved``: a full state
    (:meth:`Integrator.save`, e.g. from a restart dump) to continue from."""
    if threads:
        import numba

        numba.set_num_threads(int(threads))
    if not len(model.particles) and not len(model.hexes):
        raise SolverError("the model has no SPH particles and no solid elements to run")
    integ = Integrator(model)
    if saved is not None:
        integ.restore(saved)
    return integ.run(writers, observer, resume=saved is not None)
