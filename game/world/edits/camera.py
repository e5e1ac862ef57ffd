"""The camera: orbit, pan, zoom, follow, views and framing."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from game.config.actions import Action
from game.config.schema import PARAMS
from game.world import framing, rig, state
from game.world import view as cam
from game.world.components import Camera, Target
from game.world.edits.registry import Env, handles
from game.world.edits.values import toggle
from game.world.selection import Refused, describe
from game.world.world import World


def _camera_move(world: World, move: Callable[[Camera], None]) -> str:
    """Move the camera (a glide under way stops: the user moved it); a move that would leave
    the range scene files accept is not made."""
    rig.cancel_glide(world.rig)
    camera = world.camera
    before = (camera.position, camera.target)
    move(camera)
    lo, hi = PARAMS["camera.position"].bounds
    if not all(lo <= c <= hi for c in (*camera.position, *camera.target)):
        camera.position, camera.target = before
    return ""


@handles("view_reset")
def _reset_view(world: World, action: Action, value: Any, env: Env) -> str:
    world.camera = Camera.placed(world.config.camera)
    rig.cancel_glide(world.rig)
    return "view reset"


@handles("orbit")
def _orbit(world: World, action: Action, value: Any, env: Env) -> str:
    return _camera_move(world, lambda c: cam.orbit(c, value[0], value[1]))


@handles("pan")
def _pan(world: World, action: Action, value: Any, env: Env) -> str:
    """Pan; the follow camera would pull the view straight back, so panning turns it off."""
    message = follow_off(world)
    _camera_move(world, lambda c: cam.pan(c, value[0], value[1], value[2]))
    return message


def _zoom_by(world: World, clicks: float) -> str:
    return _camera_move(world, lambda c: cam.zoom(c, clicks))


def follow_off(world: World) -> str:
    if not world.camera.cfg.follow:
        return ""
    state.put(world, "camera.follow", False)
    return "follow camera off"


@handles("follow")
def _follow(world: World, action: Action, value: Any, env: Env) -> str:
    if world.ball is None and not world.camera.cfg.follow:
        raise Refused("this scene has no ball to follow")
    return toggle(world, "camera.follow")


#: The fixed views by action: their name and the camera's (yaw, pitch) about its target.
_PRESETS = {
    "view_front": ("front", (0.0, 0.0)),
    "view_side": ("side", (math.pi / 2, 0.0)),
    "view_top": ("top", (0.0, framing.TOP_PITCH)),
}


@handles(*_PRESETS)
def _view_preset(world: World, action: Action, value: Any, env: Env) -> str:
    """Glide to a fixed orientation, keeping the distance (and the follow, if on)."""
    name, world.rig.turn = _PRESETS[action.name]
    return f"{name} view"


@handles("view_chain")
def _view_chain(world: World, action: Action, value: Any, env: Env) -> str:
    box = framing.chain_box(world)
    if box is None:
        raise Refused("this scene has nothing to view")
    return _glide_to(world, box, "whole chain", follow_off(world))


@handles("focus")
def _focus(world: World, action: Action, value: Any, env: Env) -> str:
    """Frame the selection; focusing the followed ball only brings the camera closer."""
    box = framing.selection_box(world)
    if box is None:
        raise Refused(f"{describe(world)} has no place in the scene to focus on")
    off = "" if world.ui.selected.target is Target.BALL else follow_off(world)
    return _glide_to(world, box, f"focus on {describe(world)}", off)


def _glide_to(world: World, box: framing.Box, what: str, follow_message: str) -> str:
    """Frame `box`; the message says `what` and whether the follow camera went off."""
    world.rig.frame = box
    return what + (" (follow camera off)" if follow_message else "")


# The wheel's clicks, or the keys' steps.
handles("zoom")(lambda world, action, value, env: _zoom_by(world, float(value)))
handles("zoom_in", "zoom_out")(lambda world, action, value, env: _zoom_by(world, action.steps))
