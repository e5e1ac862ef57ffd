"""The scripts in tools/ run from a checkout or an installed package alike: they import the
product (and libraries), never the tests, and do not edit sys.path to reach anything."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

TOOLS = sorted((Path(__file__).resolve().parents[2] / "tools").glob("*.py"))
TEST_HELPERS = {p.stem for p in Path(__file__).resolve().parents[1].rglob("*.py")}


@pytest.mark.parametrize("tool", TOOLS, ids=[t.name for t in TOOLS])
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
