"""The world's camera and the scene's camera table: the camera holds the table itself (its
parameters' one truth) and a pose placed by it, saved back by field name, so a key added to
the table cannot be dropped."""

from __future__ import annotations

from dataclasses import replace

from game.config.schema import CameraConfig
from game.world.build import world_to_config
from game.world.components import Camera
from game.world.world import World


def test_the_camera_holds_every_key_of_its_table() -> None:
    table = CameraConfig((1.0, 2.0, 3.0), (0.5, 1.0, -0.5), 60.0, follow=True)
    camera = Camera.placed(table)
    assert camera.cfg is table
    assert (camera.position, camera.target) == (table.position, table.target)


def test_a_still_camera_saves_every_key_as_it_is_now(world: World) -> None:
    world.camera = Camera.placed(replace(world.config.camera, follow=False))
    world.camera.position, world.camera.target = (2.0, 3.0, 4.0), (0.25, 0.5, 0.0)
    world.camera.cfg = replace(world.camera.cfg, fov_y=70.0)
    saved = world_to_config(world).camera
    assert saved == CameraConfig((2.0, 3.0, 4.0), (0.25, 0.5, 0.0), 70.0, follow=False)
