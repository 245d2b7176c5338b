"""Initial smoothing length of SPH parts (``*SECTION_SPH`` CSLH, SPHINI, HMIN, HMAX; CONTROL_SPH INI).

LS-DYNA's rule (d3VIEW, "Smooth length in SPH", confirmed in the keyword reference §4): one h0 per
part,

    h0 = CSLH · max_i ( min_{j≠i} |x_i − x_j| ),

i.e. CSLH times the largest nearest-neighbour distance in the part; SPHINI > 0 replaces it (CSLH
not applied). h then evolves per particle within [HMIN·h0, HMAX·h0]. INI = 0 (bucket sort) and
INI = 1 (global search) give the same h0 here — both are exact nearest-neighbour searches; INI = 2
(from the mass, unpublished) is sphrun's choice h0 = CSLH · (m/ρ)^(1/3) with the part's largest
particle volume m/ρ.

The nearest-neighbour distance is :func:`sphrun.geometry.nearest_distance` (a cell search).
"""

from __future__ import annotations

import numpy as np

from ..geometry import nearest_distance


def initial_h(x: np.ndarray, volume: np.ndarray, cslh: float, sphini: float, ini: int) -> float:
    """h0 of one part from its particle positions and volumes (see the module docstring)."""
    if sphini > 0.0:
        return float(sphini)
    if ini == 2:
        return float(cslh * np.max(volume) ** (1.0 / 3.0))
    if len(x) < 2:
        raise ValueError("a part with a single particle has no nearest neighbour: set SPHINI")
    return float(cslh * nearest_distance(x).max())
