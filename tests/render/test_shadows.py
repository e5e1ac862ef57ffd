"""Shadow truth: shadowed pixels match a ray-cast ground truth (trimesh ray queries from each
pixel's surface point toward the light), outside a one-texel penumbra band, below 1 %."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from helpers_render import (
    ball_entity,
    board_entity,
    floor_entity,
    free_target,
    make_world,
    material,
    pendulum_entity,
    phong,
    phong_terms,
    pixel,
    srgb_decode,
    to_light,
    unit,
)

from game.bench.floor_paths import FloorPathRenderer, FloorShadows
from game.bench.shadow_truth import mesh_data, penumbra_band, read_depth, unproject
from game.config.schema import CameraConfig
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.camera import look_at, perspective
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.items import build_items
from game.systems.render.scene import FAR, NEAR
from game.world.components import Camera, DirectionalLight

SIZE = (256, 256)
LIGHT = DirectionalLight((0.9, -1.0, 0.45), 1.0, (1.0, 1.0, 1.0))
MAT = material(color=(0.6, 0.6, 0.6), ka=0.3, kd=0.7, ks=0.0)


def _scene():
    entities = [
        floor_entity(1, size=(4.0, 4.0), mat=MAT),
        board_entity(2, center=(0.25, 0.9), board=(1.4, 0.06, 0.8), tilt=0.12, mat=MAT),
        ball_entity(3, pos=(0.05, 1.25), radius=0.18, z=0.1, mat=MAT),
    ]
    cam = Camera.placed(CameraConfig((0.3, 3.6, 1.2), (0.0, 0.0, -0.1), 55.0))
    return entities, cam


def _world_meshes(world):
    """Full-detail world-space trimesh per entity id (what the truth is cast against)."""
    out: dict[int, list[trimesh.Trimesh]] = {}
    items, _ = build_items(world)
    for it in items:
        data = mesh_data(it)
        pos = data.positions @ it.model[:3, :3].T + it.model[:3, 3]
        out.setdefault(it.entity_id, []).append(trimesh.Trimesh(pos, data.indices, process=False))
    return {k: trimesh.util.concatenate(v) for k, v in out.items()}


def _truth(casters: trimesh.Trimesh, points: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Whether the ray from each point toward the light meets a caster."""
    origin = points + normals * 1e-4
    dirs = np.ascontiguousarray(np.broadcast_to(to_light(LIGHT), points.shape))
    return casters.ray.intersects_any(origin, dirs)


