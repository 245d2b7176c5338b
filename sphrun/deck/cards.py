"""The schema as tables: ``sphrun cards`` and the generated ``docs/cards.md`` (docs never drift)."""

from __future__ import annotations

from .schema import REGISTRY, Card, Keyword


def _default_text(f) -> str:
    if f.default is None:
        return "required" if f.required else "-"
    return repr(f.default) if isinstance(f.default, str) else f"{f.default:g}" if isinstance(f.default, float) else str(f.default)


def _allowed(f) -> str:
    if f.choices is not None:
        s = ", ".join(str(c) for c in f.choices)
        if f.names:
            s += "; names: " + ", ".join(n for n, _ in f.names)
        return s
    if f.gt is not None:
        return f"> {f.gt:g}"
    if f.ge is not None:
        return f">= {f.ge:g}"
    return ""


def card_rows(c: Card) -> list[tuple[str, str, str, str, str, str]]:
    """(field, columns, kind, default, allowed, doc) for each field of a card."""
    out = []
    for f, c0, c1 in c.columns():
        width = f"{c0}-{c1}" if not (c.text and len(c.fields) == 1) else f"{c0}-"
        out.append((f.name, width, f.kind + str(f.width), _default_text(f), _allowed(f), f.doc))
    return out


def keyword_cards(kw: Keyword) -> list[tuple[str, Card]]:
    """(heading, card) pairs in reading order, options labelled."""
    out = []
    for o in kw.options:
        if o.where == "pre":
            out += [(f"_{o.name}: {c.label}", c) for c in o.cards]
    for c in kw.cards:
        extra = " (optional)" if c.optional else f" (only if {c.when})" if c.when else ""
        out.append((c.label + extra, c))
    for o in kw.options:
        if o.where == "post":
            out += [(f"_{o.name}: {c.label}", c) for c in o.cards]
    if kw.rows is not None:
        out.append((kw.rows.label + " (repeated until the next keyword)", kw.rows))
    return out


def markdown() -> str:
    lines = ["# Keyword cards", "",
             "Generated from sphrun's card schema (`sphrun cards KEYWORD` shows the same); do not edit by hand.",
             "Columns are 1-based and inclusive in standard fixed format (long format: every field 20 wide).",
             ""]
    for group in sorted({k.group for k in REGISTRY}):
        lines += [f"## {group}", ""]
        for kw in sorted((k for k in REGISTRY if k.group == group), key=lambda k: k.name):
            title = f"### *{kw.name}"
            if kw.aliases:
                title += " (alias " + ", ".join("*" + a for a in kw.aliases) + ")"
            lines += [title, "", kw.doc, ""]
            if kw.options:
                lines += ["Options: " + ", ".join("_" + o.name for o in kw.options), ""]
            if kw.repeat:
                lines += ["The card set may repeat within one keyword block.", ""]
            if kw.effect == "noeffect":
                lines += ["Accepted with **no effect** in sphrun.", ""]
            for head, c in keyword_cards(kw):
                lines += [f"**{head}**", "", "| field | columns | type | default | allowed | meaning |",
                          "|---|---|---|---|---|---|"]
                for r in card_rows(c):
                    lines.append("| " + " | ".join(x.replace("|", "\\|") for x in r) + " |")
                lines.append("")
    return "\n".join(lines).rstrip() + "\n"
