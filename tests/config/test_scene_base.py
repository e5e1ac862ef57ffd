"""A scene on another (`base = "file"`): the showcase states only its differences from the
default scene, tables merge key by key, arrays of tables are replaced whole, every error names
the file and the key, and a scene loaded that way saves as a complete file."""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import pytest

from game import DEFAULT_SCENE
from game.config.loader import load_scene
from game.config.schema import RenderConfig, SceneSettings, SimulationConfig
from game.config.writer import save_scene
from game.errors import ConfigError

SHOWCASE = DEFAULT_SCENE.parent / "showcase.toml"


def _same_but_source(a: object, b: object) -> bool:
    return dataclasses.replace(a, source=None) == dataclasses.replace(b, source=None)


def test_showcase_is_the_default_scene_with_a_textured_ball() -> None:
    scene, showcase = load_scene(DEFAULT_SCENE), load_scene(SHOWCASE)
    assert showcase.ball is not None and scene.ball is not None
    assert Path(showcase.ball.material.texture or "").name == "ball.png"
    assert showcase.ball.material.color == (1.0, 1.0, 1.0)
    assert scene.ball.material.texture is None
    ball = dataclasses.replace(showcase.ball, material=scene.ball.material)
    assert _same_but_source(dataclasses.replace(showcase, ball=ball), scene)
    # and it says so in a few lines, not as a copy
    text = SHOWCASE.read_text(encoding="utf-8")
    assert tomllib.loads(text)["base"] == "scene.toml"
    assert len(text.splitlines()) < 12


def test_tables_merge_key_by_key_and_arrays_of_tables_are_replaced(write_scene) -> None:
    base = load_scene(DEFAULT_SCENE)
    assert len(base.swings) > 1 and len(base.lights) > 1
    over = write_scene(
        f'base = "{DEFAULT_SCENE.as_posix()}"\n'
        "[simulation]\ngravity = 5.0\n"
        "[[light]]\ndirection = [0.0, -1.0, 0.0]\n"
    )
    cfg = load_scene(over)
    assert cfg.simulation.gravity == 5.0
    assert cfg.simulation.step_hz == base.simulation.step_hz  # the rest of the table kept
    assert len(cfg.lights) == 1 and cfg.swings == base.swings  # replaced / kept whole
    assert cfg.render == base.render and cfg.camera == base.camera


def test_a_base_can_have_a_base(tmp_path: Path) -> None:
    (tmp_path / "a.toml").write_text(
        f'base = "{DEFAULT_SCENE.as_posix()}"\n[scene]\nambient = 2.0\n'
    )
    (tmp_path / "b.toml").write_text('base = "a.toml"\n[render]\npcf = 9\n')
    cfg = load_scene(tmp_path / "b.toml")
    assert (cfg.scene.ambient, cfg.render.pcf) == (2.0, 9)
    assert cfg.ball == load_scene(DEFAULT_SCENE).ball


@pytest.mark.parametrize(
    ("text", "file", "message"),
    [
        ("base = 3\n", "c.toml", r"c\.toml: base: found 3, expected the path of a scene file"),
        ('base = ""\n', "c.toml", r"c\.toml: base: .*expected the path of a scene file"),
        ('base = "nope.toml"\n', "c.toml", r"c\.toml: base: found .*nope\.toml.*no such file"),
        (
            'base = "."\n',
            "c.toml",
            r"c\.toml: base: found \"'\.' \(a folder\)\", expected the path",
        ),
        (
            f'base = "{"b" * 300}.toml"\n',
            "c.toml",
            r"c\.toml: base: found 'b+\.\.\., expected the path of a scene file .*; this one "
            r"cannot be read \(File name too long\)$",
        ),
        ('base = "c.toml"\n', "c.toml", r"c\.toml: base: .*includes this file"),
        ('base = "d.toml"\n', "d.toml", r"d\.toml: base: .*includes this file"),
        ('base = "bad.toml"\n', "bad.toml", r"bad\.toml: render\.pcf: found 3"),
        (
            f'base = "{DEFAULT_SCENE.as_posix()}"\n[render]\nshadow_map_sizes = 512\n',
            "c.toml",
            r"c\.toml: render\.shadow_map_sizes: unknown key",
        ),
    ],
)
def test_errors_name_the_file_and_the_key(tmp_path: Path, text: str, file: str, message) -> None:
    (tmp_path / "d.toml").write_text('base = "c.toml"\n')
    (tmp_path / "bad.toml").write_text("[render]\npcf = 3\n")
    (tmp_path / "c.toml").write_text(text)
    with pytest.raises(ConfigError, match=message) as caught:
        load_scene(tmp_path / "c.toml")
    assert Path(caught.value.file).name == file


