"""What both renderers draw the scene with: this renderer (system.py) and the benchmark
baseline (game/bench/baseline/original.py) each compose a SceneDrawer and add their own
shadows.

It holds the GL object registry, the shader programs, the mesh and texture caches; turns the
world into draw items (dropping those whose mesh cannot be loaded) and picks each item's
level of detail; and runs the main pass's draw loop, in which each renderer's own program
choice and shadow uniforms come in as arguments. The lights' uniforms are one buffer
(`LightBlock`, shaders/lights.glsl): written once a frame (and only when a value changed) and
read by every program, instead of each light's arrays set again on each program. Bound at
LIGHTS_BINDING (programs.py points each program's block there as it compiles it); pyglet's
binding 0 is left alone.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

import moderngl
import numpy as np

from game.assets.meshgen import FLOOR_UV_TILES, board_radius
from game.config.schema import MAX_LIGHTS, Look
from game.errors import AssetError, UserError
from game.systems.render.camera import gl_bytes, look_at, perspective
from game.systems.render.colour import linear_rgb
from game.systems.render.context import cpu_rasterizer, texture_anisotropy
from game.systems.render.frame import Viewport, cull_faces
from game.systems.render.items import DrawItem, FloorPlane, build_items
from game.systems.render.limits import ALBEDO_UNIT
from game.systems.render.meshes import GpuMesh, MeshCache, PartLook
from game.systems.render.modes import MeshDetail
from game.systems.render.programs import LIGHTS_BINDING, Programs, set_uniform, uniform_bytes
from game.systems.render.resources import Resources
from game.systems.render.shadows import NORMAL_OFFSET_TEXELS, LightShadow, light_directions
from game.systems.render.textures import TextureCache
from game.world.components import Camera, DirectionalLight
from game.world.world import World

NEAR = 0.05
FAR = 200.0
#: Objects whose bounding sphere spans fewer pixels (radius) than this use their low-poly
#: variant in the main pass ...
LOD_PIXELS = 48.0
#: ... or whose typical triangle (median shortest edge) is narrower than this on screen,
LOD_EDGE_PIXELS = 2.0
#: ... unless that would move a generated board's silhouette by more than this.
LOD_SILHOUETTE_PIXELS = 1.0

Key = TypeVar("Key", bound=Hashable)

_FLOAT, _FLOAT2, _FLOAT3 = struct.Struct("f"), struct.Struct("2f"), struct.Struct("3f")


def floor_uv_scale(size: tuple[float, float, float]) -> tuple[float, float]:
    """The shipped floor's top face spans FLOOR_UV_TILES texture repeats whatever its size:
    scaled so the texture repeats once a metre (its tiles stay square on any floor)."""
    return (size[0] / FLOOR_UV_TILES[0], size[2] / FLOOR_UV_TILES[1])


def exposure_scale(ev: float) -> float:
    """The multiplier of an exposure in stops."""
    return float(2.0 ** float(ev))


@dataclass(frozen=True)
class View:
    """This frame's camera: matrices, eye, pixels per radian (for level of detail) and the
    projection's width over height."""

    view: np.ndarray
    view_proj: np.ndarray
    eye: np.ndarray
    pixels_per_radian: float
    aspect: float


@dataclass(frozen=True)
class Part(Generic[Key]):
    """Triangles first..first+count of `mesh`, drawn for `item` with program `key`; with
    an own `look` (the mesh file's colour and texture), that instead of the item's."""

    item: DrawItem
    mesh: GpuMesh
    first: int
    count: int
    key: Key
    look: PartLook | None = None


def uses_file_look(item: DrawItem, mesh: GpuMesh) -> bool:
    """Whether `item` draws `mesh` part by part in the file's own materials: the mesh has
    them and the item's material leaves them be (`Look.MESH`)."""
    return bool(mesh.looks) and item.material.look is Look.MESH


def object_parts(item: DrawItem, mesh: GpuMesh, key: Key) -> list[Part[Key]]:
    """What the main pass draws of one object: the whole mesh with the item's material, or
    per part where the file's own looks apply (`uses_file_look`)."""
    if not uses_file_look(item, mesh):
        return [Part(item, mesh, 0, mesh.triangles, key)]
    return [Part(item, mesh, lk.first, lk.count, key, lk) for lk in mesh.looks if lk.count > 0]


