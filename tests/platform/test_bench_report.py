"""The benches' one table writer (game/bench/report.py): each field's column written as
declared, in the CSV and in the Markdown table, and the shipped benches' rows declare one."""

from __future__ import annotations

import csv
from dataclasses import dataclass, fields
from enum import Enum
from pathlib import Path

from game.bench import (
    antialias,
    app,
    colliders,
    hands,
    lights,
    overhead,
    physics,
    report,
    scale,
    shadows,
)
from game.bench.report import column


class Mode(Enum):
    FAST = "fast"


@dataclass(frozen=True)
class Row:
    mode: Mode = column("mode")
    ms: float = column("frame_ms", ".2f", md="frame ms", md_spec=".1f")
    share: float = column("share_pct", ".1f", scale=100, md="share", suffix=" %")
    shown: bool = column("default")
    arrival: float | None = column("arrival_s", ".3f")
    pixels: int = column("pixels", "d", md=None)
    note: str = column("", csv=False, md="note")


ROWS = [
    Row(Mode.FAST, 12.345, 0.25, True, None, 7, "a"),
    Row(Mode.FAST, 3.0, 1.0, False, 1.5, 0, "b"),
]


def test_csv_has_every_csv_column_in_field_order(tmp_path: Path) -> None:
    report.write_csv(tmp_path / "t.csv", Row, ROWS)
    with (tmp_path / "t.csv").open(newline="", encoding="utf-8") as handle:
        table = list(csv.reader(handle))
    assert table == [
        ["mode", "frame_ms", "share_pct", "default", "arrival_s", "pixels"],
        ["fast", "12.35", "25.0", "yes", "-", "7"],
        ["fast", "3.00", "100.0", "", "1.500", "0"],
    ]


def test_markdown_uses_its_own_headers_formats_and_suffixes() -> None:
    lines = report.markdown_table(Row, ROWS, bold=lambda r: r.shown)
    assert lines == [
        "| mode | frame ms | share | default | arrival_s | note |",
        "|---|---|---|---|---|---|",
        "| **fast** | **12.3** | **25.0 %** | **yes** | **-** | **a** |",
        "| fast | 3.0 | 100.0 % | | 1.500 | b |".replace("| |", "|  |"),
    ]


def test_every_field_of_the_benches_rows_is_a_column() -> None:
    kinds = (
        physics.Row,
        physics.CoupledRow,
        physics.SummaryRow,
        antialias.Row,
        shadows.Row,
        colliders.Row,
        hands.Row,
        lights.Row,
        lights.FeatureRow,
        overhead.Row,
        overhead.PassRow,
        overhead.StepRow,
        scale.Row,
        app.Row,
        app.SectionRow,
    )
    for kind in kinds:
        assert [name for name, _ in report.columns(kind)] == [f.name for f in fields(kind)]


@dataclass(frozen=True)
class Profiled:
    name: str = column("name")
    parts: dict[str, float] = column("{}_ms", ".2f", md="{}", md_spec=".1f", missing="", each=True)


def test_a_mapping_column_is_one_column_per_key_given(tmp_path: Path) -> None:
    rows = [Profiled("a", {"main pass": 1.234, "sky": 2.0}), Profiled("b", {"sky": 0.5})]
    keys = ["main pass", "sky"]
    report.write_csv(tmp_path / "t.csv", Profiled, rows, keys)
    with (tmp_path / "t.csv").open(newline="", encoding="utf-8") as handle:
        assert list(csv.reader(handle)) == [
            ["name", "main_pass_ms", "sky_ms"],
            ["a", "1.23", "2.00"],
            ["b", "", "0.50"],
        ]
    assert report.markdown_table(Profiled, rows, keys=keys) == [
        "| name | main pass | sky |",
        "|---|---|---|",
        "| a | 1.2 | 2.0 |",
        "| b |  | 0.5 |",
    ]
    assert report.markdown_table(Profiled, rows, keys=["sky"])[0] == "| name | sky |"
