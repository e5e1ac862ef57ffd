"""RenderSystem: draws the world (shadow passes, main pass, gizmos, debug views) each frame.

It reads only plain world data (entities, lights, camera, render settings) and never
imports physics. State left behind after `update` (the app draws its HUD next): `target`
bound with `viewport`, depth test, face culling and blending disabled, blend equation
FUNC_ADD, polygon offset zero, texture unit 0 bound to some renderer texture. No uniform
blocks are used, so pyglet's binding 0 is untouched. Texture units: limits.py assigns them
(albedo 0, depth maps from 1, the floor's after them), all within the context's limits.
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field
from functools import partial

import moderngl

from game.config.schema import MAX_LIGHTS, RenderConfig, ScaleMode, Upscale
from game.systems.render.antialias import Antialiasing, edge_sources
from game.systems.render.camera import transform_points
from game.systems.render.colour import linear_light
from game.systems.render.context import check_capabilities
from game.systems.render.debug import PhysicsOverlay, draw_gizmos, draw_shadow_debug
from game.systems.render.floor_light import FloorLight
from game.systems.render.frame import OffscreenTarget, Upscaler, Viewport, bind
from game.systems.render.items import DrawItem, FloorPlane
from game.systems.render.limits import (
    SHADOW_UNIT,
    GlLimits,
    ShadowLayout,
    floor_unit,
    shadow_layout,
)
from game.systems.render.meshes import GpuMesh
from game.systems.render.modes import MeshDetail, ShadowPath
from game.systems.render.profile import FrameProfile
from game.systems.render.programs import SceneKey
from game.systems.render.scale import AutoScale, clamp_scale, scaled_size
from game.systems.render.scene import Part, SceneDrawer, View, object_parts
from game.systems.render.shadows import CasterCache, FloorMasks, ShadowMaps
from game.systems.render.sky import Sky
from game.world.components import DirectionalLight
from game.world.world import World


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
    #: Main-pass draws by how they read their shadows.
    shadow_paths: dict[ShadowPath, int] = field(default_factory=dict)
    #: Shadow textures drawn (depth textures, floor light map or masks): 0 when nothing
    #: they depend on changed since the last frame, so last frame's were used again.
    shadow_redraws: int = 0
    #: The filter that upscaled the scene (None: drawn at full scale, nothing upscaled).
    upscale: Upscale | None = None


class RenderSystem:
    """Owns every GL object it creates; `release()` frees them all.

    `limits` replaces the context's own limits (`limits.read_limits`), e.g. to run as on a
    smaller context."""

    def __init__(self, ctx: moderngl.Context, limits: GlLimits | None = None) -> None:
        self.limits = check_capabilities(ctx, limits=limits)
        self.ctx = ctx
        self.scene = SceneDrawer(ctx)
        #: The registry every GL object of this renderer goes through, and the meshes.
        self.res, self.meshes = self.scene.res, self.scene.meshes
        programs = self.scene.programs
        self.shadows = ShadowMaps(self.res, programs)
        self.masks = FloorMasks(self.res, programs)
        self.light_map = FloorLight(self.res, programs)
        #: The shadow textures each path reads, and the texture unit they are bound from
        #: (the floor's after the most depth-map textures a shader takes).
        self._sources: dict[ShadowPath, tuple[ShadowMaps | FloorMasks | FloorLight, int]] = {
            ShadowPath.DEPTH_MAPS: (self.shadows, SHADOW_UNIT),
            ShadowPath.FLOOR_MASKS: (self.masks, floor_unit(self.limits)),
            ShadowPath.FLOOR_LIGHT: (self.light_map, floor_unit(self.limits)),
        }
        #: The casters' batch, rebuilt only when one of them moved or changed mesh.
        self.casters = CasterCache(self.res)
        self.scaled = OffscreenTarget(self.res)
        self.upscaler = Upscaler(self.res, programs)
        self.overlay = PhysicsOverlay(self.res, programs)
        self.sky = Sky(self.res, programs)
        self.antialias = Antialiasing(self.res, programs)
        #: The automatic render scale, fed by `observe_frame_time`.
        self.auto_scale = AutoScale()
        self._auto_on = False
        #: Times the passes (`section`); disabled unless the app turns it on.
        self.profile = FrameProfile(ctx, enabled=False)
        #: Why the last frame drew fewer lights than the world has ("" when it drew all).
        self._light_note = ""

    # Public API ------------------------------------------------------------------------
    def update(self, world: World, target: moderngl.Framebuffer, viewport: Viewport) -> FrameStats:
        """Draw one frame of `world` into `target` within `viewport` (x, y, w, h)."""
        start = time.perf_counter()
        ctx = self.ctx
        rs = world.render
        vx, vy, vw, vh = (int(v) for v in viewport)
        vw, vh = max(vw, 1), max(vh, 1)
        whole: Viewport = (vx, vy, vw, vh)
        scale = self.scale_for(rs)
        items, floor = self.scene.items(world)
        shown = list(world.lights[:MAX_LIGHTS])
        shadows = bool(rs.shadows and shown)
        layout = ShadowLayout(0, 1, 1, 1)
        if shadows:
            layout = shadow_layout(len(shown), rs.shadow_map_size, self.limits)
            shown = shown[: layout.lights]
        # Lighting is linear: the lights' colours decoded once here for every pass.
        lights = [linear_light(lt) for lt in shown]
        self._light_note = layout.note
        floor_path = self._floor_path(items, floor, shadows)
        scaled = scale < 0.999
        size = scaled_size((vw, vh), scale) if scaled else (vw, vh)
        view = self.scene.view(world.camera, (0, 0, *size), vw / vh)
        # Shadow textures no pass of this frame reads go (floor_path is NONE unshadowed).
        used = {floor_path, ShadowPath.DEPTH_MAPS if shadows else ShadowPath.NONE}
        for path, (source, _) in self._sources.items():
            if path not in used:
                source.release()
        # Bring the shadow textures this frame reads up to date: the depth maps first, as
        # the objects, drawn first in the main pass, then wait only for them while the
        # floor's map (which only the floor, drawn last, reads) is still being rasterized.
        redraws = 0
        section = self.profile.section
        if floor_path is not ShadowPath.NONE:
            casters = self.casters
            casters.update(
                [(self.meshes.of(it, MeshDetail.CASTER), it.model) for it in items if it.caster]
            )
            light_map = floor_path is ShadowPath.FLOOR_LIGHT
            pixels = self._floor_pixels(items, view, size) if light_map else 0.0
            with section("shadow maps"):
                redraws = self.shadows.update(casters, lights, rs.shadow_map_size, layout)
            if floor is not None:
                with section("floor light map"):
                    if floor_path is ShadowPath.FLOOR_MASKS:
                        redraws += self.masks.update(casters, lights, floor, rs.shadow_map_size)
                    else:
                        redraws += self.light_map.update(
                            casters, lights, floor, rs.shadow_map_size, rs.pcf, pixels
                        )

        if scaled:
            dest = self.scaled.ensure(size)
            dvp: Viewport = (0, 0, *size)
        else:
            self.scaled.release()
            dest, dvp = target, whole
        method = self.antialias.method(rs.antialias)
        draw_to, svp = self.antialias.begin(method, dest, dvp)
        bind(ctx, draw_to, svp)
        draw_to.clear(*world.scene.background, 1.0, depth=1.0, viewport=svp)

        parts = self._main_parts(items, view, world, lights, floor_path, layout)
        # Every light's uniforms (shaders/lights.glsl) in one upload for all programs.
        maps = self.shadows.lights if shadows else []
        self.scene.lights.write(lights, maps)
        prepare = partial(self._frame_uniforms, view, world)
        with self.profile.cpu("antialias edges"):
            edges = self.antialias.edges(method, edge_sources(parts), view)
        with section("main pass"):
            draws, tris = self.scene.draw(parts, self.scene.programs.scene, prepare)
        with section("sky"):
            draws += self.sky.draw(world, view, items, lights)
        with section("antialias"):
            draws += self.antialias.end(method, dest, dvp, edges, view)

        debug = world.view
        if rs.gizmos or debug.physics_debug:  # the light gizmos and the physics debug view
            with section("overlays"):
                if rs.gizmos:
                    draws += draw_gizmos(self.scene, shown, view, world.camera.cfg.fov_y)
                if debug.physics_debug:
                    draws += self.overlay.draw(world, view.view_proj)

        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        upscale = None
        if scaled:
            assert self.scaled.color is not None
            with section("upscale"):
                upscale = self.upscaler.draw(self.scaled.color, target, whole, rs.upscale)
            draws += 1
        bind(ctx, target, whole)
        if debug.shadow_debug and shadows:
            index = world.ui.light_index
            draw_shadow_debug(self.scene, self.shadows, self.masks, self.light_map, index, whole)
        self.scene.end_frame()
        ms = (time.perf_counter() - start) * 1000.0
        paths = dict(Counter(part.key.shadow_path for part in parts))
        return FrameStats(
            ms, draws, tris, len(lights), len(maps), scale, size, paths, redraws, upscale
        )

    def problems(self) -> list[str]:
        """Messages for mesh and texture files that could not be used (meshes so named are
        not drawn, textures draw as their colour). The first `update` raises UserError with
        them; after that they are only reported here, so a bad pick at run time is shown,
        not fatal."""
        return self.scene.problems()

    def notices(self) -> list[str]:
        """What the last frame left out because of the GL context's limits (lights beyond
        what its texture units and texture size can give shadow maps), naming the limits."""
        return [n for n in (self._light_note, self.antialias.note) if n]

    def gl_object_count(self) -> int:
        """Live GL objects this renderer created (programs, buffers, VAOs, textures, FBOs)."""
        return self.res.count()

    def release(self) -> None:
        """Free every GL object this renderer made. If one of its framebuffers is bound,
        the default framebuffer (where there is one) is bound instead."""
        self.scene.release()

    # Passes -----------------------------------------------------------------------------
    def _floor_path(
        self, items: list[DrawItem], floor: FloorPlane | None, shadows: bool
    ) -> ShadowPath:
        """How the floor reads its shadows this frame: the floor light map (ks = 0 only),
        per-light floor masks, or the depth maps like everything else."""
        if not shadows:
            return ShadowPath.NONE
        if floor is None:
            return ShadowPath.DEPTH_MAPS
        if any(item.floor and item.material.ks > 0.0 for item in items):
            return ShadowPath.FLOOR_MASKS
        return ShadowPath.FLOOR_LIGHT

    def _floor_pixels(self, items: list[DrawItem], view: View, size: tuple[int, int]) -> float:
        """About how many of a `size` frame's pixels the floor's top face covers: the sky
        grid's cells it covers whole (a lower bound)."""
        item = next((it for it in items if it.floor), None)
        if item is None:
            return 0.0
        return float(self.sky.floor_cover(item, view.view_proj).mean()) * size[0] * size[1]

    def _main_parts(
        self,
        items: list[DrawItem],
        view: View,
        world: World,
        lights: list[DirectionalLight],
        floor_path: ShadowPath,
        layout: ShadowLayout,
    ) -> list[Part[SceneKey]]:
        """What the main pass draws, with each part's program: the floor's top face apart
        from its sides when the floor light map shades it. The floor comes last: it is
        behind everything else, so the depth test (early, before shading) skips its
        fragments under the boards and the ball instead of shading them and painting over
        them (on a CPU rasterizer, 6 % of the pass at the default view)."""
        rs = world.render
        n = len(lights)
        # Unshadowed (floor_path NONE), no draw reads shadows; else the objects the depth maps.
        objects = ShadowPath.NONE if floor_path is ShadowPath.NONE else ShadowPath.DEPTH_MAPS

        def key(item: DrawItem, path: ShadowPath) -> SceneKey:
            per = layout.per_texture if path is ShadowPath.DEPTH_MAPS else 1
            filtered = path is ShadowPath.FLOOR_LIGHT and self.light_map.prefiltered
            return SceneKey(
                n, rs.shading, path, rs.pcf, item.material.ks <= 0.0, per, rs.tone_map, filtered
            )

        parts: list[Part[SceneKey]] = []
        floors: list[Part[SceneKey]] = []
        lods = iter(self.scene.lod_meshes([it for it in items if not it.floor], view))
        for item in items:
            if not item.floor:
                parts.extend(object_parts(item, next(lods), key(item, objects)))
            elif floor_path is not ShadowPath.FLOOR_LIGHT:
                mesh = self.meshes.of(item)
                floors.append(Part(item, mesh, 0, mesh.triangles, key(item, floor_path)))
            else:
                mesh = self.meshes.get(item.mesh, item.size, top_first=True)
                top, rest = mesh.top_triangles, mesh.triangles - mesh.top_triangles
                shadowed = not self._sides_unshadowable(item, mesh)
                sides = ShadowPath.DEPTH_MAPS if shadowed else ShadowPath.NONE
                for first, count, path in ((0, top, ShadowPath.FLOOR_LIGHT), (top, rest, sides)):
                    if count > 0:
                        floors.append(Part(item, mesh, first, count, key(item, path)))
        return parts + floors

    def _sides_unshadowable(self, item: DrawItem, mesh: GpuMesh) -> bool:
        """No light can shadow the floor's sides: they lie in its box's faces, and every
        caster is inside the box's footprint and above its bottom. A ray from a side toward
        a light that lights it (N.L > 0) only moves outward through that face's plane, so
        only something beyond the plane could block it (lights with N.L <= 0 add nothing
        there anyway). Saves the sides' per-light depth-map taps: a thin strip across the
        picture, ~2 ms at 10 lights in the default scene."""
        if not mesh.sides_on_box:
            return False
        if self.casters.box is None:
            return True
        box = transform_points(item.model, mesh.corners)
        clo, chi = self.casters.box
        lo, hi = box.min(axis=0), box.max(axis=0)
        return bool((clo >= lo).all() and (chi[[0, 2]] <= hi[[0, 2]]).all())

    def _frame_uniforms(
        self, view: View, world: World, prog: moderngl.Program, key: SceneKey
    ) -> None:
        self.scene.set_frame_uniforms(prog, view, world)
        if key.lights and key.shadow_path in self._sources:
            source, unit = self._sources[key.shadow_path]
            source.attach(prog, unit)

    # Render scale -----------------------------------------------------------------------
    def auto_scaling(self, rs: RenderConfig) -> bool:
        """Whether the scale follows the frame time: `auto_scale` on, or auto on a CPU
        rasterizer (where the frame is fill: the scale is what moves it)."""
        mode = rs.auto_scale
        return mode is ScaleMode.ON or (mode is ScaleMode.AUTO and self.upscaler.software)

    def scale_for(self, rs: RenderConfig) -> float:
        """The scale the next frame is drawn at: `render_scale`, or with auto scaling the
        controller's, between `min_scale` and `render_scale` (auto starts at the latter)."""
        hi = clamp_scale(rs.render_scale)
        if not self.auto_scaling(rs):
            self._auto_on = False
            return hi
        if not self._auto_on:
            self._auto_on = True
            self.auto_scale.reset(hi)
        return clamp_scale(self.auto_scale.scale, min(clamp_scale(rs.min_scale), hi), hi)

    def observe_frame_time(self, ms: float, rs: RenderConfig) -> float:
        """Feed the app's whole last frame (ms: physics, render, HUD, panel, swap) to the
        automatic scale; returns the scale the next frame is drawn at."""
        if self.auto_scaling(rs) and self._auto_on:
            self.auto_scale.observe(ms, rs.target_fps, rs.min_scale, rs.render_scale)
        return self.scale_for(rs)
