"""A finished sweep read back from its CSV: the Markdown summary and the picture.

The picture is a heat map of one measure over the first two varied keys (a strip for one
key), small multiples over the values of a third and fourth; a broken run's cell is crossed
out and framed in red, a cell without a value (no reference crossing to time, say) is grey.
A measure spanning more than two decades is coloured on a log scale.
"""

from __future__ import annotations

import csv
import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from game.errors import UserError
from game.sweep.results import CSV_NAME, number

#: Small multiples shown at most (a third and fourth key's combinations).
MAX_PANELS = 36


@dataclass
class Table:
    """A sweep's rows as read back: the varied keys and, per run, every column's text."""

    keys: list[str]
    header: list[str]
    rows: list[dict[str, str]]

    def values(self, key: str) -> list[float]:
        """The distinct values of a varied key, in grid order."""
        seen: dict[float, None] = {}
        for r in self.rows:
            v = number(r[key])
            if v is not None:
                seen[v] = None
        return list(seen)

    def measure(self, row: dict[str, str], name: str) -> float | None:
        return number(row[name])


def read_table(out: Path, keys: list[str]) -> Table:
    with (out / CSV_NAME).open(newline="", encoding="utf-8") as handle:
        reader = csv.DictReader(handle)
        header = list(reader.fieldnames or [])
        rows = list(reader)
    return Table(keys, header, rows)


def _fmt(value: float | None, spec: str = ".3g") -> str:
    if value is None:
        return "-"
    if math.isnan(value):
        return "NaN"
    return format(value, spec)


