"""The library objects parts refer to: curves, sections, equations of state and materials.

Materials are resolved by their model in the registry (:mod:`sphrun.materials.registry`): the card's
values by LS-DYNA name go in, a ``Material`` with the packed property vector comes out. Each card is
validated once, there; a :class:`sphrun.materials.MaterialInputError` becomes a ModelError at the card
and field it names (the *MAT_, the *EOS_ or the *PART card), exit code 2. ``--lenient`` ignores only
what the material model marks ignorable (``ignore_as``, e.g. the Gruneisen energy-deposition curve
LCID); EOS V0 ≠ 1, RATEOP ≠ 0 and the like are refused with or without it (nothing could run them).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..deck import Entry
from ..errors import ModelError
from ..materials import MaterialInputError, registry
from ..materials.eos import EOS_KEYWORDS
from .model import Curve, Eos, Material, SectionSolid, SectionSPH

if TYPE_CHECKING:  # pragma: no cover
    from .context import Builder


def curves(b: Builder) -> dict[int, Curve]:
    out = {}
    for e in b.deck.find("DEFINE_CURVE"):
        sfa = e["SFA"] or 1.0
        sfo = e["SFO"] or 1.0
        if not e.rows:
            raise e.error("curve without points", "LCID", expected="at least one (A1, O1) row", cls=ModelError)
        a = np.array([r[0] for r in e.rows]) * sfa + e["OFFA"]
        o = np.array([r[1] for r in e.rows]) * sfo + e["OFFO"]
        if e["DATTYP"] == 0 and np.any(np.diff(a) <= 0):
            k = int(np.argmax(np.diff(a) <= 0)) + 1
            raise ModelError("curve abscissae must increase", e.row_where[k], e.full_name, "A1",
                             expected="increasing A1 values")
        out[e["LCID"]] = Curve(e["LCID"], a, o)
    return out


def sections(b: Builder) -> dict[int, tuple[SectionSPH | SectionSolid, Entry]]:
    out = {}
    for e in b.deck.find("SECTION_SPH"):
        if e["HMIN"] > 1.0 or e["HMAX"] < 1.0:
            raise e.error("HMIN <= 1 <= HMAX is required (h is clamped to [HMIN h0, HMAX h0])",
                          "HMIN" if e["HMIN"] > 1.0 else "HMAX", cls=ModelError)
        if e["CSLH"] < 1.0:
            from ..log import warn

            warn(f"{e.where_of('CSLH')}: CSLH {e['CSLH']:g} < 1 is inadmissible per the LS-DYNA manual")
        out[e["SECID"]] = (SectionSPH(e["SECID"], e["CSLH"], e["HMIN"], e["HMAX"], e["SPHINI"], e["DEATH"],
                                      e["START"], e["SPHKERN"]), e)
    for e in b.deck.find("SECTION_SOLID"):
        if e["ELFORM"] != 1:
            raise e.error(f"ELFORM {e['ELFORM']} is not implemented", "ELFORM",
                          expected="ELFORM 1 (constant-stress one-point hexahedron)", cls=ModelError)
        out[e["SECID"]] = (SectionSolid(e["SECID"], e["ELFORM"]), e)
    return out


def equations_of_state(b: Builder) -> tuple[dict[int, Eos], dict[int, Entry]]:
    """EOS by EOSID (card values as read; validated where a material uses them) and their entries."""
    out, entries = {}, {}
    for keyword, kind in EOS_KEYWORDS.items():
        for e in b.deck.find(keyword):
            out[e["EOSID"]] = Eos(e["EOSID"], kind, e.resolved_values())
            entries[e["EOSID"]] = e
    return out, entries


def material_entries(b: Builder) -> dict[int, tuple[Entry, int]]:
    """(entry, material number) by MID, for every keyword of the registry."""
    out = {}
    for model in registry.models():
        for e in b.deck.find(model.keyword):
            out[e["MID"]] = (e, model.kind)
    return out


def material(b: Builder, e: Entry, kind: int, eos: Eos | None, part: Entry,
             eos_entries: dict[int, Entry]) -> Material:
    """The Material of card ``e`` on part ``part`` (whose EOS is ``eos``), resolved by its model."""
    model = registry.get(kind)
    params = e.resolved_values()
    used_eos = eos if model.uses_eos else None
    cards = {"material": e, "part": part, "eos": eos_entries.get(eos.eosid) if eos is not None else None}
    while True:
        try:
            r = model.resolve(params, used_eos)
            break
        except MaterialInputError as exc:
            where = cards.get(exc.on) or e
            field = exc.field if exc.field in where.resolved_values() else None
            if exc.ignore_as is None or not b.lenient:
                raise where.error(str(exc), field, expected=exc.expected, cls=ModelError) from None
            b.ignored(where.where_of(field) if field else where.where, str(exc))  # resolve again without it
            if exc.on == "eos":
                used_eos = Eos(used_eos.eosid, used_eos.kind, {**used_eos.params, exc.field: exc.ignore_as})
            else:
                params = {**params, exc.field: exc.ignore_as}
    for text in r.notes:
        b.note_once(text)
    if eos is not None and not model.uses_eos:
        b.note(f"PART {part['PID']}: EOSID {eos.eosid} given with {model.keyword}; "
               "the pressure comes from the material's bulk modulus, the EOS is not used")
    props = r.props.copy()
    props.flags.writeable = False
    mat = Material(e["MID"], kind, r.rho, props, r.shear_modulus, r.bulk_modulus, params.get("TITLE") or "")
    _finite_wave_speed(e, mat)
    return mat


def _finite_wave_speed(e: Entry, mat: Material) -> None:
    """The time step is h / c: a wave speed that overflows (E 1e300 with RO 1e-300) or vanishes is refused
    at the card instead of a run whose time step is 0 or inf."""
    import math

    with np.errstate(all="ignore"):
        c = mat.sound_speed
    if not (math.isfinite(c) and c > 0) or not all(math.isfinite(v) for v in (mat.rho, mat.bulk_modulus,
                                                                                mat.shear_modulus)):
        field = "RO" if "RO" in e.resolved_values() else None
        raise e.error(f"the material's wave speed sqrt((K + 4G/3)/RO) is {c:g} (RO {mat.rho:g}, K {mat.bulk_modulus:g}, "
                      f"G {mat.shear_modulus:g}): no finite, positive time step follows from it", field,
                      expected="moduli and density whose ratio is a finite, positive number in the deck's units",
                      cls=ModelError)
