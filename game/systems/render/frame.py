"""Offscreen frames: reading pixels back, the targets drawn into offscreen (the
reduced-scale scene that is upscaled, the antialiasing passes' frames), and the upscale pass.

The upscale pass brings the scene drawn at the render scale up to the view's pixels in
one full-screen pass (shaders/upscale.frag, vertex stage screen.vert). Filters (`Upscale`
in the config): bilinear (one filtered tap a pixel), EASU (12 texel fetches weighed by a
kernel shaped along the local edge) and EASU with RCAS-style sharpening; the shader's
header says how. AUTO: bilinear on a CPU rasterizer, where EASU's pass costs more than the
pixels it saves, EASU on a GPU, where the pass is a small part of the frame and its
picture error is the lowest (bench/scale.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import moderngl
import numpy as np

from game.config.schema import Upscale
from game.systems.render.context import cpu_rasterizer
from game.systems.render.programs import Programs, set_uniform
from game.systems.render.resources import Resources

if TYPE_CHECKING:
    from PIL import Image

Viewport = tuple[int, int, int, int]


def read_rgba(fbo: moderngl.Framebuffer, viewport: Viewport | None = None) -> np.ndarray:
    """The framebuffer's pixels as an (H, W, 4) uint8 array, row 0 at the top.

    A read-only view of what GL returns (rows bottom-up), flipped by its strides: RGBA with
    unsigned bytes is the format a read copies without converting (llvmpipe at 1280x720:
    0.26 ms, against 0.79 ms for RGB and 0.2 ms more for the copy that flipped it)."""
    vp = viewport or (0, 0, *fbo.size)
    raw = fbo.read(viewport=vp, components=4, alignment=1)
    return np.frombuffer(raw, dtype=np.uint8).reshape(vp[3], vp[2], 4)[::-1]


def read_pixels(fbo: moderngl.Framebuffer, viewport: Viewport | None = None) -> np.ndarray:
    """The framebuffer's pixels as an (H, W, 3) uint8 array, row 0 at the top: a read-only
    view of `read_rgba` (no copy; `to_image` and `to_rgba` write it out fast)."""
    return read_rgba(fbo, viewport)[..., :3]


def _rgba_rows(pixels: np.ndarray) -> np.ndarray | None:
    """The RGBA read-back under a `read_pixels`/`read_rgba` view, rows bottom-up as GL wrote
    them (C-contiguous), or None when `pixels` is not such a view."""
    h, w = pixels.shape[:2]
    if pixels.ndim != 3 or pixels.dtype != np.uint8 or pixels.shape[2] not in (3, 4):
        return None
    if h == 0 or w == 0 or pixels.strides != (-4 * w, 4, 1):
        return None
    rows = np.lib.stride_tricks.as_strided(pixels[::-1], (h, w, 4), (4 * w, 4, 1))
    base = pixels.base
    while isinstance(base, np.ndarray):
        base = base.base
    # Only a view over a buffer of exactly h*w*4 bytes from this address can be widened back.
    if base is None or memoryview(base).nbytes != h * w * 4:
        return None
    if rows.__array_interface__["data"][0] != np.frombuffer(base, np.uint8).ctypes.data:
        return None
    return rows


def to_image(pixels: np.ndarray) -> Image.Image:
    """An RGB PIL image of (H, W, 3) pixels. For a read-back view, PIL unpacks the RGBA rows
    and flips them in one pass (Image.fromarray would first copy the strided view)."""
    from PIL import Image

    rows = _rgba_rows(pixels)
    if rows is None or pixels.shape[2] != 3:
        return Image.fromarray(np.ascontiguousarray(pixels))
    h, w = pixels.shape[:2]
    return Image.frombytes("RGB", (w, h), rows, "raw", "RGBX", 0, -1)


def to_rgba(pixels: np.ndarray) -> np.ndarray:
    """Contiguous (H, W, 4) RGBA of (H, W, 3|4) pixels, alpha 255 where it had none: for a
    read-back view one row-by-row copy of what GL returned (an encoder's input)."""
    rows = _rgba_rows(pixels)
    if rows is not None:
        return np.ascontiguousarray(rows[::-1])
    if pixels.shape[2] == 4:
        return np.ascontiguousarray(pixels)
    return np.dstack([pixels, np.full(pixels.shape[:2], 255, dtype=np.uint8)])


def bind(ctx: moderngl.Context, fbo: moderngl.Framebuffer, viewport: Viewport) -> None:
    """Draw into `fbo` within `viewport`, depth test and blending off (the screen passes)."""
    fbo.use()
    ctx.viewport = viewport
    ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)


def cull_faces(ctx: moderngl.Context, faces: str | None) -> None:
    """Cull `faces` ("back" or "front": a closed mesh's faces of one orientation cover its
    whole picture), or none (None: an open mesh shows both)."""
    if faces is None:
        ctx.disable(moderngl.CULL_FACE)
    else:
        ctx.enable(moderngl.CULL_FACE)
        ctx.cull_face = faces


def draw_screen(
    res: Resources,
    prog: moderngl.Program,
    texture: moderngl.Texture,
    uniforms: Mapping[str, object],
    sampler: str = "u_image",
) -> None:
    """Draw `texture` (unit 0, the uniform `sampler`) through `prog`, a program on
    shaders/screen.vert, over the whole bound viewport and texture, or the rectangles
    (`u_rect`, `u_uv_rect`) `uniforms` give with the program's own uniforms."""
    texture.use(0)
    whole = {sampler: 0, "u_rect": (-1.0, -1.0, 2.0, 2.0), "u_uv_rect": (0.0, 0.0, 1.0, 1.0)}
    for name, value in {**whole, **uniforms}.items():
        set_uniform(prog, name, value)
    res.unit_quad(prog).render(moderngl.TRIANGLE_STRIP, vertices=4)


class OffscreenTarget:
    """A framebuffer drawn into offscreen: a colour texture (sampled with `filtering`) or,
    multisampled, a colour renderbuffer, and a depth renderbuffer where asked; made anew
    only when asked for another size, depth or sample count (`ensure`)."""

    def __init__(self, res: Resources, filtering: int = moderngl.LINEAR) -> None:
        self._res = res
        self._filtering = filtering
        self._key: tuple[object, ...] = ()
        self._objects: tuple[object, ...] = ()
        self.fbo: moderngl.Framebuffer | None = None
        #: The colour texture (None while multisampled or released).
        self.color: moderngl.Texture | None = None

    def ensure(
        self, size: tuple[int, int], depth: bool = True, samples: int = 0
    ) -> moderngl.Framebuffer:
        if self.fbo is None or self._key != (size, depth, samples):
            self.release()
            res = self._res
            color = (
                res.track(res.ctx.renderbuffer(size, 4, samples=samples))
                if samples
                else res.target_texture(size, self._filtering)
            )
            depth_buffer = res.depth_renderbuffer(size, samples=samples) if depth else None
            self.fbo = res.framebuffer([color], depth_buffer)
            self.color = color if isinstance(color, moderngl.Texture) else None
            self._objects, self._key = (self.fbo, color, depth_buffer), (size, depth, samples)
        return self.fbo

    def release(self) -> None:
        self._res.release(*self._objects)
        self.fbo = self.color = None
        self._objects, self._key = (), ()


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
        bind(self._res.ctx, dest, viewport)
        step = (source.width / max(viewport[2], 1), source.height / max(viewport[3], 1))
        uniforms = {
            "u_source_size": (float(source.width), float(source.height)),
            "u_step": (min(step[0], 1.0), min(step[1], 1.0)),
        }
        draw_screen(self._res, prog, source, uniforms)
        return method
