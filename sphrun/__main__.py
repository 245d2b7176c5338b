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
    sys.exit(cli_main())


if __name__ == "__main__":
    main()
