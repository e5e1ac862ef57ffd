"""Colour spaces: scene files, textures and the screen hold sRGB-encoded values; lighting is
computed on linear light. Config colours are decoded here (the CPU side of the decode);
textures are decoded by the GPU (sRGB texture formats) and the one output encode is in
shaders/output.glsl."""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache

import numpy as np

from game.world.components import DirectionalLight

Rgb = tuple[float, float, float]


def srgb_to_linear(c: np.ndarray | Sequence[float] | float) -> np.ndarray:
    """The sRGB transfer function's inverse (IEC 61966-2-1), elementwise on 0..1 values."""
    x = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.04045, x / 12.92, ((x + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c: np.ndarray | Sequence[float] | float) -> np.ndarray:
    """The sRGB transfer function, elementwise on linear 0..1 values."""
    x = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.0031308, x * 12.92, 1.055 * x ** (1.0 / 2.4) - 0.055)


def linear_rgb(c: Sequence[float]) -> Rgb:
    """A config colour (sRGB-encoded r, g, b) as linear light."""
    return _linear_rgb((float(c[0]), float(c[1]), float(c[2])))


@lru_cache(maxsize=1024)
def _linear_rgb(c: Rgb) -> Rgb:
    r, g, b = (float(v) for v in srgb_to_linear(c))
    return (r, g, b)


def linear_light(light: DirectionalLight) -> DirectionalLight:
    """The light with its colour decoded to linear (power stays a plain multiplier)."""
    return DirectionalLight(light.direction, light.power, linear_rgb(light.color))
