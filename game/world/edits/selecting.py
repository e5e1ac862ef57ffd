"""What the edits apply to: the selection."""

from __future__ import annotations

from typing import Any

from game.config.actions import Action
from game.world.components import Selection, Target
from game.world.edits.registry import Env, handles
from game.world.selection import Refused, describe
from game.world.world import World


@handles("select_ball", "select_swings", "select_background", "select_floor", "select_light")
def _select_target(world: World, action: Action, value: Any, env: Env) -> str:
    """A "select_..." key picks the target of its name."""
    return _select(world, Selection(Target(action.name.removeprefix("select_"))))


handles("pick", "select")(lambda world, action, value, env: _select(world, value))


def _select(world: World, selection: Any) -> str:
    if not isinstance(selection, Selection):
        raise TypeError(f"select takes a Selection, not {selection!r}")
    target = selection.target
    if target is Target.LIGHT and not world.lights:
        raise Refused("there are no lights")
    if target is Target.BALL and world.ball is None:
        raise Refused("this scene has no ball")
    if target is Target.FLOOR and world.floor is None:
        raise Refused("this scene has no floor")
    if target is Target.SWING and not 0 <= selection.index < len(world.swings):
        raise Refused(f"this scene has no swing {selection.index}")
    world.ui.selected = selection
    return f"editing {describe(world)}"


@handles("select_swing")
def _select_next_swing(world: World, action: Action, value: Any, env: Env) -> str:
    count = len(world.swings)
    if count == 0:
        raise Refused("this scene has no swings")
    sel = world.ui.selected
    index = sel.index + 1 if sel.target is Target.SWING else 0
    return _select(world, Selection.swing(index % count))
