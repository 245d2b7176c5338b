"""One renderer for user errors: file, line, keyword, field, expectation and a caret."""

from __future__ import annotations

from ..errors import DeckError, SphrunError


def render_error(err: SphrunError) -> str:
    """Return the multi-line text shown to the user for ``err`` (no traceback)."""
    if not isinstance(err, DeckError):
        return f"error: {err}"
    w = err.where
    head = f"error: {w}" if w.line or w.file != "<input>" else "error"
    loc = []
    if err.keyword:
        loc.append(f"*{err.keyword}")
    if err.card:
        loc.append(err.card)
    if err.field:
        loc.append(f"field {err.field}")
    if w.col_start:
        loc.append(f"columns {w.col_start}-{w.col_end}" if w.col_end > w.col_start else f"column {w.col_start}")
    lines = [f"{head}: {', '.join(loc)}" if loc else head, f"  {err.message}"]
    if err.expected:
        lines.append(f"  expected: {err.expected}")
    if w.text is not None and w.line:
        text = w.text.rstrip("\n")
        gutter = f"{w.line:>6} | "
        lines.append(gutter + text)
        if w.col_start:
            width = max(1, (w.col_end or w.col_start) - w.col_start + 1)
            lines.append(" " * (len(gutter) - 2) + "| " + " " * (w.col_start - 1) + "^" * width)
    return "\n".join(lines)
