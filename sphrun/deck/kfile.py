"""LS-DYNA keyword files (``.k``, ``.key``, ``.dyn``): reader and writer over the card schema.

Format rules (LS-DYNA keyword reference §1):

* ``$`` in column 1 is a comment line; ``$#`` lines are the conventional field-name headers. An
  inline ``$`` ends the data only on cards without text fields (titles and file names keep it).
* A line whose first non-blank character is ``*`` opens a keyword; the name is its first token,
  matched case-insensitively; the rest of the line is ignored (``*KEYWORD`` reads ``LONG=``).
* Fixed format: fields by column (10 wide, or the I8/F16 layouts of ``*NODE``/``*ELEMENT_*``);
  non-blank text beyond the last field is an error ("too many fields"). A line containing a comma
  is free format: token k is field k. A ``+`` after the keyword name (or ``LONG=Y`` on
  ``*KEYWORD``) selects long format (every field 20 wide); ``-`` forces standard format.
* A blank line inside a block is a card of defaults; blank lines at the end of a block are
  ignored. Trailing optional cards may be omitted.
* ``*INCLUDE`` files are read in place, relative to the including file (cycles refused); a name
  continues on the next line after `` +``. ``*PARAMETER`` values (R/I/C) are substituted for
  ``&name`` / ``-&name``. ``*END`` ends the current file.

The writer emits ``$#`` headers and fixed-format cards; a value that cannot be written exactly in
its field width makes that one card free format (comma separated), so a written deck always reads
back to an equal :class:`~sphrun.deck.deck.Deck`.
"""

from __future__ import annotations

import io
import os
from pathlib import Path

from ..errors import DeckError, Where
from .deck import Deck, Entry, mark_origin
from .entries import default_card, fill_card, fill_row, parse_parameter, resolve_include
from .reader import (YAML_SUFFIXES, check_include_cycle, finish, read_include, read_text,
                     register_include_reader, type_letter, unknown_keyword)
from .schema import REGISTRY, Card, Keyword
from .values import Params, format_value

_STRUCTURAL = {"KEYWORD", "END", "TITLE", "INCLUDE", "PARAMETER"}


class _Line:
    __slots__ = ("no", "text")

    def __init__(self, no: int, text: str):
        self.no, self.text = no, text


def read_k(path: str | os.PathLike, params: Params | None = None) -> Deck:
    """Read a keyword file (with its includes) into a Deck."""
    path = Path(path)
    deck = Deck(source=str(path))
    params = params or Params()
    reader = _Reader(deck, params)
    reader.read_file(path, stack=(), where=None, top=True)
    finish(deck, params, reader.types)
    return deck


def read_k_string(text: str, name: str = "<string>", params: Params | None = None,
                  base_dir: str | os.PathLike = ".") -> Deck:
    """Read keyword text (tests, hypothesis); includes resolve against ``base_dir``."""
    deck = Deck(source=name)
    params = params or Params()
    reader = _Reader(deck, params)
    reader.read_lines(text, Path(base_dir) / name, stack=(), top=True)
    finish(deck, params, reader.types)
    return deck


