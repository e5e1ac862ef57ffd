"""Level of detail in the main pass: low-poly variants where the full mesh's detail is
below a pixel, and a picture that does not change for it."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from helpers_render import (
    ball_entity,
    board_entity,
    free_target,
    make_world,
    material,
)

from game.bench.lights import default_world
from game.config.schema import Antialias, CameraConfig
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.context import offscreen_framebuffer
from game.world.components import Camera, DirectionalLight

SIZE = (320, 240)
LIGHT = DirectionalLight((0.3, -1.0, 0.2), 1.0, (1.0, 1.0, 1.0))


def _triangles(ctx, entity, camera, size=SIZE, lod=True) -> int:
    world = make_world([entity], [LIGHT], camera, shadows=False)
    fbo = offscreen_framebuffer(ctx, size)
    rs = RenderSystem(ctx)
    if not lod:
        rs.scene.lod_pixels = 0.0
    try:
        return rs.update(world, fbo, (0, 0, *size)).triangles
    finally:
        rs.release()
        free_target(ctx, fbo)


def _camera_at(distance: float) -> Camera:
    return Camera.placed(CameraConfig((0.0, 1.0, distance), (0.0, 1.0, 0.0), 45.0))


def test_a_board_whose_rounded_edges_are_below_a_pixel_is_drawn_low_poly(ctx, monkeypatch):
    """At 5 m in 1280x720 the board spans ~165 px (the size rule keeps it full) but its
    rounded edges' millimetre strips are ~1 px: low-poly. At 1 m they are several pixels."""
    from game.systems.render import scene

    board = board_entity(1, center=(0.0, 1.0), board=(1.4, 0.05, 0.8), mat=material())
    hd = (1280, 720)
    full = _triangles(ctx, board, _camera_at(5.0), hd, lod=False)
    assert _triangles(ctx, board, _camera_at(1.0), hd) == full
    assert _triangles(ctx, board, _camera_at(5.0), hd) < full / 4
    monkeypatch.setattr(scene, "LOD_EDGE_PIXELS", -1.0)
    assert _triangles(ctx, board, _camera_at(5.0), hd) == full


def test_a_small_ball_is_low_poly_and_a_close_one_full(ctx):
    ball = ball_entity(1, pos=(0.0, 1.0), radius=0.06, mat=material())
    assert _triangles(ctx, ball, _camera_at(8.0)) < _triangles(ctx, ball, _camera_at(0.4))


def test_textured_objects_keep_their_full_mesh(ctx, tmp_path):
    """A mesh file's low-poly variant has other UVs: textured, it stays full. Generated
    boards share one box projection at every detail, so they go low-poly textured too."""
    from PIL import Image

    tex = tmp_path / "t.png"
    Image.new("RGB", (4, 4), (200, 100, 50)).save(tex)
    ball = ball_entity(1, pos=(0.0, 1.0), radius=0.06, mat=material(texture=tex))
    far = _camera_at(12.0)
    assert _triangles(ctx, ball, far) == _triangles(ctx, ball, far, lod=False)
    board = board_entity(1, center=(0.0, 1.0), board=(1.4, 0.05, 0.8), mat=material(texture=tex))
    assert _triangles(ctx, board, far) < _triangles(ctx, board, far, lod=False) / 4


def test_lod_leaves_the_default_scene_picture_alone(ctx):
    """Only silhouette pixels may flip (no antialiasing); shading stays the same. Seen whole
    from afar, where low-poly variants replace most meshes. (In the follow camera's close
    view the low-poly boards' rounded edges also shade differently: 0.23 % of the pixels
    change by more than 8, a quarter of them off the silhouettes.)"""
    world = default_world("config/scene.toml")
    world.camera = Camera.placed(CameraConfig((-0.5, 2.2, 7.2), (-0.5, 1.6, 0.0), 45.0))
    world.render = replace(world.render, antialias=Antialias.OFF)
    size = (1280, 720)
    fbo = offscreen_framebuffer(ctx, size)
    images, tris = [], []
    for lod in (True, False):
        rs = RenderSystem(ctx)
        if not lod:
            rs.scene.lod_pixels = 0.0
        try:
            tris.append(rs.update(world, fbo, (0, 0, *size)).triangles)
            images.append(read_pixels(fbo, (0, 0, *size)).astype(int))
        finally:
            rs.release()
    free_target(ctx, fbo)
    diff = np.abs(images[0] - images[1]).max(axis=2)
    assert tris[0] < tris[1] / 2
    assert (diff > 8).mean() < 0.002


def test_typical_edge_ignores_rotation_and_follows_scale(ctx):
    from game.assets import BOARD_MESH
    from game.systems.render.meshes import MeshCache
    from game.systems.render.resources import Resources

    res = Resources(ctx)
    try:
        mesh = MeshCache(res).get(BOARD_MESH, (1.0, 0.05, 0.4))
        one = mesh.typical_edge((1.0, 1.0, 1.0))
        assert 0.0 < one < 0.05
        assert abs(mesh.typical_edge((2.0, 2.0, 2.0)) - 2 * one) < 1e-12
    finally:
        res.release_all()
