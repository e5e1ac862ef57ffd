"""Drawn = simulated: a board's silhouette is the physics debug outline (its collider's
rounded rectangle) to within a pixel at 1280x720, for rounded corners of any size."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers_render import free_target, make_world, material

from game.assets import BOARD_MESH
from game.config.schema import Antialias, CameraConfig, SkyMode, SwingConfig, SwingKind
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.camera import look_at, perspective
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.debug import BOARD_COLOR, overlay_lines
from game.systems.render.scene import FAR, NEAR
from game.world.components import (
    Camera,
    DirectionalLight,
    Entity,
    EntityKind,
    MeshRef,
    SwingBody,
    Transform,
)

SIZE = (1280, 720)
#: Far and narrow, looking along -z: the board's front and back faces (3 cm either side of
#: the plane the outline is drawn in) project within 0.1 px of each other.
DISTANCE = 60.0


def _board(board, corner_radius: float, tilt: float) -> Entity:
    cfg = SwingConfig(
        kind=SwingKind.FIXED,
        board=board,
        corner_radius=corner_radius,
        center=(0.3, 1.1),
        material=material(color=(0.9, 0.7, 0.5), ka=0.6, kd=0.4, ks=0.0),
    )
    body = SwingBody(cfg, tilt=tilt)
    pose = body.board_pose()
    return Entity(
        1,
        EntityKind.SWING,
        Transform(pose.copy(), pose.copy()),
        MeshRef(BOARD_MESH, board),
        swing=body,
    )


def _inside(px: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon for points (N, 2) and a closed polygon (M, 2)."""
    x, y = px[:, 0:1], px[:, 1:2]
    a, b = poly, np.roll(poly, -1, axis=0)
    crosses = (a[:, 1] > y) != (b[:, 1] > y)
    t = (y - a[:, 1]) / np.where(b[:, 1] != a[:, 1], b[:, 1] - a[:, 1], 1.0)
    x_at = a[:, 0] + t * (b[:, 0] - a[:, 0])
    return (np.sum(crosses & (x < x_at), axis=1) % 2) == 1


def _distance(px: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance from each point (N, 2) to the closed polyline (M, 2)."""
    a, b = poly[None], np.roll(poly, -1, axis=0)[None]
    ab = b - a
    t = np.clip(np.sum((px[:, None] - a) * ab, axis=2) / np.sum(ab * ab, axis=2), 0.0, 1.0)
    closest = a + t[..., None] * ab
    return np.linalg.norm(px[:, None] - closest, axis=2).min(axis=1)


@pytest.mark.parametrize(
    "board,corner_radius,tilt",
    [
        ((1.2, 0.2, 0.06), 0.08, math.radians(20.0)),
        ((1.0, 0.12, 0.06), 0.05, math.radians(-35.0)),
        ((1.4, 0.1, 0.06), 0.01, 0.0),
    ],
)
def test_board_silhouette_is_the_physics_outline(ctx, board, corner_radius, tilt):
    entity = _board(board, corner_radius, tilt)
    cx, cy = 0.3, 1.1
    fov = 2 * math.degrees(math.atan(0.55 / DISTANCE))  # 1.1 m across the picture's height
    cam = Camera.placed(CameraConfig((cx, cy, DISTANCE), (cx, cy, 0.0), fov))
    light = DirectionalLight((0.2, -0.3, -1.0), 1.0, (1.0, 1.0, 1.0))
    world = make_world(
        [entity],
        [light],
        cam,
        shadows=False,
        background=(0.0, 0.0, 0.0),
        sky=SkyMode.SOLID,
        antialias=Antialias.OFF,
    )
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        img = read_pixels(fbo, (0, 0, *SIZE)).astype(np.int32)
    finally:
        rs.release()
        free_target(ctx, fbo)
    drawn = img.sum(axis=-1) > 0

    # The physics debug overlay's board outline, projected like the renderer projects.
    lines = overlay_lines(world)
    mine = np.all(np.abs(lines[:, 3:] - np.array(BOARD_COLOR)) < 1e-6, axis=1)
    pts = lines[mine, :3].astype(np.float64)[::2]  # each segment's first end, in order
    vp = perspective(cam.cfg.fov_y, SIZE[0] / SIZE[1], NEAR, FAR) @ look_at(
        cam.position, cam.target, cam.up
    )
    clip = np.c_[pts, np.ones(len(pts))] @ vp.T
    ndc = clip[:, :2] / clip[:, 3:]
    outline = np.c_[(ndc[:, 0] + 1) / 2 * SIZE[0], (1 - ndc[:, 1]) / 2 * SIZE[1]]

    ys, xs = np.mgrid[0 : SIZE[1], 0 : SIZE[0]]
    centres = np.c_[xs.ravel() + 0.5, ys.ravel() + 0.5]
    lo, hi = outline.min(axis=0) - 3, outline.max(axis=0) + 3
    near = np.all((centres >= lo) & (centres <= hi), axis=1)
    assert not drawn.ravel()[~near].any(), "drawn pixels far outside the outline"
    c = centres[near]
    inside = _inside(c, outline)
    clear = _distance(c, outline) > 1.0
    wrong = clear & (inside != drawn.ravel()[near])
    assert inside.sum() > 20000
    assert not wrong.any(), (
        f"{wrong.sum()} pixels more than 1 px from the physics outline are drawn on the "
        "wrong side of it"
    )
