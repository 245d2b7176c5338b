"""Units as the deck declares them (``*CONTROL_UNITS``), for reports only: sphrun converts nothing.

:func:`record` is what run.json ``units`` holds: the card's four words as written (LS-DYNA's
spellings: ``mm``, ``sec``, ``mtrc_ton``, ``k`` ...), where they came from, and the derived units
of the quantities sphrun reports (velocity, force, stress, energy, density) in the usual short
names. Without the card the record says the units are the deck's own and names none.

Derived units: force = mass·length/time², stress = force/length², energy = force·length. The
common consistent systems get their usual names (mm, s, tonne → N, MPa, mJ; m, s, kg → N, Pa, J;
mm, ms, kg → kN, GPa, J; mm, ms, g → N, MPa, mJ; cm, µs, g → 10⁷ N, Mbar, 10⁵ J); any other
combination is written out (e.g. ``lb·in/s²``).
"""

from __future__ import annotations

import json
from pathlib import Path

SHORT = {"sec": "s", "min": "min", "hr": "h", "ms": "ms", "micro_s": "µs", "mtrc_ton": "tonne", "ton": "ton",
         "k": "K", "c": "°C", "f": "°F", "r": "°R"}
NAMED = {  # (length, time, mass) -> force, stress, energy
    ("m", "s", "kg"): ("N", "Pa", "J"),
    ("mm", "s", "tonne"): ("N", "MPa", "mJ"),
    ("mm", "ms", "kg"): ("kN", "GPa", "J"),
    ("mm", "ms", "g"): ("N", "MPa", "mJ"),
    ("cm", "µs", "g"): ("1e7 N", "Mbar", "1e5 J"),
}
DECK_UNITS = "deck units"
NO_CARD = "no *CONTROL_UNITS: the units are the deck's own (consistent units, never converted)"


def short(word: str) -> str:
    return SHORT.get(word, word)


def record(units: dict | None) -> dict:
    """run.json's ``units`` for a Model's ``units`` ({"LENGTH", "TIME", "MASS", "TEMP"} or None)."""
    if not units:
        return {"source": "deck", "note": NO_CARD}
    length, time, mass = (short(units[k]) for k in ("LENGTH", "TIME", "MASS"))
    force, stress, energy = NAMED.get((length, time, mass), (f"{mass}·{length}/{time}²", f"{mass}/({length}·{time}²)",
                                                             f"{mass}·{length}²/{time}²"))
    return {"source": "*CONTROL_UNITS", **{k: units[k] for k in ("LENGTH", "TIME", "MASS", "TEMP")},
            "derived": {"length": length, "time": time, "mass": mass, "temperature": short(units["TEMP"]),
                        "velocity": f"{length}/{time}", "acceleration": f"{length}/{time}²", "force": force,
                        "stress": stress, "energy": energy, "density": f"{mass}/{length}³"}}


def describe(units: dict | None) -> str:
    """One line for run.log."""
    r = record(units)
    if r["source"] == "deck":
        return r["note"]
    d = r["derived"]
    return (f"*CONTROL_UNITS: LENGTH {r['LENGTH']}, TIME {r['TIME']}, MASS {r['MASS']}, TEMP {r['TEMP']} "
            f"(velocity {d['velocity']}, force {d['force']}, stress {d['stress']}, energy {d['energy']}); "
            "reported as given, nothing converted")


def run_units(run: str | Path) -> dict:
    """The ``units`` record of a run folder's run.json ({} when there is none)."""
    p = Path(run) / "run.json"
    try:
        return dict(json.loads(p.read_text()).get("units") or {})
    except (OSError, ValueError):
        return {}


def unit_of(kind: str, rec: dict) -> str:
    """The unit of a quantity kind (length, time, velocity, force, energy, stress, ...), or "deck units"."""
    d = (rec or {}).get("derived") or {}
    return d.get(kind, DECK_UNITS) if kind != "-" else "-"


def label(name: str, kind: str, rec: dict) -> str:
    """An axis label: ``name [unit]``."""
    return f"{name} [{unit_of(kind, rec)}]"
