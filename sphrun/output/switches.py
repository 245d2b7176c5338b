"""Sense switches: a ``d3kil`` file in the output directory steers a running run, as in LS-DYNA.

LS-DYNA reads a file ``d3kil`` in the folder it runs (and writes its outputs) in, acts on the
switch it names and deletes it. sphrun's counterpart of that folder is the run's output directory
(``-o OUTDIR``), so ``echo sw1 > OUTDIR/d3kil`` stops that run and not another one started from
the same working directory. Switches (the first word of the file, case-insensitive)::

    sw1   write a restart dump and stop (stop reason ``interrupted``, exit code 130)
    sw2   print a status line (time, cycle, time step, energy ratio, wall time) on stderr and in run.log
    sw3   write a restart dump and go on
    sw4   write a field state and go on
    swa   flush every history file and go on

Anything else is warned about (stderr and run.log) and consumed. The file is polled cheaply: one
``os.lstat`` at most every :data:`POLL_S` seconds of wall time, at the end of a cycle. It is acted
on and removed only when it is a regular file (not a link, a folder, a FIFO) of at most
:data:`MAX_BYTES` bytes that appeared or changed after the run started: a ``d3kil`` already there
when the run starts (left from an earlier run) is ignored, with a warning, until it is rewritten.
It is removed only if it is still the file that was read (same inode, size and modification time),
so a switch written meanwhile is not lost; one that cannot be removed is not acted on twice.
"""

from __future__ import annotations

import os
import stat
import time
from pathlib import Path

from .. import log as _log

NAME = "d3kil"
POLL_S = 0.5
MAX_BYTES = 4096
SWITCHES = {"sw1": "write a restart dump and stop", "sw2": "report time and cycle",
            "sw3": "write a restart dump and go on", "sw4": "write a field state and go on",
            "swa": "flush the histories"}


def _key(st: os.stat_result) -> tuple:
    return (st.st_ino, st.st_size, st.st_mtime_ns)


class SenseSwitches:
    """Polls ``<outdir>/d3kil`` (see the module docstring)."""

    def __init__(self, outdir: Path):
        self.path = Path(outdir) / NAME
        self._at = 0.0
        self._seen = None
        try:
            first = os.lstat(self.path)
        except OSError:
            return
        self._seen = _key(first)
        _log.warn(f"{self.path} was there before the run started: ignored until it is rewritten "
                  "(write sw1, sw2, sw3, sw4 or swa into it to steer the run)")

    def poll(self, force: bool = False) -> str | None:
        """The switch to act on now (``"sw1"`` ...), or None; at most one lstat per POLL_S seconds."""
        now = time.monotonic()
        if not force and now - self._at < POLL_S:
            return None
        self._at = now
        try:
            st = os.lstat(self.path)
        except OSError:
            return None
        key = _key(st)
        if key == self._seen:
            return None
        self._seen = key
        if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_BYTES:
            _log.warn(f"{self.path} is not a small regular file: ignored and left in place")
            return None
        try:
            with open(self.path, "rb") as fh:
                text = fh.read(MAX_BYTES).decode("utf-8", "replace")
            again = os.lstat(self.path)
        except OSError:
            return None
        if _key(again) == key:  # still the file read: consume it
            try:
                os.unlink(self.path)
            except OSError as exc:
                _log.warn(f"{self.path}: read but could not be removed ({exc.strerror or exc})")
        words = text.split()
        switch = words[0].lower() if words else ""
        if switch not in SWITCHES:
            _log.warn(f"{self.path}: unknown sense switch {switch!r} (sphrun knows "
                      + ", ".join(f"{k} = {v}" for k, v in SWITCHES.items()) + "); ignored")
            return None
        return switch
