"""All lights fitted at once give the matrices the one-light formulas give, bit for bit (the
depth maps, and so the pictures, stay the same), and the floor footprints are the boxes'
projections along each light."""

from __future__ import annotations

import math

import numpy as np

from game.bench.baseline.original import ortho
from game.systems.render.camera import NDC_TO_UNIT, look_at, look_from, transform_points
from game.systems.render.scene import LAYOUT
from game.systems.render.shadows import fit_lights, fitted_texel, footprints, snap_extent


def _directions(rng: np.random.Generator, n: int) -> np.ndarray:
    d = rng.normal(size=(n, 3))
    d[:, 1] = -np.abs(d[:, 1]) * rng.uniform(0.05, 4.0, n)
    d[:3] = [[0.0, -1.0, 0.0], [1e-5, -1.0, 0.0], [0.0, 1.0, 0.0]]  # straight down / up
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def _fit_one(d: np.ndarray, points: np.ndarray, size: int):
    """The one-light fit, written out with the scalar helpers."""
    view = look_at(tuple(-d), (0.0, 0.0, 0.0))
    v = transform_points(view, points)
    lo, hi = v.min(axis=0), v.max(axis=0)
    texel = fitted_texel(float(np.max(np.maximum(hi[:2] - lo[:2], 1e-3))), size)
    x0, nx = snap_extent(float(lo[0]), float(hi[0]), texel)
    y0, ny = snap_extent(float(lo[1]), float(hi[1]), texel)
    nx, ny = min(nx, size), min(ny, size)
    pad = 1e-3 + 0.01 * float(hi[2] - lo[2])
    proj = ortho(x0, x0 + nx * texel, y0, y0 + ny * texel, -hi[2] - pad, -lo[2] + pad)
    return proj @ view, texel, (nx, ny)


def test_all_lights_at_once_match_one_at_a_time_bit_for_bit():
    rng = np.random.default_rng(3)
    for trial in range(40):
        dirs = _directions(rng, 16)
        views = look_from(dirs)
        for k, d in enumerate(dirs):
            assert np.array_equal(views[k], look_at(tuple(-d), (0.0, 0.0, 0.0)))
        points = rng.normal(size=(8 * 18, 3)) * [3.0, 1.0, 0.4] + [0.0, 2.5, 0.0]
        size = int(rng.choice([128, 512, 2048]))
        fits = fit_lights(dirs[3:], points, size)  # (not straight up: nothing to fit)
        for k, d in enumerate(dirs[3:]):
            vp, texel, used = _fit_one(d, points, size)
            assert np.array_equal(fits.view_proj[k], vp), (trial, k)
            assert fits.texels[k] == texel and fits.used[k] == used


def test_footprints_are_each_lights_projection_of_the_box():
    lo, hi = np.array([-1.0, 0.5, -0.2]), np.array([1.0, 1.5, 0.3])
    d = np.array([[0.0, -1.0, 0.0], [0.5, -1.0, 0.0], [0.0, -1.0, -0.25], [1.0, 0.0, 0.0]])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    boxes = footprints(d, lo, hi, floor_y=0.0)
    assert np.allclose(boxes[0], [-1.0, -0.2, 1.0, 0.3])
    # Travelling +x by 0.5 per metre down: the top (1.5 m up) lands 0.75 m further.
    assert np.allclose(boxes[1], [-1.0 + 0.25, -0.2, 1.0 + 0.75, 0.3])
    assert np.allclose(boxes[2], [-1.0, -0.2 - 0.375, 1.0, 0.3 - 0.125])
    assert np.isnan(boxes[3]).all()  # horizontal: never reaches the floor
    assert math.isclose(float(boxes[1, 2]), 1.75)


def test_light_block_layout_is_std140_and_what_the_shaders_declare(ctx):
    from game.config.schema import MAX_LIGHTS, ShadingMode
    from game.systems.render.modes import ShadowPath
    from game.systems.render.programs import Programs, SceneKey
    from game.systems.render.resources import Resources

    # vec4 and mat4 arrays: 16-byte rows, no padding between the members.
    assert [LAYOUT.fields[f][1] for f in LAYOUT.names] == [
        0,
        16 * MAX_LIGHTS,
        32 * MAX_LIGHTS,
        96 * MAX_LIGHTS,
    ]
    res = Resources(ctx)
    try:
        prog = Programs(res).scene(
            SceneKey(3, ShadingMode.PHONG, ShadowPath.DEPTH_MAPS, 4, True, 2)
        )
        assert prog["Lights"].size == LAYOUT.itemsize
    finally:
        res.release_all()


def test_all_lights_directions_are_each_lights_direction():
    from game.systems.render.shadows import light_direction, light_directions
    from game.world.components import DirectionalLight

    rng = np.random.default_rng(5)
    lights = [
        DirectionalLight(tuple(rng.normal(size=3) * rng.uniform(0.01, 10.0)), 1.0, (1, 1, 1))
        for _ in range(200)
    ] + [DirectionalLight((0.0, 0.0, 0.0), 1.0, (1, 1, 1))]
    expected = np.array([light_direction(lt) for lt in lights])
    assert np.array_equal(light_directions(lights), expected)
    assert light_directions([]).shape == (0, 3)


def test_all_lights_map_matrices_are_each_lights():
    from game.systems.render.shadows import sub_rects

    def sub_rect(viewport: tuple[int, int], size: int) -> np.ndarray:
        """One viewport's map rect, written out."""
        return np.diag([viewport[0] / size, viewport[1] / size, 1.0, 1.0]) @ NDC_TO_UNIT

    rng = np.random.default_rng(11)
    dirs = _directions(rng, 16)[3:]
    points = rng.normal(size=(144, 3)) + [0.0, 2.0, 0.0]
    fits = fit_lights(dirs, points, 512)
    stacked = sub_rects(fits.used, 512) @ fits.view_proj
    for k in range(len(dirs)):
        assert np.array_equal(stacked[k], sub_rect(fits.used[k], 512) @ fits.view_proj[k])
