"""`sphrun cards`: the schema as tables; the docs page is generated from it.

The expected content of every table comes from the card schema itself (sphrun.deck.REGISTRY: the
Field objects' names, widths, kinds, defaults, choices and bounds), enumerated here independently of
sphrun.deck.cards (the code under test): cards in reading order = pre-option cards, base cards,
post-option cards, then the row card; fixed-format columns are consecutive, starting at column 1.
The rich tables fold long cells onto continuation lines (160 columns when piped), so each column is
compared as the concatenation of its cells with whitespace removed, which is insensitive to where
rich breaks a cell and still checks every character and the order of the rows.
"""

import math
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from sphrun.deck import cards
from sphrun.cli import cli
from sphrun.deck import REGISTRY

ROOT = Path(__file__).parent.parent.parent
KEYWORDS = sorted(kw.name for kw in REGISTRY)


def _squash(s: str) -> str:
    return "".join(s.split())


def _cards_in_reading_order(kw):
    """(title fragment, card) in the order a deck reads them, from the schema's own structure."""
    pre = [(f"_{o.name}: {c.label}", c) for o in kw.options if o.where == "pre" for c in o.cards]
    base = []
    for c in kw.cards:
        tail = " (optional)" if c.optional else f" (only if {c.when})" if c.when else ""
        base.append((c.label + tail, c))
    post = [(f"_{o.name}: {c.label}", c) for o in kw.options if o.where == "post" for c in o.cards]
    rows = [(kw.rows.label + " (repeated until the next keyword)", kw.rows)] if kw.rows is not None else []
    return pre + base + post + rows


def _tables(out: str):
    """[(title, [[cell, ...] per printed line])] of every rich table in the output, in order."""
    tables, title, rows = [], None, None
    for line in out.splitlines():
        if line.startswith("┏"):
            rows = []
        elif line.startswith("│") and rows is not None:
            rows.append([c.strip() for c in line.strip().strip("│").split("│")])
        elif line.startswith("└"):
            tables.append((title, rows))
            rows = None
        elif line.strip() and not line.startswith(("┃", "┡", "┗")):
            title = line.strip()
    return tables


def _columns(rows, ncol):
    assert all(len(r) == ncol for r in rows), rows  # the table's six (five) columns on every printed line
    return [_squash("".join(r[k] for r in rows)) for k in range(ncol)]


def _default_shown(text: str, f):
    """The default a reader of the table takes from the cell, in the field's own type."""
    if f.default is None:
        return None
    if f.kind == "A":
        return text.strip("'")
    return int(text) if f.kind == "I" else float(text)


def _invoke(*args):
    res = CliRunner().invoke(cli, ["cards", *args])
    assert res.exit_code == 0, res.output  # conventions: a command that succeeds exits 0
    return res.output


@pytest.mark.parametrize("name", KEYWORDS)
def test_cards_keyword_lists_every_field_of_every_card(name):
    kw = REGISTRY[name]
    out = _invoke(name)
    lines = out.splitlines()
    # first line: the keyword with its aliases (schema: Keyword.aliases)
    assert lines[0].split()[0] == "*" + kw.name
    for a in kw.aliases:
        assert a in lines[0]  # schema: Keyword.aliases
    # the keyword's description (schema: Keyword.doc) precedes the first table
    head = "\n".join(ln for ln in lines[1:] if not ln.startswith(("┏", "┃", "┡", "│", "└")))
    assert _squash(kw.doc) in _squash(head)  # schema: Keyword.doc
    expected = _cards_in_reading_order(kw)
    tables = _tables(out)
    # one table per card of the schema, titled by the card's label and its condition
    assert [t for t, _ in tables] == [t.strip() for t, _ in expected]
    for (title, rows), (_, card) in zip(tables, expected):
        # a row starts where the field cell is non-empty (field names are short and never folded)
        starts = [k for k, r in enumerate(rows) if r[0]]
        # schema: the card's fields, in order
        assert [rows[k][0] for k in starts] == [f.name for f in card.fields], title
        field_c, col_c, type_c, default_c, allowed_c, doc_c = _columns(rows, 6)
        # columns: consecutive fixed-format ranges from column 1 (a lone text field reads to the end)
        c0, cols = 1, []
        for f in card.fields:
            cols.append(f"{c0}-" if card.text and len(card.fields) == 1 else f"{c0}-{c0 + f.width - 1}")
            c0 += f.width
        assert col_c == "".join(cols), title  # columns from the widths, computed above
        # type: LS-DYNA letter and width of the schema field
        assert type_c == "".join(f.kind + str(f.width) for f in card.fields), title
        # meaning: the field's doc string, every character
        assert doc_c == _squash("".join(f.doc for f in card.fields)), title
        bounds = list(zip(starts, starts[1:] + [len(rows)]))
        for (a, b), f in zip(bounds, card.fields):
            cell = lambda j: "".join(r[j] for r in rows[a:b])  # noqa: E731 - one field's folded cell
            d = cell(3)
            # default: the schema's value, read back exactly (or 'required' / '-' when it has none)
            if f.default is None:
                assert d == ("required" if f.required else "-"), (title, f.name, d)  # schema: no default
            else:
                got = _default_shown(d, f)
                assert got == f.default or (isinstance(got, float) and math.isnan(got) and math.isnan(f.default)), \
                    (title, f.name, d, f.default)
            allowed = _squash(cell(4))
            # allowed: every choice (and accepted name) of the schema, or its lower bound
            if f.choices is not None:
                vals, _, names = allowed.partition(";names:")
                parse = (lambda s: float(s)) if any(isinstance(c, float) for c in f.choices) else \
                    (lambda s: int(s)) if all(isinstance(c, int) for c in f.choices) else str
                # schema: Field.choices
                assert [parse(v) for v in vals.split(",")] == list(f.choices), (title, f.name, allowed)
                # schema: Field.names
                assert (names.split(",") if names else []) == [n for n, _ in f.names], (title, f.name)
            elif f.gt is not None:
                # schema: Field.gt
                assert allowed.startswith(">") and not allowed.startswith(">=") and float(allowed[1:]) == f.gt
            elif f.ge is not None:
                assert allowed.startswith(">=") and float(allowed[2:]) == f.ge  # schema: Field.ge
            else:
                assert allowed == "", (title, f.name, allowed)  # schema: no restriction


