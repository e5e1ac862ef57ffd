"""The original design's renderer, re-implemented faithfully as the benchmark's baseline.

Per light: an RGBA8 colour target holding depth packed into four 8-bit digits (plus a depth
renderbuffer for the z-test), rendered from every object at full detail, no face culling,
with an orthographic projection fitted to the whole scene's bounds. The main pass tests
every fragment against every map with a hand-written bilinear 2x2 PCF (16 texel fetches
a light, light-space position per fragment). Lighting is the same shader code as ours, so
the comparison measures the shadow method alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from game.systems.render.camera import NDC_TO_UNIT, gl_bytes, look_at, ortho, transform_points
from game.systems.render.items import DrawItem, FloorPlane
from game.systems.render.programs import SceneKey, set_uniform
from game.systems.render.resources import TargetSet
from game.systems.render.shadows import light_direction
from game.systems.render.system import SHADOW_UNIT, RenderSystem
from game.world.world import World


@dataclass
class PackedMap:
    color: moderngl.Texture
    depth: moderngl.Renderbuffer
    fbo: moderngl.Framebuffer
    matrix: np.ndarray


class OriginalRenderer(RenderSystem):
    """Same frame structure and lighting as RenderSystem, the original's shadow method."""

    def __init__(self, ctx: moderngl.Context, **kw: object) -> None:
        super().__init__(ctx, floor_shadows="maps", **kw)  # type: ignore[arg-type]
        self._packed = TargetSet(self.res, self._new_map)

    @property
    def maps(self) -> list[PackedMap]:
        return self._packed.items

    def _new_map(self, size: int) -> tuple[PackedMap, tuple]:
        color = self.res.texture((size, size), 4)
        color.filter = (moderngl.NEAREST, moderngl.NEAREST)
        color.repeat_x = color.repeat_y = False
        depth = self.res.depth_renderbuffer((size, size))
        fbo = self.res.framebuffer([color], depth)
        return PackedMap(color, depth, fbo, np.eye(4)), (fbo, color, depth)

    def _shadow_pass(
        self,
        items: list[DrawItem],
        floor: FloorPlane | None,
        lights: list,
        size: int,
        floor_mode: str,
    ) -> None:
        ctx = self.ctx
        self._packed.ensure(len(lights), size)
        prog = self.programs.get("original_depth")
        corners = []
        for item in items:
            mesh = self.meshes.get(item.mesh, item.size)
            corners.append(transform_points(item.model, mesh.corners))
        pts = np.concatenate(corners)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        for light, m in zip(lights, self.maps, strict=True):
            d = light_direction(light)
            view = look_at(tuple(-d), (0.0, 0.0, 0.0))
            v = transform_points(view, pts)
            lo, hi = v.min(axis=0), v.max(axis=0)
            vp = ortho(lo[0], hi[0], lo[1], hi[1], -hi[2] - 0.01, -lo[2] + 0.01) @ view
            m.matrix = NDC_TO_UNIT @ vp
            m.fbo.use()
            m.fbo.clear(1.0, 1.0, 1.0, 1.0, depth=1.0)
            prog["u_light_view_proj"].write(gl_bytes(vp))
            for item in items:
                mesh = self.meshes.get(item.mesh, item.size)
                prog["u_model"].write(gl_bytes(item.model))
                mesh.vao(self.res, prog).render(moderngl.TRIANGLES)

    def _scene_key(
        self, item: DrawItem, lights: int, shading: str, shadows: bool, pcf: int, part: str
    ) -> SceneKey:
        return SceneKey(
            lights, shading, shadows, 4, original=True, no_specular=item.material.ks <= 0.0
        )

    def _frame_uniforms(
        self,
        prog: moderngl.Program,
        key: SceneKey,
        world: World,
        eye: np.ndarray,
        to_light: np.ndarray,
        radiance: np.ndarray,
    ) -> None:
        if key.shadows and key.lights:
            for i, m in enumerate(self.maps):
                m.color.use(SHADOW_UNIT + i)
        # shadows=False: the base sets the common uniforms and stops before its own maps.
        super()._frame_uniforms(
            prog, SceneKey(key.lights, key.shading, False, key.pcf), world, eye, to_light, radiance
        )
        if not (key.shadows and key.lights):
            return
        units = np.arange(len(self.maps), dtype="i4") + SHADOW_UNIT
        set_uniform(prog, "u_packed", units.tobytes())
        set_uniform(prog, "u_shadow_matrix", b"".join(gl_bytes(m.matrix) for m in self.maps))
        set_uniform(prog, "u_shadow_texel", 1.0 / max(self._packed.size, 1))
