"""`swingball bench scale --quick`: every scale with every filter, the native frame first; the
native frame's error is zero and every reduced scale's is not; the files are written."""

from __future__ import annotations

import csv

import pytest

from game.bench.scale import FILTERS, QUICK_SCALES
from game.cli import main

pytestmark = pytest.mark.gl


def test_quick_scale_bench_writes_csv_and_markdown(tmp_path, capsys):
    assert main(["bench", "scale", "--quick", "--out-dir", str(tmp_path)]) == 0
    with (tmp_path / "scale.csv").open() as f:
        rows = list(csv.DictReader(f))
    want = [("1.00", "native")] + [
        (f"{s:.2f}", u.value) for s in QUICK_SCALES if s < 1.0 for u in FILTERS
    ]
    assert [(r["scale"], r["filter"]) for r in rows] == want
    assert all(float(r["frame_ms"]) > 0 for r in rows)
    native, scaled = rows[0], rows[1:]
    assert float(native["frame_error"]) == 0.0 and float(native["upscale_ms"]) == 0.0
    assert all(float(r["frame_error"]) > 0 and float(r["edge_error"]) > 0 for r in scaled)
    assert all(float(r["upscale_ms"]) > 0 for r in scaled)
    # Fewer pixels, more error: each filter's error grows as the scale falls.
    for u in FILTERS:
        errors = [float(r["frame_error"]) for r in scaled if r["filter"] == u.value]
        assert errors == sorted(errors)
    md = (tmp_path / "scale.md").read_text()
    assert "| 2 | 0.70 | easu |" in md and "scale 0.7: easu" in md
    assert "wrote" in capsys.readouterr().out
