"""The app's frame profile: off unless asked for; asked for (`play --profile`), every frame's
row is written when the app ends even if nobody wrote it before (a window closed by the
user), with the loop's and the renderer's sections."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from game import DEFAULT_KEYS, DEFAULT_SCENE
from game.app.loop import App, AppOptions
from game.app.window import open_window
from game.config.keys import load_key_bindings
from game.config.loader import load_scene
from game.systems.render.profile import Timing
from game.world.build import build_world

pytestmark = pytest.mark.gl


def _app(options: AppOptions) -> App:
    gl = open_window((160, 120), headless=True)
    return App(gl, build_world(load_scene(DEFAULT_SCENE)), load_key_bindings(DEFAULT_KEYS), options)


def test_the_profile_is_off_unless_asked_for() -> None:
    app = _app(AppOptions(fixed_dt=1 / 60))
    try:
        for _ in range(3):
            app.frame()
        assert not app.profile.enabled and app.profile.ring.count == 0
        assert app.render.profile is app.profile  # one profile: the renderer's passes too
    finally:
        app.release()
        app.gl.close()


def test_an_asked_for_profile_is_written_when_the_app_ends(tmp_path: Path, capsys) -> None:
    out = tmp_path / "sub" / "profile.csv"
    options = AppOptions(
        fixed_dt=1 / 60, profile=True, profile_out=out, profile_frames=50, profile_timing=Timing.CPU
    )
    app = _app(options)
    try:
        app.start()
        for _ in range(4):
            app.frame()
            app.window.flip()
    finally:
        app.release()  # the user closed the window: nobody wrote the profile yet
        app.gl.close()
    lines = out.read_text().splitlines()
    assert lines[0].startswith("# timing: cpu")
    rows = list(csv.DictReader(lines[1:]))
    assert len(rows) == 5  # the start's frame and four more
    assert {"physics_ms", "main_pass_ms", "hud_ms", "other_ms"} <= set(rows[0])
    assert f"wrote {out}" in capsys.readouterr().out
