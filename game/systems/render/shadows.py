"""Shadow maps: one depth map per directional light, plus floor-space shadow masks.

Depth maps: the casters (low-poly variants, in world space in one batch) are drawn from
each light through an orthographic projection fitted tightly to the casters' extent in
light space, with a margin of a few texels so the map's border is always empty (lit).
Back faces only (front faces culled) where casters are closed, a slope-scaled polygon
offset, and a normal offset applied to receivers in the main pass keep acne away. Each map
is a depth texture of its own, or, where the context has too few texture units for one a
light, a tile of a texture shared with others (`limits.shadow_layout`).

Floor masks: the floor is a plane, so a floor point is in a light's shadow exactly when a
caster covers it once projected along the light onto that plane. Those projections are
rasterized into floor-space RGBA8 textures, LIGHTS_PER_MASK lights per texture, so floor
fragments (most of the picture) read all their lights' visibility with one fetch per tap.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import moderngl
import numpy as np

from game.systems.render.camera import NDC_TO_UNIT, box_corners, look_from, orthos, transform_points
from game.systems.render.frame import cull_faces
from game.systems.render.items import FloorPlane
from game.systems.render.limits import LIGHTS_PER_MASK, PCF_REACH_TEXELS, ShadowLayout, mask_groups
from game.systems.render.meshes import GpuMesh
from game.systems.render.programs import Programs, set_uniform
from game.systems.render.resources import Resources, StreamBuffer, TargetSet
from game.world.components import DirectionalLight

#: Texels kept empty around each map's fitted extent (PCF reaches 1.5 texels out).
MARGIN_TEXELS = 3
#: glPolygonOffset(factor, units) in the shadow pass: slope-scaled plus a constant.
POLYGON_OFFSET = (1.5, 2.0)
#: Receivers move this many shadow texels along their normal (scaled by 1 - N.L).
NORMAL_OFFSET_TEXELS = 1.0
#: Largest floor mask or floor light map side in texels (beyond it the texel grows).
MAX_TEXELS = 4096
#: Lights travelling more horizontally than this do not light the floor enough to matter.
MIN_DOWNWARD = 0.02
#: Fitted texels are rounded up to a power of this, and fitted extents start on a whole
#: texel: while the casters move a little the texel grid stays where it was, so shadow
#: edges do not crawl from frame to frame (the grid moves only when the size steps, 6 %).
TEXEL_STEP = 2.0 ** (1.0 / 12.0)


def fitted_texel(span: float, texels: int) -> float:
    """A stable texel for `span` metres in a map `texels` wide, leaving room for the margins
    and for the up-to-one texel that starting on a whole texel adds: the smallest power of
    TEXEL_STEP at least that wide."""
    texel = span / max(texels - 2 * MARGIN_TEXELS - 1, 1)
    return TEXEL_STEP ** math.ceil(math.log(max(texel, 1e-9), TEXEL_STEP) - 1e-9)


def snap_extent(lo: float, hi: float, texel: float) -> tuple[float, int]:
    """The extent lo..hi started on a whole texel and padded by MARGIN_TEXELS each side:
    (first edge, texels across)."""
    start = math.floor(lo / texel) * texel
    return start - MARGIN_TEXELS * texel, math.ceil((hi - start) / texel) + 2 * MARGIN_TEXELS


def light_directions(lights: Sequence[DirectionalLight]) -> np.ndarray:
    """(L, 3): each light's unit travel direction (a zero vector gives straight down), in
    plain float operations: numpy.linalg calls in the frame loop measured ~0.5 ms each
    while the rasterizer threads were busy."""
    d = np.array([lt.direction for lt in lights], dtype=np.float64).reshape(-1, 3)
    n = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])
    out = d / np.where(n > 0, n, 1.0)[:, None]
    out[n <= 0] = (0.0, -1.0, 0.0)
    return out


def light_direction(light: DirectionalLight) -> np.ndarray:
    """One light's unit travel direction: `light_directions` of one light, in plain float
    operations (ten times faster than on arrays for one light)."""
    x, y, z = (float(c) for c in light.direction)
    n = math.sqrt(x * x + y * y + z * z)
    return np.array([x / n, y / n, z / n]) if n > 0 else np.array([0.0, -1.0, 0.0])


@dataclass(frozen=True)
class LightFits:
    """Lights' orthographic projections fitted to the casters (`fit_lights`)."""

    #: (L, 4, 4) world -> NDC per light.
    view_proj: np.ndarray
    #: Texel size in metres per light.
    texels: list[float]
    #: The viewport (w, h) per light within its size x size map that its extent fills.
    used: list[tuple[int, int]]


