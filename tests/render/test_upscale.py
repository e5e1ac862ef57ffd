"""The upscale pass's filters on pictures whose answer is known: a flat image stays flat, a
ramp upscaled bilinearly is the ramp interpolated at each output pixel's centre, and a
step edge comes out sharper with EASU than with bilinear, never outside the two colours
(with RCAS's sharpening, never outside 0..1)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers_render import free_target

from game.config.schema import Upscale
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.context import offscreen_framebuffer

pytestmark = pytest.mark.gl

SOURCE = (40, 24)
OUT = (100, 60)  # scale 0.4


def _upscale(ctx, image: np.ndarray, upscale: Upscale) -> np.ndarray:
    """`image` (rows top first, RGB floats 0..1) upscaled to OUT, as 0..255 floats."""
    rs = RenderSystem(ctx)
    fbo = offscreen_framebuffer(ctx, OUT)
    try:
        data = (np.clip(image, 0, 1) * 255 + 0.5).astype(np.uint8)[::-1]  # GL rows bottom up
        rgba = np.concatenate([data, np.full((*data.shape[:2], 1), 255, np.uint8)], axis=2)
        tex = rs.res.texture(SOURCE, 4, rgba.tobytes())
        tex.filter = (ctx.LINEAR, ctx.LINEAR)
        tex.repeat_x = tex.repeat_y = False
        used = rs.upscaler.draw(tex, fbo, (0, 0, *OUT), upscale)
        assert used is upscale
        return read_pixels(fbo, (0, 0, *OUT)).astype(float)
    finally:
        rs.release()
        free_target(ctx, fbo)


def _image(fn) -> np.ndarray:
    x = np.arange(SOURCE[0])[None, :].repeat(SOURCE[1], 0)
    v = fn(x).astype(float)
    return np.stack([v, 0.5 * v + 0.2, 1.0 - v], axis=2)


FILTERS = (Upscale.BILINEAR, Upscale.EASU, Upscale.EASU_SHARP)


@pytest.mark.parametrize("upscale", FILTERS)
def test_a_flat_image_stays_flat(ctx, upscale):
    out = _upscale(ctx, np.full((SOURCE[1], SOURCE[0], 3), (0.3, 0.6, 0.8)), upscale)
    assert np.abs(out - np.array([0.3, 0.6, 0.8]) * 255).max() <= 1.0


def test_bilinear_is_the_ramp_interpolated_at_each_pixel_centre(ctx):
    ramp = _image(lambda x: x / (SOURCE[0] - 1))
    out = _upscale(ctx, ramp, Upscale.BILINEAR)
    # Output pixel i's centre in source texels, clamped to the edge texels' centres.
    u = np.clip((np.arange(OUT[0]) + 0.5) * SOURCE[0] / OUT[0] - 0.5, 0, SOURCE[0] - 1)
    want = np.stack([u / (SOURCE[0] - 1), 0.5 * u / (SOURCE[0] - 1) + 0.2, 1 - u / 39], 1)
    assert np.abs(out - want[None] * 255).max() <= 1.5


@pytest.mark.parametrize("upscale", (Upscale.EASU, Upscale.EASU_SHARP))
def test_easu_follows_a_ramp(ctx, upscale):
    ramp = _image(lambda x: x / (SOURCE[0] - 1))
    bilinear = _upscale(ctx, ramp, Upscale.BILINEAR)
    out = _upscale(ctx, ramp, upscale)
    # A ramp has no edge to sharpen: within a level or two of the exact interpolation.
    assert np.abs(out - bilinear)[:, 3:-3].max() <= 2.5


def _blur(row: np.ndarray, lo: float, hi: float) -> float:
    """How far a row across an edge is from a hard step: the sum over its pixels of the
    distance to the nearer of the two colours (0 for a step, more the wider the ramp)."""
    return float(np.minimum(np.abs(row - lo), np.abs(row - hi)).sum())


@pytest.mark.parametrize("slope", [0.0, 0.6])  # a vertical edge, and one leaning
def test_easu_keeps_an_edge_sharper_than_bilinear_without_ringing(ctx, slope):
    yy, xx = np.mgrid[0 : SOURCE[1], 0 : SOURCE[0]]
    edge = np.where(xx + slope * yy < SOURCE[0] // 2 + 6 * slope, 0.2, 0.8)
    image = np.repeat(edge[..., None], 3, axis=2)
    lo, hi = 0.2 * 255, 0.8 * 255
    blur = {}
    for upscale in FILTERS:
        rows = _upscale(ctx, image, upscale)[10:-10, :, 0]
        if upscale is not Upscale.EASU_SHARP:
            # EASU clamps to the nearest texels' range: nothing beyond the two colours, and
            # each row still only climbs across the edge.
            assert rows.min() >= lo - 1 and rows.max() <= hi + 1
            assert (np.diff(rows, axis=1) >= -1).all()
        else:  # RCAS's limit keeps every channel inside 0..1, with a halo around the edge
            assert 0 < rows.min() <= lo and hi <= rows.max() < 255
        blur[upscale] = np.mean([_blur(row, lo, hi) for row in rows])
    assert blur[Upscale.EASU] < 0.8 * blur[Upscale.BILINEAR]
