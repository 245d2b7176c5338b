"""Writers: everything the time loop hands its State to (histories, field states, manifest, log).

The loop does::

    w = Writers(model, outdir, info, fields=True)
    w.start(state)                     # t = 0: headers, first samples, first field state, run.json "running"
    for each completed step:
        w.step(state)                  # whatever output is due (cheap when nothing is)
    w.close(state, stop_reason, message)   # in a finally block

``info`` keys read: ``deck`` (path), ``deck_digest``, ``overrides`` (list of records), ``threads``,
``command`` (or ``command_line``), ``echo`` (resolved-input lines for run.log); any other key is
copied into run.json (``files``, the deck's input files, as ``deck_files``).

Cadence: each requested output (DATABASE card DT > 0) is sampled at t = 0 and then at the first
step whose ``state.t`` ≥ k·DT, k = 1, 2 ... (:class:`~sphrun.output.history.Cadence`); a step that
jumps over several output times writes one sample. ``fields=False`` (``--no-fields``) writes no
field state at all; otherwise states follow the d3plot DT and a final state is always written at
close.

``close`` is idempotent and safe after an exception or Ctrl-C: it writes the histories' last
samples (a final sample when the state moved past the last one taken), flushes every buffer, writes
the final field state, run.json (with ``stop_reason``, ``message``) and the run.log summary. Each of
these is attempted on its own; failures are recorded in run.json ``writer_errors`` and run.log
and printed as warnings. When the run itself finished (``endtim``/``endcyc``) the first failure is
re-raised after everything else was written; for a run that already failed (``error``,
``interrupted`` ...) close never raises, so it cannot mask the loop's exception.

Modules: :mod:`.history` (LS-DYNA ASCII + CSV, keyword reference §12), :mod:`.fields` (meshio VTU +
ParaView .pvd), :mod:`.manifest` (run.json, run.log).
"""

from __future__ import annotations

import math
import time as _time
from pathlib import Path

from .. import log as _log
from .fields import FieldWriter
from .history import CHUNK, FLUSH_S, Cadence, make_histories
from .manifest import FINISHED, Manifest, RunLog, now_iso, start_lines, summary_lines

__all__ = ["Writers"]


