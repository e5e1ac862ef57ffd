"""The scripts in tools/ and the measurement scripts in game/bench/ (`python -m game.bench.NAME`)
run from a checkout or an installed package alike: they import the product, libraries and
(tools/) each other by name, never the tests, and do not edit sys.path to reach anything."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
TOOLS = sorted((REPO / "tools").glob("*.py")) + sorted((REPO / "game" / "bench").rglob("*.py"))
TEST_HELPERS = {p.stem for p in Path(__file__).resolve().parents[1].rglob("*.py")}


@pytest.mark.parametrize("tool", TOOLS, ids=[t.relative_to(REPO).as_posix() for t in TOOLS])
def test_tool_imports_only_the_product_and_libraries(tool: Path) -> None:
    tree = ast.parse(tool.read_text(encoding="utf-8"))
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imported |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            imported.add(node.module.split(".")[0])
        elif isinstance(node, ast.Attribute) and node.attr == "path":
            assert not (isinstance(node.value, ast.Name) and node.value.id == "sys"), (
                f"{tool.name} edits or reads sys.path"
            )
    assert "tests" not in imported
    assert imported & TEST_HELPERS == set(), f"{tool.name} imports a test helper"


def test_the_scripts_that_left_tools_run_as_modules_of_the_bench_package() -> None:
    """The benches and soaks once in tools/ are modules of game.bench with a main()."""
    names = {t.relative_to(REPO).as_posix() for t in TOOLS}
    assert not [n for n in names if n.startswith(("tools/bench_", "tools/soak_"))]
    for name in ("colliders", "framing", "hands", "mesh_load", "soak/run_app", "soak/run_physics"):
        source = (REPO / "game" / "bench" / f"{name}.py").read_text(encoding="utf-8")
        assert "def main(" in source and 'if __name__ == "__main__":' in source, name
