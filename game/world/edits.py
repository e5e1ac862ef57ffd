"""Every edit of the world goes through `Editor.perform(world, action, value)`.

Keys, the wheel, drags, clicks, panel widgets and file drops all call it with an action of
`game.config.actions.ACTIONS` and, for actions that take one, a value. It returns an
`Outcome`: the HUD message and the `Change`s (path, old value, new value) the edit made,
found by snapshotting the world's editable values before and after (`game.world.state`).
An action that cannot be done raises `Refused` and leaves the world as it was. Listeners
registered on the editor see every outcome: that is where undo/redo and recording hook in.

Pure data edits: no pyglet, no GL, no physics. Ranges and steps come from the parameter
declarations (`game.config.schema.PARAMS`), the same ones the loader checks files against.
"""

from __future__ import annotations

import colorsys
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from game.config.actions import ACTIONS, Gesture
from game.config.params import Kind, Param
from game.config.schema import MAX_LIGHTS, PARAMS, Look, ShadingMode, param_at
from game.errors import AssetError, UserError
from game.world import chain, framing, hands, rig, state
from game.world import view as cam
from game.world.components import (
    Answer,
    Camera,
    Color,
    DirectionalLight,
    HudMode,
    Prompt,
    Selection,
    Target,
    Vec3,
)
from game.world.selection import (
    BACKGROUND,
    BALL,
    FLOOR,
    LIGHT,
    SWINGS,
    Refused,
    color_paths,
    describe,
    material_paths,
    selected_light_index,
)
from game.world.state import Change
from game.world.world import World

__all__ = ["Assign", "Change", "Editor", "Env", "HistoryHooks", "Outcome", "Refused"]

#: Elevation of a light's travel below the horizon, kept off the poles so azimuth stays
#: defined (a loaded light may point straight down; the first turn moves it off the pole).
LIGHT_ELEVATION_RANGE = (math.radians(-89.0), math.radians(89.0))
GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))
#: (shadow map size, PCF taps) from cheapest to finest; (512, 4) is the schema's default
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


def _no_check(path: Path) -> object:
    return None


def _default_screenshot() -> Path:
    return Path("screenshot.png")


class HistoryHooks(Protocol):
    """What the undo, redo and record_view actions ask of the undo history
    (`game.world.history.History`); each returns the HUD message or raises Refused."""

    def undo(self, world: World, count: int) -> str: ...

    def redo(self, world: World, count: int) -> str: ...

    def record_view(self, world: World) -> str: ...

    def seal(self) -> None:
        """The gesture ended: the next edit starts a new entry."""


@dataclass
class Env:
    """What actions need from outside the world: shipped textures, an image check, file names,
    and the undo history (None: undo and redo are refused).

    `check_image` raises `game.errors.AssetError` for a file that cannot be used as a texture.
    """

    textures: Sequence[Path] = ()
    check_image: Callable[[Path], object] = _no_check
    screenshot_path: Callable[[], Path] = _default_screenshot
    save_path: Path = Path("saved_scene.toml")
    history: HistoryHooks | None = None


@dataclass(frozen=True)
class Assign:
    """The value of the "set" action: these concrete paths all take `value`."""

    paths: tuple[str, ...]
    value: Any


@dataclass(frozen=True)
class Outcome:
    """What one `perform` did: the message for the HUD and every value it changed."""

    action: str
    value: Any
    message: str
    changes: tuple[Change, ...]

    @property
    def changed(self) -> bool:
        return bool(self.changes)


Listener = Callable[[World, Outcome], None]
Handler = Callable[[World, Any, Env], str]


