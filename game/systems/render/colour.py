"""Colour spaces: scene files, textures and the screen hold sRGB-encoded values; lighting is
computed on linear light. Config colours are decoded here (the CPU side of the decode);
textures are decoded by the GPU (sRGB texture formats) and the one output encode is in
shaders/output.glsl."""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache

import numpy as np

from game.config.schema import ToneMap
from game.systems.render.camera import floats3
from game.world.components import DirectionalLight

Rgb = tuple[float, float, float]
#: Khronos PBR Neutral's constants (shaders/output.glsl).
NEUTRAL_START = 0.8 - 0.04
NEUTRAL_DESATURATION = 0.15
#: ACES fitted's matrices by rows (shaders/output.glsl).
ACES_IN = np.array(
    [[0.59719, 0.35458, 0.04823], [0.07600, 0.90834, 0.01566], [0.02840, 0.13383, 0.83777]]
)
ACES_OUT = np.array(
    [[1.60475, -0.53108, -0.07367], [-0.10208, 1.10813, -0.00605], [-0.00327, -0.07276, 1.07602]]
)


def srgb_to_linear(c: np.ndarray | Sequence[float] | float) -> np.ndarray:
    """The sRGB transfer function's inverse (IEC 61966-2-1), elementwise on 0..1 values."""
    x = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.04045, x / 12.92, ((x + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c: np.ndarray | Sequence[float] | float) -> np.ndarray:
    """The sRGB transfer function, elementwise on linear 0..1 values."""
    x = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.0031308, x * 12.92, 1.055 * x ** (1.0 / 2.4) - 0.055)


def tone_map(c: np.ndarray, mode: ToneMap) -> np.ndarray:
    """shaders/output.glsl's tone maps on linear rgb (..., 3), for the CPU side (the sky's
    ground tint)."""
    x = np.maximum(np.asarray(c, dtype=np.float64), 0.0)
    if mode is ToneMap.NEUTRAL:
        low = x.min(axis=-1, keepdims=True)
        x = x - np.where(low < 0.08, low - 6.25 * low * low, 0.04)
        peak = x.max(axis=-1, keepdims=True)
        d = 1.0 - NEUTRAL_START
        new_peak = 1.0 - d * d / (peak + d - NEUTRAL_START)
        g = 1.0 - 1.0 / (NEUTRAL_DESATURATION * (peak - new_peak) + 1.0)
        squeezed = x * (new_peak / np.maximum(peak, 1e-12)) * (1 - g) + new_peak * g
        x = np.where(peak < NEUTRAL_START, x, squeezed)
    elif mode is ToneMap.ACES:
        a = x @ ACES_IN.T
        x = (
            (a * (a + 0.0245786) - 0.000090537) / (a * (0.983729 * a + 0.4329510) + 0.238081)
        ) @ ACES_OUT.T
    return np.clip(x, 0.0, 1.0)


def linear_rgb(c: Sequence[float]) -> Rgb:
    """A config colour (sRGB-encoded r, g, b) as linear light."""
    return _linear_rgb((float(c[0]), float(c[1]), float(c[2])))


@lru_cache(maxsize=1024)
def _linear_rgb(c: Rgb) -> Rgb:
    return floats3(srgb_to_linear(c))


def linear_light(light: DirectionalLight) -> DirectionalLight:
    """The light with its colour decoded to linear (power stays a plain multiplier)."""
    return DirectionalLight(light.direction, light.power, linear_rgb(light.color))
