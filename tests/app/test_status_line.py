"""The HUD's long status names each render switch exactly while it is on: the gizmos live in
the [render] table, the two debug views in the world's unsaved view state."""

from __future__ import annotations

from game import DEFAULT_SCENE
from game.config.loader import load_scene
from game.config.schema import PARAMS
from game.systems.hud.text import state_lines
from game.world import state
from game.world.build import build_world
from game.world.edits import Editor
from game.world.world import World

SWITCHES = ("gizmos", "physics_debug", "shadow_debug")


def _named(world: World) -> set[str]:
    text = "\n".join(state_lines(world))
    return {key for key in SWITCHES if PARAMS[f"render.{key}"].name in text}


def test_each_switch_is_named_while_it_is_on() -> None:
    world = build_world(load_scene(DEFAULT_SCENE))
    editor = Editor()
    start = {key for key in SWITCHES if state.get(world, f"render.{key}")}
    assert _named(world) == start
    on = set(start)
    for key in SWITCHES * 2:  # each turned over, then back
        editor.perform(world, key)
        on ^= {key}
        assert _named(world) == on, key
    assert on == start
