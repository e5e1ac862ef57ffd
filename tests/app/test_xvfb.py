"""Cases that need a real X server (resize, minimise, the interactive loop, closing), run in
subprocesses under an Xvfb this fixture starts. Skipped, saying why, only if Xvfb is absent
(`.ci/run` installs it)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent

pytestmark = [
    pytest.mark.gl,
    pytest.mark.skipif(
        shutil.which("Xvfb") is None, reason="Xvfb is not installed (apt-get install xvfb)"
    ),
]


@pytest.fixture
def display(xvfb_display: str) -> str:
    """The session's Xvfb (tests/conftest.py)."""
    return xvfb_display


def _env(display: str) -> dict[str, str]:
    env = dict(os.environ)
    env["DISPLAY"] = display
    env.pop("WAYLAND_DISPLAY", None)
    return env


def test_interactive_play_runs_and_exits(display: str, tmp_path: Path) -> None:
    shot = tmp_path / "play.png"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "game",
            "play",
            "--frames",
            "20",
            "--size",
            "320x240",
            "--no-vsync",
            "--panel",
            "--screenshot",
            str(shot),
        ],
        env=_env(display),
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    from PIL import Image

    with Image.open(shot) as im:
        assert im.size == (320, 240)
        # a scene, HUD and panel, not a blank window
        assert len(im.getcolors(maxcolors=1 << 20) or ()) > 50


def test_resize_minimise_drop_and_close(display: str, tmp_path: Path) -> None:
    from PIL import Image

    texture = tmp_path / "t.png"
    Image.new("RGB", (4, 4), (9, 99, 199)).save(texture)
    proc = subprocess.run(
        [sys.executable, str(HERE / "xvfb_session.py"), str(tmp_path), str(texture)],
        env=_env(display),
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["errors"] == []
    assert result["resized_fb"] == [400, 300]
    assert result["resized_shot"] == [300, 400, 3]
    assert result["restored_fb"] == [360, 200]
    assert result["frames_after_restore"] > result["frames_before_min"]
    assert result["dropped"] == str(texture.resolve())
    assert result["panel_closed_first"] is True
    assert result["quit_requested"] is True
    assert result["asked"] is True
    assert result["closing_after_key"] is True
    assert result["closed"] is True
