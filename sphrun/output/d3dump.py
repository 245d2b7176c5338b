"""Restart dumps: ``<OUTDIR>/d3dump/d3dump01``, ``d3dump02`` ... (``*DATABASE_BINARY_D3DUMP``).

A dump holds everything a run needs to continue bit for bit (:meth:`sphrun.solver.integrator.Integrator.save`:
every body's arrays, the neighbour lists with their row order and skin cache, the ghosts, the wall
and part states, Δt^(n−½) and Δt0) and the writers' positions (each history's cadence and the size
and sha256 of what its ASCII and CSV files held at the dump, the field states written, the d3dump
numbering), with a header: dump format, sphrun version, deck digest (and one per input file),
the ``--set`` overrides, the thread count, time and cycle.

**Format** (sphrun's own; LS-DYNA's d3dump layout is not documented and not reproduced): a NumPy
``.npz`` archive (zip) written without pickles and read with ``allow_pickle=False``, so reading a
dump never runs code from it. Entry ``header`` is UTF-8 JSON; the state's tree is JSON too
(``tree``), with every array (and NumPy scalar) in an entry ``a<k>`` of its own and the record
objects of the state (StepLimit, WallState, PartSums, the neighbour lists ...) by module and class
name; only classes of sphrun's own modules are written and constructed (fields set, no code of
the dump run), anything else is refused when writing and reading.

**Naming and keeping** (as LS-DYNA's d3dump family): dumps are numbered ``d3dump01``, ``d3dump02``
... (two digits, more past 99), the next number one past the highest one in the folder; at most
:data:`KEEP` are kept: after a new one is written, the oldest ones this run (or the run it
continues) wrote beyond that are removed, never a file sphrun did not write. Every dump is written
to a temporary name in ``d3dump/`` and renamed (:func:`sphrun.fileio.atomic_write`), so a dump is
either complete or absent.
"""

from __future__ import annotations

import dataclasses
import io
import json
import re
import zipfile
from pathlib import Path

import numpy as np

from .. import __version__
from ..errors import DeckError, Where
from ..fileio import atomic_write

DUMP_DIR = "d3dump"
FORMAT = "sphrun-d3dump-1"
KEEP = 3  # dumps kept in d3dump/ (the newest)
_NAME = re.compile(r"^d3dump(\d{2,})$")


def _sphrun_class(module: str, name: str):
    """A class of sphrun itself (the only kind a dump may construct: never one of another package)."""
    import importlib

    if module != "sphrun" and not module.startswith("sphrun."):
        raise ValueError(f"a dump names the class {module}.{name}, which is not sphrun's")
    cls = importlib.import_module(module)
    for part in name.split("."):
        cls = getattr(cls, part, None)
    if not isinstance(cls, type):
        raise ValueError(f"a dump names {module}.{name}, which is no class of this sphrun")
    return cls


# --------------------------------------------------------------------------------------------------
# the tree <-> JSON + arrays
# --------------------------------------------------------------------------------------------------
def _encode(v, arrays: list):
    if isinstance(v, (np.ndarray, np.generic)):
        arrays.append(np.asarray(v))
        return {"__a": len(arrays) - 1, "scalar": isinstance(v, np.generic)}
    if v is None or isinstance(v, (bool, int, str)):
        return v
    if isinstance(v, float):
        return {"__f": v.hex()}  # exact, also for inf and nan
    if isinstance(v, (list, tuple)):
        return {"__l" if isinstance(v, list) else "__t": [_encode(x, arrays) for x in v]}
    if isinstance(v, dict):
        return {"__d": [[_encode(k, arrays), _encode(x, arrays)] for k, x in v.items()]}
    cls = type(v)
    if cls.__module__.startswith("sphrun.") and "<" not in cls.__qualname__ \
            and (dataclasses.is_dataclass(v) or hasattr(v, "__dict__")):
        fields = {f.name: getattr(v, f.name) for f in dataclasses.fields(v)} if dataclasses.is_dataclass(v) \
            else vars(v)
        return {"__o": [cls.__module__, cls.__qualname__], "fields": {k: _encode(x, arrays) for k, x in fields.items()}}
    raise TypeError(f"a restart dump cannot hold a {cls.__module__}.{cls.__qualname__}")


