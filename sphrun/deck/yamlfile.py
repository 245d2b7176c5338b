"""YAML decks: the same cards and field names as the keyword files (conventions page).

Shape::

    TITLE: Taylor bar
    PARAMETER: {radius: 5.0}            # name -> value; integer text -> I, real -> R, else C
    INCLUDE: [materials/steel_1018.k]    # .k or .yaml, relative to this file
    CONTROL_TERMINATION: {ENDTIM: 3.0e-3}
    PART: [{HEADING: bar, PID: 1, SECID: 1, MID: 1}]     # one card set or a list of them
    NODE: [[1, 0.0, 0.0, 0.0], [2, 1.0, 0.0, 0.0]]       # row keywords: a list of rows
    DATABASE_HISTORY_NODE: {IDS: [1, 4000]}               # id lists
    SET_NODE_LIST: {SID: 1, IDS: [1, 2, 3]}
    DEFINE_CURVE: {LCID: 1, ROWS: [[0.0, 0.0], [1.0, 1.0]]}

Keyword and field names are case-insensitive. The document is *composed*, never constructed: every
scalar stays text and goes through :func:`sphrun.deck.values.coerce` exactly as ``.k`` text does
(so ``1e-3`` is a real and ``NO`` is just text); explicit tags are refused, a duplicate key is an
error with both lines.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from ..errors import DeckError, Where
from .deck import Deck, Entry, mark_origin
from .entries import default_card, fill_card, fill_row, resolve_include
from .reader import finish, read_include, read_text, register_include_reader, unknown_keyword
from .schema import REGISTRY, Card, Keyword
from .values import Params, parse_int, parse_real

_PLAIN_TAGS = {"tag:yaml.org,2002:" + t for t in
               ("str", "int", "float", "bool", "null", "seq", "map", "timestamp", "binary")} | {"!"}


class _Ctx:
    def __init__(self, fname: str, text: str):
        self.fname = fname
        self.lines = text.splitlines()

    def where(self, node) -> Where:
        m, e = node.start_mark, node.end_mark
        line = m.line + 1
        text = self.lines[m.line] if m.line < len(self.lines) else ""
        c1 = e.column if e.line == m.line and e.column > m.column else len(text)
        return Where(self.fname, line, m.column + 1, max(m.column + 1, c1), text)


#: deepest YAML nesting read (a deck needs 4: keyword, card list, card, value); deeper is refused
MAX_YAML_DEPTH = 64


def _depth_ok(text: str) -> bool:
    """False when flow brackets or indentation could nest deeper than MAX_YAML_DEPTH (a cheap bound, checked
    before PyYAML's recursive composer, which would exhaust Python's stack on 5000 nested lists)."""
    depth = best = 0
    for ch in text:
        if ch in "[{":
            depth += 1
            best = max(best, depth)
        elif ch in "]}":
            depth = max(depth - 1, 0)
    indent = max((len(ln) - len(ln.lstrip(" ")) for ln in text.splitlines() if ln.strip()), default=0)
    return best <= MAX_YAML_DEPTH and indent <= 2 * MAX_YAML_DEPTH * 4


def _compose(text: str, fname: str):
    if not _depth_ok(text):
        raise DeckError(f"the YAML nests deeper than {MAX_YAML_DEPTH} levels (a deck needs 4)", Where(fname),
                        expected="a YAML mapping of keyword names to card sets")
    try:
        return yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        lines = text.splitlines()
        if mark is not None:
            ln = lines[mark.line] if mark.line < len(lines) else ""
            w = Where(fname, mark.line + 1, mark.column + 1, mark.column + 1, ln)
        else:
            w = Where(fname)
        raise DeckError(f"YAML syntax error: {exc.problem or exc}", w,
                        expected="a YAML mapping of keyword names to card sets") from None
    except yaml.YAMLError as exc:
        raise DeckError(f"YAML error: {exc}", Where(fname)) from None
    except RecursionError:  # a nesting the cheap bound did not see (anchors, aliases)
        raise DeckError("the YAML nests too deeply to be read", Where(fname),
                        expected="a YAML mapping of keyword names to card sets") from None


def _check_tag(node, ctx: _Ctx) -> None:
    if node.tag and node.tag not in _PLAIN_TAGS:
        raise DeckError(f"YAML tag {node.tag} is not allowed in a deck", ctx.where(node),
                        expected="plain values, lists and mappings")


def _scalar(node, ctx: _Ctx, what: str, keyword: str | None = None, field: str | None = None):
    _check_tag(node, ctx)
    if not isinstance(node, yaml.ScalarNode):
        raise DeckError(f"{what} must be a single value, not a "
                        f"{'list' if isinstance(node, yaml.SequenceNode) else 'mapping'}",
                        ctx.where(node), keyword, field, expected="a number or a word")
    v = node.value
    if node.style is None and v in ("~", "null", "Null", "NULL"):
        return None
    try:
        v.encode("utf-8")
    except UnicodeEncodeError:  # a lone surrogate from an escape such as "\ud800"
        raise DeckError(f"{what} holds a lone surrogate (an escape such as \\ud800 that is no character)",
                        ctx.where(node), keyword, field, expected="text of real Unicode characters") from None
    return v


def _pairs(node, ctx: _Ctx, what: str, keyword: str | None = None) -> list[tuple[str, Any, Any]]:
    """(upper-cased key, key node, value node) of a mapping; duplicate keys are errors."""
    _check_tag(node, ctx)
    if not isinstance(node, yaml.MappingNode):
        raise DeckError(f"{what} must be a mapping of names to values", ctx.where(node), keyword,
                        expected="NAME: value pairs")
    seen: dict[str, Any] = {}
    out = []
    for kn, vn in node.value:
        k = _scalar(kn, ctx, "a key", keyword)
        if k is None:
            raise DeckError("empty key", ctx.where(kn), keyword)
        ku = str(k).upper()
        if ku in seen:
            raise DeckError(f"duplicate key {k} (first at line {seen[ku].start_mark.line + 1})",
                            ctx.where(kn), keyword, ku, expected="each key once per mapping")
        seen[ku] = kn
        out.append((ku, kn, vn))
    return out


def read_yaml(path: str | os.PathLike, params: Params | None = None) -> Deck:
    path = Path(path)
    deck = Deck(source=str(path))
    params = params or Params()
    types: dict[str, str] = {}
    read_yaml_into(deck, path, params, (path.resolve(),), None, types)
    finish(deck, params, types)
    return deck


def read_yaml_string(text: str, name: str = "<string>.yaml", params: Params | None = None,
                     base_dir: str | os.PathLike = ".") -> Deck:
    deck = Deck(source=name)
    params = params or Params()
    types: dict[str, str] = {}
    _read_text_into(deck, text, Path(base_dir) / name, params, (), types)
    finish(deck, params, types)
    return deck


def read_yaml_into(deck: Deck, path: Path, params: Params, stack: tuple, where: Where | None,
                   types: dict[str, str] | None = None) -> None:
    text = read_text(path, where)
    deck.files.append(str(path))
    _read_text_into(deck, text, path, params, stack, types if types is not None else {})


def _read_text_into(deck: Deck, text: str, path: Path, params: Params, stack: tuple,
                    types: dict[str, str]) -> None:
    ctx = _Ctx(str(path), text)
    root = _compose(text, str(path))
    if root is None:
        return  # empty document; an empty *deck* is refused by finish()
    for ku, kn, vn in _pairs(root, ctx, "a YAML deck"):
        if ku == "TITLE":
            t = _scalar(vn, ctx, "TITLE", "TITLE")
            deck.title = deck.title or ("" if t is None else str(t))
        elif ku == "PARAMETER":
            for pu, pkn, pvn in _pairs(vn, ctx, "PARAMETER", "PARAMETER"):
                raw = _scalar(pvn, ctx, "a parameter value", "PARAMETER", pu)
                name = str(pkn.value)
                v, t = _infer(raw)
                params.define(name, v, ctx.where(pkn))
                types[name.lower()] = t
        elif ku == "INCLUDE":
            items = vn.value if isinstance(vn, yaml.SequenceNode) else [vn]
            for it in items:
                fn = _scalar(it, ctx, "an include file name", "INCLUDE", "FILENAME")
                w = ctx.where(it)
                if not fn:
                    raise DeckError("empty include file name", w, "INCLUDE", "FILENAME")
                target = resolve_include(fn, path, w)
                first = len(deck.entries)
                read_include(deck, target, params, stack, w)
                mark_origin(deck, first, str(fn), str(target.resolve()), top=len(stack) <= 1)
        elif ku in ("KEYWORD", "END"):
            raise DeckError(f"*{ku} has no meaning in a YAML deck", ctx.where(kn), ku,
                            expected="keyword names with their card sets")
        else:
            r = REGISTRY.resolve(ku)
            if r is None:
                raise unknown_keyword(ku, ctx.where(kn))
            kw, options = r
            for e in _entries(kw, options, vn, ctx, params, ctx.where(kn)):
                deck.entries.append(e)


def _infer(raw: str | None) -> tuple[Any, str]:
    if raw is None:
        return "", "C"
    i = parse_int(raw) if "." not in raw and "e" not in raw.lower() and "d" not in raw.lower() else None
    if i is not None:
        return i, "I"
    r = parse_real(raw)
    if r is not None:
        return r, "R"
    return raw, "C"


def _entries(kw: Keyword, options: tuple[str, ...], node, ctx: _Ctx, params: Params, kw_where: Where):
    seq = kw.card_sequence(options)
    name = kw.full_name(options)
    pure_rows = kw.rows is not None and not seq
    if pure_rows:
        if isinstance(node, yaml.SequenceNode) and node.value and all(
                isinstance(n, yaml.MappingNode) and any(str(k.value).upper() in ("ROWS", "IDS")
                                                          for k, _ in n.value) for n in node.value):
            blocks = node.value
        elif isinstance(node, yaml.MappingNode):
            blocks = [node]
        else:
            blocks = [None]
        out = []
        for b in blocks:
            e = Entry(kw.name, options, where=kw_where)
            if b is None:
                _rows(e, kw, node, ctx, params, id_list=kw.id_list)
            else:
                for ku, kn, vn in _pairs(b, ctx, f"{name}", name):
                    if ku == "ROWS":
                        _rows(e, kw, vn, ctx, params, id_list=False)
                    elif ku == "IDS" and kw.id_list:
                        _rows(e, kw, vn, ctx, params, id_list=True)
                    else:
                        raise DeckError(f"unknown key {ku}", ctx.where(kn), name, ku,
                                        expected="ROWS" + (" or IDS" if kw.id_list else ""))
            out.append(e)
        return out
    items = node.value if isinstance(node, yaml.SequenceNode) else [node]
    if not items:
        raise DeckError("empty list of card sets", ctx.where(node), name, expected="one or more mappings")
    return [_card_set(kw, options, it, ctx, params, kw_where) for it in items]


def _card_set(kw: Keyword, options, node, ctx: _Ctx, params: Params, kw_where: Where) -> Entry:
    name = kw.full_name(options)
    if isinstance(node, yaml.ScalarNode) and node.value == "" and node.style is None:
        pairs = []  # "CONTROL_SPH:" with nothing: all defaults
    else:
        pairs = _pairs(node, ctx, f"*{name}", name)
    e = Entry(kw.name, options, where=ctx.where(node) if pairs else kw_where)
    given: dict[str, tuple] = {}
    seq = kw.card_sequence(options)
    valid = {f.name for c in seq for f in c.fields}
    extra_ok = {"ROWS"} if kw.rows is not None else set()
    if kw.id_list:
        extra_ok.add("IDS")
    rows_nodes = []
    for ku, kn, vn in pairs:
        if ku in extra_ok:
            rows_nodes.append((ku, vn))
            continue
        if ku not in valid:
            other = REGISTRY.keywords[kw.name].field(ku)
            hint = (f"{ku} belongs to option _{next(o.name for o in kw.options if any(f.name == ku for c in o.cards for f in c.fields))}"
                    if other is not None else None)
            raise DeckError(f"unknown field {ku}" + (f" ({hint}: use {kw.name}_... with that option)" if hint else ""),
                            ctx.where(kn), name, ku,
                            expected="one of " + ", ".join(sorted(valid | extra_ok)))
        given[ku] = (_scalar(vn, ctx, f"field {ku}", name, ku), ctx.where(vn))
    for card in seq:
        if card.when is not None and not card.when.holds(e.values):
            bad = [f.name for f in card.fields if f.name in given]
            if bad:
                raise DeckError(f"field {bad[0]} only applies when {card.when}", given[bad[0]][1], name,
                                bad[0], expected=f"{card.when} for {card.label}")
            continue
        if card.optional and not any(f.name in given for f in card.fields):
            default_card(e, card)
            continue
        fill_card(e, card, given, params, e.where)
    for ku, vn in rows_nodes:
        _rows(e, kw, vn, ctx, params, id_list=(ku == "IDS"))
    return e


def _rows(e: Entry, kw: Keyword, node, ctx: _Ctx, params: Params, id_list: bool) -> None:
    card: Card = kw.rows
    name = e.full_name
    _check_tag(node, ctx)
    if not isinstance(node, yaml.SequenceNode):
        raise DeckError("rows must be a list", ctx.where(node), name,
                        expected="a list of rows, each a list in field order or a mapping")
    items = node.value
    if id_list or (kw.id_list and items and all(isinstance(n, yaml.ScalarNode) for n in items)):
        nf = len(card.fields)
        for k in range(0, len(items), nf):
            chunk = items[k:k + nf]
            raws = {f.name: (_scalar(n, ctx, "an id", name, f.name), ctx.where(n))
                    for f, n in zip(card.fields, chunk)}
            fill_row(e, card, raws, params, ctx.where(chunk[0]))
        return
    for rn in items:
        w = ctx.where(rn)
        if isinstance(rn, yaml.SequenceNode):
            if len(rn.value) > len(card.fields):
                raise DeckError(f"too many fields: a row of *{name} has {len(card.fields)}",
                                ctx.where(rn.value[len(card.fields)]), name,
                                expected=", ".join(f.name for f in card.fields))
            raws = {f.name: (_scalar(n, ctx, f"field {f.name}", name, f.name), ctx.where(n))
                    for f, n in zip(card.fields, rn.value)}
        elif isinstance(rn, yaml.MappingNode):
            valid = {f.name for f in card.fields}
            raws = {}
            for ku, kn, vn in _pairs(rn, ctx, "a row", name):
                if ku not in valid:
                    raise DeckError(f"unknown field {ku}", ctx.where(kn), name, ku,
                                    expected="one of " + ", ".join(f.name for f in card.fields))
                raws[ku] = (_scalar(vn, ctx, f"field {ku}", name, ku), ctx.where(vn))
        else:
            raise DeckError("a row must be a list in field order or a mapping", w, name,
                            expected=", ".join(f.name for f in card.fields))
        fill_row(e, card, raws, params, w)


# ------------------------------------------------------------------------------------------------
# writer


def _trim_row(card: Card, row: tuple) -> list:
    vals = list(row)
    while vals and len(vals) > 1:
        f = card.fields[len(vals) - 1]
        if vals[-1] == f.default and not f.required and f.kind != "F":
            vals.pop()
        else:
            break
    return vals


def _mapping(e: Entry) -> dict:
    out: dict[str, Any] = {}
    for c in e.present_cards():
        for f in c.fields:
            v = e.values.get(f.name, f.default)
            if v != f.default or (f.required and v is not None):
                out[f.name] = v
    kw = e.schema
    if kw.rows is not None and e.rows:
        if kw.id_list:
            out["IDS"] = e.ids()
        else:
            out["ROWS"] = [_trim_row(kw.rows, r) for r in e.rows]
    return out


class _Dumper(yaml.SafeDumper):
    pass


def _repr_list(dumper, data):
    flow = all(not isinstance(x, (list, dict)) for x in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_Dumper.add_representer(list, _repr_list)


def dumps_yaml(deck: Deck, out_dir: str | os.PathLike | None = None) -> str:
    """The deck as a YAML document, parameters substituted and listed.

    With ``out_dir``, entries from files the main deck includes stay ``INCLUDE``s (paths relative
    to ``out_dir``); without it they are written inline.
    """
    doc: dict[str, Any] = {}
    if deck.title:
        doc["TITLE"] = deck.title
    if deck.parameters:
        doc["PARAMETER"] = dict(deck.parameters)
    groups: dict[str, list[Entry]] = {}
    includes: list[str] = []
    for e in deck.entries:
        if out_dir is not None and e.origin is not None:
            inc = os.path.relpath(e.origin[1], os.path.abspath(out_dir))
            if inc not in includes:
                includes.append(inc)
            continue
        groups.setdefault(e.full_name, []).append(e)
    if includes:
        doc["INCLUDE"] = includes
    for name, es in groups.items():
        kw = es[0].schema
        if kw.rows is not None and not kw.card_sequence(es[0].options):
            if kw.id_list:
                doc[name] = {"IDS": [i for e in es for i in e.ids()]}
            else:
                doc[name] = [_trim_row(kw.rows, r) for e in es for r in e.rows]
        else:
            maps = [_mapping(e) for e in es]
            doc[name] = maps[0] if len(maps) == 1 else maps
    return yaml.dump(doc, Dumper=_Dumper, sort_keys=False, default_flow_style=False, width=100,
                     allow_unicode=True)


def write_yaml(deck: Deck, path: str | os.PathLike) -> None:
    from ..fileio import atomic_write_text

    atomic_write_text(Path(path), "# written by sphrun\n" + dumps_yaml(deck, Path(path).parent))


register_include_reader("yaml", read_yaml_into)
