"""The deck layer: one card schema (``schema`` + ``keywords``), two syntaxes (``kfile``, ``yamlfile``).

Use :func:`load_deck` to read either syntax by file suffix, :func:`save_deck` to write either.
"""

from __future__ import annotations

import os
from pathlib import Path

from . import keywords  # noqa: F401  (fills the registry)
from ..errors import DeckError, Where
from .deck import Deck, Entry
from .kfile import dumps_k, read_k, write_k
from .reader import K_SUFFIXES, YAML_SUFFIXES
from .schema import REGISTRY
from .values import Params
from .yamlfile import dumps_yaml, read_yaml, write_yaml

__all__ = ["Deck", "Entry", "REGISTRY", "load_deck", "save_deck", "dumps_k", "dumps_yaml", "syntax_of"]


def syntax_of(path: str | os.PathLike) -> str:
    suf = Path(path).suffix.lower()
    if suf in K_SUFFIXES:
        return "k"
    if suf in YAML_SUFFIXES:
        return "yaml"
    raise DeckError(f"cannot tell the deck syntax of {path} from its suffix {suf or '(none)'}",
                    Where(str(path)), expected="a .k, .key or .dyn keyword file or a .yaml/.yml deck")


def load_deck(path: str | os.PathLike, params: dict | None = None) -> Deck:
    """Read a deck (either syntax); ``params`` override ``*PARAMETER`` values (``--param``)."""
    p = Params(params)
    if syntax_of(path) == "k":
        return read_k(path, p)
    return read_yaml(path, p)


def save_deck(deck: Deck, path: str | os.PathLike, lsdyna: bool = False) -> None:
    """Write a deck; entries from the main deck's include files stay *INCLUDEs (relative paths)."""
    if syntax_of(path) == "k":
        write_k(deck, path, lsdyna=lsdyna)
    else:
        write_yaml(deck, path)
