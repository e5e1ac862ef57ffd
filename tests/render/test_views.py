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
from game.systems.render.camera import look_at, perspective
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.debug import PANEL, overlay_lines
from game.systems.render.scale import MAX_SCALE, MIN_SCALE, AutoScale
from game.systems.render.scene import FAR, NEAR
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


def _on_screen(world, points) -> np.ndarray:
    """(column, row) pixel positions of world `points`, row 0 at the top."""
    cam = world.camera
    view = perspective(cam.fov_y, SIZE[0] / SIZE[1], NEAR, FAR) @ look_at(
        cam.position, cam.target, cam.up
    )
    clip = np.c_[np.asarray(points, dtype=float), np.ones(len(points))] @ view.T
    ndc = clip[:, :3] / clip[:, 3:]
    return np.c_[(ndc[:, 0] + 1) / 2 * SIZE[0], (1 - ndc[:, 1]) / 2 * SIZE[1]]


def test_gizmos_shadow_debug_and_physics_overlay_each_land_where_they_are_drawn(ctx):
    base = _world()
    views = [_world(gizmos=True), _world(shadow_debug=True), _world(physics_debug=True)]
    views[2].contacts = [(0.1, 1.12, 0.0, 1.0)]
    frames = _frames(ctx, [base, *views])
    ref = frames[0][0]
    changed = [np.abs(img - ref).sum(axis=2) > 30 for img, _ in frames[1:]]
    rows, cols = np.indices(ref.shape[:2])
    w, h = SIZE
    for c in changed:
        assert c.sum() > 20
    # The light arrows: a row across the top of the view.
    assert not (changed[0] & (rows > h / 2)).any()
    # The shadow debug panels: bottom right, each PANEL of the height tall and as wide.
    panel_h = PANEL * h
    assert not (changed[1] & ((rows < h - panel_h - 1) | (cols < w - 2 * panel_h - 2))).any()
    # The physics overlay: within its outlines' bounds on screen, and a mark on the contact.
    lines = overlay_lines(views[2])
    xy = _on_screen(views[2], lines[:, :3])
    (x0, y0), (x1, y1) = xy.min(axis=0) - 2, xy.max(axis=0) + 2
    assert not (changed[2] & ((cols < x0) | (cols > x1) | (rows < y0) | (rows > y1))).any()
    ((cx, cy),) = _on_screen(views[2], [(0.1, 1.12, 0.0)])
    near = (np.abs(cols - cx) <= 2) & (np.abs(rows - cy) <= 2)
    assert (changed[2] & near).sum() >= 3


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