@pytest.mark.slow
@pytest.mark.parametrize(
    "receiver,floor",
    [
        ("floor", FloorShadows.AUTO),
        ("floor", FloorShadows.MASKS),
        ("floor", FloorShadows.MAPS),
        ("board", FloorShadows.AUTO),
    ],
)
def test_shadowed_pixels_match_ray_cast_truth(ctx, receiver, floor):
    entities, cam = _scene()
    world = make_world(
        entities, [LIGHT], cam, shading="flat", shadow_map_size=1024, pcf=4, ambient=1.0
    )
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = FloorPathRenderer(ctx, floor_shadows=floor)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        img = read_pixels(fbo, (0, 0, *SIZE)).astype(np.float64)
        depth = read_depth(fbo, (0, 0, *SIZE))
        if receiver == "floor" and floor is FloorShadows.AUTO:
            assert rs.light_map.texture is not None and not rs.masks.groups
            texel = rs.light_map.texel
        elif receiver == "floor" and floor is FloorShadows.MASKS:
            texel = 1.0 / (rs.masks.size * rs.masks.groups[0].rect[2])
        else:
            texel = rs.shadows.lights[0].texel
    finally:
        rs.release()
        free_target(ctx, fbo)

    pts = unproject(
        depth,
        perspective(cam.cfg.fov_y, SIZE[0] / SIZE[1], NEAR, FAR)
        @ look_at(cam.position, cam.target, cam.up),
    )
    if receiver == "floor":
        normal = np.array([0.0, 1.0, 0.0])
        valid = (
            (np.abs(pts[..., 1]) < 2e-3)
            & (np.abs(pts[..., 0]) < 1.95)
            & (np.abs(pts[..., 2]) < 1.95)
        )
    else:
        board = entities[1].swing
        tilt = board.tilt
        normal = np.array([-np.sin(tilt), np.cos(tilt), 0.0])
        centre = np.array([*board.cfg.center, 0.0]) + normal * board.cfg.board[1] / 2
        rel = pts - centre
        along = rel @ np.array([np.cos(tilt), np.sin(tilt), 0.0])
        # On the top face, away from the rounded edges.
        valid = (
            (np.abs(rel @ normal) < 2e-3) & (np.abs(along) < 0.62) & (np.abs(rel[..., 2]) < 0.33)
        )
    assert valid.sum() > 3000

    casters = trimesh.util.concatenate([m for k, m in _world_meshes(world).items() if k != 1])
    truth = np.zeros(valid.shape, dtype=bool)
    truth[valid] = _truth(casters, pts[valid], np.broadcast_to(normal, pts[valid].shape))

    v = unit(np.asarray(cam.position) - pts[valid])
    n = np.broadcast_to(normal, v.shape)
    d, s = phong_terms(n, v, to_light(LIGHT), MAT.shininess)
    lit = pixel(MAT.color, MAT.ka, MAT.kd, MAT.ks, 1.0, [LIGHT], [d], [s])
    dark = pixel(MAT.color, MAT.ka, MAT.kd, MAT.ks, 1.0, [LIGHT], [d], [s], vis=[np.zeros(len(d))])
    shadowed = np.zeros(valid.shape, dtype=bool)
    shadowed[valid] = ((img[valid] - dark) / np.maximum(lit - dark, 1e-6)).mean(axis=1) < 0.5

    # The penumbra band: points whose truth changes within one shadow texel. Texels are
    # smaller than pixels here, so only pixels next to a truth edge can be in it.
    band = penumbra_band(
        pts,
        np.broadcast_to(normal, pts.shape),
        truth,
        valid,
        texel,
        lambda p, n: _truth(casters, p, n),
    )
    outside = valid & ~band
    mismatch = (shadowed != truth) & outside
    assert truth[valid].mean() > 0.03, "the test scene must cast a real shadow on the receiver"
    assert mismatch.sum() / outside.sum() < 0.01, (
        f"{mismatch.sum()} of {outside.sum()} pixels disagree with the ray-cast truth"
    )


def test_ball_shadow_falls_on_board_and_floor(ctx):
    """Default-scene-like check: the ball darkens both the board under it and the floor."""
    entities, cam = _scene()
    world = make_world(entities, [LIGHT], cam, shading="phong")
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        with_ball = read_pixels(fbo, (0, 0, *SIZE)).astype(int)
        world.entities[2].transform.pose.x += 5.0  # move the ball away (off the floor)
        world.entities[2].transform.previous.x += 5.0
        rs.update(world, fbo, (0, 0, *SIZE))
        without = read_pixels(fbo, (0, 0, *SIZE)).astype(int)
    finally:
        rs.release()
        free_target(ctx, fbo)
    darker = (without - with_ball).sum(axis=2) > 30
    # Ball shadow pixels: darker with the ball, and not the ball itself (ball is reddish...
    # here grey): the ball covers far fewer pixels than its shadows on board + floor.
    assert darker.sum() > 300