def fit_lights(directions: np.ndarray, points: np.ndarray, size: int) -> LightFits:
    """Fit each light's orthographic projection to `points` with square texels.

    The shorter axis uses fewer texels instead of finer ones (`used`), so no rasterizer
    work buys unneeded resolution. All lights at once: one stacked transform of the points
    and one min/max; only the few scalars of each light's snapping are per light.
    """
    views = look_from(directions)
    v = np.matmul(points[None], views[:, :3, :3].transpose(0, 2, 1)) + views[:, None, :3, 3]
    lo, hi = v.min(axis=1), v.max(axis=1)
    spans = np.max(np.maximum(hi[:, :2] - lo[:, :2], 1e-3), axis=1).tolist()
    box = np.zeros((6, len(views)))
    texels: list[float] = []
    used: list[tuple[int, int]] = []
    for k, (span, low, high) in enumerate(zip(spans, lo.tolist(), hi.tolist(), strict=True)):
        texel = fitted_texel(span, size)
        x0, nx = snap_extent(low[0], high[0], texel)
        y0, ny = snap_extent(low[1], high[1], texel)
        nx, ny = min(nx, size), min(ny, size)
        pad = 1e-3 + 0.01 * (high[2] - low[2])
        box[:, k] = (x0, x0 + nx * texel, y0, y0 + ny * texel, -high[2] - pad, -low[2] + pad)
        texels.append(texel)
        used.append((nx, ny))
    return LightFits(np.matmul(orthos(box), views), texels, used)


def sub_rects(viewports: Sequence[tuple[int, int]], size: int) -> np.ndarray:
    """(L, 4, 4): NDC -> (u, v, depth) in 0..1 for each fitted viewport in its map's
    lower-left corner."""
    scale = np.zeros((len(viewports), 4, 4))
    used = np.asarray(viewports, dtype=np.float64).reshape(-1, 2)
    scale[:, 0, 0], scale[:, 1, 1] = used[:, 0] / size, used[:, 1] / size
    scale[:, 2, 2] = scale[:, 3, 3] = 1.0
    return scale @ NDC_TO_UNIT


@dataclass
class LightShadow:
    """What the main pass needs of one light's depth map (the texture and tile it is in
    follow from `ShadowMaps.layout`)."""

    #: world -> (u, v, depth) in 0..1 of the texture
    matrix: np.ndarray = field(default_factory=lambda: np.eye(4))
    #: Texel size in metres.
    texel: float = 0.0
    #: (u0, v0, u1, v1): where look-ups are clamped in a shared texture (its tile's
    #: fitted extent less PCF_REACH_TEXELS, so they never read a neighbouring tile).
    clamp: tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0)


@dataclass
class Target:
    """A texture and its framebuffer: a depth texture holding one light's map or several as
    tiles, or a floor mask with the floor area it covers."""

    texture: moderngl.Texture
    fbo: moderngl.Framebuffer
    #: A mask's x0, z0, 1/width, 1/depth of the floor area covered.
    rect: tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0)


def bind_units(targets: Sequence[Target], unit: int) -> bytes:
    """Bind the targets' textures to texture units `unit`, `unit` + 1, ...; returns those
    units as a sampler array uniform's bytes."""
    for i, target in enumerate(targets):
        target.texture.use(unit + i)
    return np.arange(unit, unit + len(targets), dtype="i4").tobytes()


