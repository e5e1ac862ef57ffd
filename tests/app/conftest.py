"""App test fixtures: pyglet in headless mode (set before any window module loads), the
shipped scene as a fresh world, small texture files, and the default bindings."""

from __future__ import annotations

from pathlib import Path

import pyglet
import pytest

pyglet.options["headless"] = True

from PIL import Image  # noqa: E402

from game import DEFAULT_KEYS, DEFAULT_SCENE  # noqa: E402
from game.config.keys import load_key_bindings  # noqa: E402
from game.config.loader import load_scene  # noqa: E402
from game.world.build import build_world  # noqa: E402
from game.world.edits import Editor, Env  # noqa: E402
from game.world.history import History  # noqa: E402
from game.world.world import World  # noqa: E402


@pytest.fixture
def world() -> World:
    return build_world(load_scene(DEFAULT_SCENE))


@pytest.fixture
def textures(tmp_path: Path) -> list[Path]:
    out = []
    for name, color in (("red.png", (200, 30, 30)), ("green.png", (30, 200, 30))):
        path = tmp_path / "tex" / name
        path.parent.mkdir(exist_ok=True)
        Image.new("RGB", (8, 8), color).save(path)
        out.append(path.resolve())
    return out


def pil_check(path: Path) -> None:
    """Stand-in image check: raises for a file Pillow cannot decode."""
    from game.errors import AssetError

    try:
        with Image.open(path) as im:
            im.load()
    except Exception as exc:  # noqa: BLE001
        raise AssetError(path, f"not a readable image ({exc.__class__.__name__})") from None


@pytest.fixture
def env(tmp_path: Path, textures: list[Path]) -> Env:
    shots = iter(range(1000))
    return Env(
        textures=textures,
        check_image=pil_check,
        screenshot_path=lambda: tmp_path / f"shot{next(shots)}.png",
        save_path=tmp_path / "saved_scene.toml",
    )


@pytest.fixture
def editor(env: Env, world: World) -> Editor:
    """The editor on `world`, with an undo history listening as the app's does."""
    history = History()
    history.clear(world)
    env.history = history
    editor = Editor(env)
    editor.listeners.append(history.record)
    return editor


@pytest.fixture
def bindings():
    return load_key_bindings(DEFAULT_KEYS)