def _decode(v, arrays):
    if not isinstance(v, dict):
        if isinstance(v, list):
            raise ValueError("bad tree")
        return v
    if "__a" in v:
        a = arrays[f"a{int(v['__a'])}"]
        return a[()] if v.get("scalar") else a
    if "__f" in v:
        return float.fromhex(v["__f"])
    if "__l" in v:
        return [_decode(x, arrays) for x in v["__l"]]
    if "__t" in v:
        return tuple(_decode(x, arrays) for x in v["__t"])
    if "__d" in v:
        return {_decode(k, arrays): _decode(x, arrays) for k, x in v["__d"]}
    if "__o" in v:
        cls = _sphrun_class(*v["__o"])
        fields = {k: _decode(x, arrays) for k, x in v["fields"].items()}
        if dataclasses.is_dataclass(cls):
            return cls(**fields)
        obj = cls.__new__(cls)
        obj.__dict__.update(fields)
        return obj
    raise ValueError("bad tree")


def write_dump(path: Path, header: dict, tree) -> None:
    """Write one dump atomically (see the module docstring)."""
    arrays: list = []
    enc = _encode(tree, arrays)
    entries = {f"a{k}": a for k, a in enumerate(arrays)}
    entries["header"] = np.frombuffer(json.dumps(header).encode("utf-8"), dtype=np.uint8)
    entries["tree"] = np.frombuffer(json.dumps(enc).encode("utf-8"), dtype=np.uint8)

    def _w(tmp: str) -> None:
        with open(tmp, "wb") as fh:
            np.savez(fh, allow_pickle=False, **entries)

    atomic_write(path, _w)


def read_dump(path) -> tuple[dict, object]:
    """(header, state tree) of a dump; a file that is not a complete sphrun dump is a DeckError at --restart."""
    p = Path(path)
    where = Where("--restart")
    if not p.is_file():
        raise DeckError(f"restart file {p} does not exist or is not a regular file", where,
                        expected="a d3dump file that sphrun wrote (<OUTDIR>/d3dump/d3dumpNN)")
    try:
        with np.load(p, allow_pickle=False) as z:
            header = json.loads(bytes(z["header"]).decode("utf-8"))
            if not isinstance(header, dict) or header.get("format") != FORMAT:
                raise ValueError(f"format {header.get('format') if isinstance(header, dict) else None!r}")
            arrays = {k: z[k] for k in z.files if k.startswith("a")}
            tree = _decode(json.loads(bytes(z["tree"]).decode("utf-8")), arrays)
    except (OSError, ValueError, KeyError, TypeError, zipfile.BadZipFile, EOFError, UnicodeDecodeError,
            io.UnsupportedOperation, ImportError, AttributeError) as exc:
        raise DeckError(f"restart file {p} is not a readable sphrun restart dump ({type(exc).__name__}: {exc})",
                        where, expected=f"a complete d3dump written by sphrun (format {FORMAT})") from None
    return header, tree


# --------------------------------------------------------------------------------------------------
# the family in d3dump/
# --------------------------------------------------------------------------------------------------
def dump_number(name: str) -> int | None:
    m = _NAME.match(name)
    return int(m.group(1)) if m else None


