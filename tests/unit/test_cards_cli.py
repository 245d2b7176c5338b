"""`sphrun cards`: the schema as tables; the docs page is generated from it."""

from pathlib import Path

from click.testing import CliRunner

from sphrun.deck import cards
from sphrun.cli import cli

ROOT = Path(__file__).parent.parent.parent


def test_cards_control_sph_shows_three_cards_with_defaults_and_docs():
    res = CliRunner().invoke(cli, ["cards", "CONTROL_SPH"], terminal_width=200)
    assert res.exit_code == 0, res.output
    out = res.output
    for label in ("card 1", "card 2 (optional)", "card 3 (optional)"):
        assert label in out
    for field, default in (("NCBS", "1"), ("NMNEIGH", "150"), ("ISYMP", "100"), ("QL", "0.01"), ("MAXV", "1e+15")):
        line = next(ln for ln in out.splitlines() if f" {field} " in ln)
        assert default in line, (field, line)
    assert "cycles between particle sorts" in out and "contact thickness" in out


def test_cards_lists_every_keyword():
    res = CliRunner().invoke(cli, ["cards"], terminal_width=250)
    assert res.exit_code == 0
    assert "*SPHRUN_SPH_CYLINDER" in res.output and "*MAT_PLASTIC_KINEMATIC" in res.output


def test_cards_unknown_keyword_is_a_deck_error():
    from sphrun.cli import main

    assert main(["cards", "CONTROL_SPHH"]) == 2


def test_docs_page_is_generated_from_the_schema():
    assert (ROOT / "docs" / "cards.md").read_text() == cards.markdown(), \
        "docs/cards.md is stale: run 'sphrun cards --markdown > docs/cards.md'"


def test_version():
    res = CliRunner().invoke(cli, ["--version"])
    assert res.exit_code == 0 and "sphrun, version" in res.output
