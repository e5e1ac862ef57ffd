"""Floor light map: the floor's shadowed diffuse irradiance from every light in one texture.

On the floor plane N is constant, so a point's diffuse light sum_l vis_l * radiance_l *
max(N.L_l, 0) varies only through the visibilities. The map holds that sum divided by its
unshadowed value E0 (per channel, so RGBA8 holds it: llvmpipe filters 8-bit textures on a
fast path, half floats cost the floor ~2 core-ms more a frame). It is cleared to 1 and each
light's casters, projected along it onto the floor (as for FloorMasks), subtract that
light's share once (floor_light.vert says how "once" is kept). PCF is linear, so filtering
this map equals filtering every light's visibility and summing the weighted results: the
floor's shading reads one texture per tap whatever the light count.

The floor's PCF taps (K x K, one texel apart) are linear too: for an even K the map is
prefiltered once it is drawn (shaders/floor_light_filter.frag), so each floor pixel reads
one tap instead of K^2, where that is worth it (`worth_prefiltering`: the prefilter costs
about PREFILTER_TEXEL_COST floor taps a texel). At 1280x720 (the default view: about 700k
floor pixels against 250k texels) the frame costs 5 % less CPU time on llvmpipe; at render
scale 0.5 (175k floor pixels) or in a small window the floor reads its K^2 taps.

Only for a floor without specular (ks = 0), whose light does not depend on the viewer;
a shiny floor keeps the per-light FloorMasks.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from game.config.schema import MAX_LIGHTS
from game.systems.render.camera import floats3
from game.systems.render.frame import OffscreenTarget, bind, draw_screen
from game.systems.render.items import FloorPlane
from game.systems.render.programs import Programs, set_uniform
from game.systems.render.resources import Resources
from game.systems.render.shadows import (
    MAX_TEXELS,
    MIN_DOWNWARD,
    CasterCache,
    fit_floor,
    light_directions,
)
from game.world.components import DirectionalLight

#: The light map's texels along its longer side, per depth-map texel (`shadow_map_size`).
#: The floor is most of the picture and the map is one texture for every light, so it
#: pays to make it finer: at 512 texels the follow view's map had 17.5 mm texels, wider
#: than a rod (16 mm), and the rods' shadows broke into dashes; at 2x they are lines, for
#: about 1 ms of a 38 ms frame (1280x720, 2 lights, swings moving, llvmpipe).
RESOLUTION = 2
#: Texture sides grow in steps of this many texels, so small changes reuse the texture.
GRANULE = 128
#: What one texel of the prefilter costs, in floor taps saved (llvmpipe, 1280x720, the
#: default view, one thread: the prefilter's pass 7.9 ns a texel, a floor pixel's three
#: saved taps 7.6 ns together).
PREFILTER_TEXEL_COST = 3.2
#: Hysteresis of that choice: the floor's pixels must pass the balance point by this
#: fraction before the map switches between prefiltered and raw.
PREFILTER_BAND = 0.15


def worth_prefiltering(pcf: int, floor_pixels: float, texels: int) -> bool:
    """Whether prefiltering a map of `texels` for `pcf` taps (an even side of them) saves
    more floor taps than it costs, with `floor_pixels` of floor on screen."""
    side = math.isqrt(pcf)
    if side % 2 or side * side != pcf:
        return False
    return floor_pixels * (pcf - 1) > PREFILTER_TEXEL_COST * texels * (side // 2) ** 2


class FloorLight:
    """One RGBA8 map of the floor's shadowed irradiance / `unshadowed` (rgb), up to
    MAX_LIGHTS lights (each a depth layer of its pass: see floor_light.vert)."""

    def __init__(self, res: Resources, programs: Programs) -> None:
        self._res = res
        self._programs = programs
        #: The map (with a depth buffer: see floor_light.vert), and the map prefiltered for
        #: the floor's taps (an even side of them).
        self._map = OffscreenTarget(res)
        self._filtered = OffscreenTarget(res)
        #: Whether `filtered` holds the current map prefiltered (the floor reads it).
        self.prefiltered = False
        #: The texture's size in texels (it is reused while the used part fits).
        self.capacity: tuple[int, int] = (0, 0)
        #: Texels the current frame uses, from the texture's corner.
        self.used: tuple[int, int] = (0, 0)
        #: x0, z0, 1/width, 1/depth: floor (x, z) -> texture uv (the used part and beyond).
        self.rect: tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0)
        #: Texel size in metres.
        self.texel = 0.0
        #: Unshadowed irradiance E0 (rgb): the map's 1.0, where no caster falls.
        self.unshadowed: tuple[float, float, float] = (0.0, 0.0, 0.0)
        #: What the map was last drawn from (`update`), None before the first.
        self._drawn: tuple[object, ...] | None = None

    @property
    def texture(self) -> moderngl.Texture | None:
        """The map (None before the first `update` and after `release`)."""
        return self._map.color

    @property
    def filtered(self) -> moderngl.Texture | None:
        """The map prefiltered for the floor's taps (an even side of them), once drawn."""
        return self._filtered.color

    @property
    def sampled(self) -> moderngl.Texture | None:
        """The texture the floor reads: the prefiltered map where there is one."""
        return self.filtered if self.prefiltered else self.texture

    def update(
        self,
        casters: CasterCache,
        lights: list[DirectionalLight],
        floor: FloorPlane,
        size: int,
        pcf: int = 4,
        floor_pixels: float = math.inf,
    ) -> bool:
        """Fit the map to the lights' caster footprints on the floor and render it. With
        the same casters (their `version`), lights, floor and size as last time the map is
        kept as it is. `pcf` is the floor's taps (1, 4, 9 or 16) and `floor_pixels` about
        how many pixels the floor covers: the map is prefiltered for the taps where that is
        worth it (module docstring). Returns whether it was drawn."""
        dirs = light_directions(lights)
        colours = np.array([lt.color for lt in lights], dtype=np.float64).reshape(-1, 3)
        powers = np.array([lt.power for lt in lights], dtype=np.float64)
        fit = fit_floor(dirs, casters, floor, min(RESOLUTION * size, MAX_TEXELS))
        # The pixel estimate moves with the camera: a band around the balance point keeps
        # the floor from swapping between one tap and K^2 taps from frame to frame.
        band = 1.0 + PREFILTER_BAND if self.prefiltered else 1.0 / (1.0 + PREFILTER_BAND)
        taps = pcf if worth_prefiltering(pcf, floor_pixels * band, fit[1][0] * fit[1][1]) else 1
        key = (casters.version, size, taps, floor, np.c_[dirs, colours, powers].tobytes())
        if self.texture is not None and key == self._drawn:
            return False
        terms = (colours * powers[:, None] * np.maximum(-dirs[:, 1], 0.0)[:, None]).astype("f4")
        self.unshadowed = floats3(terms.sum(axis=0))
        (left, near), self.used, self.texel = fit
        self._ensure(self.used)  # (may make a new texture, forgetting the key)
        cw, ch = self.capacity
        self.rect = (left, near, 1.0 / (cw * self.texel), 1.0 / (ch * self.texel))
        self._drawn = key
        fbo = self._map.fbo
        assert fbo is not None
        bind(self._res.ctx, fbo, (0, 0, *self.used))
        # The whole texture: llvmpipe clears a whole surface on a fast path and a part of
        # one by drawing it (0.3 ms of a core here), and texels beyond the used part, which
        # the prefilter's last blocks reach, then hold the lit margin too.
        fbo.clear(1.0, 1.0, 1.0, 0.0, depth=1.0)
        if casters.box is not None:
            self._draw(casters, dirs, terms, floor)
        self.prefilter(taps)
        return True

    def _draw(
        self, casters: CasterCache, dirs: np.ndarray, terms: np.ndarray, floor: FloorPlane
    ) -> None:
        """Subtract each light's share where its casters fall (the bound map's viewport)."""
        ctx = self._res.ctx
        prog = self._programs.get("floor_light", {"MIN_DOWNWARD": repr(MIN_DOWNWARD)})
        pad = np.zeros((2, MAX_LIGHTS, 3), dtype="f4")
        pad[0, : len(dirs)] = dirs.astype("f4")
        pad[1, : len(terms)] = terms / np.maximum(terms.sum(axis=0), 1e-12)
        set_uniform(prog, "u_dirs", pad[0].tobytes())
        set_uniform(prog, "u_terms", pad[1].tobytes())
        set_uniform(prog, "u_lights", len(dirs))
        set_uniform(prog, "u_floor_y", floor.y)
        # `rect` for the used viewport (the vertex shader maps into it, not the texture).
        x0, z0, sx, sz = self.rect
        cw, ch = self.capacity
        set_uniform(prog, "u_rect", (x0, z0, sx * cw / self.used[0], sz * ch / self.used[1]))
        ctx.enable(moderngl.DEPTH_TEST | moderngl.BLEND)
        ctx.depth_func = "<"
        ctx.blend_equation = (moderngl.FUNC_REVERSE_SUBTRACT, moderngl.FUNC_REVERSE_SUBTRACT)
        ctx.blend_func = moderngl.ONE, moderngl.ONE
        # With open casters, one draw keeps each texel's fragments in light order (see
        # floor_light.vert); open casters need both faces, so none are culled.
        casters.draw(prog, None if casters.n_open else True, len(dirs))
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        ctx.blend_equation = (moderngl.FUNC_ADD, moderngl.FUNC_ADD)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA

    def prefilter(self, pcf: int) -> None:
        """Fill the second target with the map prefiltered for `pcf` taps where their side is even
        (shaders/floor_light_filter.frag), else leave the floor reading the map itself."""
        side = math.isqrt(pcf)
        self.prefiltered = side % 2 == 0
        if not self.prefiltered:
            return
        assert self.texture is not None and self._filtered.fbo is not None
        prog = self._programs.get("floor_light_filter", {"PCF_K": str(side)}, vertex="screen")
        bind(self._res.ctx, self._filtered.fbo, (0, 0, *self.used))
        texel = (1.0 / self.capacity[0], 1.0 / self.capacity[1])
        draw_screen(self._res, prog, self.texture, {"u_texel": texel}, sampler="u_map")

    def _ensure(self, used: tuple[int, int]) -> None:
        cw, ch = self.capacity
        fits = self.texture is not None and used[0] <= cw and used[1] <= ch
        if fits and used[0] * used[1] * 4 > cw * ch:  # kept while the used part fills a 1/4
            return
        size = (_granular(used[0]), _granular(used[1]))
        self.release()
        self._map.ensure(size)
        self._filtered.ensure(size, depth=False)
        self.capacity = size

    def attach(self, prog: moderngl.Program, unit: int) -> None:
        """Bind the map the floor reads to texture unit `unit` and point `prog` at it."""
        if self.sampled is not None:
            self.sampled.use(unit)
        set_uniform(prog, "u_floor_light", unit)
        set_uniform(prog, "u_floor_rect", self.rect)
        set_uniform(prog, "u_floor_unshadowed", self.unshadowed)
        cw, ch = max(self.capacity[0], 1), max(self.capacity[1], 1)
        # Lookups clamp here: the last texels of the used part are lit margin.
        set_uniform(prog, "u_floor_uv_max", ((self.used[0] - 1.5) / cw, (self.used[1] - 1.5) / ch))
        set_uniform(prog, "u_floor_texel", (1.0 / cw, 1.0 / ch))

    def release(self) -> None:
        self._map.release()
        self._filtered.release()
        self.prefiltered = False
        self.capacity = (0, 0)
        self._drawn = None


def _granular(texels: int) -> int:
    """`texels` rounded up to a whole GRANULE, at most MAX_TEXELS."""
    return min(-(-texels // GRANULE) * GRANULE, MAX_TEXELS)
