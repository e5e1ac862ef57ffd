"""`swingball bench overhead --quick`: frame times of all three ways and the floor at both
picture sizes, each row's distance from its floor, in the CSV and the markdown table."""

from __future__ import annotations

import csv

import pytest

from game.cli import main

pytestmark = pytest.mark.gl


def test_quick_overhead_bench_writes_rows_against_the_floor(tmp_path, capsys):
    assert main(["bench", "overhead", "--quick", "--out-dir", str(tmp_path)]) == 0
    with (tmp_path / "overhead.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [(r["width"], r["lights"]) for r in rows] == [
        ("64", "1"),
        ("64", "4"),
        ("1280", "1"),
        ("1280", "4"),
    ]
    for r in rows:
        floor = float(r["floor_ms"])
        assert floor > 0
        for m in ("moving", "still", "original"):
            ms = float(r[f"{m}_ms"])
            assert ms > 0 and abs(float(r[f"{m}_over_floor"]) / (ms / floor) - 1) < 0.01
    big = [r for r in rows if r["width"] == "1280"]
    # More lights, more floor: one more depth clear and the objects' taps per light.
    assert float(big[1]["floor_ms"]) > float(big[0]["floor_ms"])
    text = (tmp_path / "overhead.md").read_text()
    assert "**64x36**" in text and "**1280x720**" in text and "floor parts" in text
    out = capsys.readouterr().out
    assert "ms per added light" in out and "read-back" in out
