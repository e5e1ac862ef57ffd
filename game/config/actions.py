"""Every user action the app offers, with the line the help overlay shows for it.

The order here is the order of the help overlay and of the README's key table. Key actions
are bound in `config/keys.toml` under `[keys]`, mouse gestures under `[mouse]`.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ActionInfo:
    name: str
    group: str
    help: str


KEY_ACTIONS: tuple[ActionInfo, ...] = (
    ActionInfo("help", "app", "show / hide this help"),
    ActionInfo("panel", "app", "show / hide the editing panel"),
    ActionInfo("hud", "app", "show / hide the HUD text"),
    ActionInfo("screenshot", "app", "save a PNG screenshot"),
    ActionInfo("save", "app", "save the scene to TOML (loads back with --config)"),
    ActionInfo("quit", "app", "quit"),
    ActionInfo("pause", "simulation", "pause / resume the simulation"),
    ActionInfo("step", "simulation", "pause and advance one physics step"),
    ActionInfo("reset", "simulation", "reset the scene to its start"),
    ActionInfo("ball_faster", "simulation", "ball speed x1.25"),
    ActionInfo("ball_slower", "simulation", "ball speed /1.25"),
    ActionInfo("time_faster", "simulation", "time scale x2 (fast forward)"),
    ActionInfo("time_slower", "simulation", "time scale /2 (slow motion)"),
    ActionInfo("time_normal", "simulation", "time scale back to 1"),
    ActionInfo("select_ball", "select", "edit the ball"),
    ActionInfo("select_swings", "select", "edit all swings"),
    ActionInfo("select_swing", "select", "edit one swing (press again for the next)"),
    ActionInfo("select_background", "select", "edit the background"),
    ActionInfo("select_floor", "select", "edit the floor"),
    ActionInfo("select_light", "select", "edit the selected light's colour"),
    ActionInfo("color_next", "colour", "next colour preset for the selection"),
    ActionInfo("color_prev", "colour", "previous colour preset for the selection"),
    ActionInfo("hue_up", "colour", "hue +15 degrees"),
    ActionInfo("hue_down", "colour", "hue -15 degrees"),
    ActionInfo("saturation_up", "colour", "saturation +0.05"),
    ActionInfo("saturation_down", "colour", "saturation -0.05"),
    ActionInfo("value_up", "colour", "value (brightness) +0.05"),
    ActionInfo("value_down", "colour", "value (brightness) -0.05"),
    ActionInfo("ka_up", "material", "ambient ka +0.05"),
    ActionInfo("ka_down", "material", "ambient ka -0.05"),
    ActionInfo("kd_up", "material", "diffuse kd +0.05"),
    ActionInfo("kd_down", "material", "diffuse kd -0.05"),
    ActionInfo("ks_up", "material", "specular ks +0.05"),
    ActionInfo("ks_down", "material", "specular ks -0.05"),
    ActionInfo("shininess_up", "material", "shininess x1.25"),
    ActionInfo("shininess_down", "material", "shininess /1.25"),
    ActionInfo("texture_next", "material", "next shipped texture (or none)"),
    ActionInfo("texture_prev", "material", "previous shipped texture (or none)"),
    ActionInfo("light_add", "lights", "add a light (new direction and colour)"),
    ActionInfo("light_remove", "lights", "remove the selected light"),
    ActionInfo("light_next", "lights", "select the next light"),
    ActionInfo("light_prev", "lights", "select the previous light"),
    ActionInfo("light_left", "lights", "turn the selected light 5 degrees left"),
    ActionInfo("light_right", "lights", "turn the selected light 5 degrees right"),
    ActionInfo("light_up", "lights", "raise the selected light 5 degrees (steeper)"),
    ActionInfo("light_down", "lights", "lower the selected light 5 degrees (flatter)"),
    ActionInfo("light_brighter", "lights", "selected light's power +0.1"),
    ActionInfo("light_dimmer", "lights", "selected light's power -0.1"),
    ActionInfo("light_color", "lights", "next colour preset for the selected light"),
    ActionInfo("shading", "render", "next shading mode (flat / gouraud / phong)"),
    ActionInfo("shadows", "render", "shadows on / off"),
    ActionInfo("shadow_quality", "render", "next shadow quality (map size and PCF taps)"),
    ActionInfo("gizmos", "render", "light gizmos on / off"),
    ActionInfo("shadow_debug", "render", "shadow-map debug view on / off"),
    ActionInfo("physics_debug", "render", "2D physics debug overlay on / off"),
    ActionInfo("view_reset", "camera", "reset the camera to the scene's view"),
    ActionInfo("zoom_in", "camera", "zoom in"),
    ActionInfo("zoom_out", "camera", "zoom out"),
)

MOUSE_ACTIONS: tuple[ActionInfo, ...] = (
    ActionInfo("orbit", "camera", "orbit the camera around its target"),
    ActionInfo("pan", "camera", "pan the camera"),
    ActionInfo("zoom", "camera", "zoom the camera"),
    ActionInfo("pick", "select", "select the object under the pointer"),
    ActionInfo("turn_light", "lights", "turn the selected light"),
    ActionInfo("ka", "material", "ambient ka of the selection"),
    ActionInfo("kd", "material", "diffuse kd of the selection"),
    ActionInfo("ks", "material", "specular ks of the selection"),
    ActionInfo("shininess", "material", "shininess of the selection"),
)

KEY_ACTION_NAMES: tuple[str, ...] = tuple(a.name for a in KEY_ACTIONS)
MOUSE_ACTION_NAMES: tuple[str, ...] = tuple(a.name for a in MOUSE_ACTIONS)
#: Mouse actions driven by a drag, a click and the wheel respectively.
DRAG_ACTIONS = frozenset({"orbit", "pan", "turn_light"})
CLICK_ACTIONS = frozenset({"pick"})
WHEEL_ACTIONS = frozenset({"zoom", "ka", "kd", "ks", "shininess"})


def help_of(name: str) -> str:
    for info in KEY_ACTIONS + MOUSE_ACTIONS:
        if info.name == name:
            return info.help
    raise KeyError(name)
