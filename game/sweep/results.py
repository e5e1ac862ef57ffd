"""A sweep's files: the CSV (one row per run, streamed as runs finish), the manifest that
says which sweep a folder holds (so `--resume` completes the same one), the Markdown summary
and the picture.

Numbers are written with `repr` (the shortest text that reads back to the same float), so
the same runs write the same bytes whoever ran them; only `wall_s` differs between two runs
of a sweep. When the sweep completes, the CSV is rewritten in grid order.

The picture is a heat map of one measure over the first two varied keys (a strip for one
key), small multiples over the values of a third and fourth; a broken run's cell is crossed
out and framed in red, a cell without a value (no reference crossing to time, say) is grey.
A measure spanning more than two decades is coloured on a log scale.
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import math
import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import numpy as np

from game.config.writer import atomic_write, replacing
from game.errors import UserError

CSV_NAME = "sweep.csv"
MANIFEST_NAME = "sweep.json"
SUMMARY_NAME = "sweep.md"
PICTURE_NAME = "sweep.png"
LOCK_NAME = ".sweep.lock"

#: Result columns after `run` and the varied keys, in order, each with whether a picture
#: can show it (numbers; booleans as 0/1).
MEASURES = {
    "step_hz": False,
    "seconds": False,
    "crossed": True,
    "cross_time_s": True,
    "first_run_end": False,
    "runs_started": False,
    "runs_finished": False,
    "energy_drift": True,
    "sink_um": True,
    "impact_mm": True,
    "tunnels": True,
    "top_speed_m_s": True,
    "speed_cap_m_s": False,
    "invalid": False,
    "broken": False,
    "ref_hz": False,
    "ref_crossed": False,
    "arrival_error_s": True,
    "ref_window_s": False,
    "ref_error_mm": True,
    "ref_error_at_s": False,
    "ref_rms_error_mm": True,
    "ref_angle_error_deg": True,
    "wall_s": True,
}
PLOTTABLE = tuple(m for m, shown in MEASURES.items() if shown)


def cell(value: Any) -> str:
    """One CSV cell: empty for None, 1/0 for booleans, else its text (a float's is its
    repr, the shortest text that reads back to it)."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "1" if value else "0"
    return str(value)


def prepare_folder(out: Path, identity: dict[str, Any], resume: bool) -> None:
    """Make `out` ready: a fresh sweep needs a folder without one; a resumed sweep the same
    manifest as the one that started it."""
    path = out / MANIFEST_NAME
    try:
        held = (out / CSV_NAME).exists() or path.exists()
    except OSError as exc:  # a name too long for the file system
        what = "read" if resume else "create"
        raise UserError(f"--out: cannot {what} {out} ({exc.strerror})") from None
    if resume:
        if not path.is_file():
            raise UserError(f"--resume: {out} holds no sweep ({MANIFEST_NAME} missing)")
        try:
            old = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise UserError(f"--resume: cannot read {path} ({exc})") from None
        if not isinstance(old, dict):
            raise UserError(
                f"--resume: cannot read {path} (a JSON {type(old).__name__}, expected an "
                "object: the manifest a sweep writes)"
            )
        if old != identity:
            changed = sorted(k for k in identity if old.get(k) != identity.get(k))
            raise UserError(
                f"--resume: {out} holds another sweep (its {', '.join(changed)} differ); "
                "give the same --config, --vary, --seconds and reference as it was started with"
            )
        return
    if held:
        raise UserError(
            f"--out: {out} already holds a sweep; --resume completes it, or choose another folder"
        )
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"--out: cannot create {out} ({exc.strerror})") from None
    atomic_write(path, json.dumps(identity, indent=2) + "\n")


def hold(out: Path) -> IO[str]:
    """An exclusive lock on the folder for as long as the returned file stays open: two
    sweeps writing the same CSV at once would interleave rows (UserError if one is)."""
    handle = (out / LOCK_NAME).open("w", encoding="utf-8")
    try:
        import fcntl
    except ImportError:  # Windows: no advisory locks; the user keeps sweeps apart
        return handle
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        handle.close()
        raise UserError(f"--out: another sweep is writing to {out} now") from None
    return handle


def read_done(out: Path, header: list[str]) -> dict[int, list[str]]:
    """The complete rows a CSV already holds, by run index (a row cut short by an
    interruption, or one of another header, is dropped); the file is rewritten with them."""
    path = out / CSV_NAME
    if not path.exists():
        return {}
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        raise UserError(f"--resume: cannot read {path} ({why})") from None
    ours = bool(rows) and rows[0] == header
    done = {int(r[0]): r for r in rows[1:] if ours and len(r) == len(header) and r[0].isdigit()}
    write_rows(path, header, [done[i] for i in sorted(done)])
    return done


