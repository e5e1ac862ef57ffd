"""Colour presets and hue / saturation / value steps of the selection."""

from __future__ import annotations

import colorsys
from collections.abc import Sequence

from game.config.actions import Action
from game.world import state
from game.world.components import (
    Color,
    Target,
)
from game.world.edits.registry import key
from game.world.edits.values import clamp
from game.world.selection import (
    color_paths,
    describe,
)
from game.world.world import World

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


def next_preset(
    current: Color, presets: Sequence[tuple[str, Color]], step: int
) -> tuple[str, Color]:
    here = [
        i
        for i, (_, c) in enumerate(presets)
        if max(abs(a - b) for a, b in zip(c, current, strict=True)) < 1e-6
    ]
    index = (here[0] + step) % len(presets) if here else (0 if step > 0 else len(presets) - 1)
    return presets[index]


@key("color_next", "color_prev")
def _preset_color(world: World, action: Action) -> str:
    step = int(action.steps)
    paths = color_paths(world)
    presets = LIGHT_PRESETS if world.ui.selected.target is Target.LIGHT else PRESETS
    name, color = next_preset(state.get(world, paths[0]), presets, step)
    for path in paths:
        state.put(world, path, color)
    return f"{describe(world)}: {name}"


@key("hue_up", "hue_down", "saturation_up", "saturation_down", "value_up", "value_down")
def _hsv_step(world: World, action: Action) -> str:
    """Change hue (channel 0, wrapping), saturation (1) or value (2) of the selection's colour."""
    channel = ("hue", "saturation", "value").index(action.name.rpartition("_")[0])
    step = action.steps / (360.0 if channel == 0 else 1.0)
    paths = color_paths(world)
    for path in paths:
        hsv = list(colorsys.rgb_to_hsv(*state.get(world, path)))
        hsv[channel] = (
            (hsv[channel] + step) % 1.0 if channel == 0 else clamp(hsv[channel] + step, 0.0, 1.0)
        )
        rgb = colorsys.hsv_to_rgb(*hsv)
        state.put(world, path, tuple(round(clamp(c, 0.0, 1.0), 6) for c in rgb))
    h, s, v = colorsys.rgb_to_hsv(*state.get(world, paths[0]))
    return f"{describe(world)}: hue {h * 360:.0f}, saturation {s:.2f}, value {v:.2f}"
