"""Procedural textures for the shipped assets: wood, a beach-ball pattern, floor tiles, marble,
brushed metal. Seeded numpy noise, so `tools/make_assets.py` reproduces identical files.

All textures tile seamlessly (the noise is periodic over the image), so REPEAT wrap shows no
seams. Arrays are (H, W, 3) uint8 with row 0 at the TOP, as image files store them.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from game.assets import BALL_TEXTURE, FLOOR_TEXTURE, MARBLE_TEXTURE, METAL_TEXTURE, WOOD_TEXTURE


def periodic_noise(
    shape: tuple[int, int], cells: tuple[int, int], seed: int
) -> NDArray[np.float64]:
    """Smooth value noise in [0, 1] that wraps around both edges (`cells` lattice cells)."""
    h, w = shape
    cy, cx = cells
    lattice = np.random.default_rng(seed).random((cy, cx))
    y = np.arange(h) * cy / h
    x = np.arange(w) * cx / w
    y0, x0 = np.floor(y).astype(np.intp), np.floor(x).astype(np.intp)
    fy, fx = _fade(y - y0), _fade(x - x0)
    y1, x1 = (y0 + 1) % cy, (x0 + 1) % cx
    top = lattice[y0][:, x0] * (1 - fx) + lattice[y0][:, x1] * fx
    bottom = lattice[y1][:, x0] * (1 - fx) + lattice[y1][:, x1] * fx
    return top * (1 - fy)[:, None] + bottom * fy[:, None]


def fractal_noise(
    shape: tuple[int, int], cells: tuple[int, int], octaves: int, seed: int
) -> np.ndarray:
    """Sum of octaves of periodic noise (each twice as fine, half as strong), in [0, 1]."""
    total = np.zeros(shape)
    weight = 0.0
    for k in range(octaves):
        amp = 0.5**k
        total += amp * periodic_noise(shape, (cells[0] * 2**k, cells[1] * 2**k), seed + k)
        weight += amp
    return total / weight


def wood(size: int = 512) -> np.ndarray:
    """Plank grain running along u (the board's length): warped growth rings plus fibres."""
    shape = (size, size)
    v = np.arange(size)[:, None] / size
    warp = fractal_noise(shape, (2, 1), 4, seed=11) - 0.5
    rings = (v * 9 + warp * 2.2) % 1.0
    ring = np.clip(np.abs(rings - 0.5) * 2, 0, 1) ** 3
    fibres = fractal_noise(shape, (64, 2), 3, seed=23)
    t = np.clip(0.55 * ring + 0.45 * fibres, 0, 1)[..., None]
    light = np.array([0.80, 0.60, 0.38])
    dark = np.array([0.52, 0.33, 0.18])
    return _to_u8(light * (1 - t) + dark * t)


def ball(size: int = 512) -> np.ndarray:
    """A beach ball for an equirectangular UV sphere: six coloured gores (u) and white caps
    round the poles (v), so spin about any axis is visible."""
    ss = 2  # supersampling for clean gore edges
    n = size * ss
    u = (np.arange(n) + 0.5) / n
    v = (np.arange(n) + 0.5) / n
    white, red = [0.96, 0.96, 0.94], [0.86, 0.16, 0.12]
    blue, yellow = [0.13, 0.36, 0.80], [0.98, 0.80, 0.12]
    colours = np.array([red, white, blue, white, yellow, white])
    gore = np.floor(u * 6).astype(int) % 6
    img = np.broadcast_to(colours[gore][None, :, :], (n, n, 3)).copy()
    latitude = np.abs(v - 0.5) * 2  # 0 at the equator, 1 at the poles
    img[latitude > 0.86] = white
    ring = (latitude > 0.82) & (latitude <= 0.86)
    img[ring] = [0.15, 0.15, 0.17]
    img = img.reshape(size, ss, size, ss, 3).mean(axis=(1, 3))
    return _to_u8(img)


def floor(size: int = 256) -> np.ndarray:
    """Two-by-two stone tiles with grout lines and a little mottling (tiles 0.5 m: the
    renderer repeats the floor's texture once a metre). Two warm greys close together, so
    the floor reads as stone without competing with the wood and the ball."""
    y, x = np.mgrid[0:size, 0:size] / size
    checker = ((np.floor(x * 2) + np.floor(y * 2)) % 2)[..., None]
    mottle = fractal_noise((size, size), (8, 8), 4, seed=5)[..., None] - 0.5
    a = np.array([0.68, 0.66, 0.62])
    b = np.array([0.58, 0.57, 0.55])
    img = a * (1 - checker) + b * checker + 0.07 * mottle
    edge = np.minimum(np.abs((x * 2) % 1 - 0.5), np.abs((y * 2) % 1 - 0.5))
    grout = (0.5 - edge) < 0.012
    img[grout] = [0.36, 0.35, 0.33]
    return _to_u8(img)


def marble(size: int = 512) -> np.ndarray:
    """White marble: sine veins bent by turbulence."""
    shape = (size, size)
    y, x = np.mgrid[0:size, 0:size] / size
    turb = fractal_noise(shape, (3, 3), 4, seed=41)
    veins = np.abs(np.sin(2 * np.pi * (x * 2 + y * 1 + turb * 1.6)))
    t = (1 - veins) ** 6
    base = np.array([0.92, 0.91, 0.89])
    vein = np.array([0.45, 0.47, 0.52])
    cloud = 0.05 * (fractal_noise(shape, (8, 8), 3, seed=43) - 0.5)
    return _to_u8(base * (1 - t[..., None]) + vein * t[..., None] + cloud[..., None])


def metal(size: int = 256) -> np.ndarray:
    """Brushed steel: fine streaks along u."""
    streaks = fractal_noise((size, size), (128, 2), 3, seed=61)
    blotch = fractal_noise((size, size), (4, 4), 3, seed=67)
    grey = 0.55 + 0.18 * (streaks - 0.5) + 0.08 * (blotch - 0.5)
    return _to_u8(grey[..., None] * np.array([1.0, 1.0, 1.03]))


TEXTURES: dict[Path, Callable[[], np.ndarray]] = {
    WOOD_TEXTURE: wood,
    BALL_TEXTURE: ball,
    FLOOR_TEXTURE: floor,
    MARBLE_TEXTURE: marble,
    METAL_TEXTURE: metal,
}


def save_png(rgb: np.ndarray, path: Path, colours: int = 96) -> None:
    """Save as a paletted PNG (`colours` entries): about 4x smaller than RGB for these."""
    from PIL import Image

    img = Image.fromarray(rgb, "RGB").quantize(
        colours, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
    )
    img.save(path, optimize=True)


def _fade(t: NDArray[np.float64]) -> NDArray[np.float64]:
    """Perlin's quintic smoothstep: continuous slope and curvature across lattice cells."""
    return t * t * t * (t * (t * 6 - 15) + 10)


def _to_u8(rgb: np.ndarray) -> np.ndarray:
    return np.clip(np.round(rgb * 255), 0, 255).astype(np.uint8)
