"""Chain edits on the world alone: an empty chain, the last swing, the swing limit, and a
swing's values held by the loader's rules (kind, range, corner radius)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest

from game.config.loader import load_scene
from game.config.schema import MAX_SWINGS, PARAMS
from game.config.writer import scene_to_toml
from game.systems.physics import PhysicsSystem
from game.world import state
from game.world.build import build_world, world_to_config
from game.world.chain import entry_end
from game.world.components import Selection, Target
from game.world.edits import Assign, Editor, Refused
from game.world.world import World


def _reload(world: World, folder: Path) -> World:
    path = folder / "scene.toml"
    path.write_text(scene_to_toml(world_to_config(world), folder), encoding="utf-8")
    return build_world(load_scene(path))


def test_a_first_swing_hangs_under_the_ball_and_catches_it(world: World, tmp_path: Path):
    editor = Editor()
    world.ui.selected = Selection.swing(0)
    while world.swings:
        editor.perform(world, "swing_remove")
    assert world.ui.selected == Selection(Target.BALL)
    PhysicsSystem(world).advance(world, 240)  # no swings: the ball just falls
    editor.perform(world, "swing_add")
    (first,) = world.swings
    x, y = entry_end(first.swing, 1)
    spawn = world.ball.ball.cfg.position
    assert x == pytest.approx(spawn[0], abs=1e-4) and y < spawn[1]
    physics = PhysicsSystem(world)
    physics.advance(world, 240 * 3)
    assert world.stats.runs_finished >= 1  # it landed on the (one, last) board
    again = _reload(world, tmp_path)
    assert len(again.swings) == 1 and again.swings[0].swing.cfg.mount == first.swing.cfg.mount


def test_the_chain_has_a_limit(world: World):
    editor = Editor()
    world.ui.selected = Selection(Target.BALL)  # no swing selected: add at the end
    for _ in range(MAX_SWINGS - len(world.swings)):
        editor.perform(world, "swing_add")
    assert len(world.swings) == MAX_SWINGS
    with pytest.raises(Refused, match=f"at most {MAX_SWINGS} swings"):
        editor.perform(world, "swing_add")
    world.ui.selected = Selection(Target.SWINGS)
    with pytest.raises(Refused, match="select one swing"):
        editor.perform(world, "swing_remove")


@pytest.mark.parametrize(
    ("path", "bad"),
    [
        ("simulation.time_scale", math.nan),
        ("ball.material.shininess", math.inf),
        ("light[0].power", -math.inf),
        ("ball.material.color", (0.5, math.nan, 0.5)),
        ("scene.background", (math.inf, 0.0, 0.0)),
    ],
)
def test_a_value_that_is_not_a_finite_number_is_refused_and_changes_nothing(
    world: World, path: str, bad: object
):
    """The panel's typed numbers and a recording's puts reach "set": NaN or an infinity
    there is refused (as the loader refuses it), not clamped through to the physics."""
    before = state.snapshot(world)
    with pytest.raises(Refused, match="must be a finite number"):
        Editor().perform(world, "set", Assign((path,), bad))
    assert state.snapshot(world) == before


def test_a_swings_values_are_held_by_the_loaders_rules(world: World, tmp_path: Path):
    editor = Editor()
    with pytest.raises(Refused, match="swing 0 is a fixed board: it has no rod length"):
        editor.perform(world, "set", Assign(("swing[0].rod_length",), 2.0))
    with pytest.raises(Refused, match="must be a finite number"):
        editor.perform(world, "set", Assign(("swing[1].tilt",), math.nan))
    lo, hi = PARAMS["swing.tilt"].bounds
    editor.perform(world, "set", Assign(("swing[1].tilt",), 1000.0))
    assert state.get(world, "swing[1].tilt") == hi
    # The corner radius stays at most half the board's thickness, both ways round.
    editor.perform(world, "set", Assign(("swing[1].corner_radius",), 5.0))
    assert world.swings[1].swing.cfg.corner_radius == world.swings[1].swing.cfg.board[1] / 2
    editor.perform(world, "set", Assign(("swing[2].board",), (2.0, 0.001, 0.5)))
    assert world.swings[2].swing.cfg.board == (
        2.0,
        2 * world.swings[2].swing.cfg.corner_radius,
        0.5,
    )
    with pytest.raises(Refused, match="takes 3 numbers"):
        editor.perform(world, "set", Assign(("swing[2].board",), (1.0, 2.0)))
    # Degrees stay as written: reading and writing back changes no bit, the file keeps them.
    editor.perform(world, "set", Assign(("swing[3].tilt",), -7.123))
    assert state.get(world, "swing[3].tilt") == -7.123
    assert world.swings[3].swing.tilt == math.radians(-7.123)
    again = _reload(world, tmp_path)
    assert replace(world_to_config(again), source=None) == replace(
        world_to_config(world), source=None
    )
    assert again.swings[3].swing.cfg.tilt == -7.123
