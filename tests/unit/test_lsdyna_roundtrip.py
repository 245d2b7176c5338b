"""``sphrun convert --lsdyna`` read back by an LS-DYNA keyword reader that no one here wrote
(ansys-dyna-core, a test-only dependency): every card it models holds the values sphrun's own reader
reads from the same file. Its ElementSph keeps one row per keyword (a limit of that reader): that
row is compared, and all rows are compared by sphrun's reader against the Model (test_model.py)."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from sphrun import api
from sphrun.deck import load_deck

dyna = pytest.importorskip("ansys.dyna.core", reason="ansys-dyna-core (test extra) reads the keyword files")
ROOT = Path(__file__).resolve().parents[2]


def pydyna_deck(path: Path):
    d = dyna.Deck()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        d.loads(path.read_text())
    return d, [str(w.message) for w in caught if "unclosed file" not in str(w.message)]


def same(a, b) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        return float(a) == float(b)
    return str(a).strip() == str(b).strip()


def blank(v) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v))


def compare_file(path: Path) -> tuple[int, set]:
    """Compare every field ansys-dyna-core models with sphrun's reading of ``path``; returns the
    number of values compared and the keywords seen."""
    ours = load_deck(path)
    theirs, warned = pydyna_deck(path)
    assert warned == [], f"{path.name}: {warned}"
    seen: dict[str, int] = {}
    n = 0
    for kw in theirs.keywords:
        name = f"{kw.keyword}_{kw.subkeyword}"
        if name == "INCLUDE_INCLUDE":
            continue
        k = seen.get(name, 0)
        seen[name] = k + 1
        ours_name = kw.keyword if kw.keyword == kw.subkeyword else name  # *NODE is NODE / NODE there
        entries = [e for e in ours.entries if e.origin is None and e.keyword == ours_name]
        assert len(entries) > k, f"{path.name}: sphrun did not read *{name} #{k + 1}"
        e = entries[k]
        for card in kw.cards:
            if not card.active:
                continue
            if not hasattr(card, "table"):
                if hasattr(card, "_fields"):
                    pairs = [(f.name.upper(), card.get_value(f.name)) for f in card._fields]
                else:  # a card set (SECTION_SOLID): its items carry the fields as attributes
                    pairs = [(fld, getattr(item, fld.lower())) for item in card._items for fld in e.values
                             if hasattr(item, fld.lower())]
                for field, v_theirs in pairs:
                    if field not in e.values:
                        continue
                    v_ours = e.values[field]
                    if blank(v_theirs) and (blank(v_ours) or e.schema.field(field).default == v_ours):
                        continue
                    assert same(v_theirs, v_ours), f"*{name} {field}: ansys-dyna-core {v_theirs!r}, sphrun {v_ours!r}"
                    n += 1
            else:  # a table card: one DataFrame row per sphrun row (or the entry's values for PART)
                frame = card.table
                rows = e.rows or [tuple(e.values.get(f.name) for f in e.schema.all_cards()[0].fields)]
                fields = [f.name for f in (e.schema.rows or e.schema.all_cards()[0]).fields]
                assert len(frame) == len(rows), f"*{name}: {len(frame)} rows, sphrun {len(rows)}"
                for col in frame.columns:
                    if col.upper() in fields:
                        j = fields.index(col.upper())
                        got = frame[col].to_numpy()
                        exp = [r[j] for r in rows]
                        if all(isinstance(x, (int, float)) for x in exp):
                            np.testing.assert_array_equal(got.astype(float), np.array(exp, float), err_msg=f"*{name} {col}")
                        else:
                            assert [str(x).strip() for x in got] == [str(x).strip() for x in exp]
                        n += len(exp)
    return n, set(seen)


@pytest.mark.parametrize("deck,must", [
    ("taylor_bar.yaml", {"NODE_NODE", "ELEMENT_SPH", "SECTION_SPH", "CONTROL_UNITS", "RIGIDWALL_PLANAR"}),
    ("taylor_bar_fem.yaml", {"NODE_NODE", "ELEMENT_SOLID", "SECTION_SOLID", "CONTROL_UNITS"}),
])
def test_convert_lsdyna_reads_back_in_ansys_dyna_core(tmp_path, deck, must):
    out = tmp_path / "lsdyna.k"
    api.convert(ROOT / "decks" / deck, out, lsdyna=True)
    sph_lines = out.read_text().split("*ELEMENT_SPH\n", 1)
    if len(sph_lines) == 2:  # NID I8, PID I8, MASS E16, one particle a line
        rows = [ln for ln in sph_lines[1].splitlines() if not ln.startswith("$")][:5]
        assert all(len(ln) == 32 and "," not in ln for ln in rows), rows
    files = load_deck(out).files
    total, kws = 0, set()
    for f in files:
        n, seen = compare_file(Path(f))
        total += n
        kws |= seen
    assert must <= kws and total > 1000
    theirs, _ = pydyna_deck(out)
    (es,) = [k for k in theirs.keywords if type(k).__name__ == "ElementSph"] or [None]
    if es is not None:  # its single row: the first particle
        first = load_deck(out).find("ELEMENT_SPH")[0].rows[0]
        assert (es.nid, es.pid, es.mass) == (first[0], first[1], first[2])
