"""The package's layout rules (docs/architecture.md, design.md §6), read from the modules' own imports.

Every ``import`` / ``from ... import`` of a module counts, at module level or inside a function (a
deferred import is still a dependency). A target is resolved to the longest module of the package
it names (``from ..kernels import theta`` -> ``sphrun.kernels``; ``from . import checks`` inside
``sphrun/kernels/`` -> ``sphrun.kernels.checks``).

* no import cycle between modules; a package ``__init__`` importing its own submodules is not one;
* ``sphrun.post`` (reads result files) imports nothing of the solver side: ``solver``, ``sph``,
  ``fem``, ``materials``, ``contact``;
* ``sphrun.kernels`` is a package and imports nothing of ``deck``, ``model``, ``solver``;
* the loose top-level modules it replaced are gone (no shims);
* no function longer than 150 lines, no class longer than 300, except an explicit list of today's
  violators that may only shrink.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "sphrun"

MAX_FUNCTION_LINES = 150
MAX_CLASS_LINES = 300
# Known violators of the size limits (may only shrink; empty since the physics-core split)
SIZE_ALLOWLIST: set[str] = set()


def modules(pkg: Path) -> dict[str, Path]:
    """Dotted module name -> file, for every module of the package at ``pkg``."""
    out = {}
    for p in sorted(pkg.rglob("*.py")):
        parts = list(p.relative_to(pkg.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = p
    return out


def imports(name: str, path: Path) -> set[str]:
    """Every dotted name the module ``name`` imports (relative imports made absolute)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            out.add(target)
            out.update(f"{target}.{a.name}" for a in node.names)
    return out


def import_graph(pkg: Path) -> dict[str, set[str]]:
    """Module -> the package's modules it imports (not itself; a package not its own submodules)."""
    mods = modules(pkg)

    def resolve(target: str) -> str | None:
        while target and target not in mods:
            target = target.rpartition(".")[0]
        return target or None

    graph = {}
    for name, path in mods.items():
        targets = {resolve(t) for t in imports(name, path)} - {None, name}
        graph[name] = {t for t in targets if not t.startswith(name + ".")}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def under(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


def layer_breaks(graph: dict[str, set[str]], layer: str, forbidden: tuple[str, ...]) -> list[str]:
    return sorted(f"{m} imports {t}" for m, ts in graph.items() if under(m, layer)
                  for t in ts if any(under(t, f) for f in forbidden))


def oversized(pkg: Path) -> dict[str, int]:
    """'path:Qual.name' -> length in lines of every function over 150 and class over 300 lines."""
    out = {}

    def visit(node, path: str, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                qual = prefix + child.name
                lines = child.end_lineno - child.lineno + 1
                limit = MAX_CLASS_LINES if isinstance(child, ast.ClassDef) else MAX_FUNCTION_LINES
                if lines > limit:
                    out[f"{path}:{qual}"] = lines
                visit(child, path, qual + ".")
            else:
                visit(child, path, prefix)

    for p in sorted(pkg.rglob("*.py")):
        visit(ast.parse(p.read_text(), str(p)), p.relative_to(pkg.parent).as_posix(), "")
    return out


# ------------------------------------------------------------------------------------- the rules
@pytest.fixture(scope="module")
def graph():
    return import_graph(PKG)


def test_no_import_cycle(graph):
    assert cycles(graph) == []


POST_FORBIDDEN = ("sphrun.solver", "sphrun.sph", "sphrun.fem", "sphrun.materials", "sphrun.contact")
KERNELS_FORBIDDEN = ("sphrun.deck", "sphrun.model", "sphrun.solver")


def test_post_imports_no_solver_module(graph):
    assert any(under(m, "sphrun.post") for m in graph)
    assert layer_breaks(graph, "sphrun.post", POST_FORBIDDEN) == []


def test_kernels_is_a_package_below_deck_model_and_solver(graph):
    assert (PKG / "kernels" / "__init__.py").is_file()
    assert not (PKG / "kernels.py").exists()
    assert {"sphrun.kernels.functions", "sphrun.kernels.checks", "sphrun.kernels.names"} <= set(graph)
    assert layer_breaks(graph, "sphrun.kernels", KERNELS_FORBIDDEN) == []
    # the one kernel name table: the deck schema reads it from the kernels, never the reverse
    assert "sphrun.kernels.names" in graph["sphrun.deck.keywords.section"]


def test_old_loose_modules_are_gone():
    old = ("kernels.py", "kernel_checks.py", "kernel_plots.py", "kernels_names.py", "cli.py",
           "cli_kernels.py", "render.py", "validate.py", "bench.py", "cards.py")
    assert [n for n in old if (PKG / n).exists()] == []


def test_functions_and_classes_are_short():
    big = oversized(PKG)
    assert sorted(set(big) - SIZE_ALLOWLIST) == [], "new oversized functions or classes"
    # an allowlisted one that was split (or renamed) must leave the list
    assert sorted(SIZE_ALLOWLIST - set(big)) == [], "remove these from SIZE_ALLOWLIST"


# --------------------------------------------------------------- the checks see what they look for
def test_checks_find_a_cycle_a_layer_break_and_a_long_function(tmp_path):
    pkg = tmp_path / "toy"
    for d in ("post", "solver", "kernels"):
        (pkg / d).mkdir(parents=True)
    files = {
        "__init__.py": "",
        "post/__init__.py": "from . import metrics\n",  # a package importing its submodule: no cycle
        "post/metrics.py": "def f():\n    from ..solver.loop import run\n",
        "solver/__init__.py": "",
        "solver/loop.py": "from .. import a\n\ndef run():\n" + "    x = 1\n" * 150,
        "kernels/__init__.py": "from .functions import w\n",
        "kernels/functions.py": "import numpy as np\n\nclass K:\n    def w(self):\n        pass\n",
        "a.py": "from .b import g\n",
        "b.py": "import toy.a\n\ndef g():\n    pass\n",
    }
    for rel, text in files.items():
        (pkg / rel).write_text(text)
    g = import_graph(pkg)
    assert cycles(g) == [["toy.a", "toy.b"]]
    assert layer_breaks(g, "toy.post", ("toy.solver",)) == ["toy.post.metrics imports toy.solver.loop"]
    assert layer_breaks(g, "toy.kernels", ("toy.solver",)) == []
    assert g["toy.kernels"] == set() and g["toy.kernels.functions"] == set()
    assert oversized(pkg) == {"toy/solver/loop.py:run": 151}
