"""Offscreen frames: reading pixels back, and the reduced-scale target that is upscaled."""

from __future__ import annotations

import moderngl
import numpy as np

from game.systems.render.programs import Programs, set_uniform
from game.systems.render.resources import Resources

Viewport = tuple[int, int, int, int]


def read_pixels(
    fbo: moderngl.Framebuffer, viewport: Viewport | None = None, components: int = 3
) -> np.ndarray:
    """The framebuffer's pixels as an (H, W, components) uint8 array, row 0 at the top."""
    vp = viewport or (0, 0, *fbo.size)
    raw = fbo.read(viewport=vp, components=components, alignment=1)
    img = np.frombuffer(raw, dtype=np.uint8).reshape(vp[3], vp[2], components)
    return np.ascontiguousarray(img[::-1])


def read_depth(fbo: moderngl.Framebuffer, viewport: Viewport | None = None) -> np.ndarray:
    """The depth buffer as an (H, W) float64 array of window depths in 0..1, row 0 at the
    top (to unproject pixels into world points, as the shadow checks do)."""
    vp = viewport or (0, 0, *fbo.size)
    raw = fbo.read(viewport=vp, components=1, attachment=-1, dtype="f4")
    return np.frombuffer(raw, dtype="f4").reshape(vp[3], vp[2])[::-1].astype(np.float64)


class ScreenQuad:
    """A unit quad drawn through shaders/screen.* into a rectangle of the bound viewport."""

    def __init__(self, res: Resources, programs: Programs) -> None:
        self.prog = programs.get("screen")
        self._vbo = res.buffer(np.array([0, 0, 1, 0, 0, 1, 1, 1], dtype="f4").tobytes())
        self.vao = res.vertex_array(self.prog, [(self._vbo, "2f", "in_position")])

    def draw(
        self,
        texture: moderngl.Texture,
        rect: tuple[float, float, float, float] = (-1.0, -1.0, 2.0, 2.0),
        channel: int = -1,
        value_range: tuple[float, float] = (0.0, 1.0),
        uv_rect: tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0),
    ) -> None:
        texture.use(0)
        set_uniform(self.prog, "u_image", 0)
        set_uniform(self.prog, "u_rect", rect)
        set_uniform(self.prog, "u_uv_rect", uv_rect)
        set_uniform(self.prog, "u_channel", channel)
        set_uniform(self.prog, "u_range", value_range)
        self.vao.render(moderngl.TRIANGLE_STRIP)


class ScaledTarget:
    """A colour texture + depth framebuffer at a fraction of the output size (render scale)."""

    def __init__(self, res: Resources) -> None:
        self._res = res
        self.size = (0, 0)
        self.color: moderngl.Texture | None = None
        self.depth: moderngl.Renderbuffer | None = None
        self.fbo: moderngl.Framebuffer | None = None

    def ensure(self, size: tuple[int, int]) -> moderngl.Framebuffer:
        if size != self.size or self.fbo is None:
            self.release()
            self.size = size
            self.color = self._res.texture(size, 4)
            self.color.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self.color.repeat_x = self.color.repeat_y = False
            self.depth = self._res.depth_renderbuffer(size)
            self.fbo = self._res.framebuffer([self.color], self.depth)
        return self.fbo

    def release(self) -> None:
        for obj in (self.fbo, self.color, self.depth):
            self._res.release(obj)
        self.fbo = self.color = self.depth = None
        self.size = (0, 0)
