"""The rich console the commands print their tables on."""

from __future__ import annotations

import sys


def console_out():
    """A rich console on stdout: the terminal's width, or 160 columns when piped."""
    import shutil

    from rich.console import Console

    width = shutil.get_terminal_size((160, 24)).columns if sys.stdout.isatty() else 160
    return Console(width=width, soft_wrap=False)