class Writers:
    def __init__(self, model, outdir, info: dict | None = None, fields: bool = True, chunk: int = CHUNK,
                 flush_s: float = FLUSH_S):
        self.model = model
        self.outdir = Path(outdir)
        self.outdir.mkdir(parents=True, exist_ok=True)
        self.info = dict(info or {})
        self.fields_enabled = bool(fields)
        self.histories, self._notes = make_histories(model, self.outdir, chunk, flush_s)
        self.fields = FieldWriter(model, self.outdir) if self.fields_enabled else None
        self.field_cadence = Cadence(model.outputs.d3plot if self.fields_enabled else 0.0)
        self.manifest = Manifest(model, self.outdir, self.info)
        self.runlog = RunLog(self.outdir)
        self._t0 = _time.perf_counter()
        self._next = -math.inf
        self._started = False
        self._closed = False
        self._nwarn = len(_log.messages())
        self.errors: list[str] = []
        self.document: dict | None = None

    # -- public -----------------------------------------------------------------------------------
    @property
    def next_time(self) -> float:
        """The earliest time at which some output is due next (inf when none)."""
        return self._next

    def needs_neighbour_counts(self, t: float) -> bool:
        """True when an output that reports neighbour counts (d3plot fields, sphout) is due at t."""
        if t < self._next:
            return False
        if self.fields is not None and self.field_cadence.due(t):
            return True
        return any(h.name == "sphout" and h.cadence.due(t) for h in self.histories)

    def files(self) -> list[str]:
        """Every file written so far, relative to the output directory."""
        paths = [p for h in self.histories for p in h.files()]
        if self.fields is not None:
            paths += self.fields.files()
        if self.manifest.path.exists():
            paths.append(self.manifest.path)
        if self.runlog.opened:
            paths.append(self.runlog.path)
        return sorted({p.relative_to(self.outdir).as_posix() for p in paths})

    def note(self, text: str) -> None:
        """A line in run.log (e.g. a choice made by the loop)."""
        self.runlog.write(text)

    def start(self, state, notes=()) -> None:
        """Open the outputs at the initial state; ``notes``: what the solver noticed (run log
        interpretations, after the model's)."""
        self._t0 = _time.perf_counter()
        self.manifest.started = now_iso()
        self._started = True
        self._log_start(notes)
        for h in self.histories:
            h.open()
            h.maybe_sample(state)
        if self.fields is not None and self.field_cadence.due(state.t):
            self.fields.write(state)
            self.field_cadence.advance(state.t)
        self._update_next()
        self.manifest.write(state, "running", "", 0.0, self.files())

    def step(self, state) -> bool:
        """Write whatever output is due at this state; True when something was written."""
        if state.t < self._next:
            return False
        wrote = False
        for h in self.histories:
            wrote |= h.maybe_sample(state)
        if self.fields is not None and self.field_cadence.due(state.t):
            self.fields.write(state)
            self.field_cadence.advance(state.t)
            wrote = True
        self._update_next()
        return wrote

    def flush(self) -> None:
        for h in self.histories:
            h.flush()

    def close(self, state, stop_reason: str, message: str = "") -> dict | None:
        if self._closed:
            return self.document
        self._closed = True
        errors = self.errors
        first: list[BaseException] = []

        def attempt(what, fn, *a):
            try:
                return fn(*a)
            except Exception as exc:  # noqa: BLE001 - recorded, see the module docstring
                errors.append(f"{what}: {type(exc).__name__}: {exc}")
                first.append(exc)
                return None

        if not self._started:
            attempt("run.log", self._log_start)
            for h in self.histories:
                attempt(h.name, h.open)
        if state is not None:
            for h in self.histories:
                if h.last_cycle != int(state.cycle) or h.last_time != float(state.t):
                    attempt(h.name, h.sample, state)
        for h in self.histories:
            attempt(h.name, h.flush)
        if self.fields is not None and state is not None:
            attempt("d3plot", self.fields.write_final, state)
        wall = _time.perf_counter() - self._t0
        new_warn = _log.messages()[self._nwarn:]
        if new_warn:
            attempt("run.log", self.runlog.section, "warnings during the run", new_warn)
        ended = now_iso()
        files = self.files()
        for extra in ("run.json", "run.log"):
            if extra not in files:
                files.append(extra)
        doc = attempt("run.json", self.manifest.write, state, stop_reason, message, wall, files, errors, ended)
        if doc is None:
            doc = self.manifest.document(state, stop_reason, message, wall, files, errors, ended)
        self.document = doc
        try:
            self.runlog.write(summary_lines(doc))
        except Exception as exc:  # noqa: BLE001
            errors.append(f"run.log: {type(exc).__name__}: {exc}")
            first.append(exc)
        for e in errors:
            _log.warn(f"output: {e}")
        if first and stop_reason in FINISHED:
            raise first[0]
        return doc

    # -- internals --------------------------------------------------------------------------------
    def _update_next(self) -> None:
        times = [h.cadence.next_time for h in self.histories]
        if self.fields is not None:
            times.append(self.field_cadence.next_time)
        self._next = min(times, default=math.inf)

    def _log_start(self, notes=()) -> None:
        rl, m = self.runlog, self.model
        rl.write([""] + start_lines(m, self.info))
        rl.section("resolved input", self.info.get("echo") or [])
        rl.section("interpretations", list(m.interpretations) + [n for n in notes if n not in m.interpretations])
        rl.section("warnings", _log.messages())
        self._nwarn = len(_log.messages())
        outs = [f"{h.name} every {h.cadence.dt:g} (+ {h.name}.csv)" for h in self.histories]
        if self.fields is None:
            outs.append("field states: none (fields disabled)")
        elif self.field_cadence.active:
            outs.append(f"field states every {self.field_cadence.dt:g} and at the end (d3plot.pvd)")
        else:
            outs.append("field states: the final state only (no DATABASE_BINARY_D3PLOT)")
        rl.section("outputs", outs + self._notes)
