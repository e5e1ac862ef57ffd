"""What each user action does to the world. Pure data edits: no pyglet, no GL, no physics.

`perform(world, name, env)` applies one action and returns a short message for the HUD
(may be empty); an action that cannot be done raises `Refused` before changing anything.
"""

from __future__ import annotations

import colorsys
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from game.config.schema import MAX_LIGHTS, SHADING_MODES
from game.errors import AssetError, UserError
from game.world import view as cam
from game.world.components import Camera, Color, DirectionalLight, Vec3
from game.world.selection import (
    Refused,
    color_holders,
    describe,
    selected_light_index,
    selected_materials,
)
from game.world.world import World

MATERIAL_STEP = 0.05
SHININESS_FACTOR = 1.25
SHININESS_RANGE = (1.0, 1000.0)
BALL_SPEED_FACTOR = 1.25
BALL_SPEED_RANGE = (0.1, 4.0)
TIME_SCALE_RANGE = (1.0 / 32.0, 8.0)
LIGHT_TURN = math.radians(5.0)
LIGHT_POWER_STEP = 0.1
LIGHT_POWER_RANGE = (0.0, 100.0)
#: Elevation of a light's travel below the horizon, kept off the poles so azimuth stays defined.
LIGHT_ELEVATION_RANGE = (math.radians(-89.0), math.radians(89.0))
HUE_STEP = 15.0 / 360.0
SV_STEP = 0.05
GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))
#: (shadow map size, PCF taps) from cheapest to finest; (512, 4) is the default scene's
#: setting. Costs and errors of each: bench/shadows.md.
SHADOW_QUALITY: tuple[tuple[int, int], ...] = ((512, 1), (512, 4), (1024, 4), (2048, 9))
PRESETS: tuple[tuple[str, Color], ...] = (
    ("red", (0.85, 0.18, 0.12)),
    ("orange", (0.95, 0.55, 0.1)),
    ("yellow", (0.95, 0.85, 0.2)),
    ("green", (0.25, 0.7, 0.3)),
    ("teal", (0.1, 0.6, 0.6)),
    ("blue", (0.2, 0.4, 0.9)),
    ("purple", (0.55, 0.3, 0.8)),
    ("wood", (0.72, 0.52, 0.32)),
    ("white", (0.95, 0.95, 0.95)),
    ("grey", (0.5, 0.52, 0.55)),
    ("charcoal", (0.08, 0.09, 0.12)),
    ("sky", (0.55, 0.7, 0.9)),
)
LIGHT_PRESETS: tuple[tuple[str, Color], ...] = (
    ("white", (1.0, 1.0, 1.0)),
    ("warm", (1.0, 0.85, 0.6)),
    ("cool", (0.6, 0.75, 1.0)),
    ("red", (1.0, 0.3, 0.25)),
    ("green", (0.35, 1.0, 0.4)),
    ("blue", (0.3, 0.45, 1.0)),
    ("amber", (1.0, 0.65, 0.2)),
    ("magenta", (1.0, 0.35, 0.9)),
)


@dataclass
class Env:
    """What actions need from outside the world: shipped textures, an image check, file names.

    `check_image` raises `game.errors.AssetError` for a file that cannot be used as a texture.
    """

    textures: Sequence[Path] = ()
    check_image: Callable[[Path], object] = lambda path: None
    screenshot_path: Callable[[], Path] = lambda: Path("screenshot.png")
    save_path: Path = Path("saved_scene.toml")


def clamp(value: float, lo: float, hi: float) -> float:
    return lo if value < lo else hi if value > hi else value


def stable_unit(v: Vec3) -> Vec3:
    """v normalised to a fixed point of normalisation, so save-then-load keeps it exactly."""
    for _ in range(8):
        n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
        w = (v[0] / n, v[1] / n, v[2] / n)
        if w == v:
            break
        v = w
    return v


# -- lights ------------------------------------------------------------------------------
def light_angles(direction: Vec3) -> tuple[float, float]:
    """(azimuth about +y, elevation below the horizon) of a light's travel direction."""
    x, y, z = direction
    return math.atan2(x, z), math.asin(clamp(-y, -1.0, 1.0))


def light_direction(azimuth: float, elevation: float) -> Vec3:
    c = math.cos(elevation)
    return stable_unit((c * math.sin(azimuth), -math.sin(elevation), c * math.cos(azimuth)))