class _Reader:
    def __init__(self, deck: Deck, params: Params):
        self.deck, self.params = deck, params
        self.types: dict[str, str] = {}
        self.long = False

    # -- files -------------------------------------------------------------------------------
    def read_file(self, path: Path, stack: tuple, where: Where | None, top: bool) -> None:
        if path.suffix.lower() in YAML_SUFFIXES and not top:
            read_include(self.deck, path, self.params, stack, where)
            return
        self.read_checked(path, stack + (check_include_cycle(path, stack, where),), where, top)

    def read_checked(self, path: Path, stack: tuple, where: Where | None, top: bool) -> None:
        """Read a keyword file whose include cycle check is done (``stack`` ends with it)."""
        text = read_text(path, where)
        self.deck.files.append(str(path))
        self.read_lines(text, path, stack, top)

    def read_lines(self, text: str, path: Path, stack: tuple, top: bool) -> None:
        fname = str(path)
        blocks: list[tuple[_Line, list[_Line]]] = []
        seen_keyword = False
        for no, raw in enumerate(text.splitlines(), 1):
            line = raw.rstrip("\r\n")
            if line.startswith("$"):
                continue
            if line.lstrip().startswith("*"):
                blocks.append((_Line(no, line), []))
                seen_keyword = True
                continue
            if not seen_keyword:
                if line.strip():
                    raise DeckError("data before the first keyword", Where(fname, no, 1, len(line), line),
                                    expected="*KEYWORD as the first keyword (only $ comments before it)")
                continue
            blocks[-1][1].append(_Line(no, line))
        if top and blocks:
            first = blocks[0][0]
            toks = first.text.strip()[1:].split()
            if not toks or toks[0].rstrip("+-").upper() != "KEYWORD":
                raise DeckError("a keyword file must start with *KEYWORD", Where(fname, first.no, 1,
                                len(first.text), first.text), expected="*KEYWORD before any other keyword")
        for kline, data in blocks:
            while data and not data[-1].text.strip():
                data.pop()
            if self.block(kline, data, path, fname, stack) == "END":
                break

    # -- one keyword block ---------------------------------------------------------------------
    def block(self, kline: _Line, data: list[_Line], path: Path, fname: str, stack: tuple):
        stripped = kline.text.strip()
        tokens = stripped[1:].split()
        kw_where = Where(fname, kline.no, 1, len(kline.text), kline.text)
        if not tokens:
            raise DeckError("'*' without a keyword name", kw_where, expected="a keyword name after '*'")
        tok = tokens[0]
        long = self.long
        if tok.endswith("+"):
            long, tok = True, tok[:-1]
        elif tok.endswith("-"):
            long, tok = False, tok[:-1]
        name = tok.upper()
        if len(tokens) > 1 and tokens[1] == "%":
            raise DeckError(f"*{name} % (large-id I10 layout) is not supported", kw_where, name,
                            expected=f"*{name} with the standard I8 layout")
        if name == "END":
            return "END"
        if name == "KEYWORD":
            for t in tokens[1:]:
                if t.upper().startswith("LONG="):
                    flag = t.split("=", 1)[1].upper()
                    if flag not in ("Y", "K", "S"):
                        raise DeckError(f"bad LONG flag {flag!r}", kw_where, "KEYWORD", "LONG",
                                        expected="LONG=Y, LONG=K or LONG=S")
                    self.long = flag == "Y"
                    self.deck.long_format = self.long
            return None
        if name == "TITLE":
            if data:
                self.deck.title = self.deck.title or data[0].text.rstrip()[:80].strip()
            return None
        if name == "INCLUDE":
            self.include(data, path, fname, stack, kw_where)
            return None
        if name == "PARAMETER":
            self.parameter(data, fname, long)
            return None
        r = REGISTRY.resolve(name)
        if r is None:
            raise unknown_keyword(name, kw_where)
        kw, options = r
        for e in parse_block(kw, options, data, fname, long, self.params, kw_where):
            self.deck.entries.append(e)
        return None

    def include(self, data: list[_Line], path: Path, fname: str, stack: tuple, kw_where: Where) -> None:
        names: list[tuple[str, Where]] = []
        pending = ""
        for ln in data:
            w = Where(fname, ln.no, 1, len(ln.text), ln.text)
            t = ln.text.rstrip()
            if t.endswith(" +"):
                pending += t[:-2].strip()
                continue
            full = (pending + t.strip()) if pending else t.strip()
            pending = ""
            if full:
                names.append((full, w))
        if pending:
            raise DeckError("file name continued with ' +' but no next line", kw_where, "INCLUDE", "FILENAME")
        if not names:
            raise DeckError("*INCLUDE without a file name", kw_where, "INCLUDE", "FILENAME",
                            expected="a file name on the next line")
        for n, w in names:
            target = resolve_include(n, path, w)
            first = len(self.deck.entries)
            self.read_file(target, stack, w, top=False)
            mark_origin(self.deck, first, n, str(target.resolve()), top=len(stack) <= 1)

    def parameter(self, data: list[_Line], fname: str, long: bool) -> None:
        card = REGISTRY.keywords["PARAMETER"].rows
        for ln in data:
            if not ln.text.strip():
                continue
            w = Where(fname, ln.no, 1, len(ln.text), ln.text)
            raws = split_line(card, ln.text, long, w, "PARAMETER")
            vals = [(raws.get(f.name, (None, w))) for f in card.fields]
            for k in range(0, len(vals), 2):
                nm, nw = vals[k]
                vv, vw = vals[k + 1]
                parse_parameter(nm or "", vv or "", nw, self.params, self.types, vw)


