"""`swingball bench app --quick`: the app's whole frame per configuration (panel closed and
open, scale 1.0 and auto), written as CSV and markdown with the profile's sections."""

from __future__ import annotations

import csv

import pytest

from game.cli import main

pytestmark = pytest.mark.gl


def test_quick_app_bench_writes_csv_and_markdown(tmp_path, capsys):
    assert main(["bench", "app", "--quick", "--out-dir", str(tmp_path)]) == 0
    with (tmp_path / "app.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [(r["panel"], r["lights"], r["scale_mode"]) for r in rows] == [
        ("closed", "2", "1.0"),
        ("closed", "2", "auto"),
        ("open", "2", "1.0"),
        ("open", "2", "auto"),
    ]
    for r in rows:
        median, p95 = float(r["median_ms"]), float(r["p95_ms"])
        assert 0 < median <= p95
        scale = float(r["scale"])
        assert scale == 1.0 if r["scale_mode"] == "1.0" else 0.25 <= scale <= 1.0
        # The picture error auto costs: none at 1.0, some below it.
        frame_error, edge_error = float(r["frame_error"]), float(r["edge_error"])
        if scale == 1.0:
            assert frame_error == edge_error == 0.0
        else:
            assert 0.0 < frame_error < edge_error
        for section in ("main_pass_ms", "shadow_maps_ms", "hud_ms", "physics_ms"):
            assert float(r[section]) >= 0
        # The panel's own sections are there only where it is open.
        assert (r["panel_ms"] != "") == (r["panel"] == "open")
    md = (tmp_path / "app.md").read_text()
    assert "| panel | lights | scale | median ms | p95 ms |" in md
    assert "Where the frame goes" in md and "main pass" in md
    assert "scale settled" in md and "load average" in md and "error frame" in md
    assert "panel closed, 2 lights, scale 1.0: median" in capsys.readouterr().out
