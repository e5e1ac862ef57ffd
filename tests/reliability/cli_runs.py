"""Reliability helpers: run the command line in-process or as a subprocess and check how it
failed (pyglet is headless by then: conftest.py sets it before any window module loads)."""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from game import ROOT
from game.cli import main

#: Generous: a command that has not finished in this time is taken as hung.
SUBPROCESS_TIMEOUT = 120.0


@dataclass
class Outcome:
    code: int
    stdout: str
    stderr: str


def run_in_process(argv: Sequence[str]) -> Outcome:
    """`game.cli.main(argv)` with stdout/stderr captured; SystemExit becomes the code."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as exc:  # argparse errors
            code = exc.code if isinstance(exc.code, int) else 2
    return Outcome(int(code), out.getvalue(), err.getvalue())


def cli_env(**extra: str) -> dict[str, str]:
    """The environment a subprocess runs in: no display, the project importable, `extra`."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env.update(extra)
    return env


def start_cli(argv: Sequence[str], cwd: Path, **extra_env: str) -> subprocess.Popen:
    """`python -m game ARGV` started in `cwd` with `extra_env`, pipes captured."""
    return subprocess.Popen(
        [sys.executable, "-m", "game", *argv],
        cwd=cwd,
        env=cli_env(**extra_env),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def finish(proc: subprocess.Popen, timeout: float = SUBPROCESS_TIMEOUT) -> Outcome:
    """Wait for a started command; a hang is a test failure (the process is killed)."""
    try:
        stdout, stderr = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        raise AssertionError(f"{proc.args} did not finish within {timeout:g} s") from None
    return Outcome(proc.returncode, stdout, stderr)


def run_cli(argv: Sequence[str], cwd: Path, timeout: float = SUBPROCESS_TIMEOUT) -> Outcome:
    return finish(start_cli(argv, cwd), timeout)


def assert_clean_failure(outcome: Outcome, *names: str) -> str:
    """Exit 2, no traceback, and stderr one paragraph `swingball: ...` naming each of `names`.

    Returns the message."""
    assert outcome.code == 2, (outcome.code, outcome.stderr[-2000:])
    assert "Traceback" not in outcome.stderr, outcome.stderr[-2000:]
    message = outcome.stderr.strip()
    assert message.startswith("swingball: "), message
    assert "\n\n" not in message and len(message) < 2000, message
    for name in names:
        assert name in message, (name, message)
    return message


def assert_ran_or_failed_cleanly(outcome: Outcome, *names: str) -> None:
    """Exit 0, or a clean exit-2 failure naming `names`; never a traceback."""
    assert "Traceback" not in outcome.stderr, outcome.stderr[-2000:]
    if outcome.code != 0:
        assert_clean_failure(outcome, *names)
