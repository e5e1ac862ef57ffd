"""The default scene's framing in rendered frames: the ball's pixels, found by drawing each
frame with and without it, agree with a ray cast of the sphere through every pixel and
with the projected size the minute-long framing test checks (tests/app/test_follow_camera.py)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from game import DEFAULT_SCENE
from game.bench import shadow_truth
from game.commands.render import Director
from game.config.loader import load_scene
from game.systems.render import RenderSystem, read_pixels
from game.world import view
from game.world.build import build_world
from game.world.components import Pose

SIZE = (1280, 720)
#: On the ramp, rolling on swings, leaving the last swing, falling to the floor.
TIMES = (0.3, 1.2, 2.1, 2.75, 2.95)


def _ray_cast(camera, centre, radius) -> np.ndarray:
    """Pixels (row 0 at the top) whose centre ray meets the sphere."""
    w, h = SIZE
    forward, right, up = view.basis(camera)
    t = math.tan(math.radians(camera.cfg.fov_y) / 2)
    xs = (2.0 * (np.arange(w) + 0.5) / w - 1.0) * t * w / h
    ys = (2.0 * (np.arange(h)[::-1] + 0.5) / h - 1.0) * t
    d = (
        np.asarray(forward)[None, None, :]
        + xs[None, :, None] * np.asarray(right)[None, None, :]
        + ys[:, None, None] * np.asarray(up)[None, None, :]
    )
    d /= np.linalg.norm(d, axis=2, keepdims=True)
    oc = np.asarray(camera.position) - np.asarray(centre)
    b = d @ oc
    disc = b * b - (oc @ oc - radius * radius)
    return disc >= 0


@pytest.fixture
def director_and_renderer(ctx):
    from game.systems.render.resources import Resources

    fbo_res = Resources(ctx)
    color = fbo_res.texture(SIZE, 4)
    depth = fbo_res.depth_renderbuffer(SIZE)
    fbo = fbo_res.framebuffer([color], depth)
    renderer = RenderSystem(ctx)
    world = build_world(load_scene(DEFAULT_SCENE))
    world.render = replace(
        world.render, shadows=False
    )  # the ball's shadow would count as the ball's pixels
    yield Director(world, SIZE[0] / SIZE[1]), renderer, fbo
    ctx.extra["home"].use()
    renderer.release()
    fbo_res.release_all()


@pytest.mark.slow  # a ray cast of every pixel, five times
def test_rendered_ball_matches_the_ray_cast_and_the_projected_size(director_and_renderer):
    director, renderer, fbo = director_and_renderer
    world = director.world
    ball = world.ball
    viewport = (0, 0, *SIZE)
    for t in TIMES:
        director.advance(t)
        renderer.update(world, fbo, viewport)
        with_ball = read_pixels(fbo, viewport).astype(int)
        pose, previous = ball.transform.pose, ball.transform.previous
        ball.transform.pose = ball.transform.previous = Pose(500.0, 500.0, 0.0)  # out of view
        renderer.update(world, fbo, viewport)
        without = read_pixels(fbo, viewport).astype(int)
        ball.transform.pose, ball.transform.previous = pose, previous
        drawn = np.abs(with_ball - without).sum(axis=2) > 0
        p = ball.transform.at(world.clock.alpha)
        centre = (p.x, p.y, ball.transform.z)
        truth = _ray_cast(world.camera, centre, ball.ball.cfg.radius)
        count, exact = int(drawn.sum()), int(truth.sum())
        overlap = (drawn & truth).sum() / (drawn | truth).sum()
        equivalent = 2 * math.sqrt(count / math.pi)
        projected = shadow_truth.projected_diameter(
            world.camera.position, centre, ball.ball.cfg.radius, world.camera.cfg.fov_y, SIZE[1]
        )
        print(
            f"t {t}: ball {count} px drawn, {exact} ray cast, overlap {overlap:.3f}, "
            f"width {equivalent:.1f} px drawn vs {projected:.1f} projected"
        )
        assert overlap > 0.9
        assert abs(count - exact) <= 0.06 * exact  # a faceted sphere covers a little less
        assert projected - 1.5 <= equivalent <= projected * 1.08
        assert equivalent >= 40.0
