"""The camera system: moves the world's camera each frame (follow, view glides)."""

from game.systems.camera.system import CameraSystem

__all__ = ["CameraSystem"]