class ShadowMaps(TargetSet[Target]):
    """Depth maps for the lights, laid out by a ShadowLayout (textures allocated as needed,
    freed when lights go or the size or layout changes); `size` is a map's side in texels
    (a shared texture is `layout.cols` maps wide)."""

    def __init__(self, res: Resources, programs: Programs) -> None:
        super().__init__(res, self._new_texture)
        self._programs = programs
        self.layout = ShadowLayout(0, 1, 1, 1)
        #: One per light drawn with shadows, in light order.
        self.lights: list[LightShadow] = []

    def _new_texture(self, size: int) -> tuple[Target, tuple[object, ...]]:
        tex = self._res.depth_texture((size * self.layout.cols, size * self.layout.rows))
        tex.compare_func = "<="
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        tex.repeat_x = tex.repeat_y = False
        fbo = self._res.framebuffer(depth_attachment=tex)
        return Target(tex, fbo), (fbo, tex)

    def update(
        self, casters: CasterCache, lights: list[DirectionalLight], size: int, layout: ShadowLayout
    ) -> int:
        """Fit each light to the casters and render its depth map (`layout` holds them all:
        `lights` has at most `layout.lights` lights). A texture whose lights' directions, map
        size, layout and casters (their `version`) are those it was drawn with keeps its
        maps and their matrices, neither cleared nor drawn. Returns how many textures were
        drawn."""
        ctx = self._res.ctx
        if (layout.cols, layout.rows) != (self.layout.cols, self.layout.rows):
            self.resize(0)
        self.layout = layout
        self.ensure(layout.textures, size)
        targets = self.items
        per = layout.per_texture
        dirs = light_directions(lights)
        todo = self.stale(
            [
                (casters.version, size, layout, dirs[i * per : (i + 1) * per].tobytes())
                for i in range(len(targets))
            ]
        )
        del self.lights[len(lights) :]
        self.lights += [LightShadow() for _ in range(len(self.lights), len(lights))]
        if not todo:
            return 0
        cols, rows = layout.cols, layout.rows
        redraw = [i for i in range(len(lights)) if layout.tile(i)[0] in todo]
        tiles = [layout.tile(i) for i in redraw]
        ctx.enable(moderngl.DEPTH_TEST)  # depth writes happen only with the test on
        ctx.depth_func = "<"
        ctx.polygon_offset = POLYGON_OFFSET
        for index in todo:
            targets[index].fbo.use()
            targets[index].fbo.clear(depth=1.0)
        if casters.box is not None:
            fits = fit_lights(dirs[redraw], casters.corners, size)
            prog = self._programs.get("shadow_depth")
            matrices = sub_rects(fits.used, size) @ fits.view_proj
            if per > 1:
                matrices = np.array([tile_matrix(c, r, cols, rows) for _, c, r in tiles]) @ matrices
            # Every light's view-projection as the shader takes it, converted in one go.
            vp_bytes = np.ascontiguousarray(fits.view_proj.transpose(0, 2, 1), dtype=np.float32)
            for k, i in enumerate(redraw):
                index, col, row = tiles[k]
                used = fits.used[k]
                ls = self.lights[i]
                ls.texel = fits.texels[k]
                ls.matrix = matrices[k]
                if per > 1:
                    ls.clamp = tile_clamp(col, row, used, size, cols, rows)
                targets[index].fbo.use()
                ctx.viewport = (col * size, row * size, *used)
                set_uniform(prog, "u_light_view_proj", vp_bytes[k].tobytes())
                # Closed casters draw back faces only (front faces culled), open ones both.
                casters.draw(prog, True, cull="front")
                casters.draw(prog, False)
        ctx.polygon_offset = (0.0, 0.0)
        ctx.cull_face = "back"
        return len(todo)

    def attach(self, prog: moderngl.Program, unit: int) -> None:
        """Bind the depth textures from texture unit `unit` on and point `prog` at them."""
        size = max(self.size, 1)
        set_uniform(prog, "u_shadow", bind_units(self.items, unit))
        set_uniform(
            prog, "u_shadow_texel", (1 / (size * self.layout.cols), 1 / (size * self.layout.rows))
        )

    def release(self) -> None:
        super().release()
        self.lights = []


def tile_matrix(col: int, row: int, cols: int, rows: int) -> np.ndarray:
    """A tile's (u, v) in 0..1 -> the shared texture's, for tile (col, row) of cols x rows."""
    m = np.eye(4)
    m[0, 0], m[1, 1] = 1.0 / cols, 1.0 / rows
    m[0, 3], m[1, 3] = col / cols, row / rows
    return m


def tile_clamp(
    col: int, row: int, used: tuple[int, int], size: int, cols: int, rows: int
) -> tuple[float, float, float, float]:
    """(u0, v0, u1, v1) in the shared texture: the tile's fitted viewport `used` (from its
    lower-left corner) less PCF_REACH_TEXELS, so clamped look-ups read only its margin."""
    w, h = size * cols, size * rows
    x0, y0 = col * size, row * size
    r = PCF_REACH_TEXELS
    return ((x0 + r) / w, (y0 + r) / h, (x0 + used[0] - r) / w, (y0 + used[1] - r) / h)


