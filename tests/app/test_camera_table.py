"""The world's camera and the scene's camera table: every key of the table is the camera's,
built from it and saved back by field name, so a key added to the table cannot be dropped."""

from __future__ import annotations

from dataclasses import fields, replace

from game.config.schema import CameraConfig
from game.world.build import camera_of, world_to_config
from game.world.components import Camera
from game.world.world import World


def test_the_camera_holds_every_key_of_its_table() -> None:
    assert {f.name for f in fields(CameraConfig)} <= {f.name for f in fields(Camera)}
    table = CameraConfig((1.0, 2.0, 3.0), (0.5, 1.0, -0.5), 60.0, follow=True)
    camera = camera_of(table)
    assert all(getattr(camera, f.name) == getattr(table, f.name) for f in fields(table))


def test_a_still_camera_saves_every_key_as_it_is_now(world: World) -> None:
    world.camera = camera_of(replace(world.config.camera, follow=False))
    world.camera.position, world.camera.target = (2.0, 3.0, 4.0), (0.25, 0.5, 0.0)
    world.camera.fov_y = 70.0
    saved = world_to_config(world).camera
    assert saved == CameraConfig((2.0, 3.0, 4.0), (0.25, 0.5, 0.0), 70.0, follow=False)
