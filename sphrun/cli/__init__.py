"""The ``sphrun`` command line: a thin click layer over :mod:`sphrun.api`.

Every user mistake arrives here as a :class:`sphrun.errors.SphrunError`, is rendered by
:func:`sphrun.cli.render.render_error` on stderr and ends the process with its exit code (2 for
input errors); no traceback is shown for it.

* :mod:`.commands` — the click group ``cli`` and its commands; :func:`main` (the console entry point);
* :mod:`.kernels` — ``sphrun kernels``;
* :mod:`.console` — the rich console the tables are printed on;
* :mod:`.render` — the one renderer of user errors.
"""

from .commands import cli, main

__all__ = ["cli", "main"]
