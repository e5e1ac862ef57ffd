"""A hash of the world's state, bit for bit: what a replay must reach to match its recording.

It covers the simulated state (clock steps and time, every pose, velocity and angle, run
counts) and every value a scene file holds (`state.snapshot`, saved paths only). Floats are
hashed by their exact bits (`float.hex`), so two states hash alike only if they are
identical. View state (selection, overlays, the renderer's interpolation alpha, HUD messages) is
left out, and so is `clock.dropped_time`, wall time the substep cap dropped: bookkeeping of
how fast the frames came, not part of the simulated state. So is the camera's position and
target: the camera rig (the follow camera, view glides) moves them every frame by the
frame's wall time, and nothing simulated depends on them (a pick is recorded as what it
selected). The camera's other keys (`fov_y`, `follow`) are in.
"""

from __future__ import annotations

import hashlib
from enum import Enum
from pathlib import Path
from typing import Any

from game.world import state
from game.world.components import Pose
from game.world.state import Change
from game.world.world import World

#: The camera's pose: view state, moved frame by frame by wall time (follow, view glides).
CAMERA_POSE = tuple(f"camera.{key}" for key in state.POSE_KEYS)


def _text(value: Any) -> str:
    """A canonical text of a value: floats by their bits, containers element by element."""
    if value is None or isinstance(value, bool | int | str):
        return repr(value)
    if isinstance(value, float):
        return value.hex()
    if isinstance(value, Enum):
        return f"{type(value).__name__}.{value.name}"
    if isinstance(value, Path):
        return repr(value.as_posix())
    if isinstance(value, Pose):
        return _text((value.x, value.y, value.angle))
    if isinstance(value, tuple | list):
        return "(" + ",".join(_text(v) for v in value) + ")"
    raise TypeError(f"cannot hash {value!r}")


def state_lines(world: World) -> list[str]:
    """The lines the hash is taken over (also handy to see where two states differ)."""
    clock, stats = world.clock, world.stats
    lines = [
        f"clock {_text((clock.steps, clock.time, clock.paused))}",
        f"stats {_text((stats.runs_started, stats.runs_finished, stats.respawns))}",
        f"stats.max_ball_speed {_text(stats.max_ball_speed)} {stats.last_event!r}",
        f"ball_speed {_text(world.simulation.ball_speed)}",
    ]
    for e in world.entities:
        t = e.transform
        parts: list[Any] = [e.id, e.kind, t.pose, t.previous]
        if e.ball is not None:
            parts += [e.ball.velocity, e.ball.omega]
        if e.swing is not None:
            parts += [e.swing.angle, e.swing.omega]
        lines.append(f"entity {_text(tuple(parts))}")
    for path, value in sorted(state.snapshot(world).items()):
        if Change(path, None, None).saved and path not in CAMERA_POSE:
            lines.append(f"{path} {_text(value)}")
    return lines


def state_hash(world: World) -> str:
    """SHA-256 (hex) of `state_lines`."""
    return hashlib.sha256("\n".join(state_lines(world)).encode("utf-8")).hexdigest()