def footprints(
    directions: np.ndarray, lo: np.ndarray, hi: np.ndarray, floor_y: float
) -> np.ndarray:
    """(L, 4): the (x0, z0, x1, z1) the box lo..hi covers on the floor, projected along
    each light, all lights at once; rows of NaN for lights that do not travel down enough
    to reach the floor."""
    d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
    corners = box_corners(lo, hi)
    down = d[:, 1] <= -MIN_DOWNWARD
    t = np.maximum(corners[:, 1] - floor_y, 0.0)[None, :] / np.where(down, -d[:, 1], 1.0)[:, None]
    xz = (corners[None] + t[:, :, None] * d[:, None, :])[:, :, [0, 2]]
    out = np.concatenate([xz.min(axis=1), xz.max(axis=1)], axis=1)
    out[~down] = np.nan
    return out


def fit_floor(
    dirs: np.ndarray, casters: CasterCache, floor: FloorPlane, texels: int
) -> tuple[tuple[float, float], tuple[int, int], float]:
    """The floor area the lights' footprints of the casters' box cover (their union that
    lands on the floor, clipped to it; the whole floor when none does), at most `texels`
    square texels along each side (stable ones, as for the depth maps): its corner (x, z),
    its texels (nx, nz) and a texel's side."""
    lo, hi = casters.box or (np.zeros(3), np.zeros(3))
    x0, z0, x1, z1 = floor.x0, floor.z0, floor.x1, floor.z1
    if len(dirs):
        boxes = footprints(dirs, lo, hi, floor.y)
        low = np.maximum(boxes[:, :2], (floor.x0, floor.z0))
        high = np.minimum(boxes[:, 2:], (floor.x1, floor.z1))
        keep = (high > low).all(axis=1)  # NaN rows (lights that miss the floor) fail it
        if keep.any():
            x0, z0 = low[keep].min(axis=0).tolist()
            x1, z1 = high[keep].max(axis=0).tolist()
    texel = fitted_texel(max(x1 - x0, z1 - z0, 1e-3), texels)
    left, nx = snap_extent(x0, x1, texel)
    near, nz = snap_extent(z0, z1, texel)
    return (left, near), (min(nx, texels), min(nz, texels)), texel


class CasterCache:
    """The casters' triangles in world space in one batch on the GPU (closed casters'
    triangles first, then the open ones'), rebuilt only when a caster's mesh or model
    matrix changed since the last `update`, with its vertex arrays for the depth and floor
    passes. `version` counts the rebuilds: the shadow passes key what they keep on it."""

    def __init__(self, res: Resources) -> None:
        self._ctx = res.ctx
        self._vertices = StreamBuffer(res, ("3f", "in_position"))
        self._indices = StreamBuffer(res)
        self.n_closed = 0
        self.n_open = 0
        #: World-space corners of each caster's bounding box (what light frusta are fitted to).
        self.corners = np.zeros((0, 3))
        self.version = 0
        #: The batch's world box (lo, hi), None when no caster has a triangle.
        self.box: tuple[np.ndarray, np.ndarray] | None = None
        self._meshes: tuple[object, ...] = ()
        self._models: np.ndarray | None = None

    def update(self, casters: Sequence[tuple[GpuMesh, np.ndarray]]) -> None:
        """Take this frame's casters (mesh, model), rebuilding the batch if they changed."""
        meshes = tuple(mesh for mesh, _ in casters)
        models = np.array([model for _, model in casters]).reshape(-1, 4, 4)
        same_meshes = len(meshes) == len(self._meshes) and all(
            a is b for a, b in zip(meshes, self._meshes, strict=True)
        )
        if same_meshes and self._models is not None and np.array_equal(models, self._models):
            return
        pos = [transform_points(model, mesh.positions) for mesh, model in casters]
        corners = [transform_points(model, mesh.corners) for mesh, model in casters]
        self.corners = np.concatenate(corners) if corners else np.zeros((0, 3))
        if not same_meshes:  # the triangles stay while the meshes do (only poses move)
            self._write_indices(meshes)
        empty = self.n_closed + self.n_open == 0
        self.box = None if empty else (self.corners.min(axis=0), self.corners.max(axis=0))
        if not empty:
            self._vertices.write(np.ascontiguousarray(np.concatenate(pos), dtype="f4").tobytes())
        self._meshes, self._models = meshes, models
        self.version += 1

    def _write_indices(self, meshes: Sequence[GpuMesh]) -> None:
        """The batch's triangles for these meshes' vertices laid end to end: the closed
        meshes' first, then the open ones'."""
        tris: tuple[list[np.ndarray], list[np.ndarray]] = ([], [])  # open, closed
        base = 0
        for mesh in meshes:
            tris[mesh.closed].append(mesh.indices + base)
            base += len(mesh.positions)
        open_, closed = (np.concatenate(t) if t else np.zeros((0, 3), dtype="u4") for t in tris)
        self.n_closed, self.n_open = len(closed), len(open_)
        if len(closed) + len(open_):
            idx = np.ascontiguousarray(np.concatenate([closed, open_]), dtype="u4")
            self._indices.write(idx.tobytes())

    def draw(
        self, prog: moderngl.Program, closed: bool | None, instances: int = -1, cull: str = "back"
    ) -> None:
        """Draw the closed casters' triangles with `cull` faces culled (a closed caster's
        faces of one orientation alone cover its whole projection), or the open ones' with
        both faces, or (`closed` None) all of them in one draw with both faces; nothing where
        there are none."""
        count, first = {
            True: (self.n_closed, 0),
            False: (self.n_open, self.n_closed),
            None: (self.n_closed + self.n_open, 0),
        }[closed]
        if not count:
            return
        cull_faces(self._ctx, cull if closed else None)
        self._vertices.vao(prog, self._indices.buffer).render(
            moderngl.TRIANGLES, vertices=count * 3, first=first * 3, instances=instances
        )