class Dumps:
    """The d3dump family of one output directory: cycle cadence, numbering, keeping (module docstring)."""

    def __init__(self, outdir: Path, every: int):
        self.outdir = Path(outdir)
        self.dir = self.outdir / DUMP_DIR
        self.every = int(every)
        self.kept: list[str] = []  # relative paths of the dumps sphrun wrote that are still there
        self.last_cycle: int | None = None

    def due(self, cycle: int) -> bool:
        return self.every > 0 and cycle > 0 and cycle % self.every == 0 and cycle != self.last_cycle

    def adopt(self, listed) -> None:
        """Continuing a run: the dumps of its run.json ``files`` that are still there are sphrun's."""
        rel = [f for f in listed if f.startswith(DUMP_DIR + "/") and dump_number(f.split("/", 1)[1]) is not None]
        self.kept = sorted((f for f in rel if (self.outdir / f).is_file()),
                           key=lambda f: dump_number(f.split("/", 1)[1]))

    def next_path(self) -> Path:
        nums = [dump_number(p.name) for p in self.dir.iterdir()] if self.dir.is_dir() else []
        n = max([k for k in nums if k is not None], default=0) + 1
        return self.dir / f"d3dump{n:02d}"

    def write(self, header: dict, tree, cycle: int) -> Path:
        path = self.next_path()
        write_dump(path, dict(header, format=FORMAT, sphrun_version=__version__, file=path.name), tree)
        self.kept.append(path.relative_to(self.outdir).as_posix())
        self.last_cycle = int(cycle)
        while len(self.kept) > KEEP:
            old = self.kept.pop(0)
            (self.outdir / old).unlink(missing_ok=True)
        return path

    def files(self) -> list[Path]:
        return [self.outdir / f for f in self.kept]


# --------------------------------------------------------------------------------------------------
# may this run continue that dump?
# --------------------------------------------------------------------------------------------------
#: overrides a restart may change (as LS-DYNA's restart deck may set a new termination)
FREE = (("CONTROL_TERMINATION", "ENDTIM"), ("CONTROL_TERMINATION", "ENDCYC"))


def _sets(records) -> list[tuple]:
    return [(r.get("keyword"), r.get("field"), repr(r.get("value"))) for r in records or []
            if (r.get("keyword"), r.get("field")) not in FREE]


def check_compatible(header: dict, digest: str, digests: list, records: list, params: dict | None,
                     threads: int) -> None:
    """Refuse (DeckError at --restart, exit 2) a dump of another deck, other overrides or another sphrun,
    naming what differs; a different thread count is only noted (results do not depend on it)."""
    from .. import log as _log

    diffs = []
    if header.get("sphrun_version") != __version__:
        diffs.append(f"it was written by sphrun {header.get('sphrun_version')}, this is sphrun {__version__}")
    if header.get("deck_digest") != digest:
        old = {p: d for p, d in header.get("file_digests") or []}
        new = {p: d for p, d in digests}
        changed = [p for p in new if p in old and old[p] != new[p]]
        added = [p for p in new if p not in old]
        gone = [p for p in old if p not in new]
        what = ([f"{p} changed" for p in changed] + [f"{p} is new" for p in added]
                + [f"{p} is no longer read" for p in gone]) or ["the deck files differ"]
        diffs.append("the deck differs from the dumped run's: " + "; ".join(what[:4]))
    if _sets(header.get("overrides")) != _sets(records):
        fmt = lambda rs: ", ".join(f"{k}.{f}={v}" for k, f, v in rs) or "none"  # noqa: E731
        diffs.append(f"the --set overrides differ (dump: {fmt(_sets(header.get('overrides')))}; now: "
                     f"{fmt(_sets(records))}; only CONTROL_TERMINATION ENDTIM and ENDCYC may change)")
    if dict(header.get("params") or {}) != dict(params or {}):
        diffs.append(f"the --param values differ (dump: {header.get('params')}; now: {params or {}})")
    if diffs:
        raise DeckError(f"restart file {header.get('file')} does not belong to this run: " + "; ".join(diffs),
                        Where("--restart"), expected="the deck, --set and --param of the dumped run, and the "
                                                     "sphrun version that wrote the dump")
    if header.get("threads") != threads:
        _log.warn(f"restart: the dump was written with {header.get('threads')} threads, this run uses {threads} "
                  "(results do not depend on the thread count)")