@dataclass
class Editor:
    """The one entry point for edits; shared by the input system and the panel."""

    env: Env = field(default_factory=Env)
    #: Called after every edit that was done (not after refusals).
    listeners: list[Listener] = field(default_factory=list)

    def perform(self, world: World, action: str, value: Any = None) -> Outcome:
        """Run `action` (a name of `ACTIONS`) with `value`; Refused leaves the world as it was."""
        handler = _HANDLERS.get(action)
        if handler is None:
            raise ValueError(f"no action named {action!r}")
        before = state.snapshot(world)
        try:
            message = handler(world, value, self.env)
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
    paths = {c.path for c in changes}
    if HORIZON_PATH in paths:
        return False
    for change in changes:
        if change.path == BACKGROUND_PATH:
            horizon = state.get(world, HORIZON_PATH)
            moved = following_horizon(change.old, change.new, horizon)
            if moved != tuple(horizon):
                state.put(world, HORIZON_PATH, moved)
                return True
    return False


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
        out.append(round(_clamp(c, 0.0, 1.0), 6))
    return (out[0], out[1], out[2])


def stable_unit(v: Vec3) -> Vec3:
    """v normalised to a fixed point of normalisation, so save-then-load keeps it exactly."""
    for _ in range(8):
        n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
        w = (v[0] / n, v[1] / n, v[2] / n)
        if w == v:
            break
        v = w
    return v


def _clamp(value: float, lo: float, hi: float) -> float:
    return lo if value < lo else hi if value > hi else value


# -- parameters ----------------------------------------------------------------------------
def _step(world: World, param: Param, paths: Sequence[str], steps: float) -> float:
    """Move each path's value by `steps` of the parameter's steps; the first's new value."""
    for path in paths:
        state.put(world, path, param.stepped(state.get(world, path), steps))
    return float(state.get(world, paths[0]))


def _stepping(world: World, name: str) -> str:
    """A stepping action on a value the world holds once (ball speed, time scale)."""
    action = ACTIONS[name]
    assert action.param is not None
    param = PARAMS[action.param]
    value = _step(world, param, [action.param], action.steps)
    return f"{param.name} {param.format(value)}"


def _checked(param: Param, value: Any) -> Any:
    """A value for `param` as the loader would accept it (numbers held in range)."""
    kind = param.kind
    if kind is Kind.NUMBER:
        return param.settle(float(value))
    if kind is Kind.BOOL:
        return bool(value)
    if kind is Kind.CHOICE:
        assert param.enum is not None
        return param.enum(value)
    if kind is Kind.COLOR:
        lo, hi = param.bounds
        return tuple(_clamp(float(c), lo, hi) for c in value[:3])
    if kind is Kind.INTEGER and param.choices and value not in param.choices:
        raise ValueError(f"{param.path}: {value!r} is not one of {param.choices}")
    if kind is Kind.INTEGER:
        bounded = param.lo is not None and param.hi is not None
        return int(param.clamp(int(value))) if bounded else int(value)
    raise ValueError(f"{param.path} cannot be set directly")


def _set(world: World, value: Any, env: Env) -> str:
    if not isinstance(value, Assign):
        raise TypeError(f"set takes an Assign, not {value!r}")
    for path in value.paths:
        if path.startswith("swing[") and path.rpartition(".")[2] in state.SWING_KEYS:
            state.put(world, path, chain.checked_value(world, path, value.value))
        else:
            state.put(world, path, _checked(param_at(path), value.value))
    return ""


# -- lights --------------------------------------------------------------------------------
def light_angles(direction: Vec3) -> tuple[float, float]:
    """(azimuth about +y, elevation below the horizon) of a light's travel direction."""
    x, y, z = direction
    return math.atan2(x, z), math.asin(_clamp(-y, -1.0, 1.0))


def light_direction(azimuth: float, elevation: float) -> Vec3:
    c = math.cos(elevation)
    return stable_unit((c * math.sin(azimuth), -math.sin(elevation), c * math.cos(azimuth)))


def _turn(world: World, d_azimuth: float, d_elevation: float) -> str:
    light = world.lights[selected_light_index(world)]
    azimuth, elevation = light_angles(light.direction)
    elevation = _clamp(elevation + d_elevation, *LIGHT_ELEVATION_RANGE)
    light.direction = light_direction(azimuth + d_azimuth, elevation)
    az, el = light_angles(light.direction)
    return (
        f"light {world.ui.light_index}: azimuth {math.degrees(az):.0f}, "
        f"elevation {math.degrees(el):.0f} degrees"
    )


