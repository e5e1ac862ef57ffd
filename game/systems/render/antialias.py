"""Antialiasing of the finished frame, shared by this renderer and the benchmark baseline.

Methods (`Antialias` in the config):
- GPAA, geometric post-process AA: the edges the picture shows (edges.py) are drawn as lines
  over the frame (and one pixel to either side), each blending the pixels it cuts with
  their neighbour across the edge by the exact area the edge cuts off (shaders/gpaa.*).
  Its cost follows the edge pixels, not the frame's: on a CPU rasterizer, where a
  full-screen pass costs as much as the floor, it is the only method that stays cheap.
  It smooths geometric edges only (not textures,
  highlights or objects thinner than a pixel).
- FXAA: a full-screen pass over the frame (shaders/fxaa.frag): any luma edge, no geometry.
- MSAA 2x/4x/8x: the scene is drawn into a multisampled target and resolved; exact coverage
  for every edge, thin ones included; cheap on a GPU, about 2.5x the frame on llvmpipe.
- AUTO: GPAA on a software rasterizer, MSAA 4x on a GPU.

`begin` gives the framebuffer and viewport the scene is drawn into, `end` finishes the frame
into the destination (`dest` bound with its viewport afterwards; depth test, culling and
blending off).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import moderngl
import numpy as np

from game.config.schema import Antialias
from game.systems.render.camera import gl_bytes
from game.systems.render.context import cpu_rasterizer
from game.systems.render.edges import EdgeBatch
from game.systems.render.frame import OffscreenTarget, Viewport, bind, draw_screen
from game.systems.render.meshes import GpuMesh
from game.systems.render.programs import Programs, set_uniform
from game.systems.render.resources import Resources, StreamBuffer
from game.systems.render.scene import Part, View

#: Samples of each MSAA method.
SAMPLES = {Antialias.MSAA2: 2, Antialias.MSAA4: 4, Antialias.MSAA8: 8}
#: GPAA lines move toward the eye by this fraction of their distance for the depth test.
EDGE_BIAS = 0.015


@dataclass(frozen=True)
class EdgeSource:
    """A mesh drawn this frame at `model` (GPAA finds its edges)."""

    mesh: GpuMesh
    model: np.ndarray


def edge_sources(parts: Sequence[Part[Any]]) -> list[EdgeSource]:
    """Each drawn (mesh, item) once (the floor's top and sides are two parts)."""
    unique = {(id(part.mesh), id(part.item)): part for part in parts}
    return [EdgeSource(part.mesh, part.item.model) for part in unique.values()]


class Antialiasing:
    """Runs the frame's antialiasing method; its targets go with the registry `res`."""

    def __init__(self, res: Resources, programs: Programs) -> None:
        self._res = res
        self._programs = programs
        ctx = res.ctx
        self.software = cpu_rasterizer(ctx)
        self.max_samples = int(ctx.max_samples)
        self._screen = programs.get("screen")
        self._fxaa = programs.get("fxaa", vertex="screen")
        self._gpaa = programs.get("gpaa")
        self._lines = StreamBuffer(res, ("3f 3f", "in_position", "in_other"), 1 << 16)
        #: The last frame's meshes laid out for GPAA's edge search (kept while they stay).
        self._edges: EdgeBatch | None = None
        #: The frame's offscreen target (MSAA, FXAA) or the copy GPAA samples.
        self._target = OffscreenTarget(res)
        #: Where an MSAA frame is resolved to when it cannot be blitted into place.
        self._resolve = OffscreenTarget(res, moderngl.NEAREST)
        #: Why the last frame used another method than asked ("" when none).
        self.note = ""

    def method(self, asked: Antialias) -> Antialias:
        """The method a setting means on this context: AUTO resolved, MSAA held to the
        context's sample count."""
        self.note = ""
        if asked is Antialias.AUTO:
            return Antialias.GPAA if self.software or self.max_samples < 4 else Antialias.MSAA4
        samples = SAMPLES.get(asked)
        if samples is not None and samples > self.max_samples:
            usable = [m for m, n in SAMPLES.items() if n <= self.max_samples]
            fallback = usable[-1] if usable else Antialias.GPAA
            self.note = (
                f"antialias {asked.value}: this GL context has at most {self.max_samples} "
                f"samples (GL_MAX_SAMPLES); using {fallback.value}"
            )
            return fallback
        return asked

    def begin(
        self, method: Antialias, dest: moderngl.Framebuffer, viewport: Viewport
    ) -> tuple[moderngl.Framebuffer, Viewport]:
        """Where the scene is drawn: `dest` itself (off, GPAA) or an offscreen target of the
        viewport's size (MSAA, FXAA), with the viewport to draw it in."""
        vx, vy, vw, vh = viewport
        if method in SAMPLES or method is Antialias.FXAA:
            return self._target.ensure((vw, vh), samples=SAMPLES.get(method, 0)), (0, 0, vw, vh)
        if method is not Antialias.GPAA:
            self._target.release()
        return dest, viewport

    def edges(self, method: Antialias, sources: Sequence[EdgeSource], view: View) -> np.ndarray:
        """The (N, 2, 3) world-space edges GPAA draws over the frame (none for the other
        methods): a CPU search, kept apart from `end` so the frame's profile times it as
        CPU work and not as the antialiasing pass."""
        if method is not Antialias.GPAA:
            return np.zeros((0, 2, 3))
        groups: dict[int, tuple[GpuMesh, list[np.ndarray]]] = {}
        for src in sources:
            groups.setdefault(id(src.mesh), (src.mesh, []))[1].append(src.model)
        tables = [mesh.edges for mesh, _ in groups.values()]
        counts = [len(models) for _, models in groups.values()]
        closed = [mesh.closed for mesh, _ in groups.values()]
        if self._edges is None or not self._edges.fits(tables, counts, closed):
            self._edges = EdgeBatch.of(tables, counts, closed)
        models = [model for _, ms in groups.values() for model in ms]
        return self._edges.visible(np.asarray(models).reshape(-1, 4, 4), view.eye)

    def end(
        self,
        method: Antialias,
        dest: moderngl.Framebuffer,
        viewport: Viewport,
        edges: np.ndarray,
        view: View,
    ) -> int:
        """Finish the frame into `dest` within `viewport` (`edges`: what `edges` found for
        GPAA); returns the draws it made."""
        ctx = self._res.ctx
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        if method in SAMPLES:
            return self._resolve_msaa(dest, viewport)
        if method is Antialias.FXAA:
            color = self._target.color
            assert color is not None
            bind(ctx, dest, viewport)
            texel = (1.0 / viewport[2], 1.0 / viewport[3])
            draw_screen(self._res, self._fxaa, color, {"u_texel": texel})
            return 1
        return self._draw_edges(dest, viewport, edges, view) if method is Antialias.GPAA else 0

    # ------------------------------------------------------------------------------------
    def _resolve_msaa(self, dest: moderngl.Framebuffer, viewport: Viewport) -> int:
        """Resolve the multisampled frame into `dest`: a blit when the viewport starts at
        the origin (the blit copies from (0, 0)), else through a texture and a quad."""
        ctx = self._res.ctx
        fbo = self._target.fbo
        assert fbo is not None
        vx, vy, vw, vh = viewport
        if vx == 0 and vy == 0:
            self._resolve.release()
            ctx.copy_framebuffer(dest, fbo)
            bind(ctx, dest, viewport)
            return 1
        ctx.copy_framebuffer(self._resolve.ensure((vw, vh), depth=False), fbo)
        resolved = self._resolve.color
        assert resolved is not None
        bind(ctx, dest, viewport)
        draw_screen(self._res, self._screen, resolved, {"u_channel": -1})
        return 2

    def _draw_edges(
        self, dest: moderngl.Framebuffer, viewport: Viewport, lines: np.ndarray, view: View
    ) -> int:
        """GPAA: copy the frame, then draw the visible edges over it sampling the copy."""
        ctx = self._res.ctx
        if not len(lines):
            bind(ctx, dest, viewport)
            return 0
        vx, vy, vw, vh = viewport
        ctx.copy_framebuffer(self._target.ensure((vx + vw, vy + vh), depth=False), dest)
        data = np.empty((len(lines), 2, 6), dtype="f4")
        data[:, 0, :3] = data[:, 1, 3:] = lines[:, 0]
        data[:, 0, 3:] = data[:, 1, :3] = lines[:, 1]
        self._lines.write(data.tobytes())
        color = self._target.color
        assert color is not None
        prog = self._gpaa
        bind(ctx, dest, viewport)
        color.use(0)
        set_uniform(prog, "u_frame", 0)
        set_uniform(prog, "u_view_proj", gl_bytes(view.view_proj))
        set_uniform(prog, "u_eye", tuple(float(v) for v in view.eye))
        set_uniform(prog, "u_viewport", tuple(float(v) for v in viewport))
        set_uniform(prog, "u_bias", EDGE_BIAS)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<="
        self._lines.vao(prog).render(moderngl.LINES, vertices=2 * len(lines), instances=3)
        ctx.depth_func = "<"
        ctx.disable(moderngl.DEPTH_TEST)
        return 1
