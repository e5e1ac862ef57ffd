"""Exposure and tone mapping keep a crowded picture readable: the default scene with 16
lights (the scene's two plus 14 added at the power `light_add` gives them, or the lights
bench's set) clips at most 1 % of its pixels and keeps the ball's shadow visible."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import trimesh
from helpers_render import free_target, srgb_decode

from game.bench.lights import bench_lights, default_world
from game.bench.shadow_truth import mesh_data, read_depth, unproject
from game.config.schema import MAX_LIGHTS, CameraConfig
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.camera import look_at, perspective
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.items import build_items
from game.systems.render.scene import FAR, NEAR
from game.systems.render.shadows import light_direction
from game.world.components import Camera, DirectionalLight, EntityKind
from game.world.edits.lights import new_light

SIZE = (1280, 720)
SHADOW_VIEW = (400, 400)


def _lights(kind: str, base: list[DirectionalLight]) -> list[DirectionalLight]:
    if kind == "added":  # what pressing "add light" 14 times gives
        return base + [new_light(i) for i in range(len(base), MAX_LIGHTS)]
    return bench_lights(base, MAX_LIGHTS)


def _render(ctx, world, size):
    fbo = offscreen_framebuffer(ctx, size)
    rs = RenderSystem(ctx)
    try:
        rs.update(world, fbo, (0, 0, *size))
        return read_pixels(fbo, (0, 0, *size)), read_depth(fbo, (0, 0, *size))
    finally:
        rs.release()
        free_target(ctx, fbo)


def _luminance(img: np.ndarray) -> np.ndarray:
    lin = srgb_decode(img.astype(np.float64) / 255.0)
    return lin @ np.array([0.2126, 0.7152, 0.0722])


@pytest.mark.parametrize("kind", ["added", "bench"])
def test_sixteen_lights_clip_at_most_one_percent_of_the_scene(ctx, kind):
    world = default_world("config/scene.toml")
    base = list(world.lights)
    two, depth = _render(ctx, world, SIZE)
    world.lights = _lights(kind, base)
    img, depth = _render(ctx, world, SIZE)
    scene = depth < 1.0
    assert scene.mean() > 0.1
    clipped = (img == 255).any(axis=-1)[scene].mean()
    assert clipped <= 0.01, f"{100 * clipped:.2f} % of scene pixels have a channel at 255"
    # The lights do add up: the scene is brighter than with two, not held constant.
    assert img[scene].mean() > two[scene].mean() + 10


@pytest.mark.parametrize("kind", ["added", "bench"])
def test_sixteen_lights_keep_the_balls_shadow_visible(ctx, kind):
    """Luminance of the floor in the ball's shadow from the key light over the same floor
    unshadowed (a render with shadows off: the same texture under both)."""
    world = default_world("config/scene.toml")
    world.lights = _lights(kind, list(world.lights))
    ball = next(e for e in world.entities if e.kind is EntityKind.BALL)
    floor = next(e for e in world.entities if e.kind is EntityKind.FLOOR)
    assert ball.ball is not None and floor.mesh is not None
    floor_y = floor.transform.pose.y + floor.mesh.size[1] / 2
    # Lift the ball clear of the boards (its spawn is over the ramp) so nothing else
    # shadows the floor under it.
    start = floor.transform.pose.x - floor.mesh.size[0] / 2 + 0.6
    for pose in (ball.transform.pose, ball.transform.previous):
        pose.x, pose.y = start, floor_y + 0.5
    key = light_direction(world.lights[0])
    centre = np.array([start, floor_y + 0.5, ball.transform.z])
    spot = centre + key * (floor_y - centre[1]) / key[1]
    world.camera = Camera.placed(
        CameraConfig(
            (float(spot[0]), floor_y + 2.0, float(spot[2]) + 1e-3),
            (float(spot[0]), floor_y, float(spot[2])),
            20.0,
        ),
        (0.0, 0.0, -1.0),
    )
    lit_img, depth = _render(ctx, world, SHADOW_VIEW)
    world.render = replace(world.render, shadows=False)
    unlit_img, _ = _render(ctx, world, SHADOW_VIEW)
    cam = world.camera
    pts = unproject(
        depth,
        perspective(cam.cfg.fov_y, 1.0, NEAR, FAR) @ look_at(cam.position, cam.target, cam.up),
    )
    on_floor = np.abs(pts[..., 1] - floor_y) < 2e-3
    # The truth: floor points the ball hides from the key light and nothing hides from
    # any other light, at least 1.5 cm (a few shadow texels) inside that shadow.
    parts = []
    for it in build_items(world)[0]:
        if not it.floor:
            data = mesh_data(it)
            pos = data.positions @ it.model[:3, :3].T + it.model[:3, 3]
            parts.append(trimesh.Trimesh(pos, data.indices, process=False))
    casters = trimesh.util.concatenate(parts)
    p = pts[on_floor]
    rel = centre - p
    toward = -key
    along = rel @ toward
    miss = np.linalg.norm(rel - along[:, None] * toward, axis=1)
    in_ball = (along > 0) & (miss < ball.ball.cfg.radius - 0.015)
    q = p[in_ball] + np.array([0.0, 1e-4, 0.0])
    others = np.zeros(len(q), dtype=bool)
    for light in world.lights[1:]:
        d = np.ascontiguousarray(np.broadcast_to(-light_direction(light), q.shape))
        others |= casters.ray.intersects_any(q, d)
    clear = in_ball.copy()
    clear[in_ball] = ~others
    shadow = np.zeros(on_floor.shape, dtype=bool)
    shadow[on_floor] = clear
    assert shadow.sum() > 300
    ratio = _luminance(lit_img)[shadow] / _luminance(unlit_img)[shadow]
    assert np.median(ratio) < 0.8, f"shadowed / lit luminance {np.median(ratio):.3f}"
    assert np.median(ratio) > 0.2  # a shadow, with the other lights still adding light
