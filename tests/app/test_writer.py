"""Saving a scene: what loads back is what was saved, paths are relative, writes are atomic."""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path

import pytest

from game.config.loader import load_scene
from game.config.writer import save_scene, scene_to_toml
from game.errors import UserError
from game.world import view as cam
from game.world.build import build_world, world_to_config
from game.world.edits import Editor, Env
from game.world.world import World


def _same(a, b) -> bool:
    return replace(a, source=None) == replace(b, source=None)


def test_shipped_scene_round_trips(world: World, tmp_path: Path) -> None:
    cfg = world_to_config(world)
    assert _same(load_scene(save_scene(cfg, tmp_path / "a.toml")), cfg)


def test_edited_scene_round_trips(world: World, editor: Editor, tmp_path: Path) -> None:
    for action in (
        "light_add",
        "light_add",
        "light_left",
        "light_up",
        "light_brighter",
        "light_color",
        "ka_up",
        "shininess_up",
        "hue_up",
        "texture_next",
        "select_swings",
        "kd_down",
        "color_next",
        "texture_prev",
        "select_floor",
        "value_down",
        "select_background",
        "saturation_up",
        "ball_faster",
        "time_slower",
        "shading",
        "shadows",
        "shadow_quality",
        "gizmos",
    ):
        editor.perform(world, action)
    cam.orbit(world.camera, 37.0, -11.0)
    cam.pan(world.camera, 5.0, 3.0, 240)
    cfg = world_to_config(world)
    saved = save_scene(cfg, tmp_path / "sub" / "edited.toml")
    back = load_scene(saved)
    assert _same(back, cfg)
    # the world built from the saved file saves to the same scene again
    assert _same(world_to_config(build_world(back)), cfg)


def test_paths_are_written_relative(world: World, editor: Editor, tmp_path: Path) -> None:
    editor.perform(world, "texture_next")
    text = scene_to_toml(world_to_config(world), tmp_path)
    assert 'texture = "tex/red.png"' in text
    assert str(tmp_path) not in text


def test_shipped_assets_are_written_by_name(world: World, tmp_path: Path) -> None:
    from game import assets

    editor = Editor(Env(textures=[assets.MARBLE_TEXTURE]))
    editor.perform(world, "texture_next")
    cfg = world_to_config(world)
    text = scene_to_toml(cfg, tmp_path)
    assert 'texture = "marble"' in text and "assets/" not in text
    moved = tmp_path / "far" / "away" / "scene.toml"
    assert _same(load_scene(save_scene(cfg, moved)), cfg)


def test_failed_write_keeps_the_old_file(world: World, tmp_path: Path, monkeypatch) -> None:
    path = tmp_path / "scene.toml"
    path.write_text("old contents\n", encoding="utf-8")

    def crash(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(UserError, match="No space left"):
        save_scene(world_to_config(world), path)
    assert path.read_text(encoding="utf-8") == "old contents\n"
    assert [p.name for p in tmp_path.iterdir()] == ["scene.toml"]  # no temp file left


def test_unwritable_folder_is_a_user_error(world: World, tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(UserError, match="cannot save the scene"):
        save_scene(world_to_config(world), blocker / "scene.toml")