def turn_light(world: World, d_azimuth: float, d_elevation: float) -> str:
    light = world.lights[selected_light_index(world)]
    azimuth, elevation = light_angles(light.direction)
    elevation = clamp(elevation + d_elevation, *LIGHT_ELEVATION_RANGE)
    light.direction = light_direction(azimuth + d_azimuth, elevation)
    az, el = light_angles(light.direction)
    return (
        f"light {world.ui.light_index}: azimuth {math.degrees(az):.0f}, "
        f"elevation {math.degrees(el):.0f} degrees"
    )


def new_light(index: int) -> DirectionalLight:
    """The index-th added light: golden-angle azimuths and hues, so each looks different."""
    azimuth = index * GOLDEN_ANGLE
    hue = (index * 0.618034) % 1.0
    r, g, b = colorsys.hsv_to_rgb(hue, 0.35, 1.0)
    return DirectionalLight(
        light_direction(azimuth, math.radians(50.0)), 0.5, (round(r, 4), round(g, 4), round(b, 4))
    )


def add_light(world: World) -> str:
    if len(world.lights) >= MAX_LIGHTS:
        raise Refused(f"at most {MAX_LIGHTS} lights")
    world.lights.append(new_light(len(world.lights)))
    world.ui.light_index = len(world.lights) - 1
    world.revision += 1
    return f"added light {world.ui.light_index}"


def remove_light(world: World) -> str:
    if not world.lights:
        raise Refused("no light to remove")
    index = selected_light_index(world)
    del world.lights[index]
    world.ui.light_index = min(index, max(len(world.lights) - 1, 0))
    world.revision += 1
    return f"removed light {index}"


def cycle_light(world: World, step: int) -> str:
    index = selected_light_index(world)
    world.ui.light_index = (index + step) % len(world.lights)
    return f"light {world.ui.light_index} selected"


def light_power(world: World, step: float) -> str:
    light = world.lights[selected_light_index(world)]
    light.power = round(clamp(light.power + step, *LIGHT_POWER_RANGE), 6)
    return f"light {world.ui.light_index} power {light.power:.2f}"


def light_color(world: World) -> str:
    light = world.lights[selected_light_index(world)]
    name, light.color = _next_preset(light.color, LIGHT_PRESETS, 1)
    return f"light {world.ui.light_index} colour {name}"


# -- colours -----------------------------------------------------------------------------
def _next_preset(
    current: Color, presets: Sequence[tuple[str, Color]], step: int
) -> tuple[str, Color]:
    here = [
        i
        for i, (_, c) in enumerate(presets)
        if max(abs(a - b) for a, b in zip(c, current, strict=True)) < 1e-6
    ]
    index = (here[0] + step) % len(presets) if here else (0 if step > 0 else len(presets) - 1)
    return presets[index]


def preset_color(world: World, step: int) -> str:
    holders = color_holders(world)
    presets = LIGHT_PRESETS if world.ui.selected == "light" else PRESETS
    name, color = _next_preset(getattr(*holders[0]), presets, step)
    for obj, attr in holders:
        setattr(obj, attr, color)
    return f"{describe(world)}: {name}"


def hsv_step(world: World, channel: int, step: float) -> str:
    """Change hue (channel 0, wrapping), saturation (1) or value (2) of the selection's colour."""
    holders = color_holders(world)
    for obj, attr in holders:
        hsv = list(colorsys.rgb_to_hsv(*getattr(obj, attr)))
        hsv[channel] = (
            (hsv[channel] + step) % 1.0 if channel == 0 else clamp(hsv[channel] + step, 0.0, 1.0)
        )
        rgb = colorsys.hsv_to_rgb(*hsv)
        setattr(obj, attr, tuple(round(clamp(c, 0.0, 1.0), 6) for c in rgb))
    h, s, v = colorsys.rgb_to_hsv(*getattr(*holders[0]))
    return f"{describe(world)}: hue {h * 360:.0f}, saturation {s:.2f}, value {v:.2f}"


# -- materials ---------------------------------------------------------------------------
def material_step(world: World, field_name: str, steps: float) -> str:
    """Move ka/kd/ks by 0.05 per step (0..1), shininess by x1.25 per step (1..1000)."""
    materials = selected_materials(world)
    for m in materials:
        if field_name == "shininess":
            value = clamp(m.shininess * SHININESS_FACTOR**steps, *SHININESS_RANGE)
            m.shininess = round(value, 3)
        else:
            value = clamp(getattr(m, field_name) + MATERIAL_STEP * steps, 0.0, 1.0)
            setattr(m, field_name, round(value, 6))
    value = getattr(materials[0], field_name)
    return f"{describe(world)}: {field_name} {value:.{1 if field_name == 'shininess' else 2}f}"


