"""Reading a run folder safely: its run.json, and whether the run finished.

A run finished when its run.json ``termination`` says ``normal`` (stop reason ``endtim`` or
``endcyc``). Otherwise its histories are partial: ``termination`` null means the run is still going
or was killed (``kill -9``, a power cut) before it could close; any other stop reason (``interrupted``,
``energy``, ``dtmin``, ``nonfinite``, ``error``) means it stopped early. The readers (``sphrun
compare``, :func:`sphrun.post.metrics.run_metrics` through them, ``sphrun validate``) refuse such a run
by default (:class:`UnfinishedRun`, exit code 2) naming why and where it stopped, instead of
computing metrics from partial histories; ``compare --partial`` accepts it with a warning and marks
its row. A folder without run.json (e.g. LS-DYNA's own output) is read as it is.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import DeckError, Where

FINISHED = ("endtim", "endcyc")


class UnfinishedRun(DeckError):
    """A run folder whose run did not finish (see the module docstring)."""


def run_info(run: str | Path) -> dict | None:
    """run.json of a run folder as a dict; None when there is none; a DeckError when it is no JSON object."""
    p = Path(run) / "run.json"
    if not p.exists():
        return None
    try:
        doc = json.loads(p.read_bytes().decode("utf-8"))
    except (OSError, ValueError) as exc:
        raise DeckError(f"{p} is not a readable run manifest ({type(exc).__name__}: {str(exc)[:120]})", Where(str(p)),
                        expected="the run.json that sphrun run wrote (JSON)") from None
    if not isinstance(doc, dict):
        raise DeckError(f"{p} is JSON but not a run manifest (a {type(doc).__name__}, not an object)", Where(str(p)),
                        expected="the run.json that sphrun run wrote")
    return doc


def unfinished(doc: dict | None) -> str | None:
    """Why the run of manifest ``doc`` did not finish (one line), or None when it did (or is unknown)."""
    if doc is None:
        return None
    term = doc.get("termination")
    reason = doc.get("stop_reason")
    where = f"t = {_num(doc.get('time'))}, cycle {doc.get('cycles')}"
    if not isinstance(term, dict):
        if reason in FINISHED:  # a manifest from before the termination record
            return None
        return (f"the run did not finish: run.json has no termination record (stop reason {reason!r}; still "
                f"running, or killed at or after {where})")
    if term.get("normal") and term.get("reason") in FINISHED:
        return None
    msg = term.get("message") or doc.get("message") or ""
    return f"the run stopped early: {term.get('reason')} at {where}" + (f" ({msg})" if msg else "")


def _num(v) -> str:
    return f"{v:.6e}" if isinstance(v, (int, float)) else str(v)


def require_finished(run: str | Path, partial: bool = False) -> str | None:
    """Raise :class:`UnfinishedRun` for a run folder that did not finish, unless ``partial`` (then the
    reason is returned, for a warning and the row's label)."""
    why = unfinished(run_info(run))
    if why is not None and not partial:
        raise UnfinishedRun(f"{run}: {why}; its histories are partial", Where(str(Path(run) / "run.json")),
                            expected="a finished run (stop reason endtim or endcyc), or compare --partial to "
                                     "compare what it wrote anyway")
    return why