def _turn_key(world: World, name: str) -> str:
    action = ACTIONS[name]
    step = PARAMS["light.direction"].step
    assert step is not None
    angle = math.radians(step) * action.steps
    vertical = name in ("light_up", "light_down")
    return _turn(world, 0.0 if vertical else angle, angle if vertical else 0.0)


def _turn_drag(world: World, value: Any, env: Env) -> str:
    dx, dy = value[0], value[1]
    per_pixel = cam.ORBIT_RADIANS_PER_PIXEL
    return _turn(world, dx * per_pixel, dy * per_pixel)


def aimed_direction(direction: Vec3) -> Vec3:
    """A light's travel direction as an edit stores it: unit length, its elevation held
    inside LIGHT_ELEVATION_RANGE like every turn; ValueError for zero or non-finite."""
    norm = math.sqrt(sum(c * c for c in direction))
    if not (math.isfinite(norm) and norm > 0.0):
        raise ValueError(f"a light's direction is three finite numbers, not all 0: {direction}")
    unit = (direction[0] / norm, direction[1] / norm, direction[2] / norm)
    azimuth, elevation = light_angles(unit)
    return light_direction(azimuth, _clamp(elevation, *LIGHT_ELEVATION_RANGE))


def _aim_light(world: World, value: Any, env: Env) -> str:
    """Point light `value[0]` along `value[1]` (where a drag of its arrow ended)."""
    try:
        index, raw = int(value[0]), tuple(float(c) for c in value[1])
        if len(raw) != 3:
            raise ValueError(raw)
        direction = aimed_direction((raw[0], raw[1], raw[2]))
    except (TypeError, ValueError, IndexError):
        raise Refused(
            f"aim_light takes (light index, (x, y, z) not all 0), not {value!r}"
        ) from None
    if not 0 <= index < len(world.lights):
        raise Refused(f"no light {index}")
    world.lights[index].direction = direction
    world.ui.light_index = index
    az, el = light_angles(direction)
    return (
        f"light {index}: azimuth {math.degrees(az):.0f}, elevation {math.degrees(el):.0f} degrees"
    )


def new_light(index: int) -> DirectionalLight:
    """The index-th added light: golden-angle azimuths and hues, so each looks different."""
    azimuth = index * GOLDEN_ANGLE
    hue = (index * 0.618034) % 1.0
    r, g, b = colorsys.hsv_to_rgb(hue, 0.35, 1.0)
    return DirectionalLight(
        light_direction(azimuth, math.radians(50.0)), 0.5, (round(r, 4), round(g, 4), round(b, 4))
    )


def _add_light(world: World, value: Any, env: Env) -> str:
    if len(world.lights) >= MAX_LIGHTS:
        raise Refused(f"at most {MAX_LIGHTS} lights")
    world.add_light(new_light(len(world.lights)))
    world.ui.light_index = len(world.lights) - 1
    return f"added light {world.ui.light_index}"


def _remove_light(world: World, value: Any, env: Env) -> str:
    if not world.lights:
        raise Refused("no light to remove")
    index = selected_light_index(world) if value is None else int(value)
    if not 0 <= index < len(world.lights):
        raise Refused(f"no light {index}")
    world.remove_light(index)
    world.ui.light_index = min(index, max(len(world.lights) - 1, 0))
    return f"removed light {index}"


def _cycle_light(world: World, step: int) -> str:
    index = selected_light_index(world)
    world.ui.light_index = (index + step) % len(world.lights)
    return f"light {world.ui.light_index} selected"


def _select_light(world: World, value: Any, env: Env) -> str:
    index = int(value)
    if not 0 <= index < len(world.lights):
        raise Refused(f"no light {index}")
    world.ui.light_index = index
    return ""


def _light_power(world: World, name: str) -> str:
    index = selected_light_index(world)
    param = PARAMS["light.power"]
    power = _step(world, param, [f"light[{index}].power"], ACTIONS[name].steps)
    return f"light {index} {param.name} {param.format(power)}"


