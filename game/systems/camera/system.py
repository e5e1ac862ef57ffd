"""CameraSystem: runs the camera rig (`game.world.rig`) once a frame.

The app calls it after physics with the frame's wall time and the 3D viewport's aspect;
`swingball render` calls it once per picture frame. It reads and writes only world data.
"""

from __future__ import annotations

from game.world import rig
from game.world.world import World


class CameraSystem:
    """Follow and view glides."""

    def update(self, world: World, dt: float, aspect: float) -> None:
        rig.update(world, dt, aspect)
