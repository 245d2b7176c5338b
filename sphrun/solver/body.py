"""The body protocol: what :class:`sphrun.solver.integrator.Integrator` asks of every body.

A body owns the arrays of one kind of discretisation of the Model (the SPH particles:
:class:`sphrun.sph.body.SPHBody`; the hexahedra and their nodes: :class:`sphrun.fem.solid.FEMBody`)
and fills its part of the shared :class:`sphrun.solver.state.State` that the writers read. The
integrator owns time, cycles, stop reasons and observers; constraints (:mod:`sphrun.contact.constraints`)
act on bodies through ``wall_points``, ``spc_dofs``, ``vh`` and ``acceleration``. Bodies do not
interact with each other (SPH-solid contact is a later part).

Backend seam: every stage below is a few calls of jitted array kernels on the body's own arrays
(``sphrun.sph.pairs``, ``sphrun.sph.steps``, ``sphrun.fem.hex8``, ``sphrun.materials``); a GPU body
would implement the same protocol with device arrays and copy to the State only in
``before_output`` (docs/architecture.md, "Adding a backend").
"""

from __future__ import annotations

import time
from typing import Protocol

import numpy as np

from .state import StepLimit


class Body(Protocol):
    kind: str  # "sph" | "solid"
    notes: list  # what the body's setup noticed (run log interpretations)
    timer: object  # StageTimer or NullTimer, set by the integrator
    vh: np.ndarray  # v^(n-1/2), then v^(n+1/2) after the kick (constraints change it in place)
    neighbour_builds: int

    @property
    def points(self) -> int: ...  # particles or elements (particle-steps/s counts these)

    @property
    def acceleration(self) -> np.ndarray: ...  # a^n of the points that carry velocity

    def start(self) -> None: ...  # the state at t = 0: a^0 (and whatever the force pass sets)

    def stable_dt(self, t: float) -> tuple[float, StepLimit]: ...

    def kick(self, k: float, keep_old: bool) -> None: ...  # vh += k a (keep_old: keep v^(n-1/2) as vold)

    def drift(self, dt: float, t: float) -> None: ...  # x += dt vh

    def rate_pass(self, t: float, dt: float) -> None: ...  # rates at x^(n+1), stress update, energy

    def force_pass(self, t: float, dt: float) -> None: ...  # a^(n+1)

    def output_velocity(self, dt: float) -> None: ...  # v^(n+1) for the energies and the outputs

    def sums(self) -> tuple[float, float, float, np.ndarray, float]: ...  # ke, ie, hourglass, momentum, mass

    def spc_dofs(self) -> tuple[np.ndarray, np.ndarray]: ...  # (indices, (k, 3) bool fixed dofs)

    def wall_points(self, wall, icont: int): ...  # a point set of sphrun.contact.rigidwall, or None

    def erode_small_dt(self, dt_limit: float) -> None: ...

    def nonfinite(self, t: float, cycle: int, after_drift: bool) -> str | None: ...

    def before_output(self) -> None: ...

    def save(self) -> dict: ...

    def restore(self, saved: dict) -> None: ...


def save_arrays(body, state_fields, own_fields) -> dict:
    """Copies of a body's State arrays (``state_fields``) and its own arrays (``own_fields``)."""
    st = body.state
    return {"state": {k: getattr(st, k).copy() for k in state_fields},
            "own": {k: getattr(body, k).copy() for k in own_fields}}


def restore_arrays(body, saved: dict) -> None:
    """Put back what :func:`save_arrays` took (as fresh copies, so a snapshot can be restored twice)."""
    st = body.state
    for k, v in saved["state"].items():
        setattr(st, k, v.copy())
    for k, v in saved["own"].items():
        setattr(body, k, v.copy())
    body.vold = body.vh


class NullTimer:
    """The stage timer of a run that is not profiled (a no-op)."""

    def mark(self, key: str) -> None:
        pass


class StageTimer:
    """Wall time per stage: ``mark(key)`` books the time since the previous mark to ``key``, so the
    stages partition the run's time (``sphrun bench`` profile)."""

    def __init__(self):
        self.seconds: dict[str, float] = {}
        self._t = time.perf_counter()

    def reset(self) -> None:
        self.seconds.clear()
        self._t = time.perf_counter()

    def mark(self, key: str) -> None:
        t = time.perf_counter()
        self.seconds[key] = self.seconds.get(key, 0.0) + t - self._t
        self._t = t