def _light_color(world: World) -> str:
    index = selected_light_index(world)
    path = f"light[{index}].color"
    name, color = _next_preset(state.get(world, path), LIGHT_PRESETS, 1)
    state.put(world, path, color)
    return f"light {index} colour {name}"


# -- colours -------------------------------------------------------------------------------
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


def _preset_color(world: World, step: int) -> str:
    paths = color_paths(world)
    presets = LIGHT_PRESETS if world.ui.selected.target is Target.LIGHT else PRESETS
    name, color = _next_preset(state.get(world, paths[0]), presets, step)
    for path in paths:
        state.put(world, path, color)
    return f"{describe(world)}: {name}"


def _hsv_step(world: World, channel: int, name: str) -> str:
    """Change hue (channel 0, wrapping), saturation (1) or value (2) of the selection's colour."""
    step = ACTIONS[name].steps / (360.0 if channel == 0 else 1.0)
    paths = color_paths(world)
    for path in paths:
        hsv = list(colorsys.rgb_to_hsv(*state.get(world, path)))
        hsv[channel] = (
            (hsv[channel] + step) % 1.0 if channel == 0 else _clamp(hsv[channel] + step, 0.0, 1.0)
        )
        rgb = colorsys.hsv_to_rgb(*hsv)
        state.put(world, path, tuple(round(_clamp(c, 0.0, 1.0), 6) for c in rgb))
    h, s, v = colorsys.rgb_to_hsv(*state.get(world, paths[0]))
    return f"{describe(world)}: hue {h * 360:.0f}, saturation {s:.2f}, value {v:.2f}"


# -- materials -----------------------------------------------------------------------------
def _material_step(world: World, key: str, steps: float) -> str:
    """Move ka/kd/ks or shininess of the selection by `steps` of the parameter's step."""
    param = PARAMS[f"material.{key}"]
    value = _step(world, param, material_paths(world, key), steps)
    return f"{describe(world)}: {key} {param.format(value)}"


def _apply_texture(world: World, value: Any, env: Env) -> str:
    """Set the selection's texture after checking the image loads; Refused otherwise."""
    paths = material_paths(world, "texture")
    path = None if value is None else Path(value).expanduser().resolve()
    if path is not None:
        try:
            if not path.is_file():
                raise AssetError(path, "no such file")
            env.check_image(path)
        except UserError as exc:
            raise Refused(f"cannot use {path.name} as a texture: {_short(exc)}") from None
        except Exception as exc:  # noqa: BLE001 - a broken file must never crash the app
            raise Refused(f"cannot use {path.name} as a texture: {exc}") from None
    for each in paths:
        state.put(world, each, path)
    return f"{describe(world)}: texture {path.name if path else 'none'}"


def _cycle_texture(world: World, step: int, env: Env) -> str:
    paths = material_paths(world, "texture")
    options: list[Path | None] = [None, *[Path(p).resolve() for p in env.textures]]
    current = state.get(world, paths[0])
    index = options.index(current) if current in options else 0
    return _apply_texture(world, options[(index + step) % len(options)], env)


def _short(exc: Exception) -> str:
    problem = getattr(exc, "problem", None)
    return str(problem if problem else exc)[:80]


# -- simulation, render, selection ---------------------------------------------------------
def _time_normal(world: World) -> str:
    param = PARAMS["simulation.time_scale"]
    world.simulation.time_scale = param.default
    return f"{param.name} {param.format(param.default)}"


def _shadow_quality(world: World) -> str:
    r = world.render
    here = [i for i, q in enumerate(SHADOW_QUALITY) if q == (r.shadow_map_size, r.pcf)]
    index = (here[0] + 1) % len(SHADOW_QUALITY) if here else 0
    r.shadow_map_size, r.pcf = SHADOW_QUALITY[index]
    return f"shadows {r.shadow_map_size}px, {r.pcf} taps"


