"""The import graph of `game`, read from the source with `ast`: no module imports another's
private (underscored) name, and the modules' own imports form no circle.

An import counts for the circle when it runs as the module is imported: at module level or in
a class body, not inside a function (a deferred import) nor under `if TYPE_CHECKING:`. A module
outside a package loads the package's `__init__` first, so that counts too. Every import
counts for the private names, wherever it stands."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

Modules = dict[str, Path]


def modules_under(root: Path, package: str) -> Modules:
    """Every module of the package in `root / package`, by dotted name."""
    out = {}
    for path in sorted((root / package).rglob("*.py")):
        parts = path.relative_to(root).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _run_at_import(body: list[ast.stmt]) -> Iterator[ast.Import | ast.ImportFrom]:
    """The import statements that run while the module is imported."""
    for node in body:
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
        elif isinstance(node, ast.If):
            if not _is_type_checking(node.test):
                yield from _run_at_import(node.body)
            yield from _run_at_import(node.orelse)
        elif isinstance(node, ast.Try):
            for block in (node.body, node.orelse, node.finalbody):
                yield from _run_at_import(block)
            for handler in node.handlers:
                yield from _run_at_import(handler.body)
        elif isinstance(node, ast.With | ast.ClassDef):
            yield from _run_at_import(node.body)


def _source(modules: Modules, module: str, node: ast.ImportFrom) -> str:
    """The dotted module a `from ... import` reads from, relative imports resolved."""
    if not node.level:
        return node.module or ""
    package = module.split(".")
    if modules[module].name != "__init__.py":
        package = package[:-1]
    base = package[: len(package) - node.level + 1]
    return ".".join([*base, node.module] if node.module else base)


def _targets(modules: Modules, module: str, node: ast.Import | ast.ImportFrom) -> Iterator[str]:
    """The modules of `modules` an import statement loads: a name from a package that is a
    module of its own counts as that module, and a module outside the importer's packages
    loads its packages' `__init__` first."""
    if isinstance(node, ast.Import):
        names = [alias.name for alias in node.names]
    else:
        source = _source(modules, module, node)
        names = [
            f"{source}.{alias.name}" if f"{source}.{alias.name}" in modules else source
            for alias in node.names
        ]
    own = {".".join(module.split(".")[:i]) for i in range(1, module.count(".") + 2)}
    for name in names:
        parts = name.split(".")
        loaded = {".".join(parts[:i]) for i in range(1, len(parts) + 1)}
        yield from (n for n in loaded - own if n in modules)


def import_graph(modules: Modules) -> dict[str, set[str]]:
    """Each module's modules loaded while it is imported."""
    graph: dict[str, set[str]] = {}
    for module, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        graph[module] = {
            target
            for node in _run_at_import(tree.body)
            for target in _targets(modules, module, node)
        }
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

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
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(found)


def private_imports(modules: Modules, package: str) -> list[str]:
    """`from <package>.x import _name` in any module but x itself, as `module:line name`."""
    found = []
    for module, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        for node in ast.walk(tree):
            if not isinstance(node, ast.ImportFrom):
                continue
            source = _source(modules, module, node)
            if source.split(".")[0] != package or source == module:
                continue
            for alias in node.names:
                if alias.name.startswith("_") and not alias.name.startswith("__"):
                    found.append(f"{module}:{node.lineno} {alias.name}")
    return found


def _package(root: Path, files: dict[str, str]) -> Modules:
    for name, text in files.items():
        path = root / "pkg" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return modules_under(root, "pkg")


def test_the_walk_finds_circles_as_python_would_meet_them(tmp_path: Path) -> None:
    modules = _package(
        tmp_path,
        {
            "__init__.py": "",
            # a -> b -> a, one side written relative and one under `try`
            "a.py": "from pkg.b import thing\n",
            "b.py": "try:\n    from . import a\nexcept ImportError:\n    pass\n",
            # deferred and type-only imports make no circle
            "c.py": "from pkg.d import x\n",
            "d.py": (
                "from typing import TYPE_CHECKING\n"
                "if TYPE_CHECKING:\n    from pkg.c import y\n"
                "def f():\n    from pkg.c import z\n"
            ),
            # a package's __init__ runs before its module: e -> sub.m -> sub -> e
            "e.py": "import pkg.sub.m\n",
            "sub/__init__.py": "from pkg import e\n",
            "sub/m.py": "",
        },
    )
    graph = import_graph(modules)
    assert graph["pkg.b"] == {"pkg.a"} and graph["pkg.c"] == {"pkg.d"} and not graph["pkg.d"]
    assert graph["pkg.e"] == {"pkg.sub", "pkg.sub.m"}
    assert cycles(graph) == [["pkg.a", "pkg.b"], ["pkg.e", "pkg.sub"]]


def test_the_walk_finds_private_names_imported(tmp_path: Path) -> None:
    modules = _package(
        tmp_path,
        {
            "__init__.py": "from __future__ import annotations\n",
            "a.py": "_hidden = 1\n__all__ = []\n",
            "b.py": "from pkg.a import _hidden, __all__\nfrom os import _exit\n",
            "c.py": "def f():\n    from .a import _hidden\n",
        },
    )
    assert private_imports(modules, "pkg") == ["pkg.b:1 _hidden", "pkg.c:2 _hidden"]


@pytest.mark.parametrize(
    ("graph", "expected"),
    [
        ({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}, [["a", "b", "c"]]),
        ({"a": {"b"}, "b": set(), "c": {"b"}}, []),
        ({"a": {"b"}, "b": {"a"}, "c": {"d"}, "d": {"c"}}, [["a", "b"], ["c", "d"]]),
    ],
)
def test_the_cycle_finder_finds_circles(
    graph: dict[str, set[str]], expected: list[list[str]]
) -> None:
    assert cycles(graph) == expected


def test_the_graph_of_game_has_its_modules_and_edges() -> None:
    graph = import_graph(modules_under(REPO, "game"))
    assert {"game", "game.cli", "game.systems.hud.panel", "game.world.world"} <= set(graph)
    assert "game.systems.hud.widgets" in graph["game.systems.hud.panel"]
    # Named only for types: no edge.
    assert "game.systems.render.profile" not in graph["game.systems.hud.panel_plots"]


def test_no_import_circle_in_game() -> None:
    assert cycles(import_graph(modules_under(REPO, "game"))) == []


def test_no_private_name_is_imported_across_modules_of_game() -> None:
    assert private_imports(modules_under(REPO, "game"), "game") == []
