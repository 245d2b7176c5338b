"""Signals that end a run, and the sections they must not cut short.

sphrun turns SIGTERM and SIGHUP into the KeyboardInterrupt that Ctrl-C (SIGINT) raises, in the main
thread, so every signal that ends a run takes one path: the integrator stops with stop_reason
``interrupted`` (time and cycle reached), the writers flush and close, the output directory's lock
is removed, the command exits with code 130 (conventions page). Before the run (imports, reading and
building the deck) the command line prints one line and exits with 130.

* :func:`install` puts the handler in place for SIGINT (only where Python's own Ctrl-C handler is
  installed: a SIGINT that the parent ignores, as a background job of a non-interactive shell, stays
  ignored), SIGTERM and SIGHUP (only where their action is the default one: a SIGHUP ignored under
  ``nohup`` stays ignored). It does nothing outside the main thread or when already installed; the
  callable it returns puts the previous handlers back (for the API in a notebook).
* The first ending signal raises KeyboardInterrupt in the main thread (at its next Python bytecode:
  a jitted call finishes first). Every later one is noted on stderr and otherwise ignored: the run
  is already stopping and writing its outputs, and a second Ctrl-C must not lose them.
* :func:`critical` — a block an ending signal may not interrupt (the writers' flushes, run.json,
  close). A signal arriving inside it is held back; when the block ends it is raised as
  KeyboardInterrupt (``deliver=True``, a step's output: the run then stops as interrupted) or only
  recorded (``deliver=False``, close: the run is ending anyway and keeps the stop reason it had).
* :func:`received` — the name of the signal that ended the run (``"SIGTERM"``), or None;
  :func:`interrupted` — whether an exception is such a stop (also when it came out wrapped); :func:`check`
  raises it again where a callback swallowed it.

Without :func:`install` (a thread other than the main one, an embedding program with its own
handlers) :func:`critical` and :func:`received` change nothing.
"""

from __future__ import annotations

import os
import signal
import threading
from contextlib import contextmanager

ENDING = ("SIGINT", "SIGTERM", "SIGHUP")


class _Guard:
    def __init__(self):
        self.installed = False
        self.saved: dict[int, object] = {}
        self.reset()

    def reset(self) -> None:
        self.fired: int | None = None  # the signal that raised KeyboardInterrupt
        self.pending: int | None = None  # held back by a critical section
        self.depth = 0


_G = _Guard()


def _name(signum: int) -> str:
    try:
        return signal.Signals(signum).name
    except ValueError:  # pragma: no cover
        return f"signal {signum}"


def _note(text: str) -> None:
    try:  # os.write: safe inside a handler (print may be in the middle of writing stderr)
        os.write(2, (text + "\n").encode())
    except OSError:  # stderr gone (SIGHUP of a closed terminal)
        pass


def _handler(signum, frame) -> None:
    if _G.fired is not None or _G.pending is not None:
        _note(f"sphrun: {_name(signum)} received again; the run is already stopping and writing its outputs")
        return
    if _G.depth > 0:
        _G.pending = signum
        return
    _G.fired = signum
    raise KeyboardInterrupt(_name(signum))


def install():
    """Install the handler (see the module docstring); returns a callable that restores the previous ones."""
    if _G.installed or threading.current_thread() is not threading.main_thread():
        return lambda: None
    _G.reset()
    saved = {}
    for name in ENDING:
        signum = getattr(signal, name, None)
        if signum is None:  # pragma: no cover - SIGHUP on Windows
            continue
        current = signal.getsignal(signum)
        wanted = signal.default_int_handler if name == "SIGINT" else signal.SIG_DFL
        if current is not wanted:
            continue
        saved[signum] = current
        signal.signal(signum, _handler)
    _G.installed, _G.saved = True, saved

    def restore() -> None:
        if not _G.installed:
            return
        for signum, old in _G.saved.items():
            if signal.getsignal(signum) is _handler:
                signal.signal(signum, old)
        _G.installed, _G.saved = False, {}
        _G.reset()  # what fired belongs to the code that has finished

    return restore


def ignore_late() -> None:
    """The command has finished and written everything: from here to the exit, an ending signal is
    ignored. (Python's interpreter teardown puts its own handlers back to the default action, so a second
    Ctrl-C arriving then would kill the process by SIGINT, exit -2, after a clean stop; an ignored signal
    stays ignored through the teardown.)"""
    if threading.current_thread() is not threading.main_thread():
        return
    for signum in list(_G.saved):
        if signal.getsignal(signum) is _handler:
            signal.signal(signum, signal.SIG_IGN)


@contextmanager
def critical(deliver: bool = True):
    """A block that an ending signal does not interrupt (see the module docstring)."""
    _G.depth += 1
    try:
        yield
    finally:
        _G.depth -= 1
    if _G.depth == 0 and _G.pending is not None:
        signum, _G.pending = _G.pending, None
        _G.fired = signum
        if deliver:
            raise KeyboardInterrupt(_name(signum))


def interrupted(exc: BaseException) -> bool:
    """Whether ``exc`` is the stop of an ending signal: a KeyboardInterrupt, or an exception that one became
    on its way up (Python 3.11 wraps an exception raised in a class's ``__set_name__`` into a RuntimeError,
    so a signal that lands while numba's type classes are being made arrives as "Error calling
    __set_name__"), or any exception once the handler has fired."""
    seen = set()
    e: BaseException | None = exc
    while e is not None and id(e) not in seen:
        if isinstance(e, KeyboardInterrupt):
            return True
        seen.add(id(e))
        e = e.__cause__ or e.__context__
    return _G.fired is not None


def check() -> None:
    """Raise the KeyboardInterrupt of a signal that has fired but did not stop the code it landed in: raised
    inside a callback or a destructor, Python prints "Exception ignored in ..." and goes on (seen: a SIGINT
    inside importlib's module-lock callback while numba was imported, after which the run went to its end).
    Called where the code can stop cleanly: after the start-up imports, between two cycles."""
    if _G.installed and _G.fired is not None:
        raise KeyboardInterrupt(_name(_G.fired))


def received() -> str | None:
    """The name of the signal that ended the run, or None."""
    s = _G.fired if _G.fired is not None else _G.pending
    return None if s is None else _name(s)
