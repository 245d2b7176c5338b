"""The run's progress bar: percentage of ENDTIM, elapsed wall time, ETA from a smoothed rate, and
particle-steps/s (rich; drawn only on a terminal).

:class:`Rates` is the arithmetic, apart from the drawing: between two updates it measures the
simulated-time rate Δt/Δwall and the particle-step rate (N + E)·Δcycles/Δwall, and smooths both
with an exponential moving average whose weight follows the wall time between updates
(time constant ``tau`` seconds), so the ETA = (ENDTIM − t)/rate does not jump with one slow or fast
interval (a neighbour rebuild, a field state being written).
"""

from __future__ import annotations

import math
import time


class Rates:
    def __init__(self, tau: float = 5.0):
        self.tau = float(tau)
        self.sim_rate: float | None = None  # simulated time per wall second (smoothed)
        self.step_rate: float | None = None  # particle-steps per wall second (smoothed)
        self._last: tuple[float, float, int] | None = None  # (wall, t, cycle)

    def update(self, wall: float, t: float, cycle: int, points: int) -> None:
        if self._last is None:
            self._last = (wall, t, cycle)
            return
        w0, t0, c0 = self._last
        dw = wall - w0
        if dw <= 0:
            return
        sim, steps = (t - t0) / dw, points * (cycle - c0) / dw
        a = 1.0 - math.exp(-dw / self.tau)
        self.sim_rate = sim if self.sim_rate is None else self.sim_rate + a * (sim - self.sim_rate)
        self.step_rate = steps if self.step_rate is None else self.step_rate + a * (steps - self.step_rate)
        self._last = (wall, t, cycle)

    def eta(self, t: float, endtim: float) -> float | None:
        """Seconds to ENDTIM at the smoothed rate (None before two updates)."""
        if not self.sim_rate or self.sim_rate <= 0:
            return None
        return max(endtim - t, 0.0) / self.sim_rate


def _clock(s: float | None) -> str:
    if s is None or not math.isfinite(s):
        return "-:--:--"
    s = int(round(s))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


class RunProgress:
    """An observer for :func:`sphrun.api.run` drawing a rich progress bar on stderr."""

    def __init__(self, interval: float = 0.2, tau: float = 5.0):
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TaskProgressColumn, TextColumn, TimeElapsedColumn

        self.progress = Progress(TaskProgressColumn(), BarColumn(), TimeElapsedColumn(),
                                 TextColumn("ETA {task.fields[eta]}"),
                                 TextColumn("{task.fields[speed]} particle-steps/s"),
                                 TextColumn("t {task.fields[t]}  cycle {task.fields[cycle]}  dt {task.fields[dt]}  "
                                            "energy ratio {task.fields[ratio]}"),
                                 console=Console(stderr=True), transient=False)
        self.rates = Rates(tau)
        self.interval = float(interval)
        self._drawn = -math.inf
        self.task = None

    def __enter__(self):
        self.progress.__enter__()
        self.task = self.progress.add_task("run", total=None, eta=_clock(None), speed="-", t="0", cycle=0, dt="-",
                                           ratio="1.0000")
        return self

    def __exit__(self, *exc):
        return self.progress.__exit__(*exc)

    def __call__(self, st) -> None:
        now = time.perf_counter()
        points = (len(st.x) if st.x is not None else 0) + (len(st.hp) if st.hp is not None else 0)
        self.rates.update(now, st.t, st.cycle, points)
        if now - self._drawn < self.interval:
            return
        self._drawn = now
        endtim = getattr(st, "endtim", None)
        speed = f"{self.rates.step_rate:.3g}" if self.rates.step_rate else "-"
        self.progress.update(self.task, total=endtim, completed=st.t, t=f"{st.t:.4e}", cycle=st.cycle,
                             dt=f"{st.dt:.3e}", ratio=f"{st.energy_ratio:.4f}", speed=speed,
                             eta=_clock(self.rates.eta(st.t, endtim) if endtim else None))
