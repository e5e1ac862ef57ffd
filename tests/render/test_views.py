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

from game.config.schema import ScaleMode, Upscale
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.camera import look_at, perspective
from game.systems.render.context import is_software, offscreen_framebuffer
from game.systems.render.debug import PANEL, overlay_lines
from game.systems.render.frame import resolve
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
    view = perspective(cam.cfg.fov_y, SIZE[0] / SIZE[1], NEAR, FAR) @ look_at(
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


def test_auto_scale_in_the_render_system_follows_the_frame_time_fed_to_it(ctx):
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    software = is_software(ctx.info["GL_RENDERER"])
    try:
        world = _world(auto_scale=ScaleMode.ON, target_fps=60.0, min_scale=0.4)
        scales = []
        for _ in range(60):
            stats = rs.update(world, fbo, (0, 0, *SIZE))
            scales.append(stats.scale)
            rs.observe_frame_time(200.0, world.render)  # 5 fps against 60: as low as allowed
        assert scales[0] == 1.0 and stats.scale == 0.4 and stats.size == (64, 48)
        assert stats.upscale is resolve(Upscale.AUTO, software)
        # Off: the fixed scale, whatever is fed; auto: on exactly where the context is a
        # CPU rasterizer.
        for mode, on in ((ScaleMode.OFF, False), (ScaleMode.AUTO, software)):
            other = _world(auto_scale=mode, render_scale=0.8, min_scale=0.4)
            for _ in range(60):
                rs.observe_frame_time(200.0, other.render)
            assert rs.update(other, fbo, (0, 0, *SIZE)).scale == (0.4 if on else 0.8)
    finally:
        rs.release()
        free_target(ctx, fbo)


def test_each_upscale_filter_fills_the_view_close_to_the_native_frame(ctx):
    (full, _), *scaled = _frames(
        ctx,
        [_world()]
        + [_world(render_scale=0.5, upscale=u) for u in (Upscale.BILINEAR, Upscale.EASU)],
    )
    for (img, stats), want in zip(scaled, (Upscale.BILINEAR, Upscale.EASU), strict=True):
        assert stats.upscale is want and img.shape == full.shape
        assert np.abs(img - full).mean() < 6
    # Different filters, different pixels.
    assert np.abs(scaled[0][0] - scaled[1][0]).sum(axis=2).max() > 30
