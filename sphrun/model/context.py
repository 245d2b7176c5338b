"""The state one model build carries: the deck, ``--lenient``, and the interpretations it records."""

from __future__ import annotations

import os

import numpy as np

from ..deck import Deck, Entry
from ..errors import ModelError


class Builder:
    """Deck, lenient flag and ``notes`` (``Model.interpretations``) of one :func:`build_model` call."""

    def __init__(self, deck: Deck, lenient: bool):
        self.deck, self.lenient = deck, lenient
        self.notes: list[str] = []

    def note(self, text: str) -> None:
        self.notes.append(text)

    def note_once(self, text: str) -> None:
        if text not in self.notes:
            self.notes.append(text)

    def ignored(self, where, text: str) -> None:
        """Warn and record that ``--lenient`` ignores a setting (``text`` says which)."""
        from ..log import warn

        msg = f"{where}: {text}; ignored (--lenient)"
        warn(msg)
        self.note(msg)

    def unsupported(self, e: Entry, field: str | None, what: str, ignorable: bool = True) -> None:
        """Refuse physics sphrun does not implement; ``--lenient`` ignores it when ``ignorable``.

        Ignorable means: without the setting the model is still one the solver runs (an add-on such
        as an activation box or a mass-scaling request); a setting the solver cannot run without is
        never ignorable.
        """
        if self.lenient and ignorable:
            self.ignored(e.where_of(field) if field else e.where, f"{what} is not implemented")
            return
        raise e.error(f"{what} is not implemented in sphrun", field,
                      expected="a supported setting" + (" (or --lenient to ignore it)" if ignorable else ""),
                      cls=ModelError)

    def check_memory(self, e: Entry, count: int, per: int, what: str) -> None:
        try:
            total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
        except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
            total = 0
        need = count * per
        if total and need > 0.8 * total:
            n_txt = f"{count:,}" if count < 10 ** 15 else f"{float(count):.3g}"
            gib = need / 2 ** 30
            g_txt = f"{gib:,.1f}" if gib < 1e9 else f"{gib:.3g}"
            raise e.error(f"this generator would create {n_txt} {what}, needing about {g_txt} GiB; this machine "
                          f"has {total / 2**30:,.1f} GiB", None,
                          expected="a coarser pitch or a smaller body", cls=ModelError)


def unit(v, e: Entry, field: str) -> np.ndarray:
    """``v`` normalised; a zero vector is a ModelError at ``field``."""
    v = np.asarray(v, dtype=float)
    n = float(np.linalg.norm(v))
    if n == 0.0:
        raise e.error("zero-length direction vector", field, expected="a non-zero vector", cls=ModelError)
    return v / n
