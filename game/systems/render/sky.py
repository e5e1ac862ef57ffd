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

import moderngl
import numpy as np

from game.config.schema import SkyMode
from game.systems.render.camera import gl_bytes
from game.systems.render.colour import linear_rgb, linear_to_srgb, tone_map
from game.systems.render.items import DrawItem
from game.systems.render.limits import ALBEDO_UNIT
from game.systems.render.programs import Programs, set_uniform
from game.systems.render.resources import Resources
from game.systems.render.scene import View, exposure_scale
from game.systems.render.shadows import light_direction
from game.systems.render.textures import ImageLoader, TextureCache, default_loader
from game.world.components import DirectionalLight, RenderSettings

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
    """Draws the backdrop; `clear_color` is what the frame is cleared to first."""

    def __init__(
        self, res: Resources, programs: Programs, image_loader: ImageLoader = default_loader
    ) -> None:
        self._res = res
        self._programs = programs
        #: The ground's own copies of the floor's textures: display values (no sRGB decode),
        #: trilinear, no anisotropy (of a plane seen to the horizon that costs a CPU
        #: rasterizer many times the frame, and the distance it would sharpen is haze).
        self.textures = TextureCache(res, 1.0, image_loader, srgb=False)
        self._vao: moderngl.VertexArray | None = None

    @staticmethod
    def clear_color(rs: RenderSettings) -> tuple[float, float, float, float]:
        """The clear colour: the background (display values, shown as given)."""
        bg = rs.background
        return (float(bg[0]), float(bg[1]), float(bg[2]), 1.0)

    def draw(
        self,
        rs: RenderSettings,
        view: View,
        items: Sequence[DrawItem],
        lights: Sequence[DirectionalLight],
    ) -> int:
        """Draw the sky and ground over the pixels the scene left empty (the bound target,
        its depth buffer holding the scene). `lights` are linear. Returns the draw count."""
        if rs.sky is not SkyMode.GRADIENT:
            return 0
        ctx = self._res.ctx
        prog = self._programs.get("sky")
        if self._vao is None:
            self._vao = self._grid(prog)
        floor = next((it for it in items if it.floor), None)
        set_uniform(prog, "u_inv_view_proj", gl_bytes(np.linalg.inv(view.view_proj)))
        set_uniform(prog, "u_eye", tuple(float(v) for v in view.eye))
        set_uniform(prog, "u_zenith", linear_rgb(rs.background))
        set_uniform(prog, "u_horizon", linear_rgb(rs.horizon))
        if lights:
            first = lights[0]
            set_uniform(prog, "u_glow_dir", tuple(float(v) for v in -light_direction(first)))
            glow = np.asarray(first.color) * first.power * GLOW
            set_uniform(prog, "u_glow", tuple(float(v) for v in glow))
        else:
            set_uniform(prog, "u_glow_dir", (0.0, 0.0, 0.0))
            set_uniform(prog, "u_glow", (0.0, 0.0, 0.0))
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
        set_uniform(prog, "u_ground_tint", ground_tint(rs, lights, ka, kd, mean))
        set_uniform(prog, "u_ground_uv", uv)
        set_uniform(prog, "u_fog", math.log2(math.e) / FOG_DISTANCE)
        set_uniform(prog, "u_albedo", ALBEDO_UNIT)
        texture.use(ALBEDO_UNIT)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        ctx.depth_func = "<="
        self._vao.render(moderngl.TRIANGLES)
        ctx.depth_func = "<"
        self.textures.end_frame()
        return 1

    def release(self) -> None:
        self._res.release(self._vao)
        self._vao = None

    def _grid(self, prog: moderngl.Program) -> moderngl.VertexArray:
        """GRID[0] x GRID[1] quads over NDC -1..1."""
        nx, ny = GRID
        x, y = np.meshgrid(np.linspace(-1, 1, nx + 1), np.linspace(-1, 1, ny + 1))
        vbo = self._res.buffer(np.stack([x, y], axis=-1).astype("f4").tobytes())
        i = np.arange(ny)[:, None] * (nx + 1) + np.arange(nx)[None, :]
        quads = np.stack([i, i + 1, i + nx + 2, i, i + nx + 2, i + nx + 1], axis=-1)
        ibo = self._res.buffer(quads.astype("u4").tobytes())
        return self._res.vertex_array(prog, [(vbo, "2f", "in_ndc")], ibo)


def ground_tint(
    rs: RenderSettings,
    lights: Sequence[DirectionalLight],
    ka: float,
    kd: float,
    mean: np.ndarray | None,
) -> tuple[float, float, float]:
    """The display-value multiplier of the ground's texture: the display value of its mean
    colour lit like a matte floor with no shadows (ambient ka + kd times the lights'
    irradiance on a level surface), the ground colour, exposure and tone map, over the
    display value of that mean colour. (The sRGB encode is close to a power law, so
    scaling display values scales light nearly alike.)"""
    irradiance = np.zeros(3)
    for lt in lights:
        irradiance += np.asarray(lt.color) * lt.power * max(-float(light_direction(lt)[1]), 0.0)
    light = (float(rs.ambient) * ka + kd * irradiance) * np.asarray(linear_rgb(rs.ground))
    base = np.ones(3) if mean is None else np.clip(np.asarray(mean, dtype=np.float64), 1e-4, 1.0)
    shown = linear_to_srgb(tone_map(base * light * exposure_scale(rs.exposure), rs.tone_map))
    tint = shown / linear_to_srgb(base)
    return (float(tint[0]), float(tint[1]), float(tint[2]))


def _floor_frame(floor: DrawItem) -> tuple[float, tuple[float, float, float, float]]:
    """The ground's height (the floor slab's bottom) and the floor top face's texture
    mapping (one repeat a metre, `scene.floor_uv_scale`) as world x, z -> u, v, so the
    ground continues the floor's tiles."""
    m = floor.model
    cx, cy, cz = float(m[0, 3]), float(m[1, 3]), float(m[2, 3])
    sx, sy, sz = floor.size
    return cy - sy / 2, (1.0, sx / 2 - cx, -1.0, sz / 2 + cz)
