"""The package's own imports form no cycle (module level and inside functions alike).

The graph is read from the source with :mod:`ast`, so nothing is imported:
an edge ``a -> b`` is any ``import`` or ``from ... import`` in module ``a``
that names module ``b`` of the package (or a name defined in ``b``'s
package, resolved to the submodule when one of that name exists). Imports of
a package's ``__init__`` by its own submodules are not edges: every
submodule import runs its parent's ``__init__`` first, so such an edge would
make every package a cycle.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import nhswim

ROOT = Path(nhswim.__file__).parent


def _modules(root: Path) -> dict[str, Path]:
    out = {}
    for path in root.rglob("*.py"):
        parts = ("nhswim", *path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _targets(module: str, node: ast.Import | ast.ImportFrom, is_pkg: bool) -> list[str]:
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    base = node.module or ""
    if node.level:
        parts = module.split(".")
        if not is_pkg:
            parts = parts[:-1]
        parts = parts[: len(parts) - (node.level - 1)]
        base = ".".join([*parts, base] if base else parts)
    return [base] + [f"{base}.{a.name}" for a in node.names]


def import_graph(root: Path = ROOT) -> dict[str, set[str]]:
    """``module -> modules of the package it imports`` (from the source, nothing run)."""
    mods = _modules(root)
    graph: dict[str, set[str]] = {}
    for name, path in mods.items():
        deps: set[str] = set()
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if not isinstance(node, ast.Import | ast.ImportFrom):
                continue
            for target in _targets(name, node, path.name == "__init__.py"):
                while target and target not in mods:
                    target = target.rpartition(".")[0]
                if target and target != name and not name.startswith(target + "."):
                    deps.add(target)
        graph[name] = deps
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_the_package_has_no_import_cycle():
    graph = import_graph()
    assert len(graph) > 100, "the walk found too few modules"
    assert cycles(graph) == []


@pytest.mark.parametrize(
    ("sources", "expected"),
    [
        # a function-level import closes the cycle as surely as a top-level one
        (
            {
                "__init__": "",
                "a": "from nhswim.b import f\n",
                "b": "def f():\n    from nhswim.a import g\n",
            },
            [["nhswim.a", "nhswim.b"]],
        ),
        # relative imports, and a name imported from a package resolved to its module
        (
            {
                "__init__": "",
                "p/__init__": "",
                "p/x": "from . import y\n",
                "p/y": "from nhswim.p import x\n",
            },
            [["nhswim.p.x", "nhswim.p.y"]],
        ),
        # a submodule importing its own package's __init__ is not a cycle
        ({"__init__": "from nhswim.a import f\n", "a": "import nhswim\n"}, []),
    ],
)
def test_the_cycle_finder_finds_cycles(tmp_path, sources, expected):
    for rel, text in sources.items():
        path = tmp_path / f"{rel}.py"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    assert cycles(import_graph(tmp_path)) == expected
