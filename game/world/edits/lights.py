"""Edits of the lights: add, remove, select, turn, aim, power, colour."""

from __future__ import annotations

import colorsys
import math
from typing import Any

from game.config.actions import Action
from game.config.params import Param
from game.config.schema import MAX_LIGHTS
from game.world import state
from game.world import view as cam
from game.world.components import DirectionalLight, Vec3
from game.world.edits.materials import LIGHT_PRESETS, next_preset
from game.world.edits.registry import Env, handles, steps
from game.world.edits.values import clamp, stable_unit, step_paths
from game.world.selection import Refused, selected_light_index
from game.world.world import World

#: Elevation of a light's travel below the horizon, kept off the poles so azimuth stays
#: defined (a loaded light may point straight down; the first turn moves it off the pole).
LIGHT_ELEVATION_RANGE = (math.radians(-89.0), math.radians(89.0))


GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))


def light_angles(direction: Vec3) -> tuple[float, float]:
    """(azimuth about +y, elevation below the horizon) of a light's travel direction."""
    x, y, z = direction
    return math.atan2(x, z), math.asin(clamp(-y, -1.0, 1.0))


def light_direction(azimuth: float, elevation: float) -> Vec3:
    c = math.cos(elevation)
    return stable_unit((c * math.sin(azimuth), -math.sin(elevation), c * math.cos(azimuth)))


def _light_index(world: World, value: Any) -> int:
    """The light `value` names (an index); Refused for one there is not."""
    index = int(value)
    if not 0 <= index < len(world.lights):
        raise Refused(f"no light {index}")
    return index


def _aim(world: World, index: int, direction: Vec3) -> str:
    """Point light `index` along `direction`."""
    state.put(world, f"light[{index}].direction", direction)
    az, el = map(math.degrees, light_angles(direction))
    return f"light {index}: azimuth {az:.0f}, elevation {el:.0f} degrees"


def _turn(world: World, d_azimuth: float, d_elevation: float) -> str:
    index = selected_light_index(world)
    azimuth, elevation = light_angles(world.lights[index].direction)
    elevation = clamp(elevation + d_elevation, *LIGHT_ELEVATION_RANGE)
    return _aim(world, index, light_direction(azimuth + d_azimuth, elevation))


@steps("light.direction")
def _turn_key(world: World, action: Action, param: Param, steps: float) -> str:
    assert param.step is not None
    angle = math.radians(param.step) * steps
    vertical = action.name in ("light_up", "light_down")
    return _turn(world, 0.0 if vertical else angle, angle if vertical else 0.0)


@handles("turn_light")
def _turn_drag(world: World, action: Action, value: Any, env: Env) -> str:
    per_pixel = cam.ORBIT_RADIANS_PER_PIXEL
    return _turn(world, value[0] * per_pixel, value[1] * per_pixel)


def aimed_direction(direction: Vec3) -> Vec3:
    """A light's travel direction as an edit stores it: unit length, its elevation held
    inside LIGHT_ELEVATION_RANGE like every turn; ValueError for zero or non-finite."""
    norm = math.sqrt(sum(c * c for c in direction))
    if not (math.isfinite(norm) and norm > 0.0):
        raise ValueError(f"a light's direction is three finite numbers, not all 0: {direction}")
    unit = (direction[0] / norm, direction[1] / norm, direction[2] / norm)
    azimuth, elevation = light_angles(unit)
    return light_direction(azimuth, clamp(elevation, *LIGHT_ELEVATION_RANGE))


@handles("aim_light")
def _aim_light(world: World, action: Action, value: Any, env: Env) -> str:
    """Point light `value[0]` along `value[1]` (where a drag of its arrow ended)."""
    try:
        index = int(value[0])
        x, y, z = (float(c) for c in value[1])  # ValueError for another count
        direction = aimed_direction((x, y, z))
    except (TypeError, ValueError, IndexError):
        raise Refused(
            f"aim_light takes (light index, (x, y, z) not all 0), not {value!r}"
        ) from None
    world.ui.light_index = _light_index(world, index)
    return _aim(world, index, direction)


def new_light(index: int) -> DirectionalLight:
    """The index-th added light: golden-angle azimuths and hues, so each looks different."""
    azimuth = index * GOLDEN_ANGLE
    hue = (index * 0.618034) % 1.0
    r, g, b = colorsys.hsv_to_rgb(hue, 0.35, 1.0)
    return DirectionalLight(
        light_direction(azimuth, math.radians(50.0)), 0.5, (round(r, 4), round(g, 4), round(b, 4))
    )


@handles("light_add")
def _add_light(world: World, action: Action, value: Any, env: Env) -> str:
    if len(world.lights) >= MAX_LIGHTS:
        raise Refused(f"at most {MAX_LIGHTS} lights")
    world.replace_lights([*world.lights, new_light(len(world.lights))])
    world.ui.light_index = len(world.lights) - 1
    return f"added light {world.ui.light_index}"


@handles("light_remove")
def _remove_light(world: World, action: Action, value: Any, env: Env) -> str:
    if not world.lights:
        raise Refused("no light to remove")
    index = selected_light_index(world) if value is None else _light_index(world, value)
    world.replace_lights([light for i, light in enumerate(world.lights) if i != index])
    world.ui.light_index = min(index, max(len(world.lights) - 1, 0))
    return f"removed light {index}"


@handles("light_next", "light_prev")
def _cycle_light(world: World, action: Action, value: Any, env: Env) -> str:
    world.ui.light_index = (selected_light_index(world) + int(action.steps)) % len(world.lights)
    return f"light {world.ui.light_index} selected"


@handles("light_select")
def _select_light(world: World, action: Action, value: Any, env: Env) -> str:
    world.ui.light_index = _light_index(world, value)
    return ""


@steps("light.power")
def _light_power(world: World, action: Action, param: Param, steps: float) -> str:
    index = selected_light_index(world)
    power = step_paths(world, param, [f"light[{index}].{param.key}"], steps)
    return f"light {index} {param.name} {param.format(power)}"


@handles("light_color")
def _light_color(world: World, action: Action, value: Any, env: Env) -> str:
    index = selected_light_index(world)
    path = f"light[{index}].color"
    name, color = next_preset(state.get(world, path), LIGHT_PRESETS, 1)
    state.put(world, path, color)
    return f"light {index} colour {name}"
