"""What a save writes, after edits made through the app's handlers: values at the precision
they were edited at (no single-precision noise from the panel), shipped textures by name (the
file still loads after it moves), the ball-speed multiplier as its own key, and the file's
permissions those of a normal user file."""

from __future__ import annotations

import os
import re
import shutil
import stat
import tomllib
from pathlib import Path

import numpy as np
import pytest
from app_drive import app_on, click, fire, frames, press, slide

from game import DEFAULT_SCENE
from game.assets import WOOD_TEXTURE
from game.config.loader import load_scene
from game.config.writer import atomic_write
from game.systems.hud.widgets import edited


@pytest.fixture
def scene(tmp_path: Path) -> Path:
    path = tmp_path / "scene.toml"
    shutil.copyfile(DEFAULT_SCENE, path)
    return path


def _mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.mark.gl
def test_panel_values_are_saved_as_edited_not_as_single_precision_noise(
    scene: Path, tmp_path: Path
) -> None:
    with app_on(scene, tmp_path, size=(1280, 900)) as app:
        app.world.ui.show_panel = True
        frames(app, 2)
        slide(app, "ka", [0.35, 0.63])
        slide(app, "time_scale", [0.5, 0.7])  # logarithmic, "x%.4g"
        click(app, "light:0:power", 0.37)
        click(app, "colour:ball")
        click(app, "colour:ball:picker", 0.3)
        press(app, "CTRL+S")
        frames(app)
        text = app.saved[-1].read_text(encoding="utf-8")
        data = tomllib.loads(text)
    ka = data["ball"]["material"]["ka"]
    scale = data["simulation"]["time_scale"]
    power = data["light"][0]["power"]
    color = data["ball"]["material"]["color"]
    assert re.search(r"^ka = 0\.\d\d?$", text, re.M)  # the slider's "%.2f": two decimals
    assert ka == round(ka, 2) and ka != 0.15
    assert scale == float(f"{scale:.4g}") and scale != 1.0
    assert power == round(power, 2) and power != 0.9
    assert color != [0.85, 0.18, 0.12]
    for c in color:  # the picker's float32, by its shortest decimal
        assert c == float(str(np.float32(c))) and len(repr(c)) <= 10
    assert "0000000" not in text and "9999999" not in text.split("[[light]]")[0]


def test_a_float32_is_taken_at_its_shortest_decimal() -> None:
    assert edited(float(np.float32(0.89))) == 0.89 != float(np.float32(0.89))
    assert edited(0.5) == 0.5 and edited(1e-3) == 0.001


@pytest.mark.gl
def test_shipped_textures_are_saved_by_name_and_the_file_can_move(
    scene: Path, tmp_path: Path
) -> None:
    with app_on(scene, tmp_path) as app:
        fire(app, "select_swings")
        fire(app, "texture_next")
        picked = app.world.swings[0].material.texture
        fire(app, "ball_faster", 2)
        press(app, "CTRL+S")
        frames(app)
        saved = app.saved[-1]
    assert picked is not None and picked.parent == WOOD_TEXTURE.parent  # a shipped one
    text = saved.read_text(encoding="utf-8")
    name = picked.stem
    assert text.count(f'texture = "{name}"') == 5 and ".png" not in text and "../" not in text
    moved = tmp_path / "far" / "away" / "moved.toml"
    moved.parent.mkdir(parents=True)
    shutil.move(saved, moved)
    cfg = load_scene(moved)
    assert all(s.material.texture is not None for s in cfg.swings)
    assert all(s.material.texture.name == picked.name for s in cfg.swings)
    data = tomllib.loads(text)
    assert data["simulation"]["ball_speed"] == 1.5625  # the multiplier is its own key...
    original = tomllib.loads(DEFAULT_SCENE.read_text(encoding="utf-8"))
    assert data["ball"]["velocity"] == original["ball"]["velocity"]  # ...not folded in here


@pytest.mark.parametrize("umask", [0o022, 0o002, 0o077])
def test_a_new_file_gets_the_permissions_open_would_give_it(tmp_path: Path, umask: int) -> None:
    old = os.umask(umask)
    try:
        path = tmp_path / "new.toml"
        atomic_write(path, "x = 1\n")
    finally:
        os.umask(old)
    assert _mode(path) == 0o666 & ~umask  # 0o644 with the usual umask, not mkstemp's 0o600


@pytest.mark.parametrize("mode", [0o600, 0o640, 0o664])
def test_a_rewritten_file_keeps_its_permissions(tmp_path: Path, mode: int) -> None:
    path = tmp_path / "old.toml"
    path.write_text("x = 1\n")
    os.chmod(path, mode)
    atomic_write(path, "x = 2\n")
    assert path.read_text() == "x = 2\n" and _mode(path) == mode


@pytest.mark.gl
def test_what_the_app_saves_and_records_is_a_normal_user_file(scene: Path, tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        run = tmp_path / "run.swb"
        with app_on(scene, tmp_path, record=run) as app:
            fire(app, "ka_up")
            press(app, "CTRL+S")
            frames(app)
            saved = app.saved[-1]
        assert _mode(saved) == 0o644 and _mode(run) == 0o644
    finally:
        os.umask(old)