def write_rows(path: Path, header: list[str], rows: Iterable[list[str]]) -> None:
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerows([header, *rows])
    atomic_write(path, buffer.getvalue())


class Stream:
    """Appends rows to the CSV as runs finish, each flushed to disk at once."""

    def __init__(self, path: Path, header: list[str]) -> None:
        new = not path.exists()
        self.handle = path.open("a", encoding="utf-8", newline="")
        self.rows = csv.writer(self.handle, lineterminator="\n")
        if new:
            self.write(header)

    def write(self, row: list[str]) -> None:
        self.rows.writerow(row)
        self.handle.flush()
        os.fsync(self.handle.fileno())

    def close(self) -> None:
        self.handle.close()


def number(text: str) -> float | None:
    """A CSV cell as a number (None: empty, or not a number)."""
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else math.nan


# --- the finished sweep read back: the summary and the picture ------------------------------

#: Small multiples shown at most (a third and fourth key's combinations).
MAX_PANELS = 36
#: Measures the summary counts in its first line (and the top speed, which the cap bounds):
#: no range of their own.
COUNTED = frozenset({"crossed", "tunnels", "top_speed_m_s"})


@dataclass
class Table:
    """A sweep's rows as read back: the varied keys and, per run, every column's text."""

    keys: list[str]
    rows: list[dict[str, str]]

    def values(self, key: str) -> list[float]:
        """The distinct values of a varied key, in grid order."""
        return list(dict.fromkeys(v for r in self.rows if (v := number(r[key])) is not None))


def read_table(out: Path, keys: list[str]) -> Table:
    with (out / CSV_NAME).open(newline="", encoding="utf-8") as handle:
        return Table(keys, list(csv.DictReader(handle)))


def _fmt(value: float | None, spec: str = ".3g") -> str:
    if value is None:
        return "-"
    if math.isnan(value):
        return "NaN"
    return format(value, spec)


