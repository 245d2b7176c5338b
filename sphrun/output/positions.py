"""Where the writers stand, for a restart dump, and putting them back there (``--restart``).

:func:`writer_positions` flushes every history and records, per history, its cadence, its sample
count and last sample, and the size and sha256 of what its ASCII and CSV files hold; the field
states written so far (time, file) and their cadence. :func:`resume_writers` puts a
:class:`sphrun.output.Writers` of the continued run back there, in the same output directory:

* every history file must still hold, byte for byte, what it held at the dump (size at least the
  recorded one, sha256 of that prefix equal), else the restart is refused (exit 2) before anything
  is changed; then each is truncated back to its recorded size, which removes only the records
  sphrun appended after the dump (the final samples of a stopped run, a run that went on after the
  dump) and never one written before it;
* field states numbered after the dump's ones that the previous run.json lists (so sphrun wrote
  them) are removed and the .pvd is rewritten with the dump's states; the continued run writes the
  next ones under the same numbers as an uninterrupted run;
* the LS-DYNA d3plot family (when the deck writes one) is checked like the histories, its last member cut
  back to the dump's state count and later members the previous run.json lists removed;
* the dumps the previous run.json lists stay sphrun's (the keep policy of :mod:`.d3dump` applies).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from ..errors import DeckError, Where
from .manifest import atomic_text


def _digest(path: Path, size: int | None = None) -> tuple[int, str]:
    h = hashlib.sha256()
    n = 0
    with open(path, "rb") as fh:
        while size is None or n < size:
            block = fh.read(1 << 20 if size is None else min(1 << 20, size - n))
            if not block:
                break
            h.update(block)
            n += len(block)
    return n, h.hexdigest()


def writer_positions(w) -> dict:
    """The positions of Writers ``w`` (flushes its histories first)."""
    hist = {}
    for h in w.histories:
        h.flush()
        files = {p.relative_to(w.outdir).as_posix(): list(_digest(p)) for p in (h.path, h.csv_path)}
        hist[h.name] = {"k": h.cadence.k, "samples": h.samples, "last_cycle": h.last_cycle,
                        "last_time": h.last_time, "files": files}
    fields = None
    if w.fields is not None:
        f = w.fields
        fields = {"k": w.field_cadence.k, "states": [[t, rel] for t, rel in f.states],
                  "last_cycle": f.last_cycle, "last_time": f.last_time}
    d3 = None
    if getattr(w, "d3plot", None) is not None:
        d = w.d3plot
        # the last state member without its end mark: the next state is written over it
        files = {m.relative_to(w.outdir).as_posix(): list(_digest(m, d._member_bytes - 4 if k == len(d.members) - 1
                                                                   and k > 0 else None))
                 for k, m in enumerate(d.members)}
        d3 = {"members": [m.relative_to(w.outdir).as_posix() for m in d.members], "member_bytes": d._member_bytes,
              "nstates": d.nstates, "files": files}
    return {"histories": hist, "fields": fields, "d3plot": d3}


def _refuse(message: str, expected: str):
    raise DeckError(message, Where("--restart"), expected=expected)


def resume_writers(w, pos: dict, listed: list[str]) -> None:
    """Put Writers ``w`` back at ``pos`` (see the module docstring); ``listed``: the previous run.json files."""
    names = {h.name for h in w.histories}
    if names != set(pos["histories"]):
        _refuse(f"the dumped run wrote the histories {sorted(pos['histories'])}, this deck writes {sorted(names)}",
                "the deck and --set overrides of the dumped run")
    if (w.fields is None) != (pos["fields"] is None):
        _refuse("the dumped run " + ("wrote" if pos["fields"] is not None else "did not write")
                + " field states; --no-fields must be given as it was", "the same --no-fields choice")
    d3 = pos.get("d3plot")
    if (getattr(w, "d3plot", None) is None) != (d3 is None):
        _refuse("the dumped run " + ("wrote" if d3 is not None else "did not write")
                + " an LS-DYNA d3plot; the deck's *DATABASE_BINARY_D3PLOT and --no-fields must be as they were",
                "the deck and --no-fields choice of the dumped run")
    checks = [(rel, size, sha) for h in w.histories for rel, (size, sha) in pos["histories"][h.name]["files"].items()]
    checks += [(rel, size, sha) for rel, (size, sha) in (d3 or {}).get("files", {}).items()]
    for rel, size, sha in checks:  # check everything before changing anything
        p = w.outdir / rel
        try:
            n, got = _digest(p, size)
        except OSError as exc:
            _refuse(f"{p}: {exc.strerror or exc}; the run to continue is not in this output directory",
                    "-o the output directory of the dumped run")
        if n < size or got != sha:
            _refuse(f"{p} no longer holds what it held at the dump ("
                    + (f"{n} bytes of {size}" if n < size else "its content changed") + ")",
                    "the history files as the dumped run left them")
    for h in w.histories:
        rec = pos["histories"][h.name]
        for rel, (size, _) in rec["files"].items():
            os.truncate(w.outdir / rel, size)
        h.cadence.k, h.samples = int(rec["k"]), int(rec["samples"])
        h.last_cycle, h.last_time = rec["last_cycle"], rec["last_time"]
        h.opened = True
        if hasattr(h, "_clock"):  # glstat's time per zone cycle: from the restart on
            import time

            h._clock = (time.perf_counter(), int(rec["last_cycle"] or 0))
    if w.fields is not None:
        f, rec = w.fields, pos["fields"]
        f.states = [(float(t), str(rel)) for t, rel in rec["states"]]
        f.last_cycle, f.last_time = rec["last_cycle"], rec["last_time"]
        w.field_cadence.k = int(rec["k"])
        keep = {rel for _, rel in f.states}
        prefix = f.next_files()[0].split("/", 1)[0] + "/"
        for rel in listed:
            if rel.startswith(prefix) and rel.endswith(".vtu") and rel not in keep:
                (w.outdir / rel).unlink(missing_ok=True)
        if f.states:
            atomic_text(f.pvd, _pvd(f.states))
        else:
            f.pvd.unlink(missing_ok=True)
    if d3 is not None:  # the d3plot family back to the dump: later states and members removed
        d = w.d3plot
        d.members = [w.outdir / rel for rel in d3["members"]]
        d._member_bytes, d.nstates = int(d3["member_bytes"]), int(d3["nstates"])
        if len(d.members) > 1:  # cut back to the dump's last state and close it with the end mark again
            from .d3plot import END_MARK

            os.truncate(d.members[-1], d._member_bytes - 4)
            with open(d.members[-1], "ab") as fh:
                fh.write(END_MARK.tobytes())
        keep = set(d3["members"])
        for rel in listed:
            if (rel == "d3plot" or (rel.startswith("d3plot") and rel[6:].isdigit())) and rel not in keep:
                (w.outdir / rel).unlink(missing_ok=True)
    w.dumps.adopt(listed)
    w.runlog.opened = w.runlog.path.exists()
    w.resumed = pos


def _pvd(states):
    from .fields import pvd_text

    return pvd_text(states)
