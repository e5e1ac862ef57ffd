"""The backdrop shades only the sky grid's cells the floor leaves uncovered: the picture is
the same as drawing every cell, and the cull finds the cells a view ray test says it must."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers_render import free_target

import game.systems.render.sky as sky
from game import DEFAULT_SCENE
from game.bench.lights import default_world
from game.config.schema import CameraConfig, SkyMode
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.items import DrawItem
from game.world.components import Camera
from game.world.edits import Editor, following_horizon

SIZE = (640, 360)


def _floor_and_view(ctx, camera: Camera | None = None):
    world = default_world(DEFAULT_SCENE)
    if camera is not None:
        world.camera = camera
    renderer = RenderSystem(ctx)
    try:
        items, _ = renderer.scene.items(world)
        view = renderer.scene.view(world.camera, (0, 0, *SIZE))
    finally:
        renderer.release()
    floor = next(it for it in items if it.floor)
    return world, floor, view


def _ray_hits_top(floor: DrawItem, inv: np.ndarray, ndc: tuple[float, float]) -> bool:
    """An independent check of one picture point: march its view ray to the top face."""
    m = floor.model
    top = m[1, 3] + floor.size[1] / 2
    a = inv @ np.array([ndc[0], ndc[1], -1.0, 1.0])
    b = inv @ np.array([ndc[0], ndc[1], 1.0, 1.0])
    a, b = a[:3] / a[3], b[:3] / b[3]
    for t in np.linspace(0.0, 1.0, 20001):
        p = a + (b - a) * t
        if p[1] <= top:
            return bool(
                abs(p[0] - m[0, 3]) <= floor.size[0] / 2
                and abs(p[2] - m[2, 3]) <= floor.size[2] / 2
            )
    return False


def test_the_default_view_culls_the_cells_under_the_floor(ctx):
    _, floor, view = _floor_and_view(ctx)
    covered = sky.cells_under_floor(floor, view.view_proj)
    nx, ny = sky.GRID
    assert 0.5 < covered.mean() < 1.0  # the floor fills most of the picture, not all of it
    inv = np.linalg.inv(view.view_proj)
    points = sky.grid_points(nx, ny)
    cells = sky.grid_cells(nx, ny)
    rng = np.random.default_rng(3)
    for c in rng.choice(len(cells), 40, replace=False):
        corners = points[np.unique(cells[c])]
        want = all(_ray_hits_top(floor, inv, tuple(p)) for p in corners)
        assert covered[c] == want, c


def test_a_view_straight_down_culls_every_cell_and_a_level_one_none(ctx):
    down = Camera.placed(CameraConfig((0.0, 6.0, 0.01), (0.0, 0.3, 0.0), 40.0, follow=False))
    _, floor, view = _floor_and_view(ctx, down)
    assert sky.cells_under_floor(floor, view.view_proj).all()
    level = Camera.placed(CameraConfig((0.0, 2.0, 3.0), (0.0, 2.0, -3.0), 40.0, follow=False))
    _, floor, view = _floor_and_view(ctx, level)
    covered = sky.cells_under_floor(floor, view.view_proj).reshape(sky.GRID[1], sky.GRID[0])
    assert not covered[sky.GRID[1] // 2 :].any()  # the upper half is sky


def test_from_under_the_floor_nothing_is_culled(ctx):
    under = Camera.placed(CameraConfig((0.0, 0.1, 3.0), (0.0, 0.0, 0.0), 40.0, follow=False))
    _, floor, view = _floor_and_view(ctx, under)
    assert not sky.cells_under_floor(floor, view.view_proj).any()


@pytest.mark.parametrize("height", [4.34, 9.0])
def test_culling_leaves_the_picture_unchanged(ctx, monkeypatch, height):
    world = default_world(DEFAULT_SCENE)
    still = dataclasses.replace(world.camera.cfg, follow=False)
    world.camera = dataclasses.replace(world.camera, cfg=still, position=(-3.273, height, 1.884))
    fbo = offscreen_framebuffer(ctx, SIZE)
    pictures = []
    try:
        for cull in (True, False):
            if not cull:
                monkeypatch.setattr(
                    sky, "cells_under_floor", lambda f, vp: np.zeros(np.prod(sky.GRID), bool)
                )
            renderer = RenderSystem(ctx)
            try:
                renderer.update(world, fbo, (0, 0, *SIZE))
                pictures.append(read_pixels(fbo, (0, 0, *SIZE)).copy())
            finally:
                renderer.release()
    finally:
        free_target(ctx, fbo)
    assert np.array_equal(pictures[0], pictures[1])


def _picture(ctx, world) -> np.ndarray:
    fbo = offscreen_framebuffer(ctx, SIZE)
    renderer = RenderSystem(ctx)
    try:
        renderer.update(world, fbo, (0, 0, *SIZE))
        return read_pixels(fbo, (0, 0, *SIZE)).astype(np.int32)
    finally:
        renderer.release()
        free_target(ctx, fbo)


def test_a_background_edit_changes_the_backdrop_the_default_view_shows(ctx):
    """Key 4 (the background), then the next preset colour: in the default view, which
    looks down at the floor and sees the sky only as the haze beyond it, most backdrop
    pixels change, and the sky keeps its shape (its horizon still lighter than its
    zenith, channel by channel, as it was). The backdrop is found independently: the
    pixels a solid magenta background leaves magenta (nothing drawn over them)."""
    world = default_world(DEFAULT_SCENE)
    probe = default_world(DEFAULT_SCENE)
    probe.render = dataclasses.replace(world.render, sky=SkyMode.SOLID)
    probe.scene = dataclasses.replace(world.scene, background=(1.0, 0.0, 1.0))
    img = _picture(ctx, probe)
    backdrop = np.all(img == (255, 0, 255), axis=2)
    assert 0.05 < backdrop.mean() < 0.5  # a strip above the floor's far edge
    before = _picture(ctx, world)
    editor = Editor()
    editor.perform(world, "select_background")
    old = (world.scene.background, world.scene.horizon)
    outcome = editor.perform(world, "color_next")
    assert {c.path for c in outcome.changes} == {"scene.background", "scene.horizon"}
    after = _picture(ctx, world)
    changed = np.abs(after - before).max(axis=2) > 3
    assert changed[backdrop].mean() > 0.9, changed[backdrop].mean()
    for z0, h0, z1, h1 in zip(*old, world.scene.background, world.scene.horizon, strict=True):
        assert (h1 >= z1) == (h0 >= z0)


def test_the_horizon_follows_the_zenith_keeping_its_place_between_it_and_white():
    """The default sky's horizon is (0.80, 0.85, 0.90) under a (0.30, 0.48, 0.72) zenith:
    per channel 5/7, 37/52 and 9/14 of the way to white. A red zenith keeps those
    fractions; a horizon darker than its zenith keeps its ratio to it."""
    h = following_horizon((0.30, 0.48, 0.72), (0.85, 0.18, 0.12), (0.80, 0.85, 0.90))
    red, fractions = (0.85, 0.18, 0.12), (5 / 7, 37 / 52, 9 / 14)
    want = [z + k * (1 - z) for z, k in zip(red, fractions, strict=True)]
    assert h == pytest.approx(want, abs=1e-6)
    assert following_horizon((0.5, 0.5, 0.5), (0.2, 0.4, 0.8), (0.25, 0.5, 1.0)) == (
        pytest.approx((0.1, 0.4, 1.0), abs=1e-6)
    )
    same = following_horizon((0.3, 0.48, 0.72), (0.3, 0.48, 0.72), (0.8, 0.85, 0.9))
    assert same == pytest.approx((0.8, 0.85, 0.9), abs=1e-6)
