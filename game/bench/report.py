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

A column with `each=True` holds a mapping and is written as one column per key, the keys
given to the writer (`keys=`, for columns known only when the bench has run: the sections
a profile saw); its headers have "{}" replaced by the key (spaces as underscores in the
CSV's), and a key the mapping lacks is None.
"""

from __future__ import annotations

import csv
import os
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
    each: bool = False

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
    each: bool = False,
) -> Any:
    """A required dataclass field written as a column (see the module docstring)."""
    return field(
        metadata={KEY: Column(header, spec, md, md_spec, suffix, scale, csv, missing, each)}
    )


def columns(kind: type) -> list[tuple[str, Column]]:
    """(attribute, Column) of every field of the dataclass `kind` that has a column."""
    found: tuple[Field[Any], ...] = fields(kind)
    return [(f.name, f.metadata[KEY]) for f in found if KEY in f.metadata]


#: One written column: its header and how a row's cell is read.
Cell = tuple[str, Callable[[Any], str]]


def _cells(kind: type, keys: Sequence[str], markdown: bool) -> list[Cell]:
    """The columns of `kind` one output writes, `each` columns expanded over `keys`."""
    out: list[Cell] = []
    for name, c in columns(kind):
        header = c.md_header if markdown else (c.header if c.csv else None)
        if header is None:
            continue
        if not c.each:
            out.append((header, _reader(name, c, None, markdown)))
            continue
        for key in keys:
            shown = key if markdown else key.replace(" ", "_")
            out.append((header.replace("{}", shown), _reader(name, c, key, markdown)))
    return out


def _reader(name: str, c: Column, key: str | None, markdown: bool) -> Callable[[Any], str]:
    """A row's cell of field `name` (at `key` of its mapping, for an `each` column)."""

    def read(row: Any) -> str:
        value = getattr(row, name)
        return c.cell(value if key is None else value.get(key), markdown)

    return read


def csv_header(kind: type, keys: Sequence[str] = ()) -> list[str]:
    return [header for header, _ in _cells(kind, keys, markdown=False)]


def csv_cells(row: object, keys: Sequence[str] = ()) -> list[str]:
    return [cell(row) for _, cell in _cells(type(row), keys, markdown=False)]


def write_csv(path: Path, kind: type, rows: Iterable[object], keys: Sequence[str] = ()) -> None:
    """`rows` (instances of `kind`) as a CSV file with a header line."""
    cells = _cells(kind, keys, markdown=False)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow([header for header, _ in cells])
        writer.writerows([cell(row) for _, cell in cells] for row in rows)


def markdown_table(
    kind: type,
    rows: Sequence[Any],
    bold: Callable[[Any], bool] | None = None,
    keys: Sequence[str] = (),
) -> list[str]:
    """`rows` as the lines of a Markdown table; the rows where `bold` says so in bold."""
    shown = _cells(kind, keys, markdown=True)
    lines = ["| " + " | ".join(header for header, _ in shown) + " |", "|---" * len(shown)]
    lines[1] += "|"
    for row in rows:
        cells = [cell(row) for _, cell in shown]
        if bold is not None and bold(row):
            cells = [f"**{cell}**" if cell else cell for cell in cells]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def host(load_before: float) -> str:
    """What a caption says of the machine: its CPUs and the load average from before the
    bench to now."""
    return f"{os.cpu_count() or 1} CPUs, load average {load_before:.1f} -> {os.getloadavg()[0]:.1f}"


def publish(
    out: Path, name: str, kind: type, rows: Sequence[Any], caption: str, notes: Sequence[str] = ()
) -> None:
    """`out/name.csv`, and `out/name.md`: the caption, the table, then `notes` as a list."""
    out.mkdir(parents=True, exist_ok=True)
    csv_path, md_path = out / f"{name}.csv", out / f"{name}.md"
    write_csv(csv_path, kind, rows)
    lines = [caption, "", *markdown_table(kind, rows)]
    if notes:
        lines += ["", *(f"- {note}" for note in notes)]
    md_path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {csv_path}, {md_path}")