def summary(table: Table, measure: str, note: str) -> str:
    """The Markdown summary: what ran, how many crossed and broke, each measure's range,
    the chosen measure over the first two keys (worst over the others), the worst runs."""
    rows = table.rows
    broken = [r for r in rows if r["broken"] == "1"]
    crossed = sum(r["crossed"] == "1" for r in rows)
    tunnels = sum(int(r["tunnels"]) for r in rows)
    invalid = sum(r["invalid"] == "1" for r in rows)
    lines = [
        "# Sweep",
        "",
        note,
        "",
        f"{len(rows)} runs; the ball crossed in {crossed}; {len(broken)} broken "
        f"({sum(int(r['tunnels']) > 0 for r in rows)} with tunnelling, {tunnels} events in "
        f"all; {invalid} gone NaN).",
        "",
    ]
    ranges = []
    for name in (m for m in PLOTTABLE if m not in COUNTED):
        found = sorted(v for r in rows if (v := number(r[name])) is not None)
        if found:
            best, median, worst = found[0], found[len(found) // 2], found[-1]
            ranges.append([name, f"{_fmt(best)} / {_fmt(median)} / {_fmt(worst)}"])
    lines += _table(["measure", "best / median / worst"], ranges)
    lines += ["", *grid_table(table, measure)]
    if broken:
        lines += ["", "Broken runs (first 20):", ""]
        listed = []
        for r in broken[:20]:
            # each reason, and whether this run has it
            why = {
                "NaN": r["invalid"] == "1",
                f"{r['tunnels']} tunnelling": int(r["tunnels"]) > 0,
                f"sink {_fmt(number(r['sink_um']))} um": number(r["sink_um"]) is not None,
                f"energy drift {_fmt(number(r['energy_drift']))}": r["energy_drift"] != "",
            }
            cells = [_fmt(number(r[k]), "g") for k in table.keys]
            listed.append([r["run"], *cells, ", ".join(w for w, has in why.items() if has)])
        lines += _table(["run", *table.keys, "why"], listed)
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
    corner = f"{keys[0]} \\ {keys[1]}" if len(keys) > 1 else keys[0]
    columns = [_fmt(b) for b in second] if len(keys) > 1 else [measure]
    text = {ab: _fmt(v) + (" x" if bad else "") for ab, (v, bad) in cells.items()}
    rows = [[_fmt(a), *(text.get((a, b), _fmt(None)) for b in second)] for a in first]
    return [f"{measure}{over}; x: broken", "", *_table([corner, *columns], rows)]


def _table(head: list[str], rows: list[list[str]]) -> list[str]:
    """A Markdown table's lines: the head, the rule under it, the rows."""
    lines = ["| " + " | ".join(cells) + " |" for cells in (head, *rows)]
    return [lines[0], "|" + "---|" * len(head), *lines[1:]]


@dataclass
class Panel:
    """One heat map: the facet's values (of the third and fourth keys), the measure per
    cell (rows: the first key's values, columns: the second's; NaN: no value), and the
    (row, column) of each broken run."""

    facet: tuple[float, ...]
    cells: list[list[float]]
    broken: list[tuple[int, int]]


def panels(table: Table, measure: str) -> tuple[list[float], list[float], list[Panel]]:
    """The first key's values, the second's ([0] with one key), and the panels."""
    keys = table.keys
    ys = table.values(keys[0])
    xs = table.values(keys[1]) if len(keys) > 1 else [0.0]
    facets = list(itertools.product(*(table.values(k) for k in keys[2:4])))[:MAX_PANELS]
    index: dict[tuple[float, ...], dict[str, str]] = {}
    for r in table.rows:
        coords = tuple(number(r[k]) or 0.0 for k in keys[:4])
        index[coords if len(keys) > 1 else (coords[0], 0.0)] = r
    out = []
    for facet in facets:
        cells = [[math.nan] * len(xs) for _ in ys]
        broken = []
        for i, y in enumerate(ys):
            for j, x in enumerate(xs):
                run = index.get((y, x, *facet))
                if run is None:
                    continue
                v = number(run[measure])
                if v is not None:
                    cells[i][j] = v
                if run["broken"] == "1":
                    broken.append((i, j))
        out.append(Panel(facet, cells, broken))
    return ys, xs, out


#: Cells are labelled with their value while the grid is at most this many a side.
LABEL_CELLS = 12


def picture(table: Table, measure: str, path: Path, title: str) -> None:
    """Heat map(s) of `measure` (see the module docstring), written as PNG."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.colors import LogNorm, Normalize
        from matplotlib.patches import Rectangle
    except ImportError:
        raise UserError(
            "the picture needs matplotlib: pip install 'swingball[plot]' (or --no-picture)"
        ) from None
    keys = table.keys
    ys, xs, shown = panels(table, measure)
    found = [v for p in shown for row in p.cells for v in row if math.isfinite(v)]
    positive = [v for v in found if v > 0.0]
    log = bool(positive) and max(positive) / min(positive) > 100.0
    norm: Any
    if log:
        norm = LogNorm(min(positive), max(positive), clip=True)
    else:
        lo, hi = (min(found), max(found)) if found else (0.0, 1.0)
        norm = Normalize(lo, hi if hi > lo else lo + 1.0)
    cols = math.ceil(math.sqrt(len(shown)))
    rows_n = math.ceil(len(shown) / cols)
    fig, axes = plt.subplots(
        rows_n,
        cols,
        figsize=(1.6 + 0.55 * max(6, len(xs)) * cols, 1.2 + 0.45 * max(6, len(ys)) * rows_n),
        squeeze=False,
        constrained_layout=True,
    )
    cmap = plt.get_cmap("viridis").with_extremes(bad="0.82")
    label = len(xs) <= LABEL_CELLS and len(ys) <= LABEL_CELLS
    for n, panel in enumerate(shown):
        ax = axes[n // cols][n % cols]
        cells = np.maximum(panel.cells, min(positive)) if log else np.array(panel.cells)
        image = ax.imshow(
            cells, origin="lower", aspect="auto", cmap=cmap, norm=norm, interpolation="nearest"
        )
        if label:
            for i, row in enumerate(panel.cells):
                for j, v in enumerate(row):
                    if math.isfinite(v):
                        light = norm(cells[i][j]) > 0.6
                        ax.text(
                            j, i, f"{v:.2g}", ha="center", va="center", fontsize=7,
                            color="black" if light else "white",
                        )  # fmt: skip
        for i, j in panel.broken:
            ax.plot([j - 0.42, j + 0.42], [i - 0.42, i + 0.42], color="red", lw=1.6)
            ax.plot([j - 0.42, j + 0.42], [i + 0.42, i - 0.42], color="red", lw=1.6)
            ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", lw=1.6))
        ax.set_yticks(range(len(ys)), [f"{y:.3g}" for y in ys])
        ax.set_ylabel(keys[0])
        if len(keys) > 1:
            ax.set_xticks(range(len(xs)), [f"{x:.3g}" for x in xs], rotation=45)
            ax.set_xlabel(keys[1])
        else:
            ax.set_xticks([])
        if panel.facet:
            ax.set_title(
                ", ".join(f"{k}={v:.3g}" for k, v in zip(keys[2:4], panel.facet, strict=True)),
                fontsize=9,
            )
    for n in range(len(shown), rows_n * cols):
        axes[n // cols][n % cols].axis("off")
    fig.colorbar(image, ax=axes, label=measure + (" (log)" if log else ""), shrink=0.9)
    fig.suptitle(title + "   (red x: broken; grey: no value)", fontsize=10)
    with replacing(path, "picture") as tmp:  # the old picture or the whole new one
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