def _toggle(world: World, path: str) -> str:
    value = not state.get(world, path)
    state.put(world, path, value)
    return f"{PARAMS[path].name} {'on' if value else 'off'}"


def _shading(world: World) -> str:
    modes = list(ShadingMode)
    current = world.render.shading
    world.render.shading = modes[(modes.index(current) + 1) % len(modes)]
    return f"shading {world.render.shading}"


def _select(world: World, selection: Any, env: Env | None = None) -> str:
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


def _select_next_swing(world: World) -> str:
    count = len(world.swings)
    if count == 0:
        raise Refused("this scene has no swings")
    sel = world.ui.selected
    index = sel.index + 1 if sel.target is Target.SWING else 0
    return _select(world, Selection.swing(index % count))


# -- the camera ----------------------------------------------------------------------------
def _camera_move(world: World, move: Callable[[Camera], None]) -> str:
    """Move the camera; a move that would leave the range scene files accept is not made."""
    camera = world.camera
    before = (camera.position, camera.target)
    move(camera)
    lo, hi = PARAMS["camera.position"].bounds
    if not all(lo <= c <= hi for c in (*camera.position, *camera.target)):
        camera.position, camera.target = before
    return ""


def _reset_view(world: World) -> str:
    c = world.config.camera
    world.camera = Camera(c.position, c.target, c.fov_y, follow=c.follow)
    rig.cancel_glide(world.rig)
    return "view reset"


def _orbit(world: World, value: Any, env: Env) -> str:
    rig.cancel_glide(world.rig)
    return _camera_move(world, lambda c: cam.orbit(c, value[0], value[1]))


def _pan(world: World, value: Any, env: Env) -> str:
    """Pan; the follow camera would pull the view straight back, so panning turns it off."""
    rig.cancel_glide(world.rig)
    message = _follow_off(world)
    _camera_move(world, lambda c: cam.pan(c, value[0], value[1], value[2]))
    return message


def _zoom(world: World, clicks: float) -> str:
    rig.cancel_glide(world.rig)
    return _camera_move(world, lambda c: cam.zoom(c, clicks))


def _follow_off(world: World) -> str:
    if not world.camera.follow:
        return ""
    world.camera.follow = False
    return "follow camera off"


def _follow(world: World) -> str:
    if world.ball is None and not world.camera.follow:
        raise Refused("this scene has no ball to follow")
    return _toggle(world, "camera.follow")


def _view_preset(world: World, preset: framing.ViewPreset) -> str:
    """Glide to a fixed orientation, keeping the distance (and the follow, if on)."""
    world.rig.turn = preset.angles
    return f"{preset.value} view"


def _view_chain(world: World) -> str:
    box = framing.chain_box(world)
    if box is None:
        raise Refused("this scene has nothing to view")
    off = _follow_off(world)
    world.rig.frame = box
    return "whole chain" + (" (follow camera off)" if off else "")


def _focus(world: World) -> str:
    """Frame the selection; focusing the followed ball only brings the camera closer."""
    box = framing.selection_box(world)
    if box is None:
        raise Refused(f"{describe(world)} has no place in the scene to focus on")
    off = "" if world.ui.selected.target is Target.BALL else _follow_off(world)
    world.rig.frame = box
    return f"focus on {describe(world)}" + (" (follow camera off)" if off else "")


# -- the table -----------------------------------------------------------------------------
def _pause(world: World) -> str:
    world.clock.paused = not world.clock.paused
    return "paused" if world.clock.paused else "running"


def _step_once(world: World) -> str:
    world.clock.paused = True
    world.requests.steps += 1
    return "step"


def _reset(world: World) -> str:
    world.requests.reset = True
    world.revision += 1
    return "reset"


def _toggle_ui(world: World, attr: str) -> str:
    setattr(world.ui, attr, not getattr(world.ui, attr))
    return ""


def _cycle_hud(world: World) -> str:
    modes = list(HudMode)
    world.ui.hud = modes[(modes.index(world.ui.hud) + 1) % len(modes)]
    return ""