def apply_texture(world: World, path: Path | None, env: Env) -> str:
    """Set the selection's texture after checking the image loads; Refused otherwise."""
    materials = selected_materials(world)
    if path is not None:
        path = Path(path).expanduser().resolve()
        try:
            if not path.is_file():
                raise AssetError(path, "no such file")
            env.check_image(path)
        except UserError as exc:
            raise Refused(f"cannot use {path.name} as a texture: {_short(exc)}") from None
        except Exception as exc:  # noqa: BLE001 - a broken file must never crash the app
            raise Refused(f"cannot use {path.name} as a texture: {exc}") from None
    for m in materials:
        m.texture = path
    return f"{describe(world)}: texture {path.name if path else 'none'}"


def cycle_texture(world: World, step: int, env: Env) -> str:
    materials = selected_materials(world)
    options: list[Path | None] = [None, *[Path(p).resolve() for p in env.textures]]
    current = materials[0].texture
    index = options.index(current) if current in options else 0
    return apply_texture(world, options[(index + step) % len(options)], env)


def _short(exc: Exception) -> str:
    problem = getattr(exc, "problem", None)
    return str(problem if problem else exc)[:80]


# -- simulation and render ---------------------------------------------------------------
def ball_speed(world: World, factor: float) -> str:
    world.ball_speed = round(clamp(world.ball_speed * factor, *BALL_SPEED_RANGE), 6)
    return f"ball speed x{world.ball_speed:.2f}"


def time_scale(world: World, value: float) -> str:
    world.simulation.time_scale = clamp(value, *TIME_SCALE_RANGE)
    return f"time scale x{world.simulation.time_scale:g}"


def shadow_quality(world: World) -> str:
    r = world.render
    here = [i for i, q in enumerate(SHADOW_QUALITY) if q == (r.shadow_map_size, r.pcf)]
    index = (here[0] + 1) % len(SHADOW_QUALITY) if here else 0
    r.shadow_map_size, r.pcf = SHADOW_QUALITY[index]
    return f"shadows {r.shadow_map_size}px, {r.pcf} taps"


def _toggle(world: World, attr: str, label: str) -> str:
    value = not getattr(world.render, attr)
    setattr(world.render, attr, value)
    return f"{label} {'on' if value else 'off'}"


def _select(world: World, selection: str) -> str:
    if selection == "light" and not world.lights:
        raise Refused("there are no lights")
    if selection == "ball" and world.ball is None:
        raise Refused("this scene has no ball")
    if selection == "floor" and world.floor is None:
        raise Refused("this scene has no floor")
    world.ui.selected = selection
    return f"editing {describe(world)}"


def select_next_swing(world: World) -> str:
    count = len(world.swings)
    if count == 0:
        raise Refused("this scene has no swings")
    sel = world.ui.selected
    index = int(sel.split(":")[1]) + 1 if sel.startswith("swing:") else 0
    return _select(world, f"swing:{index % count}")


def reset_view(world: World) -> str:
    c = world.config.camera
    world.camera = Camera(tuple(c.position), tuple(c.target), c.fov_y)  # type: ignore[arg-type]
    return "view reset"


# -- the table ---------------------------------------------------------------------------
def _pause(world: World) -> str:
    world.clock.paused = not world.clock.paused
    return "paused" if world.clock.paused else "running"


def _step(world: World) -> str:
    world.clock.paused = True
    world.requests.steps += 1
    return "step"


def _toggle_ui(world: World, attr: str) -> str:
    setattr(world.ui, attr, not getattr(world.ui, attr))
    return ""


def _set_request(world: World, attr: str, value: object) -> str:
    setattr(world.requests, attr, value)
    return ""


def _zoom(world: World, clicks: float) -> str:
    cam.zoom(world.camera, clicks)
    return ""


def _shading(world: World) -> str:
    modes = SHADING_MODES
    current = world.render.shading
    world.render.shading = (
        modes[(modes.index(current) + 1) % len(modes)] if current in modes else modes[0]
    )
    return f"shading {world.render.shading}"


Handler = Callable[[World, Env], str]

