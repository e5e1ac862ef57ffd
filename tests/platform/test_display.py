"""Whether `swingball` opens a window is pyglet's answer, not the DISPLAY variable's: macOS and
Windows have a display and no such variable. Each case runs in a fresh process, as pyglet
picks its platform layer once per process."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import imageio_ffmpeg
import pytest

ASK = "from game.app.window import display_problem; print(display_problem())"
#: pyglet's default display stood in for: one that opens, or one that fails.
OPENS = "import pyglet.display; pyglet.display.get_display = lambda: object()\n"
FAILS = (
    "import pyglet.display\n"
    "def fail():\n"
    "    raise RuntimeError('no screen here')\n"
    "pyglet.display.get_display = fail\n"
)


def _ask(code: str, cwd: Path, **env: str) -> str:
    full_env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    full_env.update(env)
    proc = subprocess.run(
        [sys.executable, "-c", code + ASK],
        cwd=cwd,
        env=full_env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.strip()


def test_a_display_pyglet_opens_counts_without_any_display_variable(tmp_path: Path) -> None:
    assert _ask(OPENS, tmp_path) == "None"


def test_a_display_pyglet_cannot_open_does_not_count_whatever_the_variables_say(
    tmp_path: Path,
) -> None:
    answer = _ask(FAILS, tmp_path, DISPLAY=":0", WAYLAND_DISPLAY="wayland-0")
    assert answer == "pyglet: no screen here"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11 is Linux's display")
def test_no_x_server_is_said_with_the_display_tried(tmp_path: Path) -> None:
    assert _ask("", tmp_path) == "DISPLAY is not set"
    assert _ask("", tmp_path, DISPLAY=":4242") == "no X server answers at DISPLAY=:4242"


@pytest.mark.xvfb
def test_a_real_x_server_is_a_display(tmp_path: Path, xvfb_display: str) -> None:
    assert _ask("", tmp_path, DISPLAY=xvfb_display) == "None"


@pytest.mark.gl
def test_an_unreachable_display_falls_back_to_a_video_saying_why(tmp_path: Path) -> None:
    """The window command with a DISPLAY no server answers: one line naming it, then the
    headless video as with no display at all (its --frames frames)."""
    proc = subprocess.run(
        [sys.executable, "-m", "game", "play", "--frames", "2"],
        cwd=tmp_path,
        env=dict(os.environ, DISPLAY=":4242"),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    (line,) = proc.stdout.strip().splitlines()
    video = tmp_path / "swingball.mp4"
    assert line.startswith("swingball: no display: no X server answers at DISPLAY=:4242;")
    assert str(video) in line and "a 2-frame 1280x720 video" in line
    reader = imageio_ffmpeg.read_frames(str(video))
    assert tuple(next(reader)["size"]) == (1280, 720)
    assert sum(1 for _ in reader) == 2
