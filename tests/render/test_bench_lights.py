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
    assert "original / ours" in (tmp_path / "lights.md").read_text()
    with Image.open(tmp_path / "lights.png") as im:
        assert im.size[0] > 300
    assert "per-light slope" in capsys.readouterr().out
