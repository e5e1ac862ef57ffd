"""A sweep's files: the CSV (one row per run, streamed as runs finish), the manifest that
says which sweep a folder holds (so `--resume` completes the same one), the Markdown summary
and the picture.

Numbers are written with `repr` (the shortest text that reads back to the same float), so
the same runs write the same bytes whoever ran them; only `wall_s` differs between two runs
of a sweep. When the sweep completes, the CSV is rewritten in grid order.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Iterable
from pathlib import Path
from typing import IO, Any

from game.config.writer import atomic_write
from game.errors import UserError

CSV_NAME, MANIFEST_NAME, SUMMARY_NAME, PICTURE_NAME = (
    "sweep.csv",
    "sweep.json",
    "sweep.md",
    "sweep.png",
)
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
    if resume:
        if not path.is_file():
            raise UserError(f"--resume: {out} holds no sweep ({MANIFEST_NAME} missing)")
        try:
            old = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise UserError(f"--resume: cannot read {path} ({exc})") from None
        if old != identity:
            changed = sorted(k for k in identity if old.get(k) != identity.get(k))
            raise UserError(
                f"--resume: {out} holds another sweep (its {', '.join(changed)} differ); "
                "give the same --config, --vary, --seconds and reference as it was started with"
            )
        return
    if (out / CSV_NAME).exists() or path.exists():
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
    with path.open(newline="", encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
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
    """A CSV cell as a number (None: empty)."""
    if text == "":
        return None
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else math.nan
