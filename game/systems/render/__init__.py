"""The moderngl renderer: per-light shadow maps, Phong lighting, three shading modes.

Never imports physics; reads the plain-data world. See system.py for the frame's passes.
"""

from game.systems.render.context import RenderError, create_headless
from game.systems.render.frame import read_depth, read_pixels
from game.systems.render.system import FrameStats, RenderSystem

__all__ = [
    "FrameStats",
    "RenderError",
    "RenderSystem",
    "create_headless",
    "read_depth",
    "read_pixels",
]
