"""The world's editable values, addressed by scene-key paths: read, write, snapshot, diff.

A path is the key path a scene file and its loader errors use ("simulation.time_scale",
"swing[2].material.ka", "light[0].power", "scene.background", "camera.position"), or a path
of view state that is not saved ("render.physics_debug", "clock.paused", "ui.selected").
"lights" is the whole light list, as a tuple of `(direction, power, color)`: adding or
removing a light changes it as one value.

`snapshot` and `diff` are how `game.world.edits.Editor` reports what an edit changed, and
`put(world, change.path, change.old)` undoes a change.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, fields
from typing import Any

from game.config.params import table_path
from game.config.schema import PARAMS, section_params
from game.world.components import (
    DirectionalLight,
    Entity,
    RenderSettings,
    SimulationSettings,
    UiState,
)
from game.world.world import World

LightState = tuple[tuple[float, float, float], float, tuple[float, float, float]]

_SIMULATION_KEYS = tuple(f.name for f in fields(SimulationSettings))
_SCENE_KEYS = tuple(p.key for p in section_params("scene"))
_RENDER_KEYS = tuple(f.name for f in fields(RenderSettings) if f.name not in _SCENE_KEYS)
_CAMERA_KEYS = tuple(p.key for p in section_params("camera"))
_MATERIAL_KEYS = tuple(p.key for p in section_params("material"))
_LIGHT_KEYS = tuple(p.key for p in section_params("light"))
_UI_KEYS = tuple(f.name for f in fields(UiState) if f.name != "messages")
_LIGHT = re.compile(r"light\[(\d+)\]")
_SWING = re.compile(r"swing\[(\d+)\]")
LIGHTS = "lights"


@dataclass(frozen=True)
class Change:
    """One value an edit changed: where, what it was, what it is now."""

    path: str
    old: Any
    new: Any

    @property
    def saved(self) -> bool:
        """Whether the value belongs to the scene file (undo-worthy), not to the view."""
        if self.path == LIGHTS:
            return True
        param = PARAMS.get(table_path(self.path))
        return param is not None and param.saved


def _entity(world: World, owner: str) -> Entity:
    if owner == "ball" and world.ball is not None:
        return world.ball
    if owner == "floor" and world.floor is not None:
        return world.floor
    match = _SWING.fullmatch(owner)
    if match is not None and int(match.group(1)) < len(world.swings):
        return world.swings[int(match.group(1))]
    raise KeyError(owner)


def _locate(world: World, path: str) -> tuple[object, str]:
    """The object holding a path's value and the attribute name; KeyError for no such path."""
    owner, _, key = path.rpartition(".")
    holder: object
    if owner == "simulation" and key == "ball_speed":
        holder = world
    elif owner == "simulation" and key in _SIMULATION_KEYS:
        holder = world.simulation
    elif (owner == "render" and key in _RENDER_KEYS) or (owner == "scene" and key in _SCENE_KEYS):
        holder = world.render
    elif owner == "camera" and key in _CAMERA_KEYS:
        holder = world.camera
    elif owner == "ui" and key in _UI_KEYS:
        holder = world.ui
    elif owner == "clock" and key == "paused":
        holder = world.clock
    elif owner.endswith(".material") and key in _MATERIAL_KEYS:
        holder = _entity(world, owner.removesuffix(".material")).material
    elif (match := _LIGHT.fullmatch(owner)) is not None and key in _LIGHT_KEYS:
        index = int(match.group(1))
        if index >= len(world.lights):
            raise KeyError(path)
        holder = world.lights[index]
    else:
        raise KeyError(path)
    return holder, key


def get(world: World, path: str) -> Any:
    """The value at `path`."""
    if path == LIGHTS:
        return tuple((lt.direction, lt.power, lt.color) for lt in world.lights)
    holder, key = _locate(world, path)
    return getattr(holder, key)


def put(world: World, path: str, value: Any) -> None:
    """Set the value at `path` (the caller has checked it; see `Editor.perform`)."""
    if path == LIGHTS:
        world.replace_lights([DirectionalLight(d, p, c) for d, p, c in value])
        return
    holder, key = _locate(world, path)
    setattr(holder, key, value)


def _holders(world: World) -> list[tuple[str, object, tuple[str, ...]]]:
    """(path prefix, object, attribute names) for every editable value but the light list."""
    out: list[tuple[str, object, tuple[str, ...]]] = [
        ("simulation.", world.simulation, _SIMULATION_KEYS),
        ("render.", world.render, _RENDER_KEYS),
        ("scene.", world.render, _SCENE_KEYS),
        ("camera.", world.camera, _CAMERA_KEYS),
        ("ui.", world.ui, _UI_KEYS),
        ("clock.", world.clock, ("paused",)),
    ]
    if world.ball is not None:
        out.append(("ball.material.", world.ball.material, _MATERIAL_KEYS))
    for i, swing in enumerate(world.swings):
        out.append((f"swing[{i}].material.", swing.material, _MATERIAL_KEYS))
    if world.floor is not None:
        out.append(("floor.material.", world.floor.material, _MATERIAL_KEYS))
    for i, light in enumerate(world.lights):
        out.append((f"light[{i}].", light, _LIGHT_KEYS))
    return out


def paths(world: World) -> list[str]:
    """Every editable path of this world."""
    out = [prefix + key for prefix, _, keys in _holders(world) for key in keys]
    return [*out, "simulation.ball_speed", LIGHTS]


def snapshot(world: World) -> dict[str, Any]:
    """Every editable value by path (values are immutable: tuples, numbers, enums, paths)."""
    out = {
        prefix + key: getattr(holder, key)
        for prefix, holder, keys in _holders(world)
        for key in keys
    }
    out["simulation.ball_speed"] = world.ball_speed
    out[LIGHTS] = get(world, LIGHTS)
    return out


def diff(before: dict[str, Any], after: dict[str, Any]) -> tuple[Change, ...]:
    """What changed between two snapshots; a changed light count is one "lights" change."""
    lights_resized = len(before[LIGHTS]) != len(after[LIGHTS])
    out = []
    for path in after.keys() | before.keys():
        if lights_resized and path.startswith("light["):
            continue
        if path == LIGHTS and not lights_resized:
            continue
        old, new = before.get(path), after.get(path)
        if old != new:
            out.append(Change(path, old, new))
    return tuple(sorted(out, key=lambda c: c.path))


def restore(world: World, before: dict[str, Any]) -> None:
    """Put back every value that differs from the snapshot `before`."""
    for change in diff(before, snapshot(world)):
        put(world, change.path, change.old)