def split_line(card: Card, text: str, long: bool, where: Where, keyword: str) -> dict:
    """Cut one data line into raw field texts with their column spans."""
    out = {}
    fname, no = where.file, where.line
    if card.text and len(card.fields) == 1:
        f = card.fields[0]
        out[f.name] = (text.rstrip(), Where(fname, no, 1, max(1, len(text.rstrip())), text))
        return out
    has_text_field = any(f.kind == "A" for f in card.fields)
    body = text
    if not has_text_field and "$" in body:
        body = body[: body.index("$")]
    if "\t" in body and "," not in body:
        c = body.index("\t") + 1
        raise DeckError("tab character in a fixed-format card", Where(fname, no, c, c, text), keyword,
                        expected="spaces (fixed columns) or commas (free format)")
    if "," in body:
        toks = body.split(",")
        pos = 1
        spans = []
        for t in toks:
            spans.append((t, pos, pos + max(len(t), 1) - 1))
            pos += len(t) + 1
        if len(toks) > len(card.fields):
            extra = [s for s in spans[len(card.fields):] if s[0].strip()]
            if extra:
                t, c0, c1 = extra[0]
                raise DeckError(f"too many fields: {card.label or 'this card'} has {len(card.fields)}",
                                Where(fname, no, c0, c1, text), keyword,
                                expected=f"at most {len(card.fields)} comma-separated values "
                                         f"({', '.join(f.name for f in card.fields)})")
        for f, (t, c0, c1) in zip(card.fields, spans):
            out[f.name] = (t, Where(fname, no, c0, c1, text))
        return out
    cols = card.columns(long)
    for f, c0, c1 in cols:
        out[f.name] = (body[c0 - 1:c1], Where(fname, no, c0, c1, text))
    end = cols[-1][2]
    rest = body[end:]
    if rest.strip():
        c0 = end + len(rest) - len(rest.lstrip()) + 1
        raise DeckError(f"too many fields: text beyond column {end}, the end of "
                        f"{card.label or 'this card'}", Where(fname, no, c0, len(body.rstrip()), text), keyword,
                        expected=f"{len(card.fields)} fields in columns 1-{end} "
                                 f"({', '.join(f.name for f in card.fields)})")
    return out


def parse_block(kw: Keyword, options: tuple[str, ...], data: list[_Line], fname: str, long: bool,
                params: Params, kw_where: Where) -> list[Entry]:
    """The data lines of one keyword block -> one or more entries (repeating card sets)."""
    seq = kw.card_sequence(options)
    entries: list[Entry] = []
    i = 0
    if kw.name == "ELEMENT_SOLID" and data and len(data[0].text.strip()) <= 16:
        ln = data[0]
        raise DeckError("the two-line (ten-node) *ELEMENT_SOLID layout is not supported",
                        Where(fname, ln.no, 1, len(ln.text), ln.text), kw.name,
                        expected="EID, PID, N1..N8 on one line (I8 each)")
    while True:
        e = Entry(kw.name, options, where=kw_where)
        for card in seq:
            if card.when is not None and not card.when.holds(e.values):
                continue
            if i >= len(data):
                if entries and card is seq[0]:
                    return entries
                default_card(e, card)
                continue
            ln = data[i]
            w = Where(fname, ln.no, 1, len(ln.text), ln.text)
            fill_card(e, card, split_line(card, ln.text, long, w, e.full_name), params, w)
            i += 1
        if kw.rows is not None:
            for ln in data[i:]:
                w = Where(fname, ln.no, 1, max(1, len(ln.text)), ln.text)
                fill_row(e, kw.rows, split_line(kw.rows, ln.text, long, w, e.full_name), params, w)
            entries.append(e)
            return entries
        entries.append(e)
        if i >= len(data):
            return entries
        if not kw.repeat or not seq:
            ln = data[i]
            raise DeckError(f"too many cards: *{e.full_name} has {len(seq)} card(s)",
                            Where(fname, ln.no, 1, len(ln.text), ln.text), e.full_name,
                            expected="the next keyword (a line starting with '*')")


# ------------------------------------------------------------------------------------------------
# writer


def _header(card: Card) -> str:
    parts = []
    for k, f in enumerate(card.fields):
        w = f.write_width or f.width
        name = f.name.lower()
        parts.append(name.rjust(w - 2 if k == 0 else w) if len(card.fields) > 1 else name)
    return "$#" + "".join(parts)


def format_card(card: Card, values: list) -> str:
    """Fixed-format line of a card, or a free-format line if some value does not fit exactly."""
    if card.text and len(card.fields) == 1:
        v = values[0]
        return "" if v is None else str(v)
    texts = []
    for f, v in zip(card.fields, values):
        w = f.write_width or f.width
        s = format_value(f, v, w)
        if s is None:
            return _free(card, values)
        texts.append(s.ljust(w) if f.kind == "A" else s.rjust(w))
    return "".join(texts).rstrip()


def _free(card: Card, values: list) -> str:
    out = []
    for f, v in zip(card.fields, values):
        if v is None:
            out.append("")
        elif f.kind == "F":
            out.append(repr(float(v)))
        else:
            s = str(v)
            if "," in s:
                raise DeckError(f"value {s!r} of {f.name} contains a comma and does not fit its "
                                f"{f.width}-character field", Where(), None, f.name)
            out.append(s)
    while out and out[-1] == "":
        out.pop()
    return ",".join(out)


