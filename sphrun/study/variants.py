"""The variants of a study: ``--vary`` / ``--param`` specifications, their product or zip, and the
name of each variant's run folder.

A specification is an override of ``sphrun run`` (:mod:`sphrun.deck.overrides`: ``CARD.FIELD=V``,
``CARD[ID].FIELD=V``; or ``NAME=V`` for a ``*PARAMETER``) whose value is

* a list ``V1,V2,...`` (each value kept as the user's text, coerced by the deck layer when the variant
  runs, so a bad value fails that variant alone with the deck layer's message);
* a range ``START:STOP:COUNT``: COUNT numbers from START to STOP, both ends included;
* for ``sphrun calibrate`` only, an interval ``LOW:HIGH``: a continuous dimension within bounds.

``product`` makes the cartesian product of the dimensions (the last varies fastest), ``zip`` pairs
them (all lists of one length). A variant's folder name joins ``FIELD=V`` per dimension with ``_``
(the card is prefixed only when two dimensions share a field name; numbers written with ``%g``); a
dimension of one value applies to every variant and is not part of the names.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field

import numpy as np

from ..deck.overrides import parse_set
from ..errors import DeckError, Where

_NAME_SAFE = re.compile(r"[^A-Za-z0-9._+=-]+")
_PARAM = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*=(.*)$")


@dataclass(frozen=True)
class Dimension:
    """One varied quantity: ``key`` (``CARD.FIELD`` / ``CARD[ID].FIELD`` or a parameter NAME),
    ``values`` (texts) or, for a continuous dimension, ``bounds``."""

    option: str  # "--vary" or "--param"
    key: str
    label: str  # the short name used in folder names
    values: tuple[str, ...] = ()
    bounds: tuple[float, float] | None = None

    @property
    def continuous(self) -> bool:
        return self.bounds is not None

    def override(self, value: str) -> str:
        return f"{self.key}={value}"


@dataclass
class Variant:
    """One run of a study: its folder name, ``--set`` specs, ``*PARAMETER`` values and the varied values."""

    name: str
    sets: list[str]
    params: dict
    values: dict[str, str] = field(default_factory=dict)  # dimension key -> value text

    def as_dict(self) -> dict:
        return {"name": self.name, "sets": list(self.sets), "params": dict(self.params), "values": dict(self.values)}


def _number(text: str, where: Where, what: str) -> float:
    from ..deck.values import parse_real

    v = parse_real(text.strip())
    if v is None:
        raise DeckError(f"{what} {text.strip()!r} is not a number", where, expected="START:STOP:COUNT with numbers, "
                        "e.g. SECTION_SPH.CSLH=1.05:1.3:6")
    return v


def number_text(v: float) -> str:
    """A range value as override text: 12 significant digits, so 1.05 + k*0.05 has no binary tail."""
    return f"{float(v):.12g}"


def _values(raw: str, where: Where, continuous_ok: bool) -> tuple[tuple[str, ...], tuple[float, float] | None]:
    if ":" not in raw:
        vals = tuple(v.strip() for v in raw.split(","))
        if not raw.strip() or any(not v for v in vals):
            raise DeckError(f"empty value in {where.text!r}", where, expected="V1,V2,... or START:STOP:COUNT")
        return vals, None
    parts = raw.split(":")
    if len(parts) == 2 and continuous_ok:
        lo, hi = (_number(p, where, "bound") for p in parts)
        if not lo < hi:
            raise DeckError(f"interval {raw.strip()} is empty", where, expected="LOW:HIGH with LOW < HIGH")
        return (), (lo, hi)
    if len(parts) != 3:
        expected = "START:STOP:COUNT (ends included)" + (" or LOW:HIGH (continuous)" if continuous_ok else "")
        raise DeckError(f"bad range {raw.strip()!r}", where, expected=expected)
    start, stop = (_number(p, where, "range end") for p in parts[:2])
    count = parts[2].strip()
    if not count.isdigit() or int(count) < 1:
        raise DeckError(f"range count {count!r} is not a positive integer", where, expected="START:STOP:COUNT, COUNT >= 1")
    n = int(count)
    return tuple(number_text(v) for v in (np.linspace(start, stop, n) if n > 1 else [start])), None


def parse_dimensions(varies: list[str], params: list[str], continuous_ok: bool = False) -> list[Dimension]:
    """The dimensions of ``--vary`` and ``--param`` specifications (syntax errors: exit 2, nothing run)."""
    dims = []
    for spec in varies:
        where = Where("--vary", 0, 0, 0, spec)
        kw, ident, fname, raw = parse_set(spec)  # its syntax and its error, as for sphrun run --set
        key = f"{kw}[{ident.strip()}].{fname}" if ident is not None else f"{kw}.{fname}"
        vals, bounds = _values(raw, where, continuous_ok)
        dims.append(Dimension("--vary", key, fname, vals, bounds))
    for spec in params:
        m = _PARAM.match(spec)
        if not m:
            raise DeckError(f"bad --param {spec!r}", Where("--param"), expected="NAME=VALUE, NAME=V1,V2 or NAME=START:STOP:COUNT")
        where = Where("--param", 0, 0, 0, spec)
        vals, bounds = _values(m.group(2), where, continuous_ok)
        dims.append(Dimension("--param", m.group(1), m.group(1), vals, bounds))
    keys = [d.key.upper() for d in dims]
    dup = next((k for k in keys if keys.count(k) > 1), None)
    if dup:
        raise DeckError(f"{dup} is varied twice", Where("--vary"), expected="each CARD.FIELD or parameter once")
    labels = [d.label for d in dims]
    return [Dimension(d.option, d.key, d.key if labels.count(d.label) > 1 else d.label, d.values, d.bounds)
            for d in dims]


def value_label(text: str) -> str:
    """A value as it appears in a folder name: numbers with ``%g``, other text made file-name safe."""
    from ..deck.values import parse_real

    v = parse_real(text.strip())
    out = f"{v:g}" if v is not None else text.strip()
    return _NAME_SAFE.sub("_", out) or "_"


def variant(dims: list[Dimension], values: list[str], fixed_sets: list[str], fixed_params: dict) -> Variant:
    """The variant of one value per dimension (value texts, parameters typed as ``--param`` types them)."""
    from ..deck.yamlfile import _infer

    sets, params, named = list(fixed_sets), dict(fixed_params), {}
    for d, v in zip(dims, values):
        if d.option == "--vary":
            sets.append(d.override(v))
        else:
            params[d.key] = _infer(v.strip())[0]
        named[d.key] = v
    name = "_".join(f"{_NAME_SAFE.sub('_', d.label)}={value_label(v)}" for d, v in zip(dims, values)
                    if d.continuous or len(d.values) > 1) or "base"
    return Variant(name, sets, params, named)


def expand(dims: list[Dimension], zipped: bool, fixed_sets: list[str], fixed_params: dict) -> list[Variant]:
    """Every variant of a sweep: the cartesian product of the dimensions, or with ``zipped`` their pairs."""
    for d in dims:
        if d.continuous:
            raise DeckError(f"{d.key}: an interval LOW:HIGH is a calibrate dimension", Where(d.option),
                            expected="V1,V2,... or START:STOP:COUNT in a sweep")
    if zipped:
        lengths = {len(d.values) for d in dims}
        if len(lengths) > 1:
            raise DeckError("--zip needs lists of one length: " + ", ".join(f"{d.key} has {len(d.values)}" for d in dims),
                            Where("--zip"), expected="every --vary with the same number of values")
        combos = list(zip(*(d.values for d in dims)))
    else:
        combos = list(itertools.product(*(d.values for d in dims)))
    out = [variant(dims, list(c), fixed_sets, fixed_params) for c in combos]
    seen: dict[str, Variant] = {}
    for v in out:
        if v.name in seen:
            raise DeckError(f"two variants have the folder name {v.name!r}: {seen[v.name].values} and {v.values}",
                            Where("--vary"), expected="values that differ in their first 6 significant digits")
        seen[v.name] = v
    return out
