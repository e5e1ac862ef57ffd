"""The editor: `Editor.perform` runs an action's handler and reports what changed."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from game.config.actions import ACTIONS
from game.config.schema import Look
from game.world import state
from game.world.components import Color
from game.world.edits.registry import HANDLERS, Env
from game.world.edits.values import clamp
from game.world.selection import Refused
from game.world.state import Change
from game.world.world import World


@dataclass(frozen=True)
class Outcome:
    """What one `perform` did: the message for the HUD and every value it changed."""

    action: str
    value: Any
    message: str
    changes: tuple[Change, ...]


Listener = Callable[[World, Outcome], None]


@dataclass
class Editor:
    """The one entry point for edits; shared by the input system and the panel."""

    env: Env = field(default_factory=Env)
    #: Called after every edit that was done (not after refusals).
    listeners: list[Listener] = field(default_factory=list)

    def attempt(self, world: World, action: str, value: Any = None) -> Outcome | Refused:
        """`perform`, with a refusal returned rather than raised: what happened, or why it
        could not (both have the HUD `message`). Keys, the mouse and the panel use this."""
        try:
            return self.perform(world, action, value)
        except Refused as refusal:
            return refusal

    def perform(self, world: World, action: str, value: Any = None) -> Outcome:
        """Run `action` (a name of `ACTIONS`) with `value`; Refused leaves the world as it was."""
        handler = HANDLERS.get(action)
        if handler is None:
            raise ValueError(f"no action named {action!r}")
        before = state.snapshot(world)
        try:
            message = handler(world, ACTIONS[action], value, self.env)
        except Exception:  # a refusal, or a bad value: either way nothing stays changed
            state.restore(world, before)
            raise
        changes = state.diff(before, state.snapshot(world))
        if _paint_over_mesh_looks(world, changes) | _sky_follows_background(world, changes):
            changes = state.diff(before, state.snapshot(world))
        outcome = Outcome(action, value, message, changes)
        for listener in self.listeners:
            listener(world, outcome)
        return outcome


def _paint_over_mesh_looks(world: World, changes: Sequence[Change]) -> bool:
    """A material whose colour or texture an edit changed takes the scene's look: with
    `Look.MESH` the mesh file's own colours would hide the edit. True if any switched (the
    switch is part of the edit's changes, so undo puts it back; an edit that changed the
    look too, such as that undo, is left as it is)."""
    switched = False
    changed = {c.path for c in changes}
    for change in changes:
        owner, _, key = change.path.rpartition(".")
        if key in ("color", "texture") and owner.endswith(".material"):
            look = f"{owner}.look"
            # An edit that set the look itself (undo, redo putting one back) keeps it.
            if look not in changed and state.get(world, look) is Look.MESH:
                state.put(world, look, Look.SCENE)
                switched = True
    return switched


#: The background's colour (the sky's zenith) and the horizon's, which follows it.
BACKGROUND_PATH, HORIZON_PATH = "scene.background", "scene.horizon"


def _sky_follows_background(world: World, changes: Sequence[Change]) -> bool:
    """An edit of the background colour moves the whole sky: the horizon (and so the haze
    the ground fades into, most of the backdrop in a view looking down) follows the zenith
    keeping its place relative to it (`following_horizon`). True if the horizon moved (part
    of the edit's changes, so undo puts it back; an edit that set the horizon too, such as
    that undo, is left as it is)."""
    by_path = {c.path: c for c in changes}
    background = by_path.get(BACKGROUND_PATH)
    if background is None or HORIZON_PATH in by_path:
        return False
    horizon = state.get(world, HORIZON_PATH)
    moved = following_horizon(background.old, background.new, horizon)
    if moved == tuple(horizon):
        return False
    state.put(world, HORIZON_PATH, moved)
    return True


def following_horizon(old: Color, new: Color, horizon: Color) -> Color:
    """The horizon colour for a sky whose zenith moves from `old` to `new`, keeping the
    gradient's shape: per channel, a horizon lighter than the zenith stays the same fraction
    of the way from the zenith to white (the default sky's pale horizon stays pale), a
    darker one the same fraction of the zenith."""
    out = []
    for z0, z1, h in zip(old, new, horizon, strict=True):
        if h >= z0:
            k = (h - z0) / (1.0 - z0) if z0 < 1.0 else 1.0
            c = z1 + k * (1.0 - z1)
        else:
            c = z1 * h / z0
        out.append(round(clamp(c, 0.0, 1.0), 6))
    return (out[0], out[1], out[2])