def _screenshot(world: World, env: Env) -> str:
    world.requests.screenshot = env.screenshot_path()
    return ""


def _save(world: World, env: Env) -> str:
    world.requests.save = env.save_path
    return ""


def _quit(world: World) -> str:
    world.requests.quit = True
    return ""


def _back(world: World) -> str:
    """Close the innermost open thing: a question, the help, the panel; else ask to quit.
    (The app closes the panel's popups before this is fired.)"""
    ui = world.ui
    if ui.prompt is not None:
        ui.prompt, ui.prompt_text = None, ""
        return "cancelled"
    if ui.show_help:
        ui.show_help = False
    elif ui.show_panel:
        ui.show_panel = False
    else:
        world.requests.quit = True
    return ""


# -- files and history ---------------------------------------------------------------------
def _history(env: Env) -> HistoryHooks:
    if env.history is None:
        raise Refused("there is no undo history here")
    return env.history


def _count(value: Any) -> int:
    """How many steps an undo or redo takes: None means one."""
    count = 1 if value is None else int(value)
    if count < 1:
        raise ValueError(f"undo and redo take a count >= 1, not {value!r}")
    return count


def _scene_path(value: Any) -> Path:
    text = "" if value is None else str(value).strip()
    if not text:
        raise Refused("no file name given")
    return Path(text).expanduser().resolve()


def _open(world: World) -> str:
    world.ui.prompt, world.ui.prompt_text = Prompt.OPEN, ""
    return ""


def _open_file(world: World, value: Any, env: Env) -> str:
    world.ui.prompt, world.ui.prompt_text = None, ""
    world.requests.open = _scene_path(value)
    return ""


def _reload(world: World) -> str:
    world.requests.reload = True
    return ""


def _save_as(world: World, value: Any, env: Env) -> str:
    world.requests.save = _scene_path(value)
    return ""


def _watch(world: World, value: Any, env: Env) -> str:
    world.ui.watch = bool(value)
    return "watching the scene file" if world.ui.watch else "not watching the scene file"


def _answer(world: World, value: Any, env: Env) -> str:
    """Save, discard or cancel: the app serves the first two and then does what was asked."""
    answer = Answer(value)
    if answer is Answer.CANCEL:
        world.ui.prompt = None
        return "cancelled"
    world.requests.answer = answer
    return ""


def _key(run: Callable[[World], str]) -> Handler:
    """A handler for an action that takes no value."""
    return lambda w, v, e: run(w)


