"""One writer for every bench's tables: CSV and Markdown from a dataclass's fields.

A row is a dataclass whose fields say how they are written, declared once beside the value:

    @dataclass(frozen=True)
    class Row:
        setting: str = column("setting")
        ms: float = column("frame_ms", ".2f", md="frame ms", md_spec=".1f")

`write_csv` writes every field with a column (its `header`, formatted with `spec`);
`markdown_table` writes the fields with a Markdown header (`md`, the CSV header unless told,
None to leave it out), formatted with `md_spec` (the CSV's unless told) and `suffix`. A
column with `csv=False` is Markdown only. None is written as `missing`, a bool as "yes" or
nothing, an enum as its value; `scale` multiplies a number before it is formatted.
"""

from __future__ import annotations

import csv
from collections.abc import Callable, Iterable, Sequence
from dataclasses import Field, dataclass, field, fields
from enum import Enum
from pathlib import Path
from typing import Any

#: The key of a field's metadata that holds its Column.
KEY = "report"
#: `md=SAME`: the Markdown header is the CSV header.
SAME = "\0same"


@dataclass(frozen=True)
class Column:
    """How one field is written: its headers, number formats and where it appears."""

    header: str
    spec: str = ""
    md: str | None = SAME
    md_spec: str | None = None
    suffix: str = ""
    scale: float = 1.0
    csv: bool = True
    missing: str = "-"

    @property
    def md_header(self) -> str | None:
        return self.header if self.md == SAME else self.md

    def cell(self, value: object, markdown: bool = False) -> str:
        """`value` as text: the Markdown format (and suffix) or the CSV's."""
        if value is None:
            return self.missing
        if isinstance(value, bool):
            return "yes" if value else ""
        if isinstance(value, Enum):
            value = value.value
        if self.scale != 1.0 and isinstance(value, int | float):
            value = value * self.scale
        spec = self.md_spec if markdown and self.md_spec is not None else self.spec
        return format(value, spec) + (self.suffix if markdown else "")


def column(
    header: str,
    spec: str = "",
    *,
    md: str | None = SAME,
    md_spec: str | None = None,
    suffix: str = "",
    scale: float = 1.0,
    csv: bool = True,
    missing: str = "-",
) -> Any:
    """A required dataclass field written as a column (see the module docstring)."""
    return field(metadata={KEY: Column(header, spec, md, md_spec, suffix, scale, csv, missing)})


def columns(kind: type) -> list[tuple[str, Column]]:
    """(attribute, Column) of every field of the dataclass `kind` that has a column."""
    found: tuple[Field[Any], ...] = fields(kind)
    return [(f.name, f.metadata[KEY]) for f in found if KEY in f.metadata]


def csv_header(kind: type) -> list[str]:
    return [c.header for _, c in columns(kind) if c.csv]


def csv_cells(row: object) -> list[str]:
    return [c.cell(getattr(row, name)) for name, c in columns(type(row)) if c.csv]


def write_csv(path: Path, kind: type, rows: Iterable[object]) -> None:
    """`rows` (instances of `kind`) as a CSV file with a header line."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(csv_header(kind))
        writer.writerows(csv_cells(row) for row in rows)


def markdown_table(
    kind: type, rows: Sequence[Any], bold: Callable[[Any], bool] | None = None
) -> list[str]:
    """`rows` as the lines of a Markdown table; the rows where `bold` says so in bold."""
    shown = [(name, c) for name, c in columns(kind) if c.md_header is not None]
    lines = ["| " + " | ".join(str(c.md_header) for _, c in shown) + " |", "|---" * len(shown)]
    lines[1] += "|"
    for row in rows:
        cells = [c.cell(getattr(row, name), markdown=True) for name, c in shown]
        if bold is not None and bold(row):
            cells = [f"**{cell}**" if cell else cell for cell in cells]
        lines.append("| " + " | ".join(cells) + " |")
    return lines
