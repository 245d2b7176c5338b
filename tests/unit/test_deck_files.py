"""Deck files are read only when they are regular files of a bounded size (issue 18: an *INCLUDE of
/dev/zero or of a FIFO allocated gigabytes or hung before any check)."""

import os
from pathlib import Path

import pytest

from sphrun.cli import main
from sphrun.deck import reader
from sphrun.deck.kfile import read_k
from sphrun.errors import DeckError

DECK = "*KEYWORD\n*CONTROL_TERMINATION\n1.0e-3\n*INCLUDE\n{inc}\n*END\n"


def _deck(tmp_path, inc):
    p = tmp_path / "main.k"
    p.write_text(DECK.format(inc=inc))
    return p


def test_include_of_a_device_is_refused_at_its_line(tmp_path, capsys):
    if not Path("/dev/zero").exists():
        pytest.skip("no /dev/zero")
    p = _deck(tmp_path, "/dev/zero")
    with pytest.raises(DeckError) as e:
        read_k(p)
    assert "not a regular file" in str(e.value) and e.value.where.line == 5  # the *INCLUDE's file name card
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert "/dev/zero" in err and "Traceback" not in err


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_include_of_a_fifo_is_refused_without_hanging(tmp_path):
    fifo = tmp_path / "pipe.k"
    os.mkfifo(fifo)  # opening it for reading would block until a writer comes: it must not be opened
    with pytest.raises(DeckError, match="not a regular file"):
        read_k(_deck(tmp_path, "pipe.k"))
    with pytest.raises(DeckError, match="not a regular file"):
        read_k(fifo)  # as the main deck too


def test_a_deck_above_the_size_limit_is_refused_naming_the_limit(tmp_path, monkeypatch):
    inc = tmp_path / "big.k"
    inc.write_text("$ comment\n" * 50)  # 500 bytes
    monkeypatch.setattr(reader, "MAX_DECK_BYTES", 400)
    with pytest.raises(DeckError) as e:
        read_k(_deck(tmp_path, "big.k"))
    assert "above the limit" in str(e.value) and "GiB" in str(e.value)
    monkeypatch.setattr(reader, "MAX_DECK_BYTES", 10_000)
    read_k(_deck(tmp_path, "big.k"))  # within the limit: read


def test_element_sph_nend_of_2e9_is_refused_before_any_allocation(tmp_path, capsys):
    """NEND 2e9 once allocated a 16 GB id range before looking at the nodes; now the span is checked
    against the nodes the deck defines first (exit 2 at the NEND field)."""
    p = tmp_path / "nend.k"
    p.write_text("*KEYWORD\n*CONTROL_TERMINATION\n1.0e-3\n*SECTION_SPH\n1\n"
                 "*MAT_ELASTIC\n1,7.85e-9,2.0e5,0.3\n*PART\nbar\n1,1,1\n"
                 "*NODE\n1,0.0,0.0,0.0\n2,1.0,0.0,0.0\n"
                 "*ELEMENT_SPH\n1,1,1.0e-9,2000000000\n*END\n")
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert "NEND" in err and "2,000,000,000" in err and "defines only 2 nodes" in err and "Traceback" not in err


@pytest.mark.parametrize("setting", ["SPHRUN_SPH_CYLINDER.PITCH=1e-300", "SPHRUN_SPH_CYLINDER.R=1e300",
                                     "SPHRUN_SPH_CYLINDER.L=1e300"])
def test_absurd_generator_sizes_are_deck_errors_not_tracebacks(setting, capsys):
    """PITCH 1e-300 or R 1e300 overflowed a float in the lattice count (a traceback); L 1e300 printed a
    300-digit particle count. Now: exit 2 naming the generator, with readable numbers."""
    deck = str(Path(__file__).resolve().parents[2] / "decks" / "taylor_bar.yaml")
    assert main(["check", deck, "--set", setting]) == 2
    err = capsys.readouterr().err
    assert "SPHRUN_SPH_CYLINDER" in err and "Traceback" not in err
    assert "far too many particles" in err or "needing about" in err
    assert max(len(w) for w in err.split()) < 60  # no 300-digit numbers


@pytest.mark.parametrize("n", ["-1", "0", "4096"])
def test_threads_out_of_range_is_refused_before_anything_is_written(tmp_path, capsys, n):
    deck = str(Path(__file__).resolve().parents[2] / "decks" / "taylor_bar.yaml")
    out = tmp_path / "out"
    assert main(["run", deck, "-o", str(out), "--threads", n, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "--threads" in err and "Traceback" not in err
    assert not out.exists()  # refused before the output folder was made


def test_yaml_nested_5000_deep_is_a_deck_error(tmp_path, capsys):
    p = tmp_path / "deep.yaml"
    p.write_text("TITLE: " + "[" * 5000 + "]" * 5000 + "\n")  # was a RecursionError traceback
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert "nests deeper" in err and "Traceback" not in err
