"""RenderSystem: draws the world (shadow passes, main pass, gizmos, debug views) each frame.

It reads only plain world data (entities, lights, camera, render settings) and never
imports physics. State left behind after `update` (the app draws its HUD next): `target`
bound with `viewport`, depth test, face culling and blending disabled, blend equation
FUNC_ADD, polygon offset zero, texture unit 0 bound to some renderer texture. No uniform
blocks are used, so pyglet's binding 0 is untouched.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import moderngl
import numpy as np

from game.config.schema import MAX_LIGHTS
from game.errors import AssetError, UserError
from game.systems.render.camera import (
    gl_bytes,
    look_at,
    normal_matrix,
    perspective,
    transform_points,
)
from game.systems.render.context import check_capabilities, max_anisotropy
from game.systems.render.debug import PhysicsOverlay, draw_shadow_debug
from game.systems.render.floor_light import FloorLight
from game.systems.render.frame import ScaledTarget, ScreenQuad, Viewport
from game.systems.render.gizmos import draw_gizmos
from game.systems.render.items import DrawItem, FloorPlane, build_items
from game.systems.render.meshes import GpuMesh, MeshCache, MeshLoader, default_loader
from game.systems.render.programs import Programs, SceneKey, set_uniform
from game.systems.render.resources import Resources
from game.systems.render.scale import AutoScale
from game.systems.render.shadows import (
    NORMAL_OFFSET_TEXELS,
    CasterBatch,
    FloorMasks,
    GpuBatch,
    ShadowMaps,
    light_direction,
)
from game.systems.render.textures import ImageLoader, TextureCache
from game.systems.render.textures import default_loader as default_image_loader
from game.world.world import World

NEAR = 0.05
FAR = 200.0
SHADOW_UNIT = 1  # shadow maps use units 1..16
MASK_UNIT = 17  # floor masks use units 17..20, the floor light map unit 17
LOD_PIXELS = 48.0
#: ... or whose typical triangle (median shortest edge) is narrower than this on screen.
LOD_EDGE_PIXELS = 2.0
FLOOR_SHADOWS = ("auto", "masks", "maps")


@dataclass
class FrameStats:
    """What one `update` did; `cpu_ms` is the time spent issuing it (GPU work may lag)."""

    cpu_ms: float
    draws: int
    triangles: int
    lights: int
    shadow_maps: int
    scale: float
    size: tuple[int, int]


class RenderSystem:
    """Owns every GL object it creates; `release()` frees them all."""

    def __init__(
        self,
        ctx: moderngl.Context,
        mesh_loader: MeshLoader = default_loader,
        image_loader: ImageLoader = default_image_loader,
        floor_shadows: str = "auto",
    ) -> None:
        check_capabilities(ctx)
        self.ctx = ctx
        self.res = Resources(ctx)
        self.programs = Programs(self.res)
        self.meshes = MeshCache(self.res, mesh_loader)
        self.textures = TextureCache(self.res, max_anisotropy(ctx), image_loader)
        self.shadows = ShadowMaps(self.res, self.programs)
        self.masks = FloorMasks(self.res, self.programs)
        self.light_map = FloorLight(self.res, self.programs)
        self.batch = GpuBatch(self.res, self.programs)
        self.quad = ScreenQuad(self.res, self.programs)
        self.scaled = ScaledTarget(self.res)
        self.overlay = PhysicsOverlay(self.res, self.programs)
        self.auto = AutoScale()
        if floor_shadows not in FLOOR_SHADOWS:
            raise ValueError(f"floor_shadows must be one of {FLOOR_SHADOWS}, not {floor_shadows!r}")
        #: How the floor gets its shadows: "auto" (the light map, or masks where the floor
        #: is shiny), "masks" or "maps" (the depth maps, like every other receiver).
        self.floor_shadows = floor_shadows
        #: Objects whose bounding sphere spans fewer pixels (radius) than this use their
        #: low-poly variant in the main pass; 0 disables it.
        self.lod_pixels = LOD_PIXELS
        self._frames = 0
        self._pixels_per_radian = 1.0
        self._last_start: float | None = None
        self.view_proj = np.eye(4)
        #: The casters' world box this frame (lo, hi), or None when there are none.
        self._caster_box: tuple[np.ndarray, np.ndarray] | None = None

    # Public API ------------------------------------------------------------------------
    def update(self, world: World, target: moderngl.Framebuffer, viewport: Viewport) -> FrameStats:
        """Draw one frame of `world` into `target` within `viewport` (x, y, w, h)."""
        start = time.perf_counter()
        self._observe_interval(start, world)
        ctx = self.ctx
        rs = world.render
        vx, vy, vw, vh = (int(v) for v in viewport)
        vw, vh = max(vw, 1), max(vh, 1)
        scale = self.auto.current(rs.render_scale, rs.auto_scale)
        items, floor = self._loadable(build_items(world))
        lights = list(world.lights[:MAX_LIGHTS])
        shadows = bool(rs.shadows and lights)
        floor_mode = self._floor_mode(items, floor, shadows)
        if shadows:
            self._shadow_pass(items, floor, lights, rs.shadow_map_size, floor_mode)
        else:
            self.shadows.release()
            self.masks.release()
            self.light_map.release()

        scaled = scale < 0.999
        if scaled:
            size = self.auto.scaled_size((vw, vh), scale)
            draw_to = self.scaled.ensure(size)
            dvp = (0, 0, *size)
        else:
            self.scaled.release()
            draw_to, dvp = target, (vx, vy, vw, vh)
        draw_to.use()
        ctx.viewport = dvp
        bg = tuple(float(c) for c in rs.background)
        draw_to.clear(*bg, 1.0, depth=1.0, viewport=dvp)

        cam = world.camera
        view = look_at(cam.position, cam.target, cam.up)
        proj = perspective(cam.fov_y, dvp[2] / dvp[3], NEAR, FAR)
        self.view_proj = proj @ view
        self._pixels_per_radian = dvp[3] / 2 / math.tan(math.radians(cam.fov_y) / 2)
        eye = np.asarray(cam.position, dtype=np.float64)
        draws, tris = self._main_pass(items, lights, world, eye, shadows, floor_mode)

        if rs.gizmos:
            draws += draw_gizmos(
                self.res, self.programs, self.meshes, lights, view, proj, cam.fov_y, dvp[2] / dvp[3]
            )
        if rs.physics_debug:
            draws += self.overlay.draw(world, self.view_proj)

        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        if scaled:
            target.use()
            ctx.viewport = (vx, vy, vw, vh)
            assert self.scaled.color is not None
            self.quad.draw(self.scaled.color)
            draws += 1
        if rs.shadow_debug and shadows:
            target.use()
            ctx.viewport = (vx, vy, vw, vh)
            draw_shadow_debug(
                ctx,
                self.quad,
                self.shadows,
                self.masks,
                self.light_map,
                world.ui.light_index,
                (vx, vy, vw, vh),
            )
        target.use()
        ctx.viewport = (vx, vy, vw, vh)
        self.meshes.end_frame()
        self.textures.end_frame()
        self._frames += 1
        if self._frames == 1 and self.problems():
            # At start a bad file is the user's scene: stop with its message. Later (a
            # texture picked at run time) the frame goes on and problems() reports it.
            raise UserError("; ".join(self.problems()))
        return FrameStats(
            cpu_ms=(time.perf_counter() - start) * 1000.0,
            draws=draws,
            triangles=tris,
            lights=len(lights),
            shadow_maps=len(self.shadows.lights) if shadows else 0,
            scale=scale,
            size=(dvp[2], dvp[3]),
        )

    def problems(self) -> list[str]:
        """Messages for mesh and texture files that could not be used (meshes so named are
        not drawn, textures draw as their colour). The first `update` raises UserError with
        them; after that they are only reported here, so a bad pick at run time is shown,
        not fatal."""
        return sorted({*self.meshes.failed.values(), *self.textures.failed.values()})

    def gl_object_count(self) -> int:
        """Live GL objects this renderer created (programs, buffers, VAOs, textures, FBOs)."""
        return self.res.count()

    def release(self) -> None:
        """Free every GL object this renderer made. If one of its framebuffers is bound,
        the default framebuffer (where there is one) is bound instead."""
        if self.ctx.screen is not None and self.res.owns(self.ctx.fbo):
            self.ctx.screen.use()
        self.res.release_all()

    # Passes -----------------------------------------------------------------------------
    def _floor_mode(self, items: list[DrawItem], floor: FloorPlane | None, shadows: bool) -> str:
        """This frame's floor shadows: "light" (the floor light map: ks = 0 only), "mask"
        (per-light floor masks) or "" (the depth maps, like everything else)."""
        if not (shadows and floor is not None) or self.floor_shadows == "maps":
            return ""
        shiny = any(item.floor and item.material.ks > 0.0 for item in items)
        return "mask" if shiny or self.floor_shadows == "masks" else "light"

    def _shadow_pass(
        self,
        items: list[DrawItem],
        floor: FloorPlane | None,
        lights: list,
        size: int,
        floor_mode: str,
    ) -> None:
        parts = []
        for item in items:
            if not item.caster:
                continue
            mesh = self.meshes.get(item.mesh, item.size, "caster")
            parts.append(
                (
                    transform_points(item.model, mesh.positions),
                    mesh.indices,
                    mesh.closed,
                    transform_points(item.model, mesh.corners),
                )
            )
        batch = CasterBatch.build(parts)
        self._caster_box = None if batch.empty else batch.bounds()
        if not batch.empty:
            self.batch.upload(batch)
        # The floor's map first: the floor, drawn first in the main pass, then waits only
        # for it while the depth maps are still being rasterized.
        if floor_mode == "mask":
            assert floor is not None
            self.masks.update(batch, self.batch, lights, floor, size)
        else:
            self.masks.release()
        if floor_mode == "light":
            assert floor is not None
            self.light_map.update(batch, self.batch, lights, floor, size)
        else:
            self.light_map.release()
        self.shadows.update(batch, self.batch, lights, size)

    def _main_pass(
        self,
        items: list[DrawItem],
        lights: list,
        world: World,
        eye: np.ndarray,
        shadows: bool,
        floor_mode: str,
    ) -> tuple[int, int]:
        ctx = self.ctx
        rs = world.render
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        n = len(lights)
        to_light = np.array([-light_direction(lt) for lt in lights], dtype="f4").reshape(-1, 3)
        radiance = np.array([np.asarray(lt.color) * lt.power for lt in lights], dtype="f4").reshape(
            -1, 3
        )
        if shadows:
            for i, ls in enumerate(self.shadows.lights):
                ls.texture.use(SHADOW_UNIT + i)
            if floor_mode == "mask":
                for g, group in enumerate(self.masks.groups):
                    group.texture.use(MASK_UNIT + g)
            elif floor_mode == "light" and self.light_map.texture is not None:
                self.light_map.texture.use(MASK_UNIT)
        prepared: set[int] = set()
        draws = tris = 0
        for item in items:
            for part, mesh, first, count in self._parts(item, eye, floor_mode):
                key = self._scene_key(item, n, rs.shading, shadows, rs.pcf, part)
                prog = self.programs.scene(key)
                if prog.glo not in prepared:
                    self._frame_uniforms(prog, key, world, eye, to_light, radiance)
                    prepared.add(prog.glo)
                mat = item.material
                self.textures.get(mat.texture).use(0)
                set_uniform(prog, "u_model", gl_bytes(item.model))
                set_uniform(prog, "u_normal_matrix", gl_bytes(normal_matrix(item.model)))
                set_uniform(prog, "u_color", tuple(float(c) for c in mat.color))
                set_uniform(prog, "u_ka", float(mat.ka))
                set_uniform(prog, "u_kd", float(mat.kd))
                set_uniform(prog, "u_ks", float(mat.ks))
                set_uniform(prog, "u_shininess", max(float(mat.shininess), 1e-3))
                if mesh.closed:
                    ctx.enable(moderngl.CULL_FACE)
                    ctx.cull_face = "back"
                else:
                    ctx.disable(moderngl.CULL_FACE)
                mesh.vao(self.res, prog).render(
                    moderngl.TRIANGLES, vertices=count * 3, first=first * 3
                )
                draws += 1
                tris += count
        return draws, tris

    def _parts(
        self, item: DrawItem, eye: np.ndarray, floor_mode: str
    ) -> list[tuple[str, GpuMesh, int, int]]:
        """(floor part, mesh, first triangle, triangles) to draw for `item`: the floor's
        top face apart from its sides when the light map shades it."""
        if not item.floor:
            mesh = self._lod_mesh(item, eye)
            return [("", mesh, 0, mesh.triangles)]
        if floor_mode != "light":
            mesh = self.meshes.get(item.mesh, item.size)
            return [(floor_mode, mesh, 0, mesh.triangles)]
        mesh = self.meshes.get(item.mesh, item.size, "floor")
        top = mesh.top_triangles
        sides = "unshadowed" if self._sides_unshadowable(item, mesh) else ""
        parts = [("light", mesh, 0, top), (sides, mesh, top, mesh.triangles - top)]
        return [p for p in parts if p[3] > 0]

    def _sides_unshadowable(self, item: DrawItem, mesh: GpuMesh) -> bool:
        """No light can shadow the floor's sides: they lie in its box's faces, and every
        caster is inside the box's footprint and above its bottom. A ray from a side toward
        a light that lights it (N.L > 0) only moves outward through that face's plane, so
        only something beyond the plane could block it (lights with N.L <= 0 add nothing
        there anyway). Saves the sides' per-light depth-map taps: a thin strip across the
        picture, ~2 ms at 10 lights in the default scene."""
        if not mesh.sides_on_box:
            return False
        if self._caster_box is None:
            return True
        box = transform_points(item.model, mesh.corners)
        lo, hi = box.min(axis=0), box.max(axis=0)
        clo, chi = self._caster_box
        return bool(
            clo[0] >= lo[0]
            and clo[2] >= lo[2]
            and chi[0] <= hi[0]
            and chi[2] <= hi[2]
            and clo[1] >= lo[1]
        )

    def _scene_key(
        self, item: DrawItem, lights: int, shading: str, shadows: bool, pcf: int, part: str
    ) -> SceneKey:
        return SceneKey(
            lights,
            shading,
            shadows and part != "unshadowed",
            pcf,
            floor_mask=part == "mask",
            floor_light=part == "light",
            no_specular=item.material.ks <= 0.0,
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
        set_uniform(prog, "u_view_proj", gl_bytes(self.view_proj))
        set_uniform(prog, "u_eye", tuple(float(v) for v in eye))
        set_uniform(prog, "u_ambient", float(world.render.ambient))
        set_uniform(prog, "u_albedo", 0)
        if key.lights == 0:
            return
        set_uniform(prog, "u_to_light", to_light.tobytes())
        set_uniform(prog, "u_radiance", radiance.tobytes())
        if not key.shadows:
            return
        if key.floor_light:
            fl = self.light_map
            set_uniform(prog, "u_floor_light", MASK_UNIT)
            set_uniform(prog, "u_floor_rect", fl.rect)
            set_uniform(prog, "u_floor_uv_max", fl.uv_max)
            set_uniform(prog, "u_floor_unshadowed", fl.unshadowed)
            set_uniform(
                prog, "u_floor_texel", (1.0 / max(fl.capacity[0], 1), 1.0 / max(fl.capacity[1], 1))
            )
        elif key.floor_mask:
            groups = self.masks.groups
            set_uniform(prog, "u_mask", (np.arange(len(groups), dtype="i4") + MASK_UNIT).tobytes())
            set_uniform(
                prog, "u_mask_rect", np.array([g.rect for g in groups], dtype="f4").tobytes()
            )
            texel = 1.0 / max(self.masks.size, 1)
            set_uniform(prog, "u_mask_texel", (texel, texel))
        else:
            maps = self.shadows.lights
            units = np.arange(len(maps), dtype="i4") + SHADOW_UNIT
            set_uniform(prog, "u_shadow", units.tobytes())
            set_uniform(prog, "u_shadow_matrix", b"".join(gl_bytes(ls.matrix) for ls in maps))
            set_uniform(
                prog,
                "u_normal_offset",
                np.array([ls.texel * NORMAL_OFFSET_TEXELS for ls in maps], dtype="f4").tobytes(),
            )
            set_uniform(prog, "u_shadow_texel", 1.0 / max(self.shadows.size, 1))

    # Helpers ------------------------------------------------------------------------------
    def _loadable(
        self, built: tuple[list[DrawItem], FloorPlane | None]
    ) -> tuple[list[DrawItem], FloorPlane | None]:
        """Drop items whose mesh file cannot be loaded (recorded in `problems()`)."""
        items, floor = built
        keep = []
        for item in items:
            if item.mesh in self.meshes.failed:
                continue
            try:
                self.meshes.get(item.mesh, item.size)
            except AssetError:
                continue
            keep.append(item)
        return keep, floor

    def _lod_mesh(self, item: DrawItem, eye: np.ndarray):
        """The full mesh, or its low-poly variant for an untextured object that covers few
        pixels or whose triangles are thinner than LOD_EDGE_PIXELS on screen: on a CPU
        rasterizer every triangle costs at least a 4x4 block of fragment shading, so a
        2,000-triangle ball 30 pixels wide shades ~30x its pixel count, and a board's
        rounded edges (millimetre strips a few metres away) shade its outline many times."""
        full = self.meshes.get(item.mesh, item.size)
        if item.floor or item.material.texture is not None or self.lod_pixels <= 0:
            return full
        box = transform_points(item.model, full.corners)
        centre = box.mean(axis=0)
        ext = box.max(axis=0) - box.min(axis=0)
        radius = math.sqrt(float(ext @ ext)) / 2
        off = centre - eye
        dist = max(math.sqrt(float(off @ off)) - radius, 1e-3)
        scale = tuple(float(math.hypot(*item.model[:3, k])) for k in range(3))
        if (
            radius / dist * self._pixels_per_radian < self.lod_pixels
            or full.typical_edge(scale) / dist * self._pixels_per_radian < LOD_EDGE_PIXELS
        ):
            return self.meshes.get(item.mesh, item.size, "caster")
        return full

    def _observe_interval(self, now: float, world: World) -> None:
        """Auto scale watches the wall time between frames (it includes GPU work)."""
        last, self._last_start = self._last_start, now
        if last is None or not world.render.auto_scale:
            return
        ms = (now - last) * 1000.0
        if ms < 1000.0:
            self.auto.observe(ms, world.render.target_fps)

    def observe_frame_time(self, ms: float, target_fps: float) -> float:
        """Feed an externally measured frame time to the auto scale (e.g. with finish())."""
        return self.auto.observe(ms, target_fps) if math.isfinite(ms) else self.auto.scale
