"""docs/scene-format.md is the page `tools/scene_docs.py` generates from the schema."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from game.config.params import Kind, Param
from game.config.schema import PARAMS, SECTIONS
from scene_docs import PAGE, TABLES, scene_format, table

ROOT = Path(__file__).resolve().parents[2]


def test_the_committed_page_is_the_generated_one() -> None:
    committed = (ROOT / "docs" / "scene-format.md").read_text(encoding="utf-8")
    assert PAGE == ROOT / "docs" / "scene-format.md"
    assert committed == scene_format(), "run: python tools/scene_docs.py"


def test_the_check_command_agrees() -> None:
    proc = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "scene_docs.py"), "--check"],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_a_row_says_what_its_declaration_says() -> None:
    """One hand-made declaration, its row read cell by cell."""
    p = Param(
        Kind.NUMBER,
        0.5,
        lo=0.1,
        hi=2.0,
        factor=1.5,
        unit="m",
        help="a | b",
        section="x",
        key="k",
        only="pendulum",
    )
    row = table((p,)).splitlines()[2]
    assert row == "| `k` | `0.5` | 0.1..2 | x1.5 | m |  | *pendulum*: a \\| b |"


def test_every_declared_key_has_its_row_under_its_table() -> None:
    page = scene_format()
    assert set(TABLES) == set(SECTIONS)
    for p in PARAMS.values():
        if not p.saved:
            assert f"`{p.path}` ({p.help})" in " ".join(page.split()), p.path
            continue
        heading = page.index(f"## {TABLES[p.section][0]}\n")
        rows = page[heading:].split("\n## ", 1)[0]
        assert f"\n| `{p.key}" in rows, p.path