ACTIONS: dict[str, Handler] = {
    "help": lambda w, e: _toggle_ui(w, "show_help"),
    "panel": lambda w, e: _toggle_ui(w, "show_panel"),
    "hud": lambda w, e: _toggle_ui(w, "show_hud"),
    "screenshot": lambda w, e: _set_request(w, "screenshot", e.screenshot_path()),
    "save": lambda w, e: _set_request(w, "save", e.save_path),
    "quit": lambda w, e: _set_request(w, "quit", True),
    "pause": lambda w, e: _pause(w),
    "step": lambda w, e: _step(w),
    "reset": lambda w, e: _set_request(w, "reset", True) or "reset",
    "ball_faster": lambda w, e: ball_speed(w, BALL_SPEED_FACTOR),
    "ball_slower": lambda w, e: ball_speed(w, 1.0 / BALL_SPEED_FACTOR),
    "time_faster": lambda w, e: time_scale(w, w.simulation.time_scale * 2.0),
    "time_slower": lambda w, e: time_scale(w, w.simulation.time_scale / 2.0),
    "time_normal": lambda w, e: time_scale(w, 1.0),
    "select_ball": lambda w, e: _select(w, "ball"),
    "select_swings": lambda w, e: _select(w, "swings"),
    "select_swing": lambda w, e: select_next_swing(w),
    "select_background": lambda w, e: _select(w, "background"),
    "select_floor": lambda w, e: _select(w, "floor"),
    "select_light": lambda w, e: _select(w, "light"),
    "color_next": lambda w, e: preset_color(w, 1),
    "color_prev": lambda w, e: preset_color(w, -1),
    "hue_up": lambda w, e: hsv_step(w, 0, HUE_STEP),
    "hue_down": lambda w, e: hsv_step(w, 0, -HUE_STEP),
    "saturation_up": lambda w, e: hsv_step(w, 1, SV_STEP),
    "saturation_down": lambda w, e: hsv_step(w, 1, -SV_STEP),
    "value_up": lambda w, e: hsv_step(w, 2, SV_STEP),
    "value_down": lambda w, e: hsv_step(w, 2, -SV_STEP),
    "ka_up": lambda w, e: material_step(w, "ka", 1),
    "ka_down": lambda w, e: material_step(w, "ka", -1),
    "kd_up": lambda w, e: material_step(w, "kd", 1),
    "kd_down": lambda w, e: material_step(w, "kd", -1),
    "ks_up": lambda w, e: material_step(w, "ks", 1),
    "ks_down": lambda w, e: material_step(w, "ks", -1),
    "shininess_up": lambda w, e: material_step(w, "shininess", 1),
    "shininess_down": lambda w, e: material_step(w, "shininess", -1),
    "texture_next": lambda w, e: cycle_texture(w, 1, e),
    "texture_prev": lambda w, e: cycle_texture(w, -1, e),
    "light_add": lambda w, e: add_light(w),
    "light_remove": lambda w, e: remove_light(w),
    "light_next": lambda w, e: cycle_light(w, 1),
    "light_prev": lambda w, e: cycle_light(w, -1),
    "light_left": lambda w, e: turn_light(w, -LIGHT_TURN, 0.0),
    "light_right": lambda w, e: turn_light(w, LIGHT_TURN, 0.0),
    "light_up": lambda w, e: turn_light(w, 0.0, LIGHT_TURN),
    "light_down": lambda w, e: turn_light(w, 0.0, -LIGHT_TURN),
    "light_brighter": lambda w, e: light_power(w, LIGHT_POWER_STEP),
    "light_dimmer": lambda w, e: light_power(w, -LIGHT_POWER_STEP),
    "light_color": lambda w, e: light_color(w),
    "shading": lambda w, e: _shading(w),
    "shadows": lambda w, e: _toggle(w, "shadows", "shadows"),
    "shadow_quality": lambda w, e: shadow_quality(w),
    "gizmos": lambda w, e: _toggle(w, "gizmos", "light gizmos"),
    "shadow_debug": lambda w, e: _toggle(w, "shadow_debug", "shadow-map view"),
    "physics_debug": lambda w, e: _toggle(w, "physics_debug", "physics overlay"),
    "view_reset": lambda w, e: reset_view(w),
    "zoom_in": lambda w, e: _zoom(w, 1.0),
    "zoom_out": lambda w, e: _zoom(w, -1.0),
}


def perform(world: World, name: str, env: Env) -> str:
    """Apply key action `name`; returns the HUD message, raises Refused if it cannot be done."""
    return ACTIONS[name](world, env)