#: row keywords written for LS-DYNA (``convert --lsdyna``) in the manual's fixed columns, only their first
#: fields: *ELEMENT_SPH as NID I8, PID I8, MASS E16 (no NEND: the expanded deck has none), one particle a
#: line; a mass whose exact text is longer than 16 characters is rounded to the nearest that fits
#: (15 characters and a blank: 10 significant digits, relative change <= 5e-10).
LSDYNA_ROWS = {"ELEMENT_SPH": 3}


def lsdyna_row(card: Card, values: list, nfields: int) -> str:
    """One row in fixed columns, reals rounded to their width when they must be (see LSDYNA_ROWS)."""
    from .values import nearest_real

    out = []
    for f, v in zip(card.fields[:nfields], values[:nfields]):
        w = f.write_width or f.width
        # one column kept blank before a real, so the line also splits on whitespace
        out.append(nearest_real(float(v), w - 1).rjust(w) if f.kind == "F" else format_value(f, v, w).rjust(w))
    return "".join(out)


def _lsdyna_header(card: Card, nfields: int) -> str:
    return "$#" + "".join(f.name.lower().rjust((f.write_width or f.width) - (2 if k == 0 else 0))
                          for k, f in enumerate(card.fields[:nfields]))


def _entry_lines(e: Entry, headers: bool, lsdyna: bool = False) -> list[str]:
    kw = e.schema
    lines = [f"*{e.full_name}"]
    cards = e.present_cards()
    last = -1
    for k, c in enumerate(cards):
        nondefault = any(e.values.get(f.name, f.default) != f.default for f in c.fields)
        if not c.optional or nondefault:
            last = k
    for c in cards[: last + 1]:
        if headers:
            lines.append(_header(c))
        lines.append(format_card(c, [e.values.get(f.name, f.default) for f in c.fields]))
    if kw.rows is not None and e.rows:
        fixed = LSDYNA_ROWS.get(kw.name) if lsdyna and not e.options else None
        if fixed:
            if headers:
                lines.append(_lsdyna_header(kw.rows, fixed))
            lines += [lsdyna_row(kw.rows, list(r), fixed) for r in e.rows]
            return lines
        if headers:
            lines.append(_header(kw.rows))
        for r in e.rows:
            lines.append(format_card(kw.rows, list(r)))
    return lines


def _include_name(e: Entry, out_dir: str | os.PathLike | None) -> str | None:
    """The *INCLUDE line that replaces an entry from a top-level include file, or None to inline it."""
    if out_dir is None or e.origin is None:
        return None
    return os.path.relpath(e.origin[1], os.path.abspath(out_dir))


def dumps_k(deck: Deck, headers: bool = True, out_dir: str | os.PathLike | None = None,
            lsdyna: bool = False) -> str:
    """The deck as LS-DYNA keyword text, parameters substituted.

    With ``out_dir`` (the directory the text will be written to), entries that came from a file the
    main deck ``*INCLUDE``s are written as that ``*INCLUDE`` again (path relative to ``out_dir``);
    without it, or for YAML includes when ``lsdyna`` is set, they are written inline.
    """
    out = ["$ written by sphrun", "*KEYWORD"]
    if deck.title:
        out += ["*TITLE", deck.title[:80]]
    if deck.parameters:
        out.append("*PARAMETER")
        for name, v in deck.parameters.items():
            t = deck.parameter_types.get(name, type_letter(v))
            from .schema import Field

            vs = format_value(Field("V", "F" if t == "R" else "I" if t == "I" else "A"), v, 10)
            if len(name) > 9 or vs is None:
                out.append(f"{t} {name},{v!r}" if t == "R" else f"{t} {name},{v}")
            else:
                out.append(f"{t}{name:>9}" + (vs.ljust(10) if t == "C" else vs.rjust(10)))
    written: set[str] = set()
    for e in deck.entries:
        inc = _include_name(e, out_dir)
        if inc is not None and lsdyna and Path(inc).suffix.lower() in (".yaml", ".yml"):
            inc = None
        if inc is not None:
            if inc not in written:
                out += ["*INCLUDE", inc]
                written.add(inc)
            continue
        out += _entry_lines(e, headers, lsdyna)
    out.append("*END")
    return "\n".join(out) + "\n"


def write_k(deck: Deck, path: str | os.PathLike | io.TextIOBase, headers: bool = True,
            keep_includes: bool = True, lsdyna: bool = False) -> None:
    if isinstance(path, io.TextIOBase):
        path.write(dumps_k(deck, headers))
        return
    text = dumps_k(deck, headers, Path(path).parent if keep_includes else None, lsdyna)
    from ..fileio import atomic_write_text

    atomic_write_text(Path(path), text)


def _read_k_include(deck: Deck, path: Path, params: Params, stack: tuple, where: Where | None) -> None:
    _Reader(deck, params).read_checked(path, stack, where, top=False)


register_include_reader("k", _read_k_include)