#: shaders/lights.glsl under std140: vec4 and mat4 arrays are tightly packed 16-byte rows.
LAYOUT = np.dtype(
    [
        ("to_light", "<f4", (MAX_LIGHTS, 4)),
        ("radiance", "<f4", (MAX_LIGHTS, 4)),
        ("shadow_matrix", "<f4", (MAX_LIGHTS, 4, 4)),
        ("shadow_clamp", "<f4", (MAX_LIGHTS, 4)),
    ]
)


class LightBlock:
    """The light block's buffer (bound at LIGHTS_BINDING by `SceneDrawer.draw`, where
    `Programs` points every program's block); `write` packs the lights."""

    def __init__(self, res: Resources) -> None:
        self.buffer = res.buffer(reserve=LAYOUT.itemsize, dynamic=True)
        self._data = np.zeros((), dtype=LAYOUT)
        self._written: bytes | None = None
        #: Uploads made (a frame whose lights did not change makes none).
        self.uploads = 0

    def write(
        self, lights: Sequence[DirectionalLight], shadows: Sequence[LightShadow] = ()
    ) -> None:
        """Pack the lights (colours in linear light) as the scene shaders take them: unit
        vectors toward them and radiance (colour times power), with their depth maps (one
        each, or none without shadows); upload them if they differ from the last upload.
        Entries beyond the lights are zero."""
        d = self._data
        d[...] = 0
        n = len(lights)
        colours = np.array([lt.color for lt in lights], dtype=np.float64).reshape(-1, 3)
        powers = np.array([lt.power for lt in lights], dtype=np.float64)
        d["to_light"][:n, :3] = -light_directions(lights)
        d["radiance"][:n, :3] = colours * powers[:, None]
        if shadows:
            # Receivers' offset along their normal, in metres.
            d["to_light"][:n, 3] = [ls.texel * NORMAL_OFFSET_TEXELS for ls in shadows]
            d["shadow_matrix"][:n] = np.array([ls.matrix.T for ls in shadows])
            d["shadow_clamp"][:n] = [ls.clamp for ls in shadows]
        raw = d.tobytes()
        if raw != self._written:
            self.buffer.write(raw)
            self._written = raw
            self.uploads += 1


