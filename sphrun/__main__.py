"""``python -m sphrun`` and the ``sphrun`` console script.

The signal handlers (:mod:`sphrun.signals`) are installed before anything heavy is imported, so a
Ctrl-C, SIGTERM or SIGHUP while numba and the commands load ends the process with one line on
stderr and exit code 130 (no traceback), as during the rest of the set-up.
"""

from __future__ import annotations

import sys


def main() -> None:
    from . import signals

    signals.install()
    try:
        from .cli.commands import main as cli_main
    except KeyboardInterrupt:
        sig = signals.received()
        print("interrupted" + (f" ({sig})" if sig else "") + " while starting; nothing was run", file=sys.stderr)
        sys.exit(130)
    code = cli_main()
    signals.ignore_late()  # everything is written: a late signal must not kill the exiting process
    sys.exit(code)


if __name__ == "__main__":
    main()
