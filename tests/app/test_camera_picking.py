"""Camera orbit/pan/zoom keep their invariants; a click selects what is drawn under it."""

from __future__ import annotations

import math

import pytest

from game.config.schema import CameraConfig
from game.systems.input.picking import pick, ray_box, ray_sphere
from game.world import view as cam
from game.world.components import Camera, Selection
from game.world.selection import BACKGROUND, BALL, FLOOR
from game.world.world import World

W, H = 320, 240


def _cam() -> Camera:
    return Camera.placed(CameraConfig((0.0, 2.0, 7.5), (0.0, 1.6, 0.0), 45.0))


def test_orbit_keeps_distance_and_clamps_pitch() -> None:
    c = _cam()
    r0 = cam.spherical(c)[0]
    cam.orbit(c, 50.0, 0.0)
    assert cam.spherical(c)[0] == pytest.approx(r0, rel=1e-12)
    assert cam.spherical(c)[1] == pytest.approx(-50 * cam.ORBIT_RADIANS_PER_PIXEL, abs=1e-12)
    cam.orbit(c, 0.0, -10_000.0)
    assert cam.spherical(c)[2] == pytest.approx(cam.MAX_PITCH)
    assert c.target == (0.0, 1.6, 0.0)


def test_pan_moves_the_point_under_the_cursor_with_it() -> None:
    c = _cam()
    x0, y0 = cam.project(c, c.target, W, H)
    cam.pan(c, 12.0, -7.0, H)
    # the old target, seen by the moved camera, sits where the drag left the cursor
    x1, y1 = cam.project(c, (0.0, 1.6, 0.0), W, H)
    assert (x1 - x0, y1 - y0) == pytest.approx((12.0, -7.0), abs=1e-9)


def test_zoom_scales_distance_and_clamps() -> None:
    c = _cam()
    r0 = cam.spherical(c)[0]
    cam.zoom(c, 2)
    assert cam.spherical(c)[0] == pytest.approx(r0 * 0.81)
    cam.zoom(c, 1000)
    assert cam.spherical(c)[0] == pytest.approx(cam.MIN_DISTANCE)


def test_ray_and_project_are_inverse() -> None:
    c = _cam()
    origin, direction = cam.ray(c, 40.0, 200.0, W, H)
    point = tuple(o + 3.7 * d for o, d in zip(origin, direction, strict=True))
    assert cam.project(c, point, W, H) == pytest.approx((40.0, 200.0), abs=1e-9)
    assert math.hypot(*direction) == pytest.approx(1.0)


def test_ray_sphere_and_box_analytic() -> None:
    assert ray_sphere((0, 0, 5), (0, 0, -1), (0, 0, 0), 1.0) == pytest.approx(4.0)
    assert ray_sphere((0, 2, 5), (0, 0, -1), (0, 0, 0), 1.0) is None
    # a 2 x 0.2 x 1 board turned 90 degrees stands upright: a ray at y = 0.9 hits it
    assert ray_box(
        (0, 0.9, 5), (0, 0, -1), (0, 0, 0), (1.0, 0.1, 0.5), math.pi / 2
    ) == pytest.approx(4.5)
    assert ray_box((0, 0.9, 5), (0, 0, -1), (0, 0, 0), (1.0, 0.1, 0.5), 0.0) is None
    assert ray_box((0, 0, 0), (0, 0, -1), (0, 0, 0), (1, 1, 1), 0.0) == pytest.approx(1.0)


def _click(world: World, point) -> Selection:
    x, y = cam.project(world.camera, point, W, H)
    return pick(world, *cam.ray(world.camera, x, y, W, H))


def test_clicks_select_ball_swings_floor_background(world: World) -> None:
    b = world.ball.transform.pose
    assert _click(world, (b.x, b.y, 0.0)) == BALL
    for i, swing in enumerate(world.swings):
        p = swing.transform.pose
        assert _click(world, (p.x, p.y, 0.0)) == Selection.swing(i)
    assert _click(world, (0.0, 0.0, 1.5)) == FLOOR
    origin, direction = cam.ray(world.camera, 2, H - 2, W, H)  # top-left corner: sky
    assert pick(world, origin, direction) == BACKGROUND


def test_projection_matches_the_renderers_matrices(world: World) -> None:
    """Picking's camera model is the one the picture is drawn with (look_at + perspective)."""
    import numpy as np

    from game.systems.render.camera import look_at, perspective

    c = Camera.placed(CameraConfig((1.5, 2.5, 6.0), (0.2, 1.4, 0.1), 50.0))
    view_proj = perspective(c.cfg.fov_y, W / H, 0.05, 200.0) @ look_at(c.position, c.target, c.up)
    for point in [(0.0, 1.0, 0.0), (-2.0, 2.5, 0.3), (1.2, 0.1, -0.4)]:
        clip = view_proj @ np.array([*point, 1.0])
        ndc = clip[:3] / clip[3]
        expected = ((ndc[0] + 1) * W / 2, (ndc[1] + 1) * H / 2)
        assert cam.project(c, point, W, H) == pytest.approx(expected, abs=1e-6)
