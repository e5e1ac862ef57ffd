"""Saving a scene: what loads back is what was saved, paths are relative, writes are atomic."""

from __future__ import annotations

import os
import re
import tomllib
from dataclasses import replace
from pathlib import Path

import pytest

from game import ROOT
from game.config.loader import load_scene, read_scene_document
from game.config.schema import param_at
from game.config.writer import save_scene, scene_to_toml, value_text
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
    # What loads back is the edited scene at the precision each parameter declares: both,
    # written from their values alone, say the same; and it saves as it was read.
    bare = (replace(back, source=None), replace(cfg, source=None))
    assert scene_to_toml(bare[0], saved.parent) == scene_to_toml(bare[1], saved.parent)
    assert scene_to_toml(back, saved.parent) == saved.read_text(encoding="utf-8")
    assert back.render == cfg.render and back.simulation == cfg.simulation
    # the world built from the saved file saves to the same scene again
    assert _same(world_to_config(build_world(back)), back)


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


def _leaves(data: object, path: str = "") -> dict[str, object]:
    """Every value of a TOML document by its key path ("swing[2].material.ka")."""
    if isinstance(data, dict):
        out: dict[str, object] = {}
        for key, value in data.items():
            out |= _leaves(value, f"{path}.{key}" if path else key)
        return out
    if isinstance(data, list) and data and all(isinstance(v, dict) for v in data):
        out = {}
        for i, value in enumerate(data):
            out |= _leaves(value, f"{path}[{i}]")
        return out
    return {path: data}


@pytest.mark.parametrize("name", ["scene.toml", "showcase.toml"])
def test_an_untouched_scene_saves_every_key_as_its_file_wrote_it(tmp_path: Path, name) -> None:
    """Loaded, built and saved with no edit, every key of the file (and of its base) comes
    back with the value the file wrote (its light directions as written, not normalised; no
    float noise), and every other key the save adds is its declared default."""
    source = ROOT / "config" / name
    saved = save_scene(world_to_config(build_world(load_scene(source))), tmp_path / name)
    text = saved.read_text(encoding="utf-8")
    document = read_scene_document(source)  # the showcase's base merged in
    document.pop("base", None)
    read = _leaves(document)
    written = _leaves(tomllib.loads(text))
    for key, value in read.items():
        assert key in written, key
        assert written[key] == value and type(written[key]) is type(value), key
    for key in written.keys() - read.keys():
        p = param_at(re.sub(r"\[\d+\]", "", key))
        default = p.default.value if hasattr(p.default, "value") else p.default
        assert written[key] == (list(default) if isinstance(default, tuple) else default), key
    assert not re.search(r"\d{7}", text), text  # no run of seven digits anywhere


def test_a_mesh_table_saves_its_numbers_as_its_file_wrote_them(tmp_path: Path) -> None:
    """A mesh's rotate, untouched, is written as the file wrote it, not rounded to the
    degrees' 3 places (which would load back as another turn)."""
    source = tmp_path / "turned.toml"
    source.write_text(
        '[ball]\nmesh = { file = "ball", fit = "uniform", rotate = [12.3456, 0, 90] }\n'
    )
    cfg = load_scene(source)
    saved = save_scene(cfg, tmp_path / "saved.toml")
    text = saved.read_text(encoding="utf-8")
    assert 'mesh = { file = "ball", fit = "uniform", rotate = [12.3456, 0, 90] }' in text
    assert _same(load_scene(saved), cfg)


def test_a_light_turned_with_the_arrow_keys_saves_short_numbers(
    world: World, editor: Editor, tmp_path: Path
) -> None:
    """Turned by the keys, a light's direction is written at 6 significant digits (of its
    largest component), the fewest that read back to it; the light not turned keeps its
    file's text."""
    for action in ("light_left", "light_up", "light_left", "light_down", "light_left"):
        editor.perform(world, action)
    turned = world.lights[0].direction
    saved = save_scene(world_to_config(world), tmp_path / "turned.toml")
    text = saved.read_text(encoding="utf-8")
    lines = re.findall(r"^direction = \[(.*)\]$", text, re.M)
    assert lines[1] == "0.5, -0.8, -0.6"
    numbers = lines[0].split(", ")
    for word, exact in zip(numbers, turned, strict=True):
        digits = word.lstrip("-").lstrip("0.").replace(".", "")
        assert len(word) <= 9 and len(digits) <= 6, word
        assert float(word) == pytest.approx(exact, abs=5e-7)  # 6 decimals here
        assert float(word) == round(exact, 6)
    back = load_scene(saved)
    assert back.lights[0].direction == pytest.approx(turned, abs=1e-6)


@pytest.mark.parametrize(
    ("path", "value", "text"),
    [
        ("camera.position", (1.23456789, -0.000012, 4.0), "[1.2346, 0.0, 4.0]"),
        ("swing.board", (1.23456789, 0.06, 0.4), "[1.2346, 0.06, 0.4]"),
        ("light.color", (0.123456789, 1.0, 0.5), "[0.12346, 1.0, 0.5]"),
        ("light.direction", (0.0123456789, -0.999, 0.0), "[0.012346, -0.999, 0.0]"),
        ("material.ka", 0.123456789, "0.123457"),
        ("simulation.stall_seconds", 1234.56789, "1234.57"),
        ("simulation.stall_seconds", 1e-9, "1e-09"),
        ("swing.tilt", -7.123456, "-7.123"),
        ("ball.radius", 0.0012345, "0.0012"),
    ],
)
def test_each_number_is_written_at_its_declared_precision(path: str, value, text: str) -> None:
    p = param_at(path)
    assert value_text(p, value, Path(".")) == text
