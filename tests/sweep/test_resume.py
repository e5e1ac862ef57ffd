"""Rows stream to the CSV as runs finish; an interrupted sweep keeps them and --resume
completes it, to the same file an uninterrupted sweep writes."""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers_sweep import only_message, rows, sweep, without_wall

from game.sweep import execute

GRID = (
    "--vary",
    "simulation.step_hz=60,120",
    "--vary",
    "simulation.ball_speed=0.5:1.5:3",
    "--seconds",
    "1.5",
    "--workers",
    "1",
    "--no-picture",
)


def test_interrupted_sweep_keeps_its_rows_and_resume_completes_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    assert sweep(*GRID, "--out", str(whole)).code == 0

    real, calls = execute.run_task, []

    def interrupted(task):
        calls.append(task)
        if len(calls) == 3:  # Ctrl-C while the third task runs
            raise KeyboardInterrupt
        return real(task)

    monkeypatch.setattr(execute, "run_task", interrupted)
    stopped = sweep(*GRID, "--out", str(cut))
    assert stopped.code == 130
    assert "--resume" in stopped.stderr
    kept = rows(cut)
    # Three tasks (one per ball speed, each both step rates); two finished.
    assert len(kept) == 4
    assert not (cut / "sweep.md").exists()
    # A row cut short as the process died: dropped on resume.
    with (cut / "sweep.csv").open("a", encoding="utf-8") as handle:
        handle.write("5,120.0,1.5,120.0,1.5,1,2.")
    monkeypatch.setattr(execute, "run_task", real)
    calls.clear()
    resumed = sweep(*GRID, "--out", str(cut), "--resume")
    assert resumed.code == 0, resumed.stderr
    assert without_wall(cut) == without_wall(whole)
    assert [r["run"] for r in rows(cut)] == [str(i) for i in range(6)]
    assert (cut / "sweep.md").exists()


def test_resume_refuses_another_sweep_and_a_fresh_sweep_an_old_folder(tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert sweep(*GRID, "--out", str(out)).code == 0
    again = sweep(*GRID, "--out", str(out))
    assert again.code == 2
    only_message(again.stderr, str(out), "--resume")
    other = list(GRID)
    other[3] = "simulation.ball_speed=0.5:1.5:4"
    changed = sweep(*other, "--out", str(out), "--resume")
    assert changed.code == 2
    only_message(changed.stderr, "vary", "another sweep")
    nothing = sweep(*GRID, "--out", str(tmp_path / "none"), "--resume")
    assert nothing.code == 2
    only_message(nothing.stderr, "holds no sweep")


@pytest.mark.parametrize(
    ("name", "spoil", "words"),
    [
        (
            "sweep.json",
            lambda p: p.write_text("[]\n", encoding="utf-8"),
            "sweep.json (a JSON list, expected an object: the manifest a sweep writes)",
        ),
        (
            "sweep.csv",
            lambda p: p.write_bytes(b"\xff\xfe run\n"),
            "sweep.csv ('utf-8' codec can't decode byte 0xff in position 0",
        ),
        ("sweep.csv", lambda p: (p.unlink(), p.mkdir()), "sweep.csv (Is a directory)"),
    ],
    ids=["manifest a list", "csv not utf-8", "csv a folder"],
)
def test_resume_on_a_spoilt_folder_is_one_line(tmp_path: Path, name, spoil, words) -> None:
    """Not an AttributeError, UnicodeDecodeError or IsADirectoryError traceback."""
    out = tmp_path / "out"
    assert sweep(*GRID, "--out", str(out)).code == 0
    spoil(out / name)
    again = sweep(*GRID, "--out", str(out), "--resume")
    assert again.code == 2
    assert only_message(again.stderr).startswith(f"swingball: --resume: cannot read {out / words}")


@pytest.mark.parametrize("resume", [False, True])
def test_an_out_name_too_long_is_one_line(tmp_path: Path, resume: bool) -> None:
    """Not an OSError traceback (File name too long) from the check for an old sweep."""
    out = tmp_path / ("x" * 300)
    outcome = sweep(*GRID, "--out", str(out), *(["--resume"] if resume else []))
    assert outcome.code == 2
    assert only_message(outcome.stderr) == (
        f"swingball: --out: cannot {'read' if resume else 'create'} {out} (File name too long)"
    )


def test_two_sweeps_never_write_one_folder_at_once(tmp_path: Path) -> None:
    from game.sweep import results

    out = tmp_path / "out"
    assert sweep(*GRID, "--out", str(out)).code == 0
    before = (out / "sweep.csv").read_bytes()
    with results.hold(out):
        busy = sweep(*GRID, "--out", str(out), "--resume")
    assert busy.code == 2
    only_message(busy.stderr, "another sweep is writing to", str(out))
    assert (out / "sweep.csv").read_bytes() == before
