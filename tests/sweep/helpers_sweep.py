"""Running `swingball sweep` in-process, and reading its CSV back, for the sweep's tests."""

from __future__ import annotations

import contextlib
import csv
import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from game.cli import main


@dataclass
class Outcome:
    code: int
    stderr: str


def sweep(*argv: str) -> Outcome:
    """`swingball sweep ARGV` in this process; SystemExit (argparse) becomes the code."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = main(["sweep", *argv])
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 2
    return Outcome(int(code), err.getvalue())


def rows(out: Path) -> list[dict[str, str]]:
    with (out / "sweep.csv").open(newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def without_wall(out: Path) -> list[list[str]]:
    """The CSV's rows with the wall-time column dropped (the one column that differs
    between two runs of the same sweep)."""
    with (out / "sweep.csv").open(newline="", encoding="utf-8") as handle:
        table = list(csv.reader(handle))
    wall = table[0].index("wall_s")
    return [row[:wall] + row[wall + 1 :] for row in table]


def only_message(stderr: str, *names: Sequence[str] | str) -> str:
    """The one line of a clean failure, checked to name each of `names`."""
    message = stderr.strip()
    assert "Traceback" not in message, message
    assert message.startswith("swingball: "), message
    assert "\n" not in message, message
    for name in names:
        assert str(name) in message, (name, message)
    return message