_HANDLERS: dict[str, Handler] = {
    "help": _key(lambda w: _toggle_ui(w, "show_help")),
    "panel": _key(lambda w: _toggle_ui(w, "show_panel")),
    "hud": _key(_cycle_hud),
    "screenshot": lambda w, v, e: _screenshot(w, e),
    "save": lambda w, v, e: _save(w, e),
    "quit": _key(_quit),
    "back": _key(_back),
    "open": _key(_open),
    "reload": _key(_reload),
    "undo": lambda w, v, e: _history(e).undo(w, _count(v)),
    "redo": lambda w, v, e: _history(e).redo(w, _count(v)),
    "record_view": lambda w, v, e: _history(e).record_view(w),
    "open_file": _open_file,
    "save_as": _save_as,
    "watch": _watch,
    "answer": _answer,
    "pause": _key(_pause),
    "step": _key(_step_once),
    "reset": _key(_reset),
    "ball_faster": _key(lambda w: _stepping(w, "ball_faster")),
    "ball_slower": _key(lambda w: _stepping(w, "ball_slower")),
    "time_faster": _key(lambda w: _stepping(w, "time_faster")),
    "time_slower": _key(lambda w: _stepping(w, "time_slower")),
    "time_normal": _key(_time_normal),
    "select_ball": _key(lambda w: _select(w, BALL)),
    "select_swings": _key(lambda w: _select(w, SWINGS)),
    "select_swing": _key(_select_next_swing),
    "select_background": _key(lambda w: _select(w, BACKGROUND)),
    "select_floor": _key(lambda w: _select(w, FLOOR)),
    "select_light": _key(lambda w: _select(w, LIGHT)),
    "color_next": _key(lambda w: _preset_color(w, 1)),
    "color_prev": _key(lambda w: _preset_color(w, -1)),
    "hue_up": _key(lambda w: _hsv_step(w, 0, "hue_up")),
    "hue_down": _key(lambda w: _hsv_step(w, 0, "hue_down")),
    "saturation_up": _key(lambda w: _hsv_step(w, 1, "saturation_up")),
    "saturation_down": _key(lambda w: _hsv_step(w, 1, "saturation_down")),
    "value_up": _key(lambda w: _hsv_step(w, 2, "value_up")),
    "value_down": _key(lambda w: _hsv_step(w, 2, "value_down")),
    "texture_next": lambda w, v, e: _cycle_texture(w, 1, e),
    "texture_prev": lambda w, v, e: _cycle_texture(w, -1, e),
    "light_add": _add_light,
    "light_remove": _remove_light,
    "light_next": _key(lambda w: _cycle_light(w, 1)),
    "light_prev": _key(lambda w: _cycle_light(w, -1)),
    "light_left": _key(lambda w: _turn_key(w, "light_left")),
    "light_right": _key(lambda w: _turn_key(w, "light_right")),
    "light_up": _key(lambda w: _turn_key(w, "light_up")),
    "light_down": _key(lambda w: _turn_key(w, "light_down")),
    "light_brighter": _key(lambda w: _light_power(w, "light_brighter")),
    "light_dimmer": _key(lambda w: _light_power(w, "light_dimmer")),
    "light_color": _key(_light_color),
    "shading": _key(_shading),
    "shadows": _key(lambda w: _toggle(w, "render.shadows")),
    "shadow_quality": _key(_shadow_quality),
    "gizmos": _key(lambda w: _toggle(w, "render.gizmos")),
    "shadow_debug": _key(lambda w: _toggle(w, "render.shadow_debug")),
    "physics_debug": _key(lambda w: _toggle(w, "render.physics_debug")),
    "follow": _key(_follow),
    "view_chain": _key(_view_chain),
    "view_front": _key(lambda w: _view_preset(w, framing.ViewPreset.FRONT)),
    "view_side": _key(lambda w: _view_preset(w, framing.ViewPreset.SIDE)),
    "view_top": _key(lambda w: _view_preset(w, framing.ViewPreset.TOP)),
    "focus": _key(_focus),
    "view_reset": _key(_reset_view),
    "zoom_in": _key(lambda w: _zoom(w, ACTIONS["zoom_in"].steps)),
    "zoom_out": _key(lambda w: _zoom(w, ACTIONS["zoom_out"].steps)),
    # the mouse
    "orbit": _orbit,
    "pan": _pan,
    "zoom": lambda w, v, e: _zoom(w, float(v)),
    "pick": _select,
    "turn_light": _turn_drag,
    "aim_light": _aim_light,
    "grab": lambda w, v, e: hands.grab(w, v),
    "move": lambda w, v, e: hands.move(w, v),
    "swing_add": _key(chain.add_swing),
    "swing_remove": _key(chain.remove_swing),
    # the panel and file drops
    "select": _select,
    "light_select": _select_light,
    "set": _set,
    "texture": _apply_texture,
}


def _material_handler(name: str) -> Handler:
    """Keys step the selection's material by the action's steps, the wheel by its clicks."""
    action = ACTIONS[name]
    assert action.param is not None
    key = action.param.removeprefix("material.")
    if action.gesture is Gesture.WHEEL:
        return lambda w, v, e: _material_step(w, key, float(v))
    return lambda w, v, e: _material_step(w, key, action.steps)


for _action in ACTIONS.values():
    if _action.param is not None and _action.param.startswith("material."):
        _HANDLERS[_action.name] = _material_handler(_action.name)

if set(_HANDLERS) != set(ACTIONS):  # every declared action is done here, and nothing else
    raise AssertionError(sorted(set(_HANDLERS) ^ set(ACTIONS)))
