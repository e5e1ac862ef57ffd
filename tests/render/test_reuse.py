"""What the shadow passes keep between frames: a frame whose casters, lights and settings are
those of the last one draws no shadow texture, one where a light turned redraws only that
light's, and every frame is byte for byte the picture a fresh renderer draws of the same
world, whatever changed (casters, a light's direction or colour, the light count, the
camera)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from helpers_render import (
    ball_entity,
    board_entity,
    floor_entity,
    free_target,
    make_world,
    material,
    oblique_camera,
    pendulum_entity,
)

from game.bench.floor_paths import FloorPathRenderer, FloorShadows
from game.config.schema import MAX_LIGHTS, CameraConfig
from game.systems.render import read_limits, read_pixels
from game.systems.render.context import offscreen_framebuffer
from game.world.components import Camera, DirectionalLight
from game.world.world import World

SIZE = (160, 120)


def _world(lights: int) -> World:
    entities = [
        floor_entity(1, size=(5.0, 4.0), mat=material(ks=0.0)),
        board_entity(2, center=(-0.6, 0.8), board=(1.0, 0.06, 0.6), tilt=0.1),
        pendulum_entity(3, mount=(0.9, 2.0), rod_length=1.0, angle=0.1),
        ball_entity(4, pos=(-0.5, 1.2), radius=0.12),
    ]
    sky = [
        DirectionalLight(
            (0.7 * np.cos(2.4 * k), -1.0, 0.7 * np.sin(2.4 * k)), 0.9 / lights, (1.0, 0.9, 0.8)
        )
        for k in range(lights)
    ]
    return make_world(entities, sky, oblique_camera(), shading="phong", pcf=4)


def _fresh(ctx, world: World, fbo, **kw: object) -> np.ndarray:
    rs = FloorPathRenderer(ctx, **kw)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        return np.array(read_pixels(fbo, (0, 0, *SIZE)))
    finally:
        rs.release()


def _move_ball(world: World) -> None:
    for e in world.entities:
        if e.ball is not None:
            e.transform.pose.x += 0.05
            e.transform.previous.x += 0.05


def _turn_light(world: World, index: int) -> None:
    light = world.lights[index]
    world.lights[index] = replace(
        light, direction=(light.direction[0] + 0.1, light.direction[1], light.direction[2])
    )


def _tint_light(world: World, index: int) -> None:
    world.lights[index] = replace(world.lights[index], color=(0.4, 0.8, 1.0))


def _drop_light(world: World, index: int) -> None:
    world.lights.pop(index)


def _move_camera(world: World) -> None:
    cam = world.camera
    world.camera = Camera.placed(
        CameraConfig((cam.position[0] + 0.3, *cam.position[1:]), cam.target, cam.cfg.fov_y)
    )


@pytest.mark.parametrize(
    "floor,lights,units",
    [
        (FloorShadows.AUTO, 3, None),
        (FloorShadows.MASKS, 5, None),
        # 16 lights on 16 texture units: the maps go two to a texture.
        (FloorShadows.AUTO, MAX_LIGHTS, 16),
    ],
)
def test_shadow_textures_are_kept_while_their_inputs_stay_and_pictures_stay_exact(
    ctx, floor, lights, units
):
    world = _world(lights)
    limits = None if units is None else replace(read_limits(ctx), texture_units=units)
    kw: dict[str, object] = {"floor_shadows": floor, "limits": limits}
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = FloorPathRenderer(ctx, **kw)
    depth_textures = -(-lights // (1 if units is None else 2))
    floor_textures = 1 if floor is FloorShadows.AUTO else -(-lights // 4)
    # (what changes, shadow textures that must be drawn: None = any number > 0)
    steps = [
        (lambda w: None, None),  # the first frame draws everything
        (lambda w: None, 0),  # nothing changed
        (_move_ball, depth_textures + floor_textures),  # a caster moved: all of them
        (lambda w: _turn_light(w, 1), 2),  # one depth texture and light 1's floor texture
        (lambda w: _tint_light(w, 0), 1 if floor is FloorShadows.AUTO else 0),  # the light map
        (_move_camera, 0),  # shadows do not depend on the camera
        (lambda w: _drop_light(w, lights - 1), None),
    ]
    try:
        for k, (change, expected) in enumerate(steps):
            change(world)
            uploads = rs.scene.lights.uploads
            stats = rs.update(world, fbo, (0, 0, *SIZE))
            image = np.array(read_pixels(fbo, (0, 0, *SIZE)))
            if expected is None:
                assert stats.shadow_redraws > 0, k
            else:
                assert stats.shadow_redraws == expected, (k, stats.shadow_redraws)
            if k in (1, 5):  # neither the lights nor their maps changed: no upload
                assert rs.scene.lights.uploads == uploads
            assert np.array_equal(image, _fresh(ctx, world, fbo, **kw)), f"step {k}"
        assert (image != image[0, 0]).any()  # a real picture
    finally:
        rs.release()
        free_target(ctx, fbo)
