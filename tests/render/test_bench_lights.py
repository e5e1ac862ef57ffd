"""`swingball bench lights --quick`: writes the CSV (columns lights, ours_ms, original_ms first),
the markdown table and the plot."""

from __future__ import annotations

import csv

import pytest
from PIL import Image

from game.cli import main

pytestmark = pytest.mark.gl


def test_quick_lights_bench_writes_csv_markdown_and_plot(tmp_path, capsys):
    assert main(["bench", "lights", "--quick", "--out-dir", str(tmp_path)]) == 0
    with (tmp_path / "lights.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0][:3] == ["lights", "ours_ms", "original_ms"]
    assert [int(r[0]) for r in rows[1:]] == [1, 2, 4]
    assert all(float(r[1]) > 0 and float(r[2]) > 0 for r in rows[1:])
    assert rows[0][-1] == "ours_aa_off_ms" and all(float(r[-1]) > 0 for r in rows[1:])
    md = (tmp_path / "lights.md").read_text()
    assert "original / ours" in md and "antialias share" in md
    features = [line for line in md.splitlines() if line.startswith("| ") and " | 2 | " in line]
    assert {line.split(" | ")[0][2:] for line in features} >= {
        "antialiasing (off)",
        "tone map (none)",
        "sky and ground (solid)",
    }
    with Image.open(tmp_path / "lights.png") as im:
        assert im.size[0] > 300
    assert "per-light slope" in capsys.readouterr().out
