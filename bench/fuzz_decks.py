"""Fuzzing at scale (issue #18): mutated copies of the shipped decks through the whole command line.

A seeded mutator (:func:`mutate`) takes one of the shipped decks (``decks/*.yaml``, ``decks/*.k``,
``tests/data/decks/*.k``; the bar decks at a coarse pitch so that building stays cheap) and applies
1-4 mutations: a number replaced by an extreme or malformed one (0, -1, 1e300, 1e-300, nan, inf,
2e9, 1.5, blank, a word), a line deleted, duplicated or swapped, characters inserted, deleted or
replaced (separators, quotes, YAML flow characters, non-ASCII, a YAML surrogate escape), the text
cut at a random place, or a keyword name changed. Each mutated deck is written next to a copy of
``decks/materials`` (so its includes resolve) and given to ``sphrun check``; every ``convert_every``-th
also to ``sphrun convert`` (to the other syntax), every ``run_every``-th to ``sphrun run`` with
``ENDCYC=3 --no-fields``. The commands run in-process through :func:`sphrun.cli.main`.

An outcome is good when the command returns 0, 2 or 3 and, for 2 and 3, printed a message on
stderr; anything escaping ``main`` (a traceback) or a silent failure is bad and is kept (deck text,
command, exception) under ``--keep DIR``. Usage::

    nice -n 10 python bench/fuzz_decks.py --count 10000 --seed 1 [--run-every 50] [--keep DIR]

prints one JSON document with the counts. ``tests/unit/test_fuzz_decks.py`` runs a small slice of
it in the normal tests, and the full count behind the ``fuzz`` marker.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import random
import re
import shutil
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COARSE = {"PITCH: 1.0": "PITCH: 2.5", "NX: 100, NY: 8, NZ: 8": "NX: 20, NY: 2, NZ: 2",
          "NCORE: 4, MRING: 3, KLAYER: 40": "NCORE: 2, MRING: 1, KLAYER: 8"}
NUMBERS = ["0", "-1", "1e300", "-1e300", "1e-300", "nan", "inf", "-inf", "2e9", "1.5", "", "abc", "1e", "0x10",
           "99999999999999999999", "-0", "1,5", "1e-30", "3.0e+3000"]
PIECES = list(",:;{}[]'\"#&*$!|>-_ \t\n.+-eE0123456789") + ["é", "\u2028", "\\ud800", "\"\\ud800\"", "\x00", "NODE",
                                                            "*PART", "&x", "!!python/object", "<<", "~"]
_NUM = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eEdD][-+]?\d+)?")


def sources() -> list[tuple[str, str]]:
    """(name, text) of the shipped decks the mutator starts from (bar decks coarsened)."""
    out = []
    for p in sorted((ROOT / "decks").glob("*.yaml")) + sorted((ROOT / "decks").glob("*.k")) + \
            sorted((ROOT / "tests" / "data" / "decks").glob("*.k")):
        text = p.read_text()
        for a, b in COARSE.items():
            text = text.replace(a, b)
        out.append((p.name, text))
    return out


def mutate(text: str, rng: random.Random) -> str:
    """1-4 random mutations of ``text`` (see the module docstring)."""
    for _ in range(rng.choice((1, 1, 1, 2, 3, 4))):
        op = rng.randrange(8)
        lines = text.split("\n")
        if op == 0:  # a number
            spans = [m.span() for m in _NUM.finditer(text)]
            if spans:
                a, b = rng.choice(spans)
                text = text[:a] + rng.choice(NUMBERS) + text[b:]
        elif op == 1 and len(lines) > 1:
            del lines[rng.randrange(len(lines))]
            text = "\n".join(lines)
        elif op == 2:
            i = rng.randrange(len(lines))
            lines.insert(i, lines[i])
            text = "\n".join(lines)
        elif op == 3 and len(lines) > 1:
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
            text = "\n".join(lines)
        elif op == 4:
            i = rng.randrange(len(text) + 1)
            text = text[:i] + rng.choice(PIECES) + text[i:]
        elif op == 5 and text:
            i = rng.randrange(len(text))
            text = text[:i] + (rng.choice(PIECES) if rng.random() < 0.5 else "") + text[i + 1:]
        elif op == 6 and text:
            text = text[: rng.randrange(len(text))]
        elif op == 7:
            words = list(re.finditer(r"\b[A-Z][A-Z_]{3,}\b", text))
            if words:
                m = rng.choice(words)
                w = m.group(0)
                w2 = rng.choice([w[:-1], w + "_X", w.lower(), w.replace("_", "", 1), "SPHRUN_" + w])
                text = text[: m.start()] + w2 + text[m.end():]
    return text


def _call(args: list[str]) -> tuple[int | None, str, str | None]:
    """(exit code, stderr, traceback text or None) of ``sphrun ARGS`` in-process."""
    from sphrun import log
    from sphrun.cli import main

    log.reset(echo=False)
    err = io.StringIO()
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
            code = main(args)
    except BaseException:  # noqa: BLE001 - the point: anything escaping the command line
        return None, err.getvalue(), traceback.format_exc()
    finally:
        log.reset()  # warnings echo again (as without the harness)
    return code, err.getvalue(), None


def fuzz(count: int, seed: int = 1, run_every: int = 50, convert_every: int = 10, keep: Path | None = None,
         progress=None) -> dict:
    """Run ``count`` mutated decks (see the module docstring); returns the counts."""
    import numba

    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    rng = random.Random(seed)
    srcs = sources()
    counts = {"decks": 0, "commands": 0, "exit": {}, "by_command": {}, "bad": 0, "seed": seed}
    bad_cases = []
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="sphrun-fuzz-") as tmp:
        work = Path(tmp)
        shutil.copytree(ROOT / "decks" / "materials", work / "materials")
        shutil.copytree(ROOT / "tests" / "data" / "decks" / "inc", work / "inc")
        for k in range(count):
            name, text = rng.choice(srcs)
            deck = work / f"d{k % 7}{Path(name).suffix}"
            deck.write_text(mutate(text, rng), encoding="utf-8", errors="surrogatepass")
            cmds = [["check", str(deck)]]
            if k % convert_every == 0:
                other = ".k" if deck.suffix != ".k" else ".yaml"
                cmds.append(["convert", str(deck), str(work / f"conv{other}")])
            if run_every and k % run_every == 0:
                out = work / "out"
                shutil.rmtree(out, ignore_errors=True)
                cmds.append(["run", str(deck), "-o", str(out), "--quiet", "--no-fields", "--threads", "2",
                             "--set", "CONTROL_TERMINATION.ENDCYC=3"])
            counts["decks"] += 1
            for args in cmds:
                code, err, tb = _call(args)
                counts["commands"] += 1
                key = "traceback" if tb else str(code)
                counts["exit"][key] = counts["exit"].get(key, 0) + 1
                per = counts["by_command"].setdefault(args[0], {})
                per[key] = per.get(key, 0) + 1
                silent = tb is None and code in (2, 3) and not err.strip()
                if tb or silent or code not in (0, 2, 3):
                    counts["bad"] += 1
                    bad_cases.append({"k": k, "source": name, "command": args[0], "code": code,
                                      "traceback": tb, "stderr": err[-2000:], "deck": deck.read_text(errors="replace")})
            if progress and (k + 1) % 500 == 0:
                progress(f"{k + 1} decks, {counts['bad']} bad, {time.perf_counter() - t0:.0f} s")
    counts["wall_s"] = round(time.perf_counter() - t0, 1)
    counts["bad_cases"] = [{k: v for k, v in b.items() if k != "deck"} for b in bad_cases[:20]]
    if keep is not None and bad_cases:
        keep.mkdir(parents=True, exist_ok=True)
        for b in bad_cases:
            (keep / f"bad_{b['k']}_{b['command']}.json").write_text(json.dumps(b, indent=1))
    return counts


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--run-every", type=int, default=50)
    ap.add_argument("--convert-every", type=int, default=10)
    ap.add_argument("--keep", type=Path, default=None, help="folder for the bad cases (deck, command, traceback)")
    a = ap.parse_args(argv)
    res = fuzz(a.count, a.seed, a.run_every, a.convert_every, a.keep,
               progress=lambda m: print(m, file=sys.stderr, flush=True))
    print(json.dumps(res, indent=1))
    return 1 if res["bad"] else 0


if __name__ == "__main__":
    sys.exit(main())
