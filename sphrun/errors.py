"""Error types of sphrun.

A user's mistake is a :class:`SphrunError`; the command line renders it through
:func:`sphrun.cli.render.render_error` (file, line, keyword, field, what was expected, a caret
under the offending columns) and exits with code 2. Anything else escaping is a bug in sphrun.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Where:
    """A place in an input file: 1-based line, 1-based inclusive column span (0 = unknown)."""

    file: str = "<input>"
    line: int = 0
    col_start: int = 0
    col_end: int = 0
    text: str | None = None  # the source line, for the caret display

    def __str__(self) -> str:
        return f"{self.file}:{self.line}" if self.line else self.file


class SphrunError(Exception):
    """Base class of every error sphrun reports to a user (exit code 2)."""

    exit_code = 2


class DeckError(SphrunError):
    """An error in a deck, located by file, line, keyword and field."""

    def __init__(
        self,
        message: str,
        where: Where | None = None,
        keyword: str | None = None,
        field: str | None = None,
        expected: str | None = None,
        card: str | None = None,
    ):
        super().__init__(message)
        self.message = message
        self.where = where or Where()
        self.keyword = keyword
        self.field = field
        self.expected = expected
        self.card = card

    def __str__(self) -> str:  # one line, for logs and pytest output
        parts = [str(self.where)]
        if self.keyword:
            parts.append(f"*{self.keyword}")
        if self.card:
            parts.append(self.card)
        if self.field:
            parts.append(f"field {self.field}")
        s = ": ".join(parts) + f": {self.message}"
        if self.expected:
            s += f" (expected {self.expected})"
        return s


class ModelError(DeckError):
    """A deck that reads but does not describe a consistent model (missing reference, bad geometry)."""


class SolverError(SphrunError):
    """The solver stopped: simulated time, cycle, why, and the particle/element ids involved."""

    exit_code = 3

    def __init__(self, why: str, t: float = 0.0, step: int = 0, ids: tuple[int, ...] = ()):
        super().__init__(why)
        self.why, self.t, self.step, self.ids = why, t, step, ids
