"""Smoothing kernels: the jitted functions the solver calls, their registry, names, checks and plots.

* :mod:`.functions` — every kernel, selected by integer id inside jitted code (``theta(kid, q,
  dim)``, ``dw(kid, r, h, dim)`` ...), and the plain-Python registry ``KERNELS`` / ``kernel_id``;
  re-exported here, so ``from sphrun import kernels; kernels.support(kid)`` is the way to call them;
* :mod:`.names` — the one table of SPHKERN names (the deck schema imports it from here);
* :mod:`.checks` — the property checks and the accuracy study (``sphrun kernels``, docs/kernels.md);
* :mod:`.plots` — their plots (optional matplotlib).

Nothing here reads a deck, a model or the solver.
"""

from .functions import (
    CUBIC,
    CUBIC_LIULIU,
    GAUSSIAN,
    GAUSSIAN_PAPER,
    KERNELS,
    LUCY,
    LUCY_PAPER,
    QUADRATIC,
    QUARTIC,
    QUINTIC,
    REFERENCE_KERNELS,
    SOLVER_KERNELS,
    WENDLAND_C2,
    WENDLAND_C4,
    WENDLAND_C6,
    KernelInfo,
    alpha,
    d2theta,
    d2w,
    dtheta,
    dw,
    kernel_id,
    support,
    theta,
    w,
)
from .names import KERNEL_NAMES, kernel_name

__all__ = [
    "CUBIC", "QUINTIC", "QUADRATIC", "QUARTIC", "LUCY", "GAUSSIAN", "WENDLAND_C2", "WENDLAND_C4",
    "WENDLAND_C6", "LUCY_PAPER", "GAUSSIAN_PAPER", "CUBIC_LIULIU",
    "support", "alpha", "theta", "dtheta", "d2theta", "w", "dw", "d2w",
    "KernelInfo", "KERNELS", "SOLVER_KERNELS", "REFERENCE_KERNELS", "kernel_id",
    "KERNEL_NAMES", "kernel_name",
]
