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

Progress: while the run goes on, at most every ``progress_s`` seconds of wall time (default
:data:`PROGRESS_S`) and at the first step after that, every history buffer is flushed and run.json
rewritten with ``stop_reason`` ``"running"``, the time and cycle reached and the files so far, so a
run killed with ``kill -9`` leaves a run.json that says how far it got and histories that reach as
far. Before a field state is written, run.json lists its file (and the .pvd), so the list always
covers what a killed run left behind (``--overwrite`` removes only listed files,
:mod:`.outdir`). The output of a step, the progress update and ``close`` run as
:func:`sphrun.signals.critical` sections: a SIGTERM, SIGHUP or Ctrl-C arriving there cannot cut a
record or a flush in two; it stops the run right after the step's output (close: after close).

``close`` is idempotent and safe after an exception or Ctrl-C: it writes the histories' last
samples (a final sample when the state moved past the last one taken), flushes every buffer, writes
the final field state, run.json (with ``stop_reason``, ``message``) and the run.log summary. Each of
these is attempted on its own; failures are recorded in run.json ``writer_errors`` and run.log
and printed as warnings. When the run itself finished (``endtim``/``endcyc``) but its last records
could not be written (a full disk), run.json records ``error`` ("the run reached its end ... but
writing the outputs failed: ...") and the first failure is re-raised after everything else was
written (the command line turns an OSError into exit 3); for a run that already failed (``error``,
``interrupted`` ...) close never raises, so it cannot mask the loop's exception.

Restart dumps and sense switches: :meth:`Writers.requests` (called by the integrator at the end of
every cycle) writes the ``*DATABASE_BINARY_D3DUMP`` dump when due and acts on a ``d3kil`` switch
(:mod:`.switches`); :meth:`Writers.dump` writes a dump of the solver state it is given plus the
writers' positions (:mod:`.d3dump`, :mod:`.positions`); :meth:`Writers.resume` puts a restarted
run's writers back at a dump's positions, after which ``start`` appends instead of creating.

Modules: :mod:`.history` (LS-DYNA ASCII + CSV, keyword reference §12), :mod:`.fields` (meshio VTU +
ParaView .pvd), :mod:`.manifest` (run.json, run.log).
"""

from __future__ import annotations

import math
import sys
import time as _time
from pathlib import Path

from .. import log as _log
from .. import signals as _signals
from .d3dump import Dumps
from .d3plot import D3plotWriter
from .fields import FieldWriter
from .history import CHUNK, FLUSH_S, Cadence, make_histories
from .positions import resume_writers, writer_positions
from .switches import SenseSwitches
from .manifest import FINISHED, Manifest, RunLog, now_iso, start_lines, summary_lines

__all__ = ["Writers"]

PROGRESS_S = 2.0  # wall-clock seconds between two progress updates of run.json (and history flushes)


class Writers:
    def __init__(self, model, outdir, info: dict | None = None, fields: bool = True, chunk: int = CHUNK,
                 flush_s: float = FLUSH_S, progress_s: float = PROGRESS_S):
        self.model = model
        self.outdir = Path(outdir)
        self.outdir.mkdir(parents=True, exist_ok=True)
        self.info = dict(info or {})
        self.fields_enabled = bool(fields)
        self.histories, self._notes = make_histories(model, self.outdir, chunk, flush_s)
        self.fields = FieldWriter(model, self.outdir) if self.fields_enabled else None
        # the LS-DYNA binary family at the same times, when the deck asks for it (*DATABASE_BINARY_D3PLOT)
        self.d3plot = D3plotWriter(model, self.outdir) if self.fields_enabled and model.outputs.d3plot > 0 else None
        self.field_cadence = Cadence(model.outputs.d3plot if self.fields_enabled else 0.0)
        self.manifest = Manifest(model, self.outdir, self.info)
        self.runlog = RunLog(self.outdir)
        self.dumps = Dumps(self.outdir, model.outputs.d3dump)
        self.switches = SenseSwitches(self.outdir)
        self.resumed: dict | None = None  # the positions a restart continues from (:meth:`resume`)
        self._t0 = _time.perf_counter()
        self.progress_s = float(progress_s)
        self._progress_at = _time.monotonic()
        self.state = None  # the last state handed in (close falls back on it)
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
        """Every file written so far, relative to the output directory (run.json once it exists)."""
        paths = [p for h in self.histories for p in h.files()]
        if self.fields is not None:
            paths += self.fields.files()
        paths += self.dumps.files()
        if self.d3plot is not None:
            paths += self.d3plot.files()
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
        with _signals.critical():
            self._t0 = _time.perf_counter()
            self.manifest.started = now_iso()
            self._started = True
            self.state = state
            if self.resumed is not None:
                self._log_restart()
                self._update_next()
                self._running(state)
                return
            planned = ["run.log"] + [p.relative_to(self.outdir).as_posix() for h in self.histories
                                     for p in (h.path, h.csv_path)]
            self._running(state, planned)  # run.json first: it lists every file before it exists
            self._log_start(notes)
            for h in self.histories:
                h.open()
                h.maybe_sample(state)
            if self.fields is not None and self.field_cadence.due(state.t):
                self._write_fields(state)
                self.field_cadence.advance(state.t)
            self._update_next()
            self._running(state)

    def step(self, state) -> bool:
        """Write whatever output is due at this state (and the progress update when due); True when
        some output was written."""
        self.state = state
        progress = _time.monotonic() - self._progress_at >= self.progress_s
        if state.t < self._next and not progress:
            return False
        wrote = False
        with _signals.critical():
            if state.t >= self._next:
                for h in self.histories:
                    wrote |= h.maybe_sample(state)
                if self.fields is not None and self.field_cadence.due(state.t):
                    self._write_fields(state)
                    self.field_cadence.advance(state.t)
                    wrote = True
                self._update_next()
            if progress:
                self.progress(state)
        return wrote

    def progress(self, state) -> None:
        """Flush the histories and rewrite run.json as "running" at ``state`` (see the module docstring)."""
        with _signals.critical():
            self._running(state)

    def flush(self) -> None:
        with _signals.critical():
            for h in self.histories:
                h.flush()

    # -- restart dumps and sense switches (.d3dump, .switches) -------------------------------------
    def resume(self, positions: dict, listed: list[str]) -> None:
        """Continue a dumped run in place (:func:`.positions.resume_writers`); ``start`` then appends."""
        resume_writers(self, positions, listed)

    def dump(self, state, tree, why: str, final: bool = False):
        """Write a restart dump of solver state ``tree`` and the writers' positions; returns its path."""
        with _signals.critical(deliver=not final):
            pos = writer_positions(self)
            info = self.info
            header = {"deck": info.get("deck"), "deck_digest": info.get("deck_digest"),
                      "file_digests": info.get("file_digests"), "overrides": info.get("overrides", []),
                      "params": info.get("params") or {},
                      "threads": info.get("threads"), "time": float(state.t), "cycle": int(state.cycle),
                      "why": why, "fields": self.fields is not None, "restarts": info.get("restarts", []),
                      "written": now_iso()}
            path = self.dumps.next_path()
            self._running(state, [path.relative_to(self.outdir).as_posix()])  # listed before it exists
            path = self.dumps.write(header, {"solver": tree, "writers": pos}, state.cycle)
            self.note(f"restart dump {path.relative_to(self.outdir).as_posix()} at t = {state.t:.6e}, "
                      f"cycle {state.cycle} ({why})")
            return path

    def dumped(self, cycle: int) -> bool:
        return self.dumps.last_cycle == int(cycle)

    def requests(self, state, save, prepare) -> str | None:
        """At the end of a cycle: the D3DUMP dump when due, then a d3kil sense switch; returns the stop
        message of ``sw1`` (the caller stops with ``interrupted`` and dumps), else None. ``save()``
        gives the solver state, ``prepare()`` readies the neighbour counts of a field state."""
        if self.dumps.due(state.cycle):
            self.dump(state, save(), f"*DATABASE_BINARY_D3DUMP every {self.dumps.every} cycles")
        switch = self.switches.poll()
        if switch is None:
            return None
        when = f"t = {state.t:.6e}, cycle {state.cycle}"
        self.note(f"sense switch {switch} (d3kil) at {when}")
        if switch == "sw1":
            return f"sense switch sw1 (d3kil): restart dump written and run stopped at {when}"
        if switch == "sw2":
            ratio = state.energy_ratio
            line = (f"sphrun status (d3kil sw2): {when}, dt {state.dt:.4e}, energy ratio {ratio:.6f}, "
                    f"wall {_time.perf_counter() - self._t0:.1f} s")
            print(line, file=sys.stderr, flush=True)
            self.note(line)
        elif switch == "sw3":
            self.dump(state, save(), "sense switch sw3 (d3kil)")
        elif switch == "sw4":
            if self.fields is None:
                _log.warn("d3kil sw4: field states are off (--no-fields); no state written")
            elif not self.fields.written(state):
                prepare()
                with _signals.critical():
                    self._write_fields(state)
        else:  # swa
            self.flush()
        return None

    def _log_restart(self) -> None:
        r = (self.info.get("restarts") or [{}])[-1]
        self.runlog.write(["", f"restart {now_iso()}: "
                               f"continuing from {r.get('from')} at t = {float(r.get('time', 0.0)):.6e}, "
                               f"cycle {r.get('cycle')}",
                           f"command: {self.info.get('command', '')}",
                           "histories truncated back to the dump; later records are rewritten"])
        self.runlog.section("warnings", _log.messages())
        self._nwarn = len(_log.messages())

    def close(self, state, stop_reason: str, message: str = "") -> dict | None:
        if self._closed:
            return self.document
        with _signals.critical(deliver=False):  # a signal now must not cut the flush short
            return self._close(state, stop_reason, message)

    def _close(self, state, stop_reason: str, message: str) -> dict | None:
        self._closed = True
        errors = self.errors
        first: list[BaseException] = []

        def attempt(what, fn, *a, **kw):
            try:
                return fn(*a, **kw)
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
        if self.fields is not None and state is not None and not self.fields.written(state):
            attempt("fields", self._write_fields, state)  # the final state
        reached_end = bool(first) and stop_reason in FINISHED
        if reached_end:  # the run reached its end, its outputs did not
            stop_reason, message = "error", (f"the run reached its end ({message}) but writing the outputs "
                                             f"failed: {errors[0]}")
        wall = _time.perf_counter() - self._t0
        new_warn = _log.messages()[self._nwarn:]
        if new_warn:
            attempt("run.log", self.runlog.section, "warnings during the run", new_warn)
        ended = now_iso()
        files = self.files()
        for extra in ("run.json", "run.log"):
            if extra not in files:
                files.append(extra)
        sig = _signals.received() if stop_reason == "interrupted" else None
        doc = attempt("run.json", self.manifest.write, state, stop_reason, message, wall, files, errors, ended,
                      signal=sig)
        if doc is None:
            doc = self.manifest.document(state, stop_reason, message, wall, files, errors, ended, signal=sig)
        self.document = doc
        try:
            self.runlog.write(summary_lines(doc))
        except Exception as exc:  # noqa: BLE001
            errors.append(f"run.log: {type(exc).__name__}: {exc}")
            first.append(exc)
        for e in errors:
            _log.warn(f"output: {e}")
        if reached_end:
            raise first[0]
        return doc

    # -- internals --------------------------------------------------------------------------------
    def _running(self, state, extra=()) -> None:
        """Flush the histories, then run.json as "running" at ``state`` (so it never claims more than the
        histories hold), listing the files so far and ``extra`` (about to be written)."""
        for h in self.histories:
            if h.opened:
                h.flush()
        files = sorted(set(self.files()) | set(extra) | {"run.json"})
        self.manifest.write(state, "running", "", _time.perf_counter() - self._t0, files)
        self._progress_at = _time.monotonic()

    def _write_fields(self, state) -> None:
        planned = self.fields.next_files() + (self.d3plot.next_files() if self.d3plot is not None else [])
        self._running(state, planned)  # listed before the file exists
        try:
            self.fields.write(state)
        finally:  # one lost format does not cost the other its state
            if self.d3plot is not None:
                self.d3plot.write(state)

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
            outs.append(f"field states every {self.field_cadence.dt:g} and at the end (fields.pvd; "
                        "LS-DYNA binary d3plot, d3plot01 ... at the same times)")
        else:
            outs.append("field states: the final state only (no DATABASE_BINARY_D3PLOT)")
        rl.section("outputs", outs + self._notes)
