"""Scene loading: the shipped scene is valid, and every rejected case gives its own message."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from game import CONFIG_DIR, DEFAULT_KEYS, DEFAULT_SCENE
from game.config import load_scene
from game.config.schema import MAX_LIGHTS, SceneConfig
from game.errors import ConfigError
from game.world import build_world, world_to_config

MINIMAL_SWING = """
[[swing]]
kind = "pendulum"
mount = [0.0, 2.0]
rod_length = 1.0
board = [1.0, 0.05, 0.3]
"""


def test_default_scene_loads_into_typed_config(default_scene: Path) -> None:
    cfg = load_scene(default_scene)
    assert isinstance(cfg, SceneConfig)
    assert cfg.ball is not None and cfg.ball.radius > 0
    assert len(cfg.swings) >= 3
    assert cfg.swings[0].kind == "fixed"
    assert all(math.isclose(math.dist(light.direction, (0, 0, 0)), 1.0) for light in cfg.lights)


def test_empty_file_is_a_valid_empty_scene(write_scene) -> None:
    cfg = load_scene(write_scene(""))
    assert cfg.ball is None and cfg.swings == () and cfg.lights == () and cfg.floor is None
    assert cfg.simulation.step_hz == 240 and cfg.simulation.gravity == pytest.approx(9.81)


def test_scene_of_swings_alone_is_valid(write_scene) -> None:
    cfg = load_scene(write_scene(MINIMAL_SWING))
    assert cfg.ball is None and len(cfg.swings) == 1


def test_relative_paths_resolve_against_the_scene_folder(tmp_path: Path) -> None:
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "tex.png").write_bytes(b"not checked here")
    scene = tmp_path / "sub" / "scene.toml"
    scene.write_text('[ball]\n[ball.material]\ntexture = "tex.png"\n', encoding="utf-8")
    cfg = load_scene(scene)
    assert cfg.ball is not None
    assert cfg.ball.material.texture == (tmp_path / "sub" / "tex.png").resolve()


def test_shipped_assets_are_named_without_a_path(write_scene) -> None:
    from game import assets

    cfg = load_scene(
        write_scene(
            '[ball]\nmesh = "board"\n[ball.material]\ntexture = "wood"\n'
            '[floor]\n[floor.material]\ntexture = "marble"\n'
        )
    )
    assert cfg.ball is not None and cfg.floor is not None
    assert cfg.ball.mesh is not None and cfg.ball.mesh.file == assets.BOARD_MESH
    assert cfg.ball.material.texture == assets.WOOD_TEXTURE
    assert cfg.floor.material.texture == assets.MARBLE_TEXTURE


def test_an_existing_file_of_the_wrong_kind_is_rejected(write_scene) -> None:
    write_scene("v 0 0 0\n", "board.obj")
    path = write_scene('[ball]\n[ball.material]\ntexture = "board.obj"\n')
    with pytest.raises(ConfigError, match=r"ball\.material\.texture: .*\.png/\.jpg"):
        load_scene(path)


@pytest.mark.parametrize(
    ("written", "direction"),
    [("[1e200, -1e200, 0]", (0.5**0.5, -(0.5**0.5), 0.0)), ("[0, 1e300, 0]", (0.0, 1.0, 0.0))],
)
def test_a_direction_of_huge_numbers_is_normalised_not_zeroed(
    write_scene, written: str, direction: tuple[float, float, float]
) -> None:
    cfg = load_scene(write_scene(f"[[light]]\ndirection = {written}\n"))
    assert cfg.lights[0].direction == pytest.approx(direction, abs=1e-15)


def test_sixteen_lights_allowed_seventeen_rejected(write_scene) -> None:
    light = "[[light]]\ndirection = [0, -1, 0]\n"
    assert len(load_scene(write_scene(light * MAX_LIGHTS)).lights) == MAX_LIGHTS
    with pytest.raises(ConfigError, match=r"light: .*at most 16"):
        load_scene(write_scene(light * (MAX_LIGHTS + 1)))


SHIPPED_SCENES = sorted(p for p in CONFIG_DIR.glob("*.toml") if p != DEFAULT_KEYS)


def test_the_shipped_scenes_are_found() -> None:
    assert DEFAULT_SCENE in SHIPPED_SCENES and len(SHIPPED_SCENES) >= 2


@pytest.mark.parametrize("scene", SHIPPED_SCENES, ids=lambda p: p.name)
def test_every_shipped_scene_round_trips_through_the_world(scene: Path) -> None:
    cfg = load_scene(scene)
    assert world_to_config(build_world(cfg)) == cfg


# Each case: TOML text, then a regex the message must match (key path and expectation).
REJECTED = {
    "nan": ("[ball]\nradius = nan\n", r"ball\.radius: found nan, expected a finite number > 0"),
    "inf": ("[simulation]\ngravity = inf\n", r"simulation\.gravity: found inf, expected a finite"),
    "negative size": (
        MINIMAL_SWING.replace("1.0, 0.05", "-1.0, 0.05"),
        r"swing\[0\]\.board: found \[-1\.0, 0\.05, 0\.3\], expected .*positive",
    ),
    "zero size": ("[ball]\nradius = 0\n", r"ball\.radius: found 0\.0, expected .*> 0"),
    "zero mass": ("[ball]\nmass = 0.0\n", r"ball\.mass: found 0\.0, expected .*> 0"),
    "negative mass": (MINIMAL_SWING + "mass = -2\n", r"swing\[0\]\.mass: found -2\.0"),
    "negative rod": (
        MINIMAL_SWING.replace("rod_length = 1.0", "rod_length = -1"),
        r"swing\[0\]\.rod_length: found -1\.0, expected .*> 0",
    ),
    "zero direction": (
        "[[light]]\ndirection = [0, 0, 0]\n",
        r"light\[0\]\.direction: .*not all zero",
    ),
    "colour above 1": (
        "[[light]]\ncolor = [1.2, 0, 0]\n",
        r"light\[0\]\.color: found \[1\.2, 0, 0\], expected .*in 0\.\.1",
    ),
    "colour below 0": ("[scene]\nbackground = [0, -0.1, 0]\n", r"scene\.background: .*in 0\.\.1"),
    "short colour": (
        "[ball]\n[ball.material]\ncolor = [1, 0]\n",
        r"ball\.material\.color: .*a list of 3",
    ),
    "missing mesh": (
        '[ball]\nmesh = "nope.obj"\n',
        r"ball\.mesh: found 'nope\.obj', expected a shipped mesh \(arrow, ball, board, floor, "
        r"mount, rod\) or a path to an existing \.obj/.*nope\.obj: file not found",
    ),
    "missing texture": (
        MINIMAL_SWING + '[swing.material]\ntexture = "wood.png"\n',
        r"swing\[0\]\.material\.texture: .*wood\.png: file not found",
    ),
    "mesh name too long to look up": (
        f'[ball]\nmesh = "{"m" * 300}.obj"\n',
        r"ball\.mesh: found 'm+\.\.\., expected a shipped mesh .*m\.obj: cannot be read "
        r"\(File name too long\)$",
    ),
    "texture name too long to look up": (
        MINIMAL_SWING + f'[swing.material]\ntexture = "{"t" * 300}.png"\n',
        r"swing\[0\]\.material\.texture: .*t\.png: cannot be read \(File name too long\)$",
    ),
    "unknown shipped texture": (
        MINIMAL_SWING + '[swing.material]\ntexture = "oak"\n',
        r"swing\[0\]\.material\.texture: found 'oak', expected a shipped texture \(ball, "
        r"floor, marble, metal, wood\) or a path .*no shipped texture of that name",
    ),
    "unknown key": (
        "[ball]\nradious = 0.1\n",
        r"ball\.radious: unknown key, expected one of: .*did you mean 'radius'\?",
    ),
    "unknown table": ("[baal]\n", r"baal: .*did you mean 'ball'\?"),
    "wrong type": ('[simulation]\nstep_hz = "fast"\n', r"simulation\.step_hz: found 'fast'"),
    "bool as number": ("[ball]\nmass = true\n", r"ball\.mass: found True"),
    "bad kind": (
        MINIMAL_SWING.replace('"pendulum"', '"pendulumn"'),
        r'swing\[0\]\.kind: .*did you mean "pendulum"',
    ),
    "fixed with rod": (
        '[[swing]]\nkind = "fixed"\nrod_length = 1.0\n',
        r"swing\[0\]\.rod_length: .*no such key on a fixed board",
    ),
    "pendulum with center": (MINIMAL_SWING + "center = [0, 0]\n", r"swing\[0\]\.center: "),
    "corner too round": (
        MINIMAL_SWING + "corner_radius = 0.1\n",
        r"swing\[0\]\.corner_radius: .*at most half the board thickness",
    ),
    "step rate too low": ("[simulation]\nstep_hz = 10\n", r"simulation\.step_hz: .*30\.\.4000"),
    "zero substeps": ("[simulation]\nmax_substeps = 0\n", r"simulation\.max_substeps: "),
    "bad shading": ('[render]\nshading = "phongg"\n', r'render\.shading: .*did you mean "phong"'),
    "bad map size": ("[render]\nshadow_map_size = 1000\n", r"render\.shadow_map_size: .*1024"),
    "camera on target": (
        "[camera]\nposition = [1, 1, 1]\ntarget = [1, 1, 1]\n",
        r"camera\.target: .*different from camera\.position",
    ),
    "swing not a table": ("swing = [1, 2]\n", r"swing\[0\]: found 1, expected a table"),
    "syntax": ("[ball\n", r"invalid TOML"),
}


@pytest.mark.parametrize("case", sorted(REJECTED))
def test_rejected_case_names_file_key_and_expectation(case: str, write_scene) -> None:
    text, pattern = REJECTED[case]
    path = write_scene(text)
    with pytest.raises(ConfigError) as info:
        load_scene(path)
    message = str(info.value)
    assert message.startswith(str(path)), message
    assert "expected" in message
    assert re.search(pattern, message), message


def test_non_utf8_bytes_are_reported(tmp_path: Path) -> None:
    path = tmp_path / "latin1.toml"
    path.write_bytes(b"[ball]\n# caf\xe9\n")
    with pytest.raises(ConfigError, match=r"not UTF-8 at offset 12"):
        load_scene(path)


def test_missing_file_is_reported(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"no such file"):
        load_scene(tmp_path / "absent.toml")


def test_a_file_too_big_for_a_scene_is_refused_before_it_fills_the_memory(
    tmp_path: Path,
) -> None:
    """A --config naming a video or /dev/zero: one error after 64 MiB, not a MemoryError
    (or the machine's OOM killer) after reading all of it."""
    from game.config.loader import MAX_TOML_BYTES

    big = tmp_path / "clip.toml"
    with big.open("wb") as f:
        f.truncate(MAX_TOML_BYTES + 1)  # sparse: no disk used
    with pytest.raises(ConfigError) as err:
        load_scene(big)
    assert str(err.value) == (
        f"{big}: found 'more than 64 MiB', expected a TOML file of at most 64 MiB"
    )
    big.write_bytes(b"# " + b"x" * (MAX_TOML_BYTES - 3) + b"\n")  # at the limit: read
    assert isinstance(load_scene(big), SceneConfig)