class SceneDrawer:
    """The scene-drawing parts both renderers share (module docstring); `release()` frees
    every GL object either renderer made through `res`."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.res = Resources(ctx)
        # Albedo textures: sRGB and trilinear on a GPU; on a CPU rasterizer display values
        # decoded in the shader after filtering (shaders/lighting.glsl, albedo_at), within
        # the nearer mip level (textures.py says what each saves).
        cpu = cpu_rasterizer(ctx)
        self.programs = Programs(self.res, defines={"ALBEDO_DISPLAY": str(int(cpu))})
        self.textures = TextureCache(
            self.res, texture_anisotropy(ctx), srgb=not cpu, linear_mips=cpu, trilinear=not cpu
        )
        self.meshes = MeshCache(self.res, upload_texture=self.textures.upload)
        #: The lights' uniforms for every scene program (written once a frame).
        self.lights = LightBlock(self.res)
        #: Objects whose bounding sphere spans fewer pixels (radius) than this use their
        #: low-poly variant in the main pass; 0 disables level of detail.
        self.lod_pixels = LOD_PIXELS
        #: Levels of detail are picked as for a view this many times smaller: a render made
        #: N times larger to be downsampled (a supersampled reference) draws the same meshes.
        self.detail_scale = 1.0
        #: Frames finished (`end_frame`).
        self.frames = 0

    def items(self, world: World) -> tuple[list[DrawItem], FloorPlane | None]:
        """The world's draw items, less those whose mesh file cannot be loaded (recorded
        in `problems()`), and the floor plane."""
        items, floor = build_items(world)
        keep = []
        for item in items:
            if item.mesh in self.meshes.failed:
                continue
            try:
                self.meshes.of(item)
            except AssetError:
                continue
            keep.append(item)
        return keep, floor

    def view(self, camera: Camera, viewport: Viewport, aspect: float | None = None) -> View:
        """The camera's matrices for a viewport (x, y, w, h) in pixels. `aspect` is the
        window area's when the viewport is that area scaled down: whole pixels round each
        side apart, and the upscaled picture must not stretch."""
        aspect = viewport[2] / viewport[3] if aspect is None else aspect
        view = look_at(camera.position, camera.target, camera.up)
        return View(
            view,
            perspective(camera.cfg.fov_y, aspect, NEAR, FAR) @ view,
            np.asarray(camera.position, dtype=np.float64),
            viewport[3] / 2 / math.tan(math.radians(camera.cfg.fov_y) / 2),
            aspect,
        )

    def lod_meshes(self, items: Sequence[DrawItem], view: View) -> list[GpuMesh]:
        """Each item's full mesh, or its low-poly variant for an object that covers few
        pixels or whose triangles are thinner than LOD_EDGE_PIXELS on screen: on a CPU
        rasterizer every triangle costs at least a 4x4 block of fragment shading, so a
        2,000-triangle ball 30 pixels wide shades ~30x its pixel count, and a board's
        rounded edges (millimetre strips a few metres away) shade its outline many times.
        Textured objects keep their full mesh (a file's low-poly variant has other UVs),
        except generated boards, whose variants share one box projection. A mesh drawn in
        its file's own materials keeps them (the stand-in has no parts). The bounding boxes
        of all items are measured at once (a frame's per-item numpy calls cost more than
        the arithmetic)."""
        fulls = [self.meshes.of(item) for item in items]
        out = list(fulls)
        picks = [
            k
            for k, (item, full) in enumerate(zip(items, fulls, strict=True))
            if not (
                item.floor
                or (item.material.texture is not None and item.rounding is None)
                or self.lod_pixels <= 0
                or uses_file_look(item, full)
            )
        ]
        if not picks:
            return out
        models = np.array([items[k].model for k in picks], dtype=np.float64)
        corners = np.array([fulls[k].corners for k in picks])
        boxes = np.einsum("nij,nkj->nki", models[:, :3, :3], corners) + models[:, None, :3, 3]
        ext = boxes.max(axis=1) - boxes.min(axis=1)
        radii = np.sqrt(np.einsum("ni,ni->n", ext, ext)) / 2
        offs = boxes.mean(axis=1) - view.eye
        dists = np.maximum(np.sqrt(np.einsum("ni,ni->n", offs, offs)) - radii, 1e-3)
        ppr = view.pixels_per_radian / self.detail_scale
        for k, radius, dist, cols in zip(
            picks,
            radii.tolist(),
            dists.tolist(),
            models[:, :3, :3].transpose(0, 2, 1).tolist(),
            strict=True,
        ):
            item, full = items[k], fulls[k]
            scale = (math.hypot(*cols[0]), math.hypot(*cols[1]), math.hypot(*cols[2]))
            if item.rounding is not None:
                # The low-poly board cuts each rounded corner by a chord, (1 - cos 45 deg)
                # of the radius inside the arc: keep the silhouette within a pixel of the
                # collider.
                sag = (1 - math.sqrt(0.5)) * board_radius(item.size, item.rounding)
                if sag / dist * ppr > LOD_SILHOUETTE_PIXELS:
                    continue
            if (
                radius / dist * ppr < self.lod_pixels
                or full.typical_edge(scale) / dist * ppr < LOD_EDGE_PIXELS
            ):
                out[k] = self.meshes.of(item, MeshDetail.CASTER)
        return out

    def set_frame_uniforms(self, prog: moderngl.Program, view: View, world: World) -> None:
        """The uniforms every scene program takes once a frame: camera, ambient, exposure (its
        light block reads the lights, written in linear light by the renderer before `draw`)."""
        set_uniform(prog, "u_view_proj", gl_bytes(view.view_proj))
        set_uniform(prog, "u_exposure", exposure_scale(world.render.exposure))
        set_uniform(prog, "u_eye", tuple(float(v) for v in view.eye))
        set_uniform(prog, "u_ambient", float(world.scene.ambient))
        set_uniform(prog, "u_albedo", ALBEDO_UNIT)

    def draw(
        self,
        parts: Sequence[Part[Key]],
        program: Callable[[Key], moderngl.Program],
        prepare: Callable[[moderngl.Program, Key], None],
    ) -> tuple[int, int]:
        """Draw `parts` with depth test: `program(key)` gives each part's program and
        `prepare(prog, key)` sets its per-frame uniforms. Returns (draws, triangles).

        Every program's and part's uniforms are set or packed before the first draw call:
        on a CPU rasterizer that call waits for the shadow maps still being drawn (it reads
        them), so this thread's work overlaps them instead of following them."""
        ctx = self.ctx
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        self.lights.buffer.bind_to_uniform_block(LIGHTS_BINDING)
        programs = [program(part.key) for part in parts]
        prepared: set[int] = set()
        for prog, part in zip(programs, parts, strict=True):
            if prog.glo not in prepared:  # with its first part's key
                prepare(prog, part.key)
                prepared.add(prog.glo)
        calls = self._calls(parts, programs)
        tris = 0
        for part, prog, (texture, values) in zip(parts, programs, calls, strict=True):
            texture.use(ALBEDO_UNIT)
            for member, data in values:
                member.write(data)
            cull_faces(ctx, "back" if part.mesh.closed else None)
            part.mesh.vao(self.res, prog).render(
                moderngl.TRIANGLES, vertices=part.count * 3, first=part.first * 3
            )
            tris += part.count
        return len(parts), tris

    def _calls(
        self, parts: Sequence[Part[Key]], programs: Sequence[moderngl.Program]
    ) -> list[tuple[moderngl.Texture, list[tuple[moderngl.Uniform, bytes]]]]:
        """Each part's albedo texture and its uniforms' bytes (those its program kept):
        the models' and normal matrices converted for all parts at once."""
        if not parts:
            return []
        models = np.array([part.item.model for part in parts], dtype=np.float64)
        # The normal matrix is the inverse transpose of the upper 3x3 (normals stay
        # perpendicular); GL reads columns, so the inverse's rows are written as they are.
        normal_bytes = np.ascontiguousarray(np.linalg.inv(models[:, :3, :3]), dtype=np.float32)
        model_bytes = np.ascontiguousarray(models.transpose(0, 2, 1), dtype=np.float32)
        out = []
        for k, (part, prog) in enumerate(zip(parts, programs, strict=True)):
            item, look, mat = part.item, part.look, part.item.material
            if look is not None and look.own:
                texture, color = look.texture or self.textures.white, look.color
            else:
                texture, color = self.textures.get(mat.texture), mat.color
            uv = floor_uv_scale(item.size) if item.floor else (1.0, 1.0)
            data = {
                "u_model": model_bytes[k].tobytes(),
                "u_normal_matrix": normal_bytes[k].tobytes(),
                "u_color": _FLOAT3.pack(*linear_rgb(color)),
                "u_ka": _FLOAT.pack(float(mat.ka)),
                "u_kd": _FLOAT.pack(float(mat.kd)),
                "u_ks": _FLOAT.pack(float(mat.ks)),
                "u_shininess": _FLOAT.pack(max(float(mat.shininess), 1e-3)),
                "u_uv_scale": _FLOAT2.pack(*uv),
            }
            out.append((texture, uniform_bytes(prog, data)))
        return out

    def end_frame(self) -> None:
        """Let the caches free what went unused, count the frame, and after the first one
        raise UserError for files that could not be used: at start a bad file is the
        user's scene, so stop with its message. Later (a texture picked at run time) the
        frame goes on and `problems()` reports it."""
        self.meshes.end_frame()
        self.textures.end_frame()
        self.frames += 1
        if self.frames == 1 and self.problems():
            raise UserError("; ".join(self.problems()))

    def problems(self) -> list[str]:
        """Messages for mesh and texture files that could not be used (meshes so named are
        not drawn, textures draw as their colour)."""
        return sorted({*self.meshes.failed.values(), *self.textures.failed.values()})

    def release(self) -> None:
        """Free every GL object made through `res`. If one of its framebuffers is bound,
        the default framebuffer (where there is one) is bound instead."""
        if self.ctx.screen is not None and self.res.owns(self.ctx.fbo):
            self.ctx.screen.use()
        self.res.release_all()