class FloorMasks(TargetSet[Target]):
    """Floor-space visibility for up to LIGHTS_PER_MASK lights per RGBA8 texture (`groups`)."""

    def __init__(self, res: Resources, programs: Programs) -> None:
        super().__init__(res, self._new_group)
        self._programs = programs

    @property
    def groups(self) -> list[Target]:
        return self.items

    def _new_group(self, size: int) -> tuple[Target, tuple[object, ...]]:
        tex = self._res.target_texture((size, size))
        fbo = self._res.framebuffer([tex])
        return Target(tex, fbo), (fbo, tex)

    def update(
        self, casters: CasterCache, lights: list[DirectionalLight], floor: FloorPlane, size: int
    ) -> int:
        """Fit and draw each group's mask (a mask whose lights, floor, size and casters are
        unchanged is kept, as for ShadowMaps.update). Returns masks drawn."""
        ctx = self._res.ctx
        self.ensure(mask_groups(len(lights)), min(size, MAX_TEXELS))
        every = light_directions(lights)
        group_dirs = [every[g : g + LIGHTS_PER_MASK] for g in range(0, len(every), LIGHTS_PER_MASK)]
        todo = self.stale([(casters.version, self.size, floor, d.tobytes()) for d in group_dirs])
        if not todo:
            return 0
        prog = self._programs.get("floor_mask", {"MIN_DOWNWARD": repr(MIN_DOWNWARD)})
        ctx.disable(moderngl.CULL_FACE | moderngl.DEPTH_TEST)
        ctx.enable(moderngl.BLEND)
        ctx.blend_equation = (moderngl.MIN, moderngl.MIN)
        for g in todo:
            group, dirs = self.groups[g], group_dirs[g]
            (left, near), _, texel = fit_floor(dirs, casters, floor, self.size)
            group.rect = (left, near, 1.0 / (self.size * texel), 1.0 / (self.size * texel))
            group.fbo.use()
            group.fbo.clear(1.0, 1.0, 1.0, 1.0)
            if casters.box is None:
                continue
            # The shader drops lights that travel upward or grazing (see floor_mask.vert).
            safe = np.zeros((LIGHTS_PER_MASK, 3))
            safe[:, 1] = 1.0
            safe[: len(dirs)] = dirs
            set_uniform(prog, "u_dirs", safe.astype("f4").tobytes())
            set_uniform(prog, "u_floor_y", floor.y)
            set_uniform(prog, "u_rect", group.rect)
            casters.draw(prog, True, len(dirs))
            casters.draw(prog, False, len(dirs))
        ctx.blend_equation = (moderngl.FUNC_ADD, moderngl.FUNC_ADD)
        ctx.disable(moderngl.BLEND)
        return len(todo)

    def attach(self, prog: moderngl.Program, unit: int) -> None:
        """Bind the masks from texture unit `unit` on and point `prog` at them."""
        texel = 1.0 / max(self.size, 1)
        set_uniform(prog, "u_mask", bind_units(self.groups, unit))
        set_uniform(prog, "u_mask_rect", np.array([g.rect for g in self.groups], "f4").tobytes())
        set_uniform(prog, "u_mask_texel", (texel, texel))
