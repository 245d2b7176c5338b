"""Fuzzing at scale (issue #18): mutated shipped decks through ``sphrun check``, ``convert`` and ``run``
(bench/fuzz_decks.py). Every outcome must be exit 0, 2 or 3 with a message; no traceback. A small
slice runs with the normal tests; the 10,000-deck run is behind the ``fuzz`` marker
(``nice -n 10 python -m pytest -m fuzz tests/unit/test_fuzz_decks.py``)."""

import importlib.util
import random
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("fuzz_decks", ROOT / "bench" / "fuzz_decks.py")
fuzz_decks = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fuzz_decks)


def test_the_mutator_is_seeded_and_mutates():
    name, text = fuzz_decks.sources()[0]
    a = [fuzz_decks.mutate(text, random.Random(5)) for _ in range(3)]
    b = [fuzz_decks.mutate(text, random.Random(5)) for _ in range(3)]
    assert a == b and all(m != text for m in a)
    assert "PITCH: 1.0" not in "".join(t for _, t in fuzz_decks.sources())  # the bar decks are coarsened


def test_a_slice_of_mutated_decks_gives_no_traceback():
    res = fuzz_decks.fuzz(60, seed=11, run_every=20, convert_every=6)
    assert res["decks"] == 60 and res["commands"] == 60 + 10 + 3
    assert res["bad"] == 0, res["bad_cases"]
    assert set(res["exit"]) <= {"0", "2", "3"}
    assert res["exit"].get("0", 0) > 0 and res["exit"].get("2", 0) > 0  # both outcomes are reached


@pytest.mark.fuzz
def test_ten_thousand_mutated_decks_give_no_traceback():
    res = fuzz_decks.fuzz(10000, seed=2026, run_every=50)
    assert res["decks"] == 10000
    assert res["bad"] == 0, res["bad_cases"]
