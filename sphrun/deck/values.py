"""The one value-coercion path shared by the ``.k`` and YAML readers and by ``--set`` overrides.

Every raw value arrives as text (the YAML reader keeps scalars as text on purpose, so ``1e-3``,
``NO`` and ``1.0+5`` mean the same in both syntaxes) and goes through :func:`coerce`:

* blank -> the field default (``None`` if it has none; an error if the field is required);
* ``&name`` / ``-&name`` -> the ``*PARAMETER`` value (case-insensitive lookup), negated for ``-&``;
* integers: ``12``, ``+3``, or a real that is integral (``2.0`` -> 2);
* reals: Fortran forms ``1.0e5``, ``1.0E+5``, ``1.0D5``, ``1.E5``, ``.5``, ``1.0+5`` (= 1.0e5),
  ``7.85-9`` (= 7.85e-9); ``inf``/``nan`` are refused;
* text: stripped;
* then the field's named values, choices and bounds are checked.
"""

from __future__ import annotations

import math
import re
from typing import Any

from ..errors import DeckError, Where
from .schema import Field

_INT = re.compile(r"^[+-]?\d+$")
_REAL = re.compile(r"^([+-]?(?:\d+\.?\d*|\.\d+))(?:([eEdD])([+-]?\d+)|([+-]\d+))?$")


def parse_real(text: str) -> float | None:
    """Parse a Fortran-style real; None if ``text`` is not one."""
    m = _REAL.match(text)
    if not m:
        return None
    mant, letter, exp1, exp2 = m.groups()
    exp = exp1 if letter else exp2
    v = float(mant + ("e" + exp if exp else ""))
    return v if math.isfinite(v) else None


def parse_int(text: str) -> int | None:
    if _INT.match(text):
        return int(text)
    r = parse_real(text)
    if r is not None and r == int(r) and abs(r) < 2**63:
        return int(r)
    return None


class Params:
    """``*PARAMETER`` table: case-insensitive names; values typed by their R/I/C letter."""

    def __init__(self, locked: dict[str, Any] | None = None):
        self.values: dict[str, Any] = {}
        self.where: dict[str, Where] = {}
        self.spelling: dict[str, str] = {}
        self.locked: set[str] = set()
        for k, v in (locked or {}).items():
            self.values[k.lower()] = v
            self.spelling[k.lower()] = k
            self.locked.add(k.lower())

    def define(self, name: str, value: Any, where: Where) -> None:
        key = name.lower()
        if key in self.locked:  # --param on the command line wins over the deck's value
            return
        self.values[key] = value
        self.where[key] = where
        self.spelling[key] = name

    def get(self, name: str, where: Where, keyword: str | None, field: str | None):
        key = name.lower()
        if key not in self.values:
            known = ", ".join(sorted(self.spelling.values())) or "none defined"
            raise DeckError(f"undefined parameter &{name}", where, keyword, field,
                            expected=f"a *PARAMETER defined before use (known: {known})")
        return self.values[key]

    def as_dict(self) -> dict[str, Any]:
        return {self.spelling[k]: v for k, v in self.values.items()}


def coerce(fld: Field, raw: str | None, where: Where, keyword: str | None = None,
           params: Params | None = None) -> Any:
    """Turn raw text into the field's value, or raise :class:`DeckError` saying what was expected."""
    text = "" if raw is None else str(raw).strip()
    if text == "":
        if fld.required and fld.default is None:
            raise DeckError("required field is blank", where, keyword, fld.name, expected=fld.expected)
        return fld.default
    value: Any
    if text.startswith("&") or text.startswith("-&"):
        neg = text.startswith("-")
        name = text[2:] if neg else text[1:]
        if params is None:
            raise DeckError(f"parameter reference &{name} outside a deck", where, keyword, fld.name)
        pv = params.get(name, where, keyword, fld.name)
        if neg:
            if isinstance(pv, str):
                raise DeckError(f"cannot negate the character parameter &{name}", where, keyword, fld.name)
            pv = -pv
        text = repr(pv) if isinstance(pv, float) else str(pv)
    value = _convert(fld, text, where, keyword)
    return check(fld, value, where, keyword)


def _convert(fld: Field, text: str, where: Where, keyword: str | None) -> Any:
    for name, v in fld.names:
        if text.lower() == name:
            return v
    if fld.kind == "A":
        return text
    if fld.kind == "I":
        v = parse_int(text)
        if v is None:
            what = "a real that is not integral" if parse_real(text) is not None else f"{text!r}"
            raise DeckError(f"{what} in an integer field", where, keyword, fld.name, expected=fld.expected)
        return v
    v = parse_real(text)
    if v is None:
        raise DeckError(f"{text!r} is not a number", where, keyword, fld.name, expected=fld.expected)
    return v


def check(fld: Field, value: Any, where: Where, keyword: str | None = None) -> Any:
    """Check choices and bounds of an already typed value (used by coerce and by the model)."""
    if value is None:
        return value
    if fld.choices is not None and value not in fld.choices:
        raise DeckError(f"value {value!r} is not allowed", where, keyword, fld.name, expected=fld.expected)
    if fld.gt is not None and not value > fld.gt:
        raise DeckError(f"value {value!r} is out of range", where, keyword, fld.name, expected=fld.expected)
    if fld.ge is not None and not value >= fld.ge:
        raise DeckError(f"value {value!r} is out of range", where, keyword, fld.name, expected=fld.expected)
    return value


def format_value(fld: Field, value: Any, width: int) -> str | None:
    """Text of ``value`` that fits ``width`` and reads back to exactly the same value, or None."""
    if value is None:
        return ""
    if fld.kind == "A":
        s = str(value)
        return s if len(s) <= width else None
    if fld.kind == "I":
        s = str(int(value))
        return s if len(s) <= width else None
    v = float(value)
    return _format_real(v, width)


def _compact_exp(s: str) -> str:
    """'7.85e-09' -> '7.85e-9', '1e+20' -> '1.0e20' (shorter, still a Fortran/Python real)."""
    if "e" not in s and "E" not in s:
        return s
    mant, exp = re.split("[eE]", s)
    if "." not in mant:
        mant += ".0"
    return f"{mant}e{int(exp)}"


def nearest_real(v: float, width: int) -> str:
    """The text of at most ``width`` characters nearest to ``v`` (exact when one exists): LS-DYNA's
    fixed columns for a value whose exact text is longer (e.g. *ELEMENT_SPH MASS, E16)."""
    exact = _format_real(float(v), width)
    if exact is not None:
        return exact
    for p in range(16, -1, -1):
        for c in (f"{v:.{p}e}", _compact_exp(f"{v:.{p}e}")):
            if len(c) <= width:
                return c
    raise ValueError(f"{v!r} has no text of {width} characters")


def _format_real(v: float, width: int) -> str | None:
    cands = []
    if v == int(v) and abs(v) < 1e15:
        cands.append(f"{v:.1f}")
    r = repr(v)
    cands += [r, _compact_exp(r)]
    cands += sorted((_compact_exp(f"{v:.{p}e}") for p in range(16, -1, -1)), key=len)
    for c in cands:
        if len(c) <= width and parse_real(c) == v:
            return c
    return None
