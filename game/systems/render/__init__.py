"""The moderngl renderer: per-light shadow maps, Phong lighting, three shading modes.

Never imports physics; reads the plain-data world. See system.py for the frame's passes,
scene.py for what it shares with the benchmark baseline (game/bench/baseline/).
"""

from game.systems.render.context import RenderError, create_headless
from game.systems.render.frame import read_pixels, read_rgba, to_image, to_rgba
from game.systems.render.limits import GlLimits, read_limits
from game.systems.render.modes import ShadowPath
from game.systems.render.system import FrameStats, RenderSystem

__all__ = [
    "FrameStats",
    "GlLimits",
    "RenderError",
    "RenderSystem",
    "ShadowPath",
    "create_headless",
    "read_limits",
    "read_pixels",
    "read_rgba",
    "to_image",
    "to_rgba",
]