def _stats(values: list[float]) -> str:
    if not values:
        return "-"
    values = sorted(values)
    median = values[len(values) // 2]
    return f"{_fmt(values[0])} / {_fmt(median)} / {_fmt(values[-1])}"


def summary(table: Table, measure: str, note: str) -> str:
    """The Markdown summary: what ran, how many crossed and broke, each measure's range,
    the chosen measure over the first two keys (worst over the others), the worst runs."""
    rows = table.rows
    n = len(rows)
    broken = [r for r in rows if r["broken"] == "1"]
    crossed = sum(r["crossed"] == "1" for r in rows)
    tunnels = sum(int(r["tunnels"]) for r in rows)
    invalid = sum(r["invalid"] == "1" for r in rows)
    lines = [
        "# Sweep",
        "",
        note,
        "",
        f"{n} runs; the ball crossed in {crossed}; {len(broken)} broken "
        f"({sum(int(r['tunnels']) > 0 for r in rows)} with tunnelling, {tunnels} events in "
        f"all; {invalid} gone NaN).",
        "",
        "| measure | best / median / worst |",
        "|---|---|",
    ]
    for name in (
        "cross_time_s",
        "energy_drift",
        "sink_um",
        "impact_mm",
        "arrival_error_s",
        "ref_error_mm",
        "ref_angle_error_deg",
        "wall_s",
    ):
        found = [v for r in rows if (v := number(r[name])) is not None]
        if found:
            lines.append(f"| {name} | {_stats(found)} |")
    lines += ["", *grid_table(table, measure)]
    if broken:
        lines += ["", "Broken runs (first 20):", ""]
        lines += [
            "| run | " + " | ".join(table.keys) + " | why |",
            "|---|" + "---|" * (len(table.keys) + 1),
        ]
        for r in broken[:20]:
            why = []
            if r["invalid"] == "1":
                why.append("NaN")
            if int(r["tunnels"]):
                why.append(f"{r['tunnels']} tunnelling")
            if number(r["sink_um"]) is not None:
                why.append(f"sink {_fmt(number(r['sink_um']))} um")
            if r["energy_drift"]:
                why.append(f"energy drift {_fmt(number(r['energy_drift']))}")
            cells = [_fmt(number(r[k]), "g") for k in table.keys]
            lines.append(f"| {r['run']} | " + " | ".join(cells) + f" | {', '.join(why)} |")
    return "\n".join(lines) + "\n"


def grid_table(table: Table, measure: str) -> list[str]:
    """The measure over the first key (rows) and second (columns), worst over the rest;
    a broken cell is marked x."""
    keys = table.keys
    first = table.values(keys[0])
    second = table.values(keys[1]) if len(keys) > 1 else [None]
    cells: dict[tuple[float, float | None], tuple[float | None, bool]] = {}
    for r in table.rows:
        a = number(r[keys[0]])
        b = number(r[keys[1]]) if len(keys) > 1 else None
        assert a is not None
        v = number(r[measure])
        old, bad = cells.get((a, b), (None, False))
        worst = v if old is None else (old if v is None else max(old, v))
        cells[(a, b)] = (worst, bad or r["broken"] == "1")
    over = " (worst over " + ", ".join(keys[2:]) + ")" if len(keys) > 2 else ""
    head = [f"{measure}{over}; x: broken", ""]
    if len(keys) > 1:
        head.append(
            f"| {keys[0]} \\ {keys[1]} | " + " | ".join(_fmt(b, "g") for b in second) + " |"
        )
    else:
        head.append(f"| {keys[0]} | {measure} |")
    head.append("|---|" + "---|" * len(second))
    for a in first:
        row = []
        for b in second:
            v, bad = cells.get((a, b), (None, False))
            row.append(_fmt(v) + (" x" if bad else ""))
        head.append(f"| {_fmt(a, 'g')} | " + " | ".join(row) + " |")
    return head


def picture(table: Table, measure: str, path: Path, title: str) -> None:
    """Heat map(s) of `measure` (see the module docstring), written as PNG."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.colors import LogNorm, Normalize
    except ImportError:
        raise UserError(
            "the picture needs matplotlib: pip install 'swingball[plot]' (or --no-picture)"
        ) from None
    keys = table.keys
    x_key = keys[1] if len(keys) > 1 else None
    y_key = keys[0]
    ys = table.values(y_key)
    xs = table.values(x_key) if x_key is not None else [0.0]
    facet_keys = keys[2:4]
    facets = list(itertools.product(*(table.values(k) for k in facet_keys)))[:MAX_PANELS]
    index: dict[tuple[float, ...], dict[str, str]] = {}
    for r in table.rows:
        coords = tuple(number(r[k]) or 0.0 for k in keys)
        index[coords] = r
    found = [v for r in table.rows if (v := number(r[measure])) is not None and math.isfinite(v)]
    positive = [v for v in found if v > 0.0]
    if positive and min(found) > 0.0 and max(positive) / min(positive) > 100.0:
        norm: Any = LogNorm(min(positive), max(positive))
    else:
        lo, hi = (min(found), max(found)) if found else (0.0, 1.0)
        norm = Normalize(lo, hi if hi > lo else lo + 1.0)
    cols = math.ceil(math.sqrt(len(facets)))
    rows_n = math.ceil(len(facets) / cols)
    fig, axes = plt.subplots(
        rows_n,
        cols,
        figsize=(1.2 + 4.2 * cols, 0.9 + 3.4 * rows_n),
        squeeze=False,
        constrained_layout=True,
    )
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("0.8")
    image = None
    for n, facet in enumerate(facets):
        ax = axes[n // cols][n % cols]
        grid = [[math.nan] * len(xs) for _ in ys]
        marks = []
        for i, y in enumerate(ys):
            for j, x in enumerate(xs):
                coords = (y, x, *facet) if x_key is not None else (y, *facet)
                found_row = index.get(coords)
                if found_row is None:
                    continue
                r = found_row
                v = number(r[measure])
                if (
                    v is not None
                    and math.isfinite(v)
                    and not (isinstance(norm, LogNorm) and v <= 0)
                ):
                    grid[i][j] = v
                if r["broken"] == "1":
                    marks.append((j, i))
        image = ax.imshow(
            grid, origin="lower", aspect="auto", cmap=cmap, norm=norm, interpolation="nearest"
        )
        for j, i in marks:
            ax.plot([j - 0.45, j + 0.45], [i - 0.45, i + 0.45], color="red", lw=1.5)
            ax.plot([j - 0.45, j + 0.45], [i + 0.45, i - 0.45], color="red", lw=1.5)
            ax.add_patch(
                plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", lw=1.5)
            )
        ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
        ax.set_ylabel(y_key)
        if x_key is not None:
            ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs], rotation=45)
            ax.set_xlabel(x_key)
        else:
            ax.set_xticks([])
        if facet_keys:
            ax.set_title(", ".join(f"{k}={v:g}" for k, v in zip(facet_keys, facet, strict=True)))
    for n in range(len(facets), rows_n * cols):
        axes[n // cols][n % cols].axis("off")
    if image is not None:
        fig.colorbar(image, ax=axes, label=measure, shrink=0.9)
    fig.suptitle(title + "   (red x: broken)", fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)
