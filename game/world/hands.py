"""Edits the mouse makes on the scene itself: holding a body on a spring, moving a swing.

`grab` sets or clears `World.grab` (the physics applies it every step); `move` puts a
swing's mount (a fixed board's centre) where a drag ended, held in the range the loader
accepts, and the physics rebuilds its space from it. `preview_position` moves the drawn
board during a drag without touching the physics or the undo history; the drag's end
puts the value back and makes the one edit.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from game.config.schema import MAX_COORD, param_at
from game.world import state
from game.world.chain import position_key
from game.world.components import Entity, SwingBody, Vec2
from game.world.grab import Grab, Held, max_force_for
from game.world.selection import Refused
from game.world.world import World


def _held_mass(world: World, grab: Grab) -> tuple[float, float]:
    """(mass, reach) of what `grab` holds: reach bounds the anchor's distance from the
    body's origin (the ball's radius; a swing's rod plus half its board)."""
    if grab.held is Held.BALL:
        ball = world.ball
        if ball is None or ball.ball is None:
            raise Refused("this scene has no ball")
        return ball.ball.cfg.mass, ball.ball.cfg.radius
    s = _swing(world, grab.index)
    if not s.is_pendulum:
        raise Refused(f"swing {grab.index} is a fixed board: nothing to push (Alt+drag moves it)")
    return s.cfg.mass, s.cfg.rod_length + math.hypot(s.cfg.board[0], s.cfg.board[1]) / 2


def grab(world: World, value: Any) -> str:
    """Hold what `value` (a Grab) says, at its target; None lets go."""
    if value is None:
        held, world.grab = world.grab, None
        if held is None:
            return ""
        return "let go of the ball" if held.held is Held.BALL else f"let go of swing {held.index}"
    if not isinstance(value, Grab):
        raise Refused(f"grab takes a Grab or None, not {type(value).__name__}")
    if not value.finite:
        raise Refused("grab: the pointer is not on the physics plane")
    mass, reach = _held_mass(world, value)
    ax, ay = value.anchor
    size = math.hypot(ax, ay)
    if size > reach:  # a point just off the silhouette: onto the body's edge
        ax, ay = ax * reach / size, ay * reach / size
    tx, ty = (min(MAX_COORD, max(-MAX_COORD, c)) for c in value.target)
    force = min(value.max_force, max_force_for(mass, world.simulation.gravity))
    was = world.grab
    started = was is None or (was.held, was.index) != (value.held, value.index)
    world.grab = replace(value, anchor=(ax, ay), target=(tx, ty), max_force=force)
    if not started:
        return ""
    return "holding the ball" if value.held is Held.BALL else f"pushing swing {value.index}"


def _swing(world: World, index: int) -> SwingBody:
    """Swing `index`'s body; Refused for a swing the scene does not have."""
    swings = world.swing_bodies
    if not 0 <= index < len(swings):
        raise Refused(f"this scene has no swing {index}")
    return swings[index]


def position_path(world: World, index: int) -> str:
    """The path of swing `index`'s place in the plane: its mount, or a fixed board's centre."""
    return f"swing[{index}].{position_key(_swing(world, index).cfg)}"


def settled_position(world: World, index: int, point: Any) -> Vec2:
    """`point` as the loader would accept it for swing `index`: each coordinate in range,
    rounded as the parameter says; Refused for a point that is not two finite numbers."""
    p = param_at(position_path(world, index))
    try:
        x, y = (float(v) for v in point)
    except (TypeError, ValueError):
        x = y = math.nan
    if not (math.isfinite(x) and math.isfinite(y)):
        raise Refused(f"{p.key} takes two finite numbers (x, y in m), not {point!r}")
    return (p.settle(x), p.settle(y))


def move(world: World, value: Any) -> str:
    """Put swing `value[0]`'s mount (or centre) at `value[1]`."""
    try:
        index, point = int(value[0]), value[1]
    except (TypeError, ValueError, IndexError):
        raise Refused(f"move takes (swing index, (x, y)), not {value!r}") from None
    path = position_path(world, index)
    where = settled_position(world, index, point)
    state.put(world, path, where)
    return f"swing {index}: {path.rpartition('.')[2]} ({where[0]:.3f}, {where[1]:.3f}) m"


def preview_position(entity: Entity, point: Vec2) -> None:
    """Draw swing `entity` with its mount (or centre) at `point`, leaving the physics alone
    (the world's revision is not bumped) until the drag's end makes the edit."""
    s = entity.swing
    assert s is not None
    place: dict[str, Any] = {position_key(s.cfg): point}
    s.cfg = replace(s.cfg, **place)
    entity.transform.teleport(s.board_pose())
