"""The summary and the picture show the CSV's values, broken runs marked."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from game.sweep.results import MEASURES, Table, grid_table, panels, picture, summary


def table(broken: set[int], keys: int = 2) -> Table:
    """A 3 x 4 (x 2) grid (3 with one key) whose ref_error_mm is 10 a + b + 100 c."""
    names = ["a", "b", "c"][:keys]
    rows = []
    n = 0
    for c in [0.0, 1.0] if keys > 2 else [0.0]:
        for a in (1.0, 2.0, 3.0):
            for b in (0.5, 1.0, 1.5, 2.0) if keys > 1 else (0.5,):
                row = dict.fromkeys(MEASURES, "")
                row.update(run=str(n), a=repr(a), b=repr(b), crossed="1", tunnels="0")
                row.update(invalid="0", broken="1" if n in broken else "0")
                row["ref_error_mm"] = repr(10 * a + b + 100 * c)
                if keys > 2:
                    row["c"] = repr(c)
                rows.append(row)
                n += 1
    return Table(names, rows)


def test_panels_hold_the_csv_values() -> None:
    ys, xs, shown = panels(table({5}), "ref_error_mm")
    assert ys == [1.0, 2.0, 3.0] and xs == [0.5, 1.0, 1.5, 2.0]
    (panel,) = shown
    assert panel.cells == [[10 * a + b for b in xs] for a in ys]
    assert panel.broken == [(1, 1)]  # run 5: a = 2, b = 1
    _, _, faceted = panels(table({13}, keys=3), "ref_error_mm")
    assert [p.facet for p in faceted] == [(0.0,), (1.0,)]
    assert faceted[1].cells[0][0] == 110.5 and faceted[1].broken == [(0, 1)]


def test_no_value_is_nan() -> None:
    t = table(set())
    t.rows[0]["ref_error_mm"] = ""
    _, _, (panel,) = panels(t, "ref_error_mm")
    assert math.isnan(panel.cells[0][0])


def red_pixels(path: Path) -> int:
    rgb = np.asarray(Image.open(path).convert("RGB")).astype(int)
    return int(((rgb[..., 0] > 200) & (rgb[..., 1] < 60) & (rgb[..., 2] < 60)).sum())


@pytest.mark.parametrize("keys", [1, 2, 3])
def test_picture_marks_broken_cells_in_red(tmp_path: Path, keys: int) -> None:
    """viridis has no red: red pixels are the marks, there only when a run broke."""
    pytest.importorskip("matplotlib", reason="matplotlib is not installed (swingball[plot])")
    clean, marked = tmp_path / "clean.png", tmp_path / "marked.png"
    picture(table(set(), keys), "ref_error_mm", clean, "clean")
    picture(table({1, 2}, keys), "ref_error_mm", marked, "marked")
    assert red_pixels(clean) == 0
    assert red_pixels(marked) > 100


def test_summary_counts_and_grid() -> None:
    text = summary(table({5}), "ref_error_mm", "note")
    assert "12 runs; the ball crossed in 12; 1 broken" in text
    lines = grid_table(table({5}), "ref_error_mm")
    assert lines[2] == "| a \\ b | 0.5 | 1 | 1.5 | 2 |"
    assert lines[5] == "| 2 | 20.5 | 21 x | 21.5 | 22 |"


def test_an_interrupted_picture_keeps_the_old_one_whole(tmp_path: Path, monkeypatch) -> None:
    """Ctrl-C while matplotlib writes the PNG leaves the picture of the last sweep as it was
    and no part file beside it; a finished one replaces it."""
    pytest.importorskip("matplotlib", reason="matplotlib is not installed (swingball[plot])")
    from matplotlib.figure import Figure

    out = tmp_path / "sweep.png"
    out.write_bytes(b"the old picture")
    real_savefig = Figure.savefig

    def savefig(self, fname, *args, **kwargs):
        Path(fname).write_bytes(b"half a")
        raise KeyboardInterrupt

    monkeypatch.setattr(Figure, "savefig", savefig)
    with pytest.raises(KeyboardInterrupt):
        picture(table(set()), "ref_error_mm", out, "interrupted")
    assert out.read_bytes() == b"the old picture"
    assert [p.name for p in tmp_path.iterdir()] == ["sweep.png"]
    monkeypatch.setattr(Figure, "savefig", real_savefig)
    picture(table(set()), "ref_error_mm", out, "finished")
    assert Image.open(out).format == "PNG"
    assert [p.name for p in tmp_path.iterdir()] == ["sweep.png"]
