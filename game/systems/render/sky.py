"""The backdrop behind the scene: the background colour, or a gradient sky over a ground.

`SkyMode.SOLID` is the background colour (the frame's clear colour, as given). With
`SkyMode.GRADIENT` a grid over the viewport at the far plane is drawn after the scene with
a LEQUAL depth test (only pixels nothing covers are shaded; shaders/sky.*): a sky from the
`horizon` colour to the `background` colour at the zenith with a glow toward the first
light, and a ground plane just below the floor that carries the floor's texture on, tinted
by the `ground` colour and by the light on it (tone-mapped like the scene, no shadows), and
fades into the horizon. Both renderers (this one and the benchmark baseline) draw it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache

import moderngl
import numpy as np

from game.assets.image import frozen
from game.config.schema import SkyMode
from game.systems.render.camera import floats3, gl_bytes
from game.systems.render.colour import linear_rgb, linear_to_srgb, tone_map
from game.systems.render.context import cpu_rasterizer
from game.systems.render.items import DrawItem
from game.systems.render.limits import ALBEDO_UNIT
from game.systems.render.programs import Programs, set_uniform
from game.systems.render.resources import Resources, StreamBuffer
from game.systems.render.scene import View, exposure_scale
from game.systems.render.shadows import light_direction
from game.systems.render.textures import TextureCache
from game.world.components import DirectionalLight
from game.world.world import World

#: The ground plane without a floor: its height, material terms and texture scale.
GROUND_Y = 0.0
DEFAULT_KA, DEFAULT_KD = 0.25, 0.7
#: Ground beyond this distance (m) is mostly haze: 1 - 1/e of the way to the horizon colour.
FOG_DISTANCE = 40.0
#: How bright the glow toward the first light is, per unit of its power.
GLOW = 0.35
#: The sky's grid of quads (columns, rows): its colours are computed per vertex.
GRID = (32, 24)


class Sky:
    """Draws the backdrop; the frame is cleared to the background colour first (display
    values, shown as given)."""

    def __init__(self, res: Resources, programs: Programs) -> None:
        self._res = res
        self._programs = programs
        #: The ground's own copies of the floor's textures: display values (no sRGB decode),
        #: no anisotropy (of a plane seen to the horizon that costs a CPU rasterizer many
        #: times the frame, and the distance it would sharpen is haze), trilinear but on a
        #: CPU rasterizer, which filters within the nearer mip level as for the floor.
        self.textures = TextureCache(res, 1.0, srgb=False, trilinear=not cpu_rasterizer(res.ctx))
        #: GRID[0] x GRID[1] quads over NDC -1..1, drawn through an index buffer that each
        #: frame holds only the cells the floor leaves uncovered.
        self._grid = StreamBuffer(res, ("2f", "in_ndc"))
        self._cells = StreamBuffer(res)
        #: The last `floor_cover`: its key (floor pose and size, view) and the cells.
        self._cover: tuple[bytes, np.ndarray] | None = None

    def floor_cover(self, floor: DrawItem, view_proj: np.ndarray) -> np.ndarray:
        """`cells_under_floor`, kept for the last floor and view: the renderer asks for it
        before its passes (how much of the frame is floor) and the sky again when drawing."""
        parts = (floor.model, floor.size, view_proj)
        key = b"".join(np.asarray(a, dtype=np.float64).tobytes() for a in parts)
        if self._cover is None or self._cover[0] != key:
            self._cover = (key, cells_under_floor(floor, view_proj))
        return self._cover[1]

    def draw(
        self, world: World, view: View, items: list[DrawItem], lights: Sequence[DirectionalLight]
    ) -> int:
        """Draw the sky and ground of `world`'s settings over the pixels the scene left empty
        (the bound target, its depth buffer holding the scene). `lights` are linear. Returns
        the draw count."""
        scene = world.scene
        if world.render.sky is not SkyMode.GRADIENT:
            return 0
        floor = next((it for it in items if it.floor), None)
        cells = grid_cells(*GRID)
        if floor is not None:
            cells = cells[~self.floor_cover(floor, view.view_proj)]
        if len(cells) == 0:
            return 0  # the floor fills the picture: nothing left empty
        ctx = self._res.ctx
        prog = self._programs.get("sky")
        if self._grid.buffer is None:
            self._grid.write(grid_points(*GRID).astype("f4").tobytes())
        self._cells.write(cells.astype("u4").tobytes())
        set_uniform(prog, "u_inv_view_proj", gl_bytes(np.linalg.inv(view.view_proj)))
        set_uniform(prog, "u_eye", tuple(float(v) for v in view.eye))
        set_uniform(prog, "u_zenith", linear_rgb(scene.background))
        set_uniform(prog, "u_horizon", linear_rgb(scene.horizon))
        glow_dir, glow = np.zeros(3), np.zeros(3)
        if lights:  # toward the first light
            glow_dir = -light_direction(lights[0])
            glow = np.asarray(lights[0].color) * lights[0].power * GLOW
        set_uniform(prog, "u_glow_dir", tuple(float(v) for v in glow_dir))
        set_uniform(prog, "u_glow", tuple(float(v) for v in glow))
        ka, kd = DEFAULT_KA, DEFAULT_KD
        ground_y, uv = GROUND_Y, (1.0, 0.0, 1.0, 0.0)
        path = None
        if floor is not None:
            ka, kd = float(floor.material.ka), float(floor.material.kd)
            ground_y, uv = _floor_frame(floor)
            path = floor.material.texture
        texture = self.textures.get(path)
        mean = self.textures.means.get(path) if path is not None else None
        set_uniform(prog, "u_ground_y", ground_y)
        set_uniform(prog, "u_ground_tint", ground_tint(world, lights, ka, kd, mean))
        set_uniform(prog, "u_ground_uv", uv)
        set_uniform(prog, "u_fog", math.log2(math.e) / FOG_DISTANCE)
        set_uniform(prog, "u_albedo", ALBEDO_UNIT)
        texture.use(ALBEDO_UNIT)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        ctx.depth_func = "<="
        self._grid.vao(prog, self._cells.buffer).render(moderngl.TRIANGLES, vertices=cells.size)
        ctx.depth_func = "<"
        self.textures.end_frame()
        return 1


@cache
def grid_points(nx: int, ny: int) -> np.ndarray:
    """The grid's (ny + 1) * (nx + 1) vertices in NDC, row by row from the bottom (made
    once per grid size and read-only: the cull reads them every frame)."""
    x, y = np.meshgrid(np.linspace(-1, 1, nx + 1), np.linspace(-1, 1, ny + 1))
    return frozen(np.stack([x.ravel(), y.ravel()], axis=-1), np.float64)


@cache
def grid_rays(nx: int, ny: int) -> tuple[np.ndarray, np.ndarray]:
    """The grid's vertices on the near and the far plane in homogeneous clip space (made
    once per grid size, read-only)."""
    ndc = grid_points(nx, ny)
    ones = np.ones(len(ndc))
    return frozen(np.c_[ndc, -ones, ones], np.float64), frozen(np.c_[ndc, ones, ones], np.float64)


@cache
def grid_cells(nx: int, ny: int) -> np.ndarray:
    """Each of the nx * ny cells' two triangles as 6 vertex indices into `grid_points`
    (made once per grid size, read-only)."""
    i = (np.arange(ny)[:, None] * (nx + 1) + np.arange(nx)[None, :]).ravel()
    return frozen(np.stack([i, i + 1, i + nx + 2, i, i + nx + 2, i + nx + 1], axis=-1), np.int64)


def ground_tint(
    world: World, lights: Sequence[DirectionalLight], ka: float, kd: float, mean: np.ndarray | None
) -> tuple[float, float, float]:
    """The display-value multiplier of the ground's texture: the display value of its mean
    colour lit like a matte floor with no shadows (ambient ka + kd times the lights'
    irradiance on a level surface), the ground colour, exposure and tone map, over the
    display value of that mean colour. (The sRGB encode is close to a power law, so
    scaling display values scales light nearly alike.)"""
    irradiance = np.zeros(3)
    for lt in lights:
        irradiance += np.asarray(lt.color) * lt.power * max(-float(light_direction(lt)[1]), 0.0)
    rs, scene = world.render, world.scene
    light = (float(scene.ambient) * ka + kd * irradiance) * np.asarray(linear_rgb(scene.ground))
    base = np.ones(3) if mean is None else np.clip(np.asarray(mean, dtype=np.float64), 1e-4, 1.0)
    shown = linear_to_srgb(tone_map(base * light * exposure_scale(rs.exposure), rs.tone_map))
    return floats3(shown / linear_to_srgb(base))


def cells_under_floor(floor: DrawItem, view_proj: np.ndarray) -> np.ndarray:
    """Which of the sky grid's cells the floor's top face covers entirely, so the backdrop
    would shade none of their pixels (yet cost a CPU rasterizer as much to depth-test them
    away as to shade them: 3.6 ms at 1280x720 either way): those whose four corners' view
    rays all hit the top face, in front of the eye and before the far plane. The face is
    convex, so its picture is too, and holding a cell's corners it holds the whole cell.
    An axis-aligned floor seen from above only (as `_floor_frame` assumes); for any other,
    no cell is said to be covered."""
    nx, ny = GRID
    none = np.zeros(nx * ny, dtype=bool)
    m = np.asarray(floor.model, dtype=np.float64)
    rows = m[:3, :3].tolist()
    if any(abs(rows[i][j]) > 1e-8 for i in range(3) for j in range(3) if i != j):
        return none  # (np.allclose to its diagonal, without its cost)
    cx, cy, cz = float(m[0, 3]), float(m[1, 3]), float(m[2, 3])
    sx, sy, sz = floor.size
    top = cy + sy / 2
    inv = np.linalg.inv(np.asarray(view_proj, dtype=np.float64))
    homogeneous = [rays @ inv.T for rays in grid_rays(nx, ny)]
    near, far = (h[:, :3] / h[:, 3:] for h in homogeneous)
    if np.any(near[:, 1] <= top):
        return none  # the eye at or under the top face
    ray = far - near
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (top - near[:, 1]) / ray[:, 1]
        hit = near + ray * t[:, None]
        on = (
            np.isfinite(t)
            & (t > 0.0)
            & (t < 1.0)  # before the far plane
            & (np.abs(hit[:, 0] - cx) <= sx / 2)
            & (np.abs(hit[:, 2] - cz) <= sz / 2)
        )
    return np.asarray(on[grid_cells(nx, ny)].all(axis=1), dtype=bool)


def _floor_frame(floor: DrawItem) -> tuple[float, tuple[float, float, float, float]]:
    """The ground's height (the floor slab's bottom) and the floor top face's texture
    mapping (one repeat a metre, `scene.floor_uv_scale`) as world x, z -> u, v, so the
    ground continues the floor's tiles."""
    m = floor.model
    cx, cy, cz = float(m[0, 3]), float(m[1, 3]), float(m[2, 3])
    sx, sy, sz = floor.size
    return cy - sy / 2, (1.0, sx / 2 - cx, -1.0, sz / 2 + cz)
