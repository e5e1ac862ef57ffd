"""The original design's renderer, re-implemented faithfully as the benchmark's baseline.

Per light: an RGBA8 colour target holding depth packed into four 8-bit digits (plus a depth
renderbuffer for the z-test), rendered from every object at full detail, no face culling,
with an orthographic projection fitted to the whole scene's bounds. The main pass tests
every fragment against every map with a hand-written bilinear 2x2 PCF (16 texel fetches
a light, light-space position per fragment; shaders/baseline/). Everything else is the
same code as this renderer's (scene.SceneDrawer: meshes, level of detail, the draw loop,
the lighting shader; the output pipeline: tone map and encode, sky.Sky, antialias.
Antialiasing), so the comparison measures the shadow method alone. It draws the scene
only: no render scale, gizmos or debug views.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import moderngl
import numpy as np

from game.config.schema import MAX_LIGHTS, ShadingMode, ToneMap
from game.systems.render.antialias import Antialiasing, edge_sources
from game.systems.render.camera import NDC_TO_UNIT, gl_bytes, look_at, transform_points
from game.systems.render.colour import linear_light
from game.systems.render.context import check_capabilities
from game.systems.render.frame import Viewport
from game.systems.render.items import DrawItem
from game.systems.render.limits import SHADOW_UNIT, GlLimits
from game.systems.render.modes import ShadowPath, mode_define
from game.systems.render.programs import for_each, set_uniform
from game.systems.render.resources import TargetSet
from game.systems.render.scene import SceneDrawer, View, object_parts
from game.systems.render.shadows import light_direction
from game.systems.render.sky import Sky
from game.systems.render.system import FrameStats
from game.world.components import DirectionalLight
from game.world.world import World

#: The baseline's shaders, in shaders/baseline/ (the vertex stage is this renderer's).
SCENE_SHADER = "baseline/original_scene"
DEPTH_SHADER = "baseline/original_depth"


@dataclass
class PackedMap:
    """One light's packed-depth map: colour target, depth renderbuffer, world -> map."""

    color: moderngl.Texture
    depth: moderngl.Renderbuffer
    fbo: moderngl.Framebuffer
    matrix: np.ndarray


@dataclass(frozen=True)
class OriginalKey:
    """Everything that changes the baseline's main-pass shader source."""

    lights: int
    shading: ShadingMode
    shadows: bool
    no_specular: bool
    tone_map: ToneMap


def ortho(
    left: float, right: float, bottom: float, top: float, near: float, far: float
) -> np.ndarray:
    """OpenGL orthographic projection: view-space box -> NDC cube (the original's, one
    light at a time; the product fits all lights at once with camera.orthos)."""
    m = np.eye(4)
    m[0, 0] = 2 / (right - left)
    m[1, 1] = 2 / (top - bottom)
    m[2, 2] = -2 / (far - near)
    m[0, 3] = -(right + left) / (right - left)
    m[1, 3] = -(top + bottom) / (top - bottom)
    m[2, 3] = -(far + near) / (far - near)
    return m


def original_defines(key: OriginalKey) -> dict[str, str]:
    return {
        "NUM_LIGHTS": str(key.lights),
        mode_define("SHADING", ShadingMode(key.shading)): "1",
        # scene.vert computes no light-space positions: the baseline does, per fragment.
        "SHADOW_PATH": mode_define("SHADOW_PATH", ShadowPath.NONE),
        "PACKED_SHADOWS": "1" if key.shadows and key.lights > 0 else "0",
        "NO_SPECULAR": "1" if key.no_specular else "0",
        "FOR_EACH_LIGHT(X)": for_each(key.lights),
        "TONE_MAP": mode_define("TONE_MAP", ToneMap(key.tone_map)),
    }


def max_lights(limits: GlLimits) -> int:
    """Most lights the baseline can shadow: its shader samples the albedo and every map."""
    return max(0, min(MAX_LIGHTS, limits.texture_units - 1))


