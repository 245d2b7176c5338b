"""Messages through :mod:`logging` (logger ``sphrun``): warnings collected for run.log, echoed on stderr.

Warnings and notes collected while reading and building go to stderr (never stdout, which may carry
``--json``) and are kept for run.log (:func:`messages`). As a library (the API, notebooks) sphrun
prints warnings as ``warning: ...`` lines; the command line calls :func:`configure`, which puts
rich's handler on the logger at the level of ``-v`` / ``-q`` (info by default, debug with ``-v``,
warnings only with ``-q``).
"""

from __future__ import annotations

import logging
import sys

LOGGER = logging.getLogger("sphrun")
_messages: list[str] = []
_echo = True


class _Plain(logging.Handler):
    """The library's default: ``warning: message`` lines on the current stderr."""

    def emit(self, record: logging.LogRecord) -> None:
        try:
            print(f"{record.levelname.lower()}: {record.getMessage()}", file=sys.stderr)
        except Exception:  # noqa: BLE001 - logging must never raise
            self.handleError(record)


_default = _Plain(logging.WARNING)
LOGGER.addHandler(_default)
LOGGER.setLevel(logging.INFO)
LOGGER.propagate = False


def configure(verbose: int = 0, quiet: bool = False) -> None:
    """The command line's handler: rich's, on stderr; INFO, DEBUG with ``-v``, WARNING with ``-q``."""
    from rich.console import Console
    from rich.logging import RichHandler

    for h in list(LOGGER.handlers):
        LOGGER.removeHandler(h)
    width = None if sys.stderr.isatty() else 200  # piped: long lines stay whole
    handler = RichHandler(console=Console(stderr=True, width=width), show_time=False, show_path=False,
                          markup=False, rich_tracebacks=False, highlighter=None)
    level = logging.WARNING if quiet else logging.DEBUG if verbose else logging.INFO
    handler.setLevel(level)
    LOGGER.addHandler(handler)
    LOGGER.setLevel(min(level, logging.INFO))


def warn(message: str) -> None:
    """Record a warning (for run.log) and log it."""
    _messages.append("warning: " + message)
    if _echo:
        LOGGER.warning(message)


def info(message: str) -> None:
    LOGGER.info(message)


def debug(message: str) -> None:
    LOGGER.debug(message)


def messages() -> list[str]:
    return list(_messages)


def reset(echo: bool = True) -> None:
    global _echo
    _messages.clear()
    _echo = echo
