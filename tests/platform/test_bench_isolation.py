"""The product never loads the measurement code: importing every module of `game` outside
`game.bench` (the `swingball bench` command's own module included) leaves `game.bench` out of
sys.modules. One fresh interpreter, so nothing imported by other tests hides an import."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
GAME = REPO / "game"


def product_modules() -> list[str]:
    """Every module of the `game` package outside `game.bench`, by its dotted name."""
    names = []
    for path in sorted(GAME.rglob("*.py")):
        parts = path.relative_to(REPO).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if parts[:2] == ("game", "bench") or parts[-1] == "__main__":
            continue
        names.append(".".join(parts))
    return names


def test_the_list_covers_the_product_and_leaves_the_benches_out() -> None:
    names = product_modules()
    assert {"game", "game.cli", "game.commands.bench", "game.systems.render.system"} <= set(names)
    assert not [n for n in names if n.startswith("game.bench")]
    assert (GAME / "bench" / "lights.py").is_file()


def test_importing_every_product_module_never_imports_the_bench_package() -> None:
    code = (
        "import importlib, sys\n"
        "import pyglet\n"
        "pyglet.options['headless'] = True\n"
        f"for name in {product_modules()!r}:\n"
        "    importlib.import_module(name)\n"
        "loaded = sorted(m for m in sys.modules if m.split('.')[:2] == ['game', 'bench'])\n"
        "print(len([m for m in sys.modules if m.startswith('game')]), loaded)\n"
    )
    env = dict(os.environ, PYTHONPATH=str(REPO))
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO, env=env, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    count, loaded = proc.stdout.split(" ", 1)
    assert int(count) >= len(product_modules())
    assert loaded.strip() == "[]", f"product modules import the measurement code: {loaded}"


def _imports() -> dict[str, set[str]]:
    """Module -> the `game` modules it imports (anywhere in it, function bodies included)."""
    modules = {}
    for path in GAME.rglob("*.py"):
        parts = path.relative_to(REPO).with_suffix("").parts
        modules[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
            else:
                continue
            graph[name] |= {t for t in targets if t in modules and t != name}
    return graph


def _reaches(graph: dict[str, set[str]], start: str, goal: str) -> bool:
    seen, todo = set(), [start]
    while todo:
        here = todo.pop()
        if here == goal:
            return True
        if here not in seen:
            seen.add(here)
            todo += graph[here]
    return False


def test_no_import_circle_runs_through_the_bench_package_or_the_config() -> None:
    graph = _imports()
    assert graph["game.bench.overhead"] >= {"game.bench.lights"}  # the graph sees imports
    mine = [m for m in graph if m.startswith(("game.bench", "game.config"))]
    circles = [(m, t) for m in mine for t in graph[m] if t != m and _reaches(graph, t, m)]
    assert circles == [], f"import circles: {circles}"
