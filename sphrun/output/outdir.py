"""The output directory: its lock, and what ``--overwrite`` may remove (conventions page, "Output directory").

**Lock.** ``<OUTDIR>/.lock`` exists while a run writes there. It is created atomically
(``O_CREAT | O_EXCL``) and holds one JSON object ``{"pid", "host", "started", "proc_start",
"command"}`` (``proc_start``: the process's start time in clock ticks since boot, from
``/proc/<pid>/stat``, or null where there is no /proc). A run into a folder whose lock belongs to a
live process is refused (:class:`~sphrun.errors.DeckError`, exit code 2) naming that process (pid,
host, since, command). A lock of this host whose process is gone (no such pid, a zombie, or the pid
now belongs to a process started at another time) is stale: it is taken over with a warning. A
lock of another host cannot be checked and is never taken over; nor is a ``.lock`` that is not
sphrun's (not its JSON): the message says to remove it when no run uses the folder. The lock is
removed when the run ends, also after an error or a signal (:mod:`sphrun.signals`); after ``kill
-9`` it stays, and is stale for the next run. (Two runs that find the same stale lock at the same
instant could both take it over; sphrun does not guard that window of a few microseconds.)

**What ``--overwrite`` removes.** Only the files the previous run's ``run.json`` lists under
``files`` (its histories, field states, ``.pvd``, ``run.log``, ``run.json`` itself; a running run
lists the file it is writing before it writes it, so a run killed with ``-9`` leaves a complete
list), the temporary files sphrun's atomic writes leave next to them when killed
(``.<listed name>.<8 characters>.tmp``), and the folders holding them once they are empty (``rmdir``:
a folder is never removed with anything in it). The whole folder is checked first; if anything
else is there (a deck, a subfolder sphrun did not fill, a link, a file the list does not name) or
there is no readable ``run.json``, the run is refused naming up to :data:`SHOWN` such entries and
nothing is deleted.
"""

from __future__ import annotations

import json
import os
import re
import socket
from pathlib import Path, PurePosixPath

from .. import log as _log
from .. import signals as _signals
from ..errors import DeckError, Where
from .manifest import now_iso

LOCK_NAME = ".lock"
MANIFEST_NAME = "run.json"
SHOWN = 4  # foreign entries named in a refusal
_TMP = re.compile(r"^\.(?P<name>.+)\.[a-z0-9_]{8}\.tmp$")  # sphrun.fileio.atomic_write's temporary names


def _where() -> Where:
    return Where("-o")


