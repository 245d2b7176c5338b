"""matplotlib for every figure sphrun draws (``kernels --plot``, ``sphrun plot``): imported lazily with
the Agg backend; without it a :class:`sphrun.errors.SphrunError` says how to install the ``plot`` extra."""

from __future__ import annotations

from .errors import SphrunError


def pyplot():
    try:
        import matplotlib
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise SphrunError("matplotlib is not installed: pip install 'sphrun[plot]'") from exc
    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt
