"""CameraSystem: runs the camera rig (`game.world.rig`) once a frame.

The app calls it after physics with the frame's wall time and the 3D viewport's aspect;
`swingball render` calls it once per picture frame. It reads and writes only world data.
"""

from __future__ import annotations

import time

from game.world import rig
from game.world.world import World


class CameraSystem:
    """Follow and view glides; `last_us` is what the last update took (microseconds)."""

    def __init__(self) -> None:
        self.last_us = 0.0

    def update(self, world: World, dt: float, aspect: float) -> None:
        start = time.perf_counter()
        rig.update(world, dt, aspect)
        self.last_us = (time.perf_counter() - start) * 1e6