class OriginalRenderer:
    """The original's shadow method on this renderer's scene drawing; `release()` frees
    every GL object it made."""

    def __init__(self, ctx: moderngl.Context, limits: GlLimits | None = None) -> None:
        self.limits = check_capabilities(ctx, limits=limits)
        self.ctx = ctx
        self.scene = SceneDrawer(ctx)
        self._packed = TargetSet(self.scene.res, self._new_map)
        self.sky = Sky(self.scene.res, self.scene.programs)
        self.antialias = Antialiasing(self.scene.res, self.scene.programs)
        self._programs: dict[OriginalKey, moderngl.Program] = {}

    @property
    def maps(self) -> list[PackedMap]:
        return self._packed.items

    def update(self, world: World, target: moderngl.Framebuffer, viewport: Viewport) -> FrameStats:
        """Draw one frame of `world` into `target` within `viewport` (x, y, w, h)."""
        start = time.perf_counter()
        ctx = self.ctx
        rs = world.render
        vx, vy, vw, vh = (int(v) for v in viewport)
        vp = (vx, vy, max(vw, 1), max(vh, 1))
        items, _ = self.scene.items(world)
        lights = [linear_light(lt) for lt in world.lights[: max_lights(self.limits)]]
        shadows = bool(rs.shadows and lights)
        if shadows:
            self._shadow_pass(items, lights, rs.shadow_map_size)
        method = self.antialias.method(rs.antialias)
        draw_to, svp = self.antialias.begin(method, target, vp)
        draw_to.use()
        ctx.viewport = svp
        draw_to.clear(*world.scene.background, 1.0, depth=1.0, viewport=svp)
        view = self.scene.view(world.camera, svp)
        parts = []
        for item, mesh in zip(items, self.scene.lod_meshes(items, view), strict=True):
            key = OriginalKey(
                len(lights), rs.shading, shadows, item.material.ks <= 0.0, rs.tone_map
            )
            parts.extend(object_parts(item, mesh, key))
        if shadows:
            for i, m in enumerate(self.maps):
                m.color.use(SHADOW_UNIT + i)
        self.scene.lights.write(lights)

        def prepare(prog: moderngl.Program, key: OriginalKey) -> None:
            self._frame_uniforms(prog, key, view, world)

        draws, tris = self.scene.draw(parts, self._program, prepare)
        draws += self.sky.draw(world, view, items, lights)
        edges = self.antialias.edges(method, edge_sources(parts), view)
        draws += self.antialias.end(method, target, vp, edges, view)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        self.scene.end_frame()
        maps = len(self.maps) if shadows else 0
        ms = (time.perf_counter() - start) * 1000.0
        return FrameStats(ms, draws, tris, len(lights), maps, 1.0, (vp[2], vp[3]))

    def problems(self) -> list[str]:
        return self.scene.problems()

    def gl_object_count(self) -> int:
        return self.scene.res.count()

    def release(self) -> None:
        self.scene.release()
        self._programs.clear()

    # ------------------------------------------------------------------------------------
    def _new_map(self, size: int) -> tuple[PackedMap, tuple[object, ...]]:
        res = self.scene.res
        color = res.texture((size, size), 4)
        color.filter = (moderngl.NEAREST, moderngl.NEAREST)
        color.repeat_x = color.repeat_y = False
        depth = res.depth_renderbuffer((size, size))
        fbo = res.framebuffer([color], depth)
        return PackedMap(color, depth, fbo, np.eye(4)), (fbo, color, depth)

    def _program(self, key: OriginalKey) -> moderngl.Program:
        prog = self._programs.get(key)
        if prog is None:
            prog = self._programs[key] = self.scene.programs.get(
                SCENE_SHADER, original_defines(key), vertex="scene"
            )
        return prog

    def _shadow_pass(
        self, items: list[DrawItem], lights: list[DirectionalLight], size: int
    ) -> None:
        """Every object at full detail into every light's packed map, the projection
        fitted to the whole scene's bounds."""
        ctx = self.ctx
        meshes = self.scene.meshes
        self._packed.ensure(len(lights), size)
        prog = self.scene.programs.get(DEPTH_SHADER)
        corners = []
        for item in items:
            mesh = meshes.of(item)
            corners.append(transform_points(item.model, mesh.corners))
        pts = np.concatenate(corners)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        for light, m in zip(lights, self.maps, strict=True):
            d = light_direction(light)
            view = look_at((float(-d[0]), float(-d[1]), float(-d[2])), (0.0, 0.0, 0.0))
            v = transform_points(view, pts)
            lo, hi = v.min(axis=0), v.max(axis=0)
            vp = ortho(lo[0], hi[0], lo[1], hi[1], -hi[2] - 0.01, -lo[2] + 0.01) @ view
            m.matrix = NDC_TO_UNIT @ vp
            m.fbo.use()
            m.fbo.clear(1.0, 1.0, 1.0, 1.0, depth=1.0)
            set_uniform(prog, "u_light_view_proj", gl_bytes(vp))
            for item in items:
                mesh = meshes.of(item)
                set_uniform(prog, "u_model", gl_bytes(item.model))
                mesh.vao(self.scene.res, prog).render(moderngl.TRIANGLES)

    def _frame_uniforms(
        self, prog: moderngl.Program, key: OriginalKey, view: View, world: World
    ) -> None:
        self.scene.set_frame_uniforms(prog, view, world)
        if not (key.shadows and key.lights):
            return
        units = np.arange(len(self.maps), dtype="i4") + SHADOW_UNIT
        set_uniform(prog, "u_packed", units.tobytes())
        set_uniform(prog, "u_shadow_matrix", b"".join(gl_bytes(m.matrix) for m in self.maps))
        set_uniform(prog, "u_shadow_texel", 1.0 / max(self._packed.size, 1))
