"""What the ``.k`` and YAML readers share: a deck file's text, the checks after a whole deck is
read, the unknown-keyword error and ``*INCLUDE`` (cycle check, reader chosen by suffix).

Neither reader imports the other: each registers here how it reads an included file of its syntax
(:func:`register_include_reader`, when its module is imported; ``sphrun.deck`` imports both), and
an include in either syntax goes through :func:`read_include`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from ..errors import DeckError, Where
from .deck import Deck, check_unique_ids
from .keywords.noeffect import UNSUPPORTED_PREFIXES
from .schema import REGISTRY
from .values import Params

K_SUFFIXES = (".k", ".key", ".dyn")
YAML_SUFFIXES = (".yaml", ".yml")

# read_into(deck, path, params, stack, where): read one included file; stack ends with its resolved path
IncludeReader = Callable[[Deck, Path, Params, tuple, Where | None], None]
_INCLUDE_READERS: dict[str, IncludeReader] = {}  # syntax ("k" or "yaml") -> its reader


def register_include_reader(syntax: str, read_into: IncludeReader) -> None:
    _INCLUDE_READERS[syntax] = read_into


def check_include_cycle(path: Path, stack: tuple, where: Where | None) -> Path:
    """The resolved ``path``; a DeckError if it is one of the files being read (``stack``)."""
    rp = path.resolve()
    if rp in stack:
        chain = " -> ".join(str(p) for p in stack + (rp,))
        raise DeckError(f"*INCLUDE cycle: {chain}", where or Where(str(path)), "INCLUDE", "FILENAME",
                        expected="include files that do not include themselves")
    return rp


def read_include(deck: Deck, path: Path, params: Params, stack: tuple, where: Where | None) -> None:
    """Read the included file ``path`` into ``deck``: YAML by its suffix, else a keyword file."""
    rp = check_include_cycle(path, stack, where)
    syntax = "yaml" if path.suffix.lower() in YAML_SUFFIXES else "k"
    _INCLUDE_READERS[syntax](deck, path, params, stack + (rp,), where)


#: the largest deck file sphrun reads (bytes); a deck or include beyond it is refused before reading
MAX_DECK_BYTES = 2 * 1024 ** 3


def read_text(path: Path, where: Where | None = None) -> str:
    """Read a deck file as text (UTF-8, or Latin-1 as LS-DYNA decks often are).

    Only regular files are read (a FIFO, a device such as /dev/zero or a socket would hang or fill
    the memory), and at most :data:`MAX_DECK_BYTES`."""
    import stat

    at = where or Where(str(path))
    try:
        info = path.stat()
    except FileNotFoundError:
        raise DeckError(f"file not found: {path}", at) from None
    except OSError as exc:
        raise DeckError(f"cannot read {path}: {exc.strerror}", at) from None
    if stat.S_ISDIR(info.st_mode):
        raise DeckError(f"is a directory, not a deck file: {path}", at)
    if not stat.S_ISREG(info.st_mode):
        raise DeckError(f"{path} is not a regular file (a device, FIFO or socket): sphrun reads decks only from "
                        "regular files", at, expected="a deck file")
    if info.st_size > MAX_DECK_BYTES:
        raise DeckError(f"{path} is {info.st_size / 1024 ** 3:.1f} GiB, above the limit of "
                        f"{MAX_DECK_BYTES / 1024 ** 3:g} GiB for one deck file", at, expected="a smaller deck file")
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_DECK_BYTES + 1)
    except OSError as exc:
        raise DeckError(f"cannot read {path}: {exc.strerror}", at) from None
    if len(data) > MAX_DECK_BYTES:  # it grew while being read
        raise DeckError(f"{path} is above the limit of {MAX_DECK_BYTES / 1024 ** 3:g} GiB for one deck file", at,
                        expected="a smaller deck file")
    if b"\x00" in data:
        raise DeckError(f"{path} is not a text file", where or Where(str(path)))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def finish(deck: Deck, params: Params, types: dict[str, str]) -> None:
    """Checks common to every deck after reading: not empty, unique ids; record parameters."""
    if not deck.entries:
        raise DeckError("the deck is empty: it defines no keyword entries", Where(deck.source),
                        expected="at least one keyword such as *PART, *NODE or *CONTROL_TERMINATION")
    check_unique_ids(deck)
    deck.parameters = params.as_dict()
    deck.parameter_types = {n: types.get(n.lower(), type_letter(v)) for n, v in deck.parameters.items()}


def type_letter(v) -> str:
    return "I" if isinstance(v, int) else "R" if isinstance(v, float) else "C"


def unknown_keyword(name: str, where: Where) -> DeckError:
    """Error for a keyword the schema does not have: a likely typo, or known but unsupported."""
    base = name.upper()
    ranked = sorted(REGISTRY.keywords, key=lambda k: _distance(k, base))
    if _distance(ranked[0], base) <= max(2, len(base) // 8):
        return DeckError(f"unknown keyword *{base}", where, base,
                         expected=f"*{ranked[0]}? (see 'sphrun cards' for every keyword)")
    if any(base.startswith(p) for p in UNSUPPORTED_PREFIXES + ("PARAMETER_", "INCLUDE_")):
        return DeckError(f"*{base} is an LS-DYNA keyword sphrun does not support", where, base,
                         expected="a keyword listed by 'sphrun cards'")
    return DeckError(f"unknown keyword *{base}", where, base,
                     expected="a keyword listed by 'sphrun cards' (closest: " + ", ".join(ranked[:3]) + ")")


def _distance(a: str, b: str) -> int:
    """Levenshtein distance (short strings), for 'did you mean' hints."""
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i]
        for j, cb in enumerate(b, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb)))
        prev = cur
    return prev[-1]
