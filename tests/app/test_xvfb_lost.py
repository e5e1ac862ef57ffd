"""Under a real X server (an Xvfb this module starts): the window destroyed under the app
(`xdotool windowclose`, XDestroyWindow) or its connection force-closed (`xdotool
windowkill`, XKillClient, what xkill does) ends `swingball play` with status 0, no traceback
and nothing saved; the title shows the file and unsaved edits; a replay plays in a window.
Skipped, saying why, only if Xvfb or xdotool is absent."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from game import DEFAULT_SCENE

pytestmark = pytest.mark.skipif(
    shutil.which("Xvfb") is None or shutil.which("xdotool") is None,
    reason="Xvfb and xdotool are needed (apt-get install xvfb xdotool)",
)


@pytest.fixture
def display(xvfb_display: str) -> str:
    """The session's Xvfb (tests/conftest.py)."""
    return xvfb_display


def _env(display: str) -> dict[str, str]:
    env = dict(os.environ)
    env["DISPLAY"] = display
    env.pop("WAYLAND_DISPLAY", None)
    return env


def _xdotool(display: str, *args: str) -> str:
    proc = subprocess.run(
        ["xdotool", *args], env=_env(display), capture_output=True, text=True, timeout=20
    )
    return proc.stdout.strip()


def _window_of(display: str, pid: int, timeout: float = 60.0) -> str:
    """The id of the app's window once it is mapped and named.

    Only mapped windows whose name ends in "SwingBall": pyglet's hidden shadow window is
    named after the script, and xdotool matches case-insensitively, so a clone under a
    folder called swingball would otherwise match that window first."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = _xdotool(
            display, "search", "--onlyvisible", "--pid", str(pid), "--name", "SwingBall$"
        )
        if found:
            return found.splitlines()[0]
        time.sleep(0.2)
    pytest.fail("the app's window did not appear")


def _title(display: str, window: str, want: str, timeout: float = 20.0) -> str:
    deadline = time.monotonic() + timeout
    name = ""
    while time.monotonic() < deadline:
        name = _xdotool(display, "getwindowname", window)
        if name == want:
            break
        time.sleep(0.1)
    return name


@pytest.mark.parametrize("how", ["windowclose", "windowkill"])
def test_a_window_gone_under_the_app_ends_it_cleanly(display: str, tmp_path: Path, how) -> None:
    scene = tmp_path / "scene.toml"
    shutil.copyfile(DEFAULT_SCENE, scene)
    saved, run = tmp_path / "saved.toml", tmp_path / "run.swb"
    proc = subprocess.Popen(
        [sys.executable, "-m", "game", "play", "--config", str(scene), "--size", "320x240"]
        + ["--no-vsync", "--save", str(saved), "--record", str(run)],
        env=_env(display),
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        window = _window_of(display, proc.pid)
        assert _title(display, window, "scene.toml - SwingBall") == "scene.toml - SwingBall"
        _xdotool(display, "key", "--window", window, "a")  # ka +0.05: an unsaved edit
        assert _title(display, window, "scene.toml * - SwingBall") == "scene.toml * - SwingBall"
        _xdotool(display, how, window)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 0, err
    assert "Traceback" not in err and "GLException" not in err and "XIO" not in err, err
    assert "the window was closed by the system; unsaved edits were not saved" in err
    assert not saved.exists()  # nothing saved that was not asked for
    assert f"recorded the session to {run}" in out  # what was asked for is kept
    replay = subprocess.run(
        [sys.executable, "-m", "game", "replay", str(run)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert replay.returncode == 0, replay.stdout + replay.stderr
    assert "1 edit in" in replay.stdout and "matches the recording" in replay.stdout


def test_a_replay_plays_in_a_window(display: str, tmp_path: Path) -> None:
    run = tmp_path / "run.swb"
    play = subprocess.run(
        [sys.executable, "-m", "game", "play", "--frames", "40", "--size", "320x240"]
        + ["--no-vsync", "--record", str(run)],
        env=_env(display),
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert play.returncode == 0, play.stderr
    proc = subprocess.run(
        [sys.executable, "-m", "game", "replay", str(run), "--window", "--size", "320x240"],
        env=_env(display),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    assert "the final state matches the recording" in proc.stdout