def test_a_scene_loaded_through_its_base_saves_as_a_complete_file(tmp_path: Path) -> None:
    showcase = load_scene(SHOWCASE)
    saved = save_scene(showcase, tmp_path / "saved.toml")
    data = tomllib.loads(saved.read_text(encoding="utf-8"))
    assert "base" not in data
    assert {"simulation", "ball", "swing", "light", "camera", "render", "scene"} <= set(data)
    assert _same_but_source(load_scene(saved), showcase)


@pytest.mark.parametrize(
    ("section", "kind"),
    [("simulation", SimulationConfig), ("scene", SceneSettings), ("render", RenderConfig)],
)
def test_the_default_scene_states_the_schema_defaults(section: str, kind: type) -> None:
    """One meaning of "default": each key of these sections that scene.toml writes holds the
    schema's default, so a scene that leaves a key out gets what the default scene shows."""
    written = tomllib.loads(DEFAULT_SCENE.read_text(encoding="utf-8"))[section]
    loaded = getattr(load_scene(DEFAULT_SCENE), section)
    defaults = kind()
    assert written
    for name in written:
        assert getattr(loaded, name) == getattr(defaults, name), f"{section}.{name}"


def test_a_bases_relative_paths_are_taken_from_its_own_folder(tmp_path: Path) -> None:
    """The base in another folder names its texture relative to itself; the overlay's own
    paths stay relative to the overlay."""
    from PIL import Image

    (tmp_path / "lib").mkdir()
    (tmp_path / "mine").mkdir()
    Image.new("RGB", (4, 4), (200, 10, 10)).save(tmp_path / "lib" / "red.png")
    Image.new("RGB", (4, 4), (10, 200, 10)).save(tmp_path / "mine" / "green.png")
    (tmp_path / "lib" / "base.toml").write_text(
        f'base = "{DEFAULT_SCENE.as_posix()}"\n[ball.material]\ntexture = "red.png"\n'
        '[floor.material]\ntexture = "wood"\n'
    )
    (tmp_path / "mine" / "over.toml").write_text(
        'base = "../lib/base.toml"\n[[swing]]\n[swing.material]\ntexture = "green.png"\n'
    )
    cfg = load_scene(tmp_path / "mine" / "over.toml")
    assert cfg.ball is not None and cfg.floor is not None
    assert cfg.ball.material.texture == (tmp_path / "lib" / "red.png").resolve()
    assert cfg.swings[0].material.texture == (tmp_path / "mine" / "green.png").resolve()
    assert Path(str(cfg.floor.material.texture)).name == "wood.png"


def test_a_base_is_read_once(tmp_path: Path, monkeypatch) -> None:
    """The base is validated and merged from one read of it, so a base rewritten while the
    scene loads cannot be validated in one state and merged in another."""
    from game.config import loader

    reads: list[str] = []
    real = loader.read_bytes

    def counted(path: Path) -> bytes:
        reads.append(Path(path).name)
        return real(path)

    monkeypatch.setattr(loader, "read_bytes", counted)
    (tmp_path / "a.toml").write_text("[scene]\nambient = 2.0\n")
    (tmp_path / "b.toml").write_text('base = "a.toml"\n[render]\npcf = 9\n')
    cfg = load_scene(tmp_path / "b.toml")
    assert (cfg.scene.ambient, cfg.render.pcf) == (2.0, 9)
    assert sorted(reads) == ["a.toml", "b.toml"]
