"""The selection's colour and material: presets, hue / saturation / value, ka, kd, ks,
shininess, texture."""

from __future__ import annotations

import colorsys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from game.config.actions import Action
from game.config.params import Param
from game.config.schema import MATERIAL_TERMS
from game.errors import AssetError, UserError
from game.world import state
from game.world.components import Color, Target
from game.world.edits.registry import Env, handles, steps
from game.world.edits.values import clamp, step_paths
from game.world.selection import Refused, color_paths, describe, material_paths
from game.world.world import World


def _named_colors(table: str) -> tuple[tuple[str, Color], ...]:
    """A table of "name r g b" groups, in order."""
    words = table.split()
    return tuple(
        (name, (float(r), float(g), float(b)))
        for name, r, g, b in zip(*[iter(words)] * 4, strict=True)
    )


#: The colours the colour keys step through, for materials and the background.
PRESETS = _named_colors("""
    red 0.85 0.18 0.12      orange 0.95 0.55 0.1     yellow 0.95 0.85 0.2
    green 0.25 0.7 0.3      teal 0.1 0.6 0.6         blue 0.2 0.4 0.9
    purple 0.55 0.3 0.8     wood 0.72 0.52 0.32      white 0.95 0.95 0.95
    grey 0.5 0.52 0.55      charcoal 0.08 0.09 0.12  sky 0.55 0.7 0.9
""")
#: The colours of lights the colour keys step through.
LIGHT_PRESETS = _named_colors("""
    white 1.0 1.0 1.0       warm 1.0 0.85 0.6        cool 0.6 0.75 1.0
    red 1.0 0.3 0.25        green 0.35 1.0 0.4       blue 0.3 0.45 1.0
    amber 1.0 0.65 0.2      magenta 1.0 0.35 0.9
""")


def next_preset(
    current: Color, presets: Sequence[tuple[str, Color]], step: int
) -> tuple[str, Color]:
    """The preset `step` places after the first one `current` is (to 1e-6 a channel); from
    none, the first stepping forward and the last stepping back."""
    for i, (_, color) in enumerate(presets):
        if max(abs(a - b) for a, b in zip(color, current, strict=True)) < 1e-6:
            return presets[(i + step) % len(presets)]
    return presets[0 if step > 0 else -1]


@handles("color_next", "color_prev")
def _preset_color(world: World, action: Action, value: Any, env: Env) -> str:
    paths = color_paths(world)
    presets = LIGHT_PRESETS if world.ui.selected.target is Target.LIGHT else PRESETS
    name, color = next_preset(state.get(world, paths[0]), presets, int(action.steps))
    for path in paths:
        state.put(world, path, color)
    return f"{describe(world)}: {name}"


@handles("hue_up", "hue_down", "saturation_up", "saturation_down", "value_up", "value_down")
def _hsv_step(world: World, action: Action, value: Any, env: Env) -> str:
    """Change hue (channel 0, wrapping), saturation (1) or value (2) of the selection's colour."""
    channel = ("hue", "saturation", "value").index(action.name.rpartition("_")[0])
    step = action.steps / (360.0 if channel == 0 else 1.0)
    paths = color_paths(world)
    for path in paths:
        hsv = list(colorsys.rgb_to_hsv(*state.get(world, path)))
        moved = hsv[channel] + step
        hsv[channel] = moved % 1.0 if channel == 0 else clamp(moved, 0.0, 1.0)
        rgb = colorsys.hsv_to_rgb(*hsv)
        state.put(world, path, tuple(round(clamp(c, 0.0, 1.0), 6) for c in rgb))
    h, s, v = colorsys.rgb_to_hsv(*state.get(world, paths[0]))
    return f"{describe(world)}: hue {h * 360:.0f}, saturation {s:.2f}, value {v:.2f}"


@steps(*(p.path for p in MATERIAL_TERMS))
def _material_step(world: World, action: Action, param: Param, steps: float) -> str:
    """Move ka/kd/ks or shininess of the selection by `steps` of the parameter's step."""
    value = step_paths(world, param, material_paths(world, param.key), steps)
    return f"{describe(world)}: {param.key} {param.format(value)}"


def apply_texture(world: World, value: Any, env: Env) -> str:
    """Set the selection's texture after checking the image loads; Refused otherwise."""
    paths = material_paths(world, "texture")
    path = None if value is None else Path(value).expanduser().resolve()
    if path is not None:
        try:
            if not path.is_file():
                raise AssetError(
                    path, "a folder, not an image file" if path.is_dir() else "no such file"
                )
            env.check_image(path)
        except UserError as exc:  # its problem, without the path the message names already
            why = str(getattr(exc, "problem", None) or exc)[:80]
            raise Refused(f"cannot use {path.name} as a texture: {why}") from None
        except Exception as exc:  # noqa: BLE001 - a broken file must never crash the app
            raise Refused(f"cannot use {path.name} as a texture: {exc}") from None
    for each in paths:
        state.put(world, each, path)
    return f"{describe(world)}: texture {path.name if path else 'none'}"


@handles("texture_next", "texture_prev")
def _cycle_texture(world: World, action: Action, value: Any, env: Env) -> str:
    paths = material_paths(world, "texture")
    options: list[Path | None] = [None, *[Path(p).resolve() for p in env.textures]]
    current = state.get(world, paths[0])
    index = options.index(current) if current in options else 0
    return apply_texture(world, options[(index + int(action.steps)) % len(options)], env)


handles("texture")(lambda world, action, value, env: apply_texture(world, value, env))
