"""Kernel names: the one table of the names of the SECTION_SPH SPHKERN codes (LS-DYNA's 0-3,
sphrun's >= 10).

``KERNEL_NAMES`` are the names a deck may give instead of the code (the deck schema takes them from
here); ``ALIASES`` adds the further spellings and the reference definitions (ids >= 100) that
:func:`sphrun.kernels.kernel_id` accepts; :func:`kernel_name` names a code in reports.
"""

# LS-DYNA's SPHKERN 0-3 plus sphrun's extra kernels (conventions: codes >= 10).
KERNEL_NAMES = (
    ("cubic_spline", 0), ("cubic", 0), ("quintic", 1), ("quintic_spline", 1),
    ("quadratic", 2), ("quadratic_spline", 2), ("quartic", 3), ("quartic_spline", 3),
    ("lucy", 10), ("gaussian", 11), ("wendland_c2", 12), ("wendland_c4", 13), ("wendland_c6", 14),
)

ALIASES: dict[str, int] = {
    **dict(KERNEL_NAMES), "cubic_b_spline": 0, "m4": 0, "m6": 1, "m5": 3,
    "lucy_paper": 100, "gaussian_paper": 101, "cubic_liu_liu": 102,
}

_BY_CODE: dict[int, str] = {}
for _name, _code in KERNEL_NAMES:
    _BY_CODE.setdefault(_code, _name)


def kernel_name(code: int) -> str:
    return _BY_CODE.get(int(code), f"kernel {code}")
