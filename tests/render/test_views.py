"""Render scale (fixed and automatic), gizmos, the shadow-map debug view, the physics overlay."""

from __future__ import annotations

import numpy as np
from helpers_render import (
    ball_entity,
    board_entity,
    floor_entity,
    free_target,
    make_world,
    oblique_camera,
)

from game.systems.render import RenderSystem, read_pixels
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.scale import MAX_SCALE, MIN_SCALE, AutoScale
from game.world.components import DirectionalLight

SIZE = (160, 120)
LIGHTS = [
    DirectionalLight((0.3, -1.0, -0.2), 0.9, (1.0, 0.2, 0.2)),
    DirectionalLight((-0.4, -1.0, 0.1), 0.5, (0.2, 0.3, 1.0)),
]


def _frames(ctx, worlds_or_edits):
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    out = []
    try:
        for world in worlds_or_edits:
            stats = rs.update(world, fbo, (0, 0, *SIZE))
            out.append((read_pixels(fbo, (0, 0, *SIZE)).astype(int), stats))
    finally:
        rs.release()
        free_target(ctx, fbo)
    return out


def _world(**kw):
    return make_world(
        [floor_entity(1), board_entity(2), ball_entity(3, pos=(0.1, 1.3))],
        list(LIGHTS),
        oblique_camera(),
        **kw,
    )


def test_render_scale_renders_fewer_pixels_and_fills_the_target(ctx):
    (full, s1), (half, s2) = _frames(ctx, [_world(), _world(render_scale=0.5)])
    assert s1.size == SIZE and s2.size == (80, 60)
    # The upscaled picture covers the whole viewport and stays close to the full one.
    assert half.shape == full.shape
    assert np.abs(half - full).mean() < 6


def test_gizmos_shadow_debug_and_physics_overlay_each_change_the_picture(ctx):
    base = _world()
    views = [_world(gizmos=True), _world(shadow_debug=True), _world(physics_debug=True)]
    views[2].contacts = [(0.1, 1.12, 0.0, 1.0)]
    frames = _frames(ctx, [base, *views])
    ref = frames[0][0]
    for img, _ in frames[1:]:
        assert (np.abs(img - ref).sum(axis=2) > 30).sum() > 20


def test_gizmo_arrows_take_their_lights_colours(ctx):
    (plain, _), (giz, _) = _frames(ctx, [_world(), _world(gizmos=True)])
    changed = np.abs(giz - plain).sum(axis=2) > 30
    px = giz[changed]
    reddish = (px[:, 0] > px[:, 2] + 40).sum()
    bluish = (px[:, 2] > px[:, 0] + 40).sum()
    assert reddish > 10 and bluish > 10


def test_auto_scale_drops_when_slow_and_recovers_when_fast():
    auto = AutoScale()
    for _ in range(40):
        auto.observe(80.0, target_fps=30.0)  # 80 ms a frame against a 33 ms budget
    assert auto.scale == MIN_SCALE
    for _ in range(200):
        auto.observe(5.0, target_fps=30.0)
    assert auto.scale == MAX_SCALE


def test_auto_scale_holds_steady_inside_its_band():
    auto = AutoScale(scale=0.75)
    for _ in range(100):
        auto.observe(1000.0 / 30.0 * 0.85, target_fps=30.0)
    assert auto.scale == 0.75


def test_auto_scale_in_the_render_system_follows_frame_time(ctx):
    world = _world(auto_scale=True, target_fps=1000.0)  # impossible: must scale down
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    try:
        for _ in range(30):
            stats = rs.update(world, fbo, (0, 0, *SIZE))
            rs.observe_frame_time(50.0, world.render.target_fps)
        assert stats.scale < 1.0
    finally:
        rs.release()
        free_target(ctx, fbo)
