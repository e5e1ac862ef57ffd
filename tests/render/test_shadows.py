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
    phong_terms,
    pixel,
    to_light,
    unit,
)

from game.systems.render import FloorShadows, RenderSystem, read_depth, read_pixels
from game.systems.render.camera import look_at, perspective
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.items import build_items, mesh_data
from game.systems.render.scene import FAR, NEAR
from game.systems.render.shadow_truth import penumbra_band, unproject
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
    cam = Camera((0.3, 3.6, 1.2), (0.0, 0.0, -0.1), 55.0)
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
    rs = RenderSystem(ctx, floor_shadows=floor)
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
        perspective(cam.fov_y, SIZE[0] / SIZE[1], NEAR, FAR)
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
        centre = np.array([*board.center, 0.0]) + normal * board.board[1] / 2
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
    cam = Camera((0.0, 3.0, 2.5), (0.0, 0.0, 0.0), 60.0)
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
    rs = RenderSystem(ctx, floor_shadows=floor)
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