def test_cards_aliases_and_option_suffixes_show_the_same_keyword():
    # the schema's aliases and option suffixes resolve to the base keyword (Registry.resolve)
    assert _invoke("SET_NODE") == _invoke("SET_NODE_LIST")
    assert _invoke("*RIGIDWALL_PLANAR_FINITE_ID") == _invoke("RIGIDWALL_PLANAR")  # schema: option suffixes
    assert _invoke("mat_elastic_title") == _invoke("MAT_ELASTIC")  # case-insensitive names (conventions)


def test_cards_lists_every_keyword():
    out = _invoke()
    (title, rows), = _tables(out)
    kws = sorted(REGISTRY, key=lambda k: (k.group, k.name))  # the listing's documented order: by group, then name
    name_c, group_c, opt_c, eff_c, doc_c = _columns(rows, 5)
    # every keyword of the registry, once, in that order
    assert name_c == "".join("*" + k.name for k in kws)
    assert len(re.findall(r"\*", name_c)) == len(REGISTRY.keywords)  # one row per registered keyword
    assert group_c == "".join(k.group for k in kws)  # schema: Keyword.group
    assert opt_c == "".join("_" + o.name for k in kws for o in k.options)  # schema: Keyword.options
    assert eff_c == "".join(k.effect for k in kws)  # schema: Keyword.effect
    assert doc_c == _squash("".join(k.doc for k in kws))  # schema: Keyword.doc


def test_cards_control_sph_shows_three_cards_with_defaults_and_docs():
    out = _invoke("CONTROL_SPH")
    for label in ("card 1", "card 2 (optional)", "card 3 (optional)"):
        assert label in out  # schema: CONTROL_SPH has three cards, two optional
    # LS-DYNA Keyword Manual defaults of *CONTROL_SPH
    for field, default in (("NCBS", "1"), ("NMNEIGH", "150"), ("ISYMP", "100"), ("QL", "0.01"), ("MAXV", "1e+15")):
        line = next(ln for ln in out.splitlines() if f" {field} " in ln)
        assert default in line, (field, line)  # the manual's default, shown in that field's row
    assert "cycles between particle sorts" in out and "contact thickness" in out  # schema: the fields' docs


def test_cards_unknown_keyword_is_a_deck_error():
    from sphrun.cli import main

    assert main(["cards", "CONTROL_SPHH"]) == 2  # conventions: input error -> exit code 2


def test_docs_page_is_generated_from_the_schema():
    text = (ROOT / "docs" / "cards.md").read_text()
    # the committed page is the one generated from the schema
    assert text == cards.markdown(), "docs/cards.md is stale: run 'sphrun cards --markdown > docs/cards.md'"
    # and the page documents every keyword and every field of the schema (not only what markdown() emits)
    sections = re.split(r"^### \*", text, flags=re.M)[1:]
    by_name = {s.split()[0]: s for s in sections}
    assert sorted(by_name) == KEYWORDS  # one section per registered keyword
    for kw in REGISTRY:
        body = by_name[kw.name]
        for _, card in _cards_in_reading_order(kw):
            for f in card.fields:
                # a row per schema field
                assert re.search(rf"^\| {re.escape(f.name)} \| ", body, flags=re.M), (kw.name, f.name)


def test_version():
    res = CliRunner().invoke(cli, ["--version"])
    from importlib.metadata import version

    assert res.exit_code == 0 and f"sphrun, version {version('sphrun')}" in res.output  # the installed metadata
