"""The upscale pass: the scene drawn at the render scale, brought up to the view's pixels in
one full-screen pass (shaders/upscale.frag, vertex stage screen.vert).

Filters (`Upscale` in the config): bilinear (one filtered tap a pixel), EASU (12 texel
fetches weighed by a kernel shaped along the local edge) and EASU with RCAS-style
sharpening; the shader's header says how. AUTO: bilinear on a CPU rasterizer, where
EASU's pass costs more than the pixels it saves, EASU on a GPU, where the pass is a small
part of the frame and its picture error is the lowest (bench/scale.md).
"""

from __future__ import annotations

import moderngl

from game.config.schema import Upscale
from game.systems.render.context import cpu_rasterizer
from game.systems.render.frame import Viewport, draw_screen
from game.systems.render.programs import Programs
from game.systems.render.resources import Resources

#: Each filter's shader variant.
_DEFINES = {
    Upscale.BILINEAR: {"UPSCALE": "UPSCALE_BILINEAR"},
    Upscale.EASU: {"UPSCALE": "UPSCALE_EASU", "SHARPEN": "0"},
    Upscale.EASU_SHARP: {"UPSCALE": "UPSCALE_EASU", "SHARPEN": "1"},
}


def resolve(asked: Upscale, software: bool) -> Upscale:
    """The filter a setting means on a context: AUTO resolved (module docstring)."""
    if asked is Upscale.AUTO:
        return Upscale.BILINEAR if software else Upscale.EASU
    return asked


class Upscaler:
    """Draws a source texture over a viewport of the bound framebuffer with a filter."""

    def __init__(self, res: Resources, programs: Programs) -> None:
        self._res = res
        self._programs = programs
        self.software = cpu_rasterizer(res.ctx)

    def draw(
        self,
        source: moderngl.Texture,
        dest: moderngl.Framebuffer,
        viewport: Viewport,
        asked: Upscale,
    ) -> Upscale:
        """Upscale `source` into `dest` within `viewport` (depth test and blending off);
        returns the filter used."""
        method = resolve(asked, self.software)
        prog = self._programs.get("upscale", _DEFINES[method], vertex="screen")
        ctx = self._res.ctx
        dest.use()
        ctx.viewport = viewport
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        step = (source.width / max(viewport[2], 1), source.height / max(viewport[3], 1))
        uniforms = {
            "u_source_size": (float(source.width), float(source.height)),
            "u_step": (min(step[0], 1.0), min(step[1], 1.0)),
        }
        draw_screen(self._res, prog, source, uniforms)
        return method
