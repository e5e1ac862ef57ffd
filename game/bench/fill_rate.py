"""The machine's fill-rate floor, measured with the passes a frame cannot do without.

`swingball bench overhead` times these beside the renderers so each frame time can be
read against the least work a frame of that picture needs on that machine: a trivial
full-screen pass (clear and one write per pixel), one hardware-compare shadow tap per pixel
(sampler2DShadow, LINEAR: 2x2 PCF), one clear of a depth map, and the scene's shadow casters
(the triangles every shadow-map method draws from each light) drawn once into a depth map,
as the depth maps draw them: on a CPU rasterizer each triangle costs its vertex shading,
setup and binning on the calling thread, whatever it covers.
"""

from __future__ import annotations

from collections.abc import Sequence

import moderngl
import numpy as np

from game.systems.render.meshes import GpuMesh
from game.systems.render.programs import Programs, set_uniform
from game.systems.render.resources import Resources
from game.systems.render.shadows import CasterCache, fit_lights

#: Texture unit the tap pass reads its depth map from.
TAP_UNIT = 0


class FillRate:
    """The probe passes into `target` (its whole size); `release()` frees what they made."""

    def __init__(self, ctx: moderngl.Context, map_size: int, maps: int = 16) -> None:
        self.ctx = ctx
        self.res = Resources(ctx)
        programs = Programs(self.res)
        self._fill = programs.get("fill_rate", {"SHADOW_TAP": "0"})
        self._tap = programs.get("fill_rate", {"SHADOW_TAP": "1"})
        self._vaos = {prog.glo: self.res.vertex_array(prog, []) for prog in (self._fill, self._tap)}
        self.depth = self.res.depth_texture((map_size, map_size))
        self.depth.compare_func = "<="
        self.depth.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.depth_fbo = self.res.framebuffer(depth_attachment=self.depth)
        self.depth_fbo.clear(depth=1.0)
        # Separate maps, as a frame has one per light: llvmpipe folds clears of one target
        # that nothing is drawn between into a single one.
        self._maps = [
            self.res.framebuffer(depth_attachment=self.res.depth_texture((map_size, map_size)))
            for _ in range(maps)
        ]
        self._depth = programs.get("shadow_depth")
        #: What `caster_passes` draws: the renderer's own caster batch (`set_casters`).
        self.casters = CasterCache(self.res)
        self._caster_viewport = (0, 0, map_size, map_size)

    def set_casters(
        self,
        casters: Sequence[tuple[GpuMesh, np.ndarray]],
        direction: np.ndarray,
        map_size: int,
    ) -> None:
        """The casters (mesh, model) `caster_passes` draws, seen along one light's travel
        `direction` through the projection the renderer fits to them in a `map_size` map."""
        self.casters.update(casters)
        fit = fit_lights(np.reshape(direction, (1, 3)), self.casters.corners, map_size)
        matrix = np.ascontiguousarray(fit.view_proj[0].T, dtype=np.float32)
        set_uniform(self._depth, "u_light_view_proj", matrix.tobytes())
        self._caster_viewport = (0, 0, *fit.used[0])

    @property
    def caster_triangles(self) -> int:
        """Triangles `caster_passes` draws into each map."""
        return self.casters.n_closed + self.casters.n_open

    def screen(self, target: moderngl.Framebuffer) -> None:
        """Clear `target` and write every pixel once with a constant colour."""
        self._pass(target, self._fill)

    def tap(self, target: moderngl.Framebuffer) -> None:
        """As `screen`, with one shadow tap per pixel."""
        self.depth.use(TAP_UNIT)
        set_uniform(self._tap, "u_shadow", TAP_UNIT)
        w, h = target.size
        set_uniform(self._tap, "u_inv_size", (1.0 / w, 1.0 / h))
        self._pass(target, self._tap)

    def clear_depth(self) -> int:
        """Clear each of the depth maps once (a frame clears one per light); returns how
        many were cleared."""
        for fbo in self._maps:
            fbo.use()
            fbo.clear(depth=1.0)
        return len(self._maps)

    def caster_passes(self) -> int:
        """Clear each depth map and draw the casters into it (as `clear_depth`, plus one
        depth pass of the casters per map); returns how many maps were drawn."""
        ctx = self.ctx
        ctx.enable(moderngl.DEPTH_TEST)
        for fbo in self._maps:
            fbo.use()
            fbo.clear(depth=1.0)
            ctx.viewport = self._caster_viewport
            # As the depth maps draw them: closed casters' back faces, open ones' both.
            self.casters.draw(self._depth, True, cull="front")
            self.casters.draw(self._depth, False)
        ctx.cull_face = "back"
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        return len(self._maps)

    def _pass(self, target: moderngl.Framebuffer, prog: moderngl.Program) -> None:
        ctx = self.ctx
        target.use()
        ctx.viewport = (0, 0, *target.size)
        target.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        self._vaos[prog.glo].render(moderngl.TRIANGLES, vertices=3)

    def release(self) -> None:
        self.res.release_all()