# --------------------------------------------------------------------------------------------------
# lock
# --------------------------------------------------------------------------------------------------
def proc_start(pid: int) -> int | None:
    """Start time of ``pid`` in clock ticks since boot (field 22 of /proc/<pid>/stat), None if unknown."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
        return int(text[text.rindex(")") + 2:].split()[19])
    except (OSError, ValueError, IndexError):
        return None


def _zombie(pid: int) -> bool:
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
        return text[text.rindex(")") + 2:].split()[0] == "Z"
    except (OSError, ValueError, IndexError):
        return False


def pid_alive(pid, start=None) -> bool:
    """True when ``pid`` is a live process of this host (and, with ``start``, the same process)."""
    if not isinstance(pid, int) or isinstance(pid, bool) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        pass
    except (OverflowError, OSError):
        return False
    if _zombie(pid):
        return False
    if start is not None:
        now = proc_start(pid)
        if now is not None and now != start:  # the pid was reused
            return False
    return True


def _holder_text(h: dict) -> str:
    s = f"pid {h.get('pid')} on host {h.get('host')} since {h.get('started')}"
    if h.get("command"):
        s += f" ({h['command']})"
    return s


class OutdirLock:
    """``<OUTDIR>/.lock`` of this process (see the module docstring)."""

    def __init__(self, path: Path, info: dict):
        self.path = Path(path)
        self.info = info
        self.took_over: dict | None = None  # the stale lock replaced, if any

    @classmethod
    def acquire(cls, outdir, command: str = "") -> "OutdirLock":
        out = Path(outdir)
        if out.exists() and not out.is_dir():
            raise DeckError(f"output path {out} exists and is not a directory", _where(), expected="a directory path")
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise DeckError(f"cannot create the output directory {out}: {exc.strerror or exc}", _where(),
                            expected="a directory path where sphrun may write") from None
        path = out / LOCK_NAME
        info = {"pid": os.getpid(), "host": socket.gethostname(), "started": now_iso(),
                "proc_start": proc_start(os.getpid()), "command": command}
        took_over = None
        for _ in range(3):
            try:
                fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
            except FileExistsError:
                holder = cls._stale_or_refuse(out, path)
                if holder:  # else it was released meanwhile
                    try:
                        path.unlink()
                    except FileNotFoundError:
                        pass
                    took_over = holder
                continue
            except OSError as exc:
                raise DeckError(f"cannot write in the output directory {out}: {exc.strerror or exc}", _where(),
                                expected="a directory where sphrun may write") from None
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(json.dumps(info) + "\n")
            lock = cls(path, info)
            if took_over is not None:
                lock.took_over = took_over
                _log.warn(f"output directory {out}: took over the stale lock of {_holder_text(took_over)}; "
                          f"that process no longer runs")
            return lock
        raise DeckError(f"output directory {out} is in use: its lock keeps reappearing", _where(),
                        expected="one run at a time per output directory")

    @staticmethod
    def _stale_or_refuse(out: Path, path: Path) -> dict:
        """The holder of an existing lock when it is stale; else raise the refusal."""
        try:
            holder = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:  # released meanwhile
            return {}
        except (OSError, ValueError):
            holder = None
        if not isinstance(holder, dict) or not isinstance(holder.get("pid"), int):
            raise DeckError(f"output directory {out} has a {LOCK_NAME} file that is not a sphrun lock "
                            f"(or one being written right now)", _where(),
                            expected=f"another -o OUTDIR, or remove {path} if no run uses the folder")
        if holder.get("host") != socket.gethostname():
            raise DeckError(f"output directory {out} is in use by {_holder_text(holder)} (another host: "
                            f"sphrun cannot tell whether that run is still going)", _where(),
                            expected=f"another -o OUTDIR, or remove {path} if that run has ended")
        if pid_alive(holder["pid"], holder.get("proc_start")):
            raise DeckError(f"output directory {out} is in use by a running sphrun: {_holder_text(holder)}",
                            _where(), expected="another -o OUTDIR, or wait until that run ends")
        return holder

    def release(self) -> None:
        """Remove the lock if it is still this process's (a signal now does not stop that)."""
        with _signals.critical(deliver=False):
            try:
                holder = json.loads(self.path.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                return
            if isinstance(holder, dict) and holder.get("pid") == self.info["pid"] \
                    and holder.get("started") == self.info["started"]:
                try:
                    self.path.unlink()
                except FileNotFoundError:
                    pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()
        return False


# --------------------------------------------------------------------------------------------------
# --overwrite
# --------------------------------------------------------------------------------------------------
def _listed(out: Path) -> set[str] | None:
    """The files the previous run.json lists (relative posix paths inside ``out``), None if unreadable."""
    try:
        doc = json.loads((out / MANIFEST_NAME).read_text(encoding="utf-8"))
    except (OSError, ValueError, UnicodeDecodeError):
        return None
    files = doc.get("files") if isinstance(doc, dict) else None
    if not isinstance(files, list):
        return None
    good = set()
    for f in files:
        if not isinstance(f, str):
            continue
        p = PurePosixPath(f)
        if p.is_absolute() or not p.parts or any(part in ("", ".", "..") for part in p.parts):
            continue  # never a path outside the folder
        good.add(p.as_posix())
    good.add(MANIFEST_NAME)
    return good


def survey(out: Path) -> tuple[list[Path], list[Path], list[str]]:
    """What --overwrite would remove in ``out``: (files, folders deepest first, foreign entries).

    ``foreign`` are paths relative to ``out`` (folders with a trailing ``/``); the lock is neither.
    """
    listed = _listed(out)
    if listed is None:
        return [], [], []
    listed_dirs = {PurePosixPath(f).parent.as_posix() for f in listed} - {"."}
    listed_dirs |= {p.as_posix() for d in list(listed_dirs) for p in PurePosixPath(d).parents} - {"."}
    files, dirs, foreign = [], [], []

    def walk(d: Path, rel: str) -> None:
        with os.scandir(d) as it:
            entries = sorted(it, key=lambda e: e.name)
        for e in entries:
            r = f"{rel}{e.name}"
            if rel == "" and e.name == LOCK_NAME:
                continue
            if e.is_symlink():
                foreign.append(r)
            elif e.is_dir(follow_symlinks=False):
                if r in listed_dirs:
                    walk(Path(e.path), r + "/")
                    dirs.append(Path(e.path))
                else:
                    foreign.append(r + "/")
            elif e.is_file(follow_symlinks=False):
                m = _TMP.match(e.name)
                if r in listed or (m and f"{rel}{m.group('name')}" in listed):
                    files.append(Path(e.path))
                else:
                    foreign.append(r)
            else:  # a FIFO, socket, device
                foreign.append(r)

    walk(out, "")
    dirs.sort(key=lambda p: len(p.parts), reverse=True)
    return files, dirs, foreign


def _names(entries: list[str]) -> str:
    shown = ", ".join(entries[:SHOWN])
    return shown + (f" and {len(entries) - SHOWN} more" if len(entries) > SHOWN else "")


def prepare(outdir, overwrite: bool) -> Path:
    """Check ``outdir`` (created if missing) for a new run and, with ``overwrite``, remove the previous
    run's files (see the module docstring). Call it holding the lock: ``.lock`` is not looked at."""
    out = Path(outdir)
    if out.exists() and not out.is_dir():
        raise DeckError(f"output path {out} exists and is not a directory", _where(), expected="a directory path")
    try:
        out.mkdir(parents=True, exist_ok=True)
        present = sorted(e.name for e in os.scandir(out) if e.name != LOCK_NAME)
    except OSError as exc:
        raise DeckError(f"cannot use the output directory {out}: {exc.strerror or exc}", _where(),
                        expected="a directory path where sphrun may write") from None
    if not present:
        return out
    if not overwrite:
        raise DeckError(f"output directory {out} is not empty", _where(),
                        expected="--overwrite to replace a previous run's files, or another -o OUTDIR")
    if _listed(out) is None:
        shown = [n + ("/" if (out / n).is_dir() and not (out / n).is_symlink() else "") for n in present]
        raise DeckError(f"output directory {out} is not a previous sphrun run (no readable {MANIFEST_NAME} listing "
                        f"its files) and is not empty: {_names(shown)}; --overwrite removes only the files a "
                        f"previous run's {MANIFEST_NAME} lists, nothing was deleted", _where(),
                        expected="an empty or new -o OUTDIR, or a folder holding only a previous run")
    files, dirs, foreign = survey(out)
    if foreign:
        raise DeckError(f"output directory {out} holds files that sphrun did not write: {_names(foreign)}; "
                        f"--overwrite removes only the files the previous run's {MANIFEST_NAME} lists, "
                        f"nothing was deleted", _where(),
                        expected="another -o OUTDIR, or move those entries out of the folder")
    try:
        for f in files:
            if f.name != MANIFEST_NAME or f.parent != out:
                f.unlink(missing_ok=True)
        (out / MANIFEST_NAME).unlink(missing_ok=True)  # last: until then the folder still says what it holds
        for d in dirs:
            d.rmdir()
    except OSError as exc:
        raise DeckError(f"cannot remove the previous run's files in {out}: {exc.strerror or exc}", _where(),
                        expected="a folder where sphrun may delete the files it wrote") from None
    return out
