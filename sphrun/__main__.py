"""``python -m sphrun`` and the ``sphrun`` console script.

The signal handlers (:mod:`sphrun.signals`) are installed before anything heavy is imported, so a
Ctrl-C, SIGTERM or SIGHUP while numba and the commands load ends the process with one line on
stderr and exit code 130 (no traceback), as during the rest of the set-up.
"""

from __future__ import annotations

import os
import sys


def main() -> None:
    from . import signals

    signals.install()
    try:
        from .cli.commands import main as cli_main
        signals.check()  # a signal whose KeyboardInterrupt a callback swallowed during the imports
    except BaseException as exc:  # noqa: BLE001 - a signal's KeyboardInterrupt may come out wrapped
        if not signals.interrupted(exc):
            raise
        sig = signals.received()
        print("interrupted" + (f" ({sig})" if sig else "") + " while starting; nothing was run", file=sys.stderr)
        sys.stdout.flush()
        sys.stderr.flush()
        # nothing was run, nothing to close: os._exit, because a KeyboardInterrupt that left C code through
        # PyRun_* (and was then cleared there) makes the interpreter end by SIGINT whatever sys.exit says
        # (exit -2, seen 3 times in 80 starts)
        os._exit(130)
    code = cli_main()
    signals.ignore_late()  # everything is written: a late signal must not kill the exiting process
    sys.exit(code)


if __name__ == "__main__":
    main()