@pytest.mark.parametrize("floor", [FloorShadows.AUTO, FloorShadows.MAPS])
def test_shadow_edges_stay_put_while_other_casters_move(ctx, floor):
    """Moving one board changes every light's fitted extent. The texel grid is snapped, so
    the other board and its shadow keep exactly their pixels from frame to frame, except
    in the rare frames where a fitted texel size steps (by 6 %)."""
    cam = Camera.placed(CameraConfig((0.0, 3.0, 2.5), (0.0, 0.0, 0.0), 60.0))
    light = DirectionalLight((0.3, -1.0, 0.2), 1.0, (1.0, 1.0, 1.0))
    mat = material(color=(0.7, 0.7, 0.7), ka=0.2, kd=0.8, ks=0.0)
    entities = [
        floor_entity(1, size=(6.0, 4.0), mat=mat),
        board_entity(2, center=(-1.2, 0.8), board=(1.0, 0.05, 0.6), tilt=0.3, mat=mat),
        board_entity(3, center=(1.3, 0.9), board=(1.0, 0.05, 0.6), mat=mat),
    ]
    world = make_world(
        entities, [light], cam, shading="phong", shadow_map_size=512, pcf=4, ambient=1.0
    )
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = FloorPathRenderer(ctx, floor_shadows=floor)
    left = slice(0, SIZE[0] // 2 - 20)  # board 2 and its shadow; board 3 is on the right
    frames = []
    try:
        for k in range(24):
            pose = world.entities[2].transform
            pose.pose.y = pose.previous.y = 0.9 + 0.004 * k
            rs.update(world, fbo, (0, 0, *SIZE))
            texels = (rs.shadows.lights[0].texel, rs.light_map.texel)
            frames.append((read_pixels(fbo, (0, 0, *SIZE))[:, left].astype(int), texels))
    finally:
        rs.release()
        free_target(ctx, fbo)
    moved = steps = 0
    for (a, ta), (b, tb) in zip(frames, frames[1:], strict=False):
        if ta != tb:
            steps += 1
            continue
        moved += int((np.abs(a - b).max(axis=2) > 0).sum() > 0)
    assert moved == 0, f"{moved} frames changed the unmoved board's pixels at a steady texel"
    assert steps <= 3, "the texel size should step rarely"


ROD_LIGHT = DirectionalLight((-0.35, -1.0, -0.2), 1.0, (1.0, 1.0, 1.0))
WOOD = material(color=(0.7, 0.55, 0.35), ka=0.3, kd=0.7, ks=0.0)
#: Sub-samples per pixel side for the area-averaged truth.
SUPERSAMPLE = 6


@pytest.mark.parametrize("map_size", [128, 512])
def test_rod_shadows_on_a_board_seen_edge_on_match_a_supersampled_truth(ctx, map_size):
    """A pendulum's board top seen nearly edge-on (5 degrees, as a low camera sees the chain's
    boards): one pixel covers a strip of the top ~10 cm deep, and the rods' shadows are
    lines 16 mm wide across it. A camera sees each such pixel's average over the strip;
    point-sampled shadows showed the lines as rows of dark dots (a pixel 80 % lit in truth
    drawn at 0-20 %), every one inside the one-texel band the pixel-centre tests leave out.
    Against the truth averaged over SUPERSAMPLE^2 rays per pixel, no top pixel may be off by
    more than 0.35 in visibility: four taps spread over the strip are off by at most about
    one tap's weight (0.25) plus the sampling of the truth. The maps give the rods ~1.5 and
    ~6 texels."""
    size = (400, 225)
    swing = pendulum_entity(1, mount=(0.1, 2.0), rod_length=1.0, angle=0.04, tilt=-0.16, mat=WOOD)
    cam = Camera.placed(CameraConfig((-0.4, 1.24, 2.2), (0.05, 1.03, 0.0), 40.0))
    world = make_world(
        [swing], [ROD_LIGHT], cam, shading="flat", shadow_map_size=map_size, pcf=4, ambient=1.0
    )
    fbo = offscreen_framebuffer(ctx, size)
    rs = RenderSystem(ctx)
    try:
        rs.update(world, fbo, (0, 0, *size))
        img = read_pixels(fbo, (0, 0, *size)).astype(np.float64)
        depth = read_depth(fbo, (0, 0, *size))
    finally:
        rs.release()
        free_target(ctx, fbo)

    view_proj = perspective(cam.cfg.fov_y, size[0] / size[1], NEAR, FAR) @ look_at(
        cam.position, cam.target, cam.up
    )
    pose, (length, thick, deep) = swing.transform.pose, swing.swing.cfg.board
    normal = np.array([-np.sin(pose.angle), np.cos(pose.angle), 0.0])
    along = np.array([np.cos(pose.angle), np.sin(pose.angle), 0.0])
    centre = np.array([pose.x, pose.y, 0.0]) + normal * thick / 2

    def on_top(p: np.ndarray) -> np.ndarray:
        """On the top face, off its rounded edges (corner radius 0.01)."""
        rel = p - centre
        return (np.abs(rel @ along) < length / 2 - 0.015) & (np.abs(rel[..., 2]) < deep / 2 - 0.015)

    pts = unproject(depth, view_proj)
    top = on_top(pts) & (np.abs((pts - centre) @ normal) < 2e-3)
    top &= np.roll(top, 1, 1) & np.roll(top, -1, 1)  # not beside a rod in front of the top
    rows, cols = np.nonzero(top)

    # Each top pixel's sub-sample rays, met with the top's plane.
    sub = (np.arange(SUPERSAMPLE) + 0.5) / SUPERSAMPLE
    sx = np.broadcast_to(
        (cols[:, None, None] + sub[None, None, :]) / size[0] * 2 - 1,
        (len(cols), SUPERSAMPLE, SUPERSAMPLE),
    )
    sy = np.broadcast_to(1 - (rows[:, None, None] + sub[None, :, None]) / size[1] * 2, sx.shape)
    ndc = np.stack([sx, sy, np.ones_like(sx), np.ones_like(sx)], axis=-1).reshape(-1, 4)
    far = ndc @ np.linalg.inv(view_proj).T
    eye = np.asarray(cam.position, dtype=np.float64)
    rays = unit(far[:, :3] / far[:, 3:] - eye)
    hits = eye + rays * (((centre - eye) @ normal) / (rays @ normal))[:, None]
    inside = on_top(hits).reshape(len(cols), -1)
    casters = trimesh.util.concatenate(list(_world_meshes(world).values()))
    lit_rays = np.ascontiguousarray(np.broadcast_to(to_light(ROD_LIGHT), hits.shape))
    blocked = casters.ray.intersects_any(hits + normal * 1e-4, lit_rays).reshape(inside.shape)
    keep = inside.mean(axis=1) >= 0.3  # the top fills a good part of the pixel
    truth = 1.0 - (blocked & inside).sum(axis=1) / np.maximum(inside.sum(axis=1), 1)

    d = np.array([max(float(normal @ to_light(ROD_LIGHT)), 0.0)])
    s = np.zeros(1)
    # Visibility is linear in linear light: the drawn pixels decoded from sRGB first.
    lit = phong(WOOD.color, WOOD.ka, WOOD.kd, WOOD.ks, 1.0, [ROD_LIGHT], [d], [s])
    dark = phong(WOOD.color, WOOD.ka, WOOD.kd, WOOD.ks, 1.0, [ROD_LIGHT], [d], [s], vis=[s])
    linear = srgb_decode(img[rows, cols] / 255.0)
    drawn = ((linear - dark) / np.maximum(lit - dark, 1e-6)).mean(axis=1)

    assert keep.sum() > 300
    assert 0.02 < 1.0 - truth[keep].mean() < 0.3, "the rods must shadow part of the top"
    error = np.abs(drawn - truth)[keep]
    assert error.max() < 0.35, (
        f"{(error >= 0.35).sum()} of {keep.sum()} top pixels differ from the supersampled "
        f"truth by up to {error.max():.2f} in visibility"
    )
