"""What the GL context can hold, and how the renderer fits its textures into it.

The renderer reads the context's limits once, through `read_limits` (a RenderSystem built
with `limits=` uses those instead, which is how the tests simulate a smaller context). From
them come the texture units each pass binds and how the lights' depth maps share textures:
one fragment shader may sample at most GL_MAX_TEXTURE_IMAGE_UNITS textures (16 is all GL 3.3
guarantees), and the objects' shader samples the albedo plus every light's depth map. When
the lights outnumber the units left, depth maps are packed as tiles into shared textures;
only if the tiles do not fit GL_MAX_TEXTURE_SIZE either are the lights capped, with a
message naming both limits (`ShadowLayout.note`).
"""

from __future__ import annotations

import math
from dataclasses import Field, dataclass, field, fields
from typing import Any

import moderngl

from game.config.schema import MAX_LIGHTS

#: Floor masks hold one light per RGBA channel.
LIGHTS_PER_MASK = 4
#: How far a depth-map look-up reaches from its point: 16-tap PCF's outer taps (1.5
#: texels) plus their bilinear footprint (0.5). Where maps share a texture, look-ups are
#: clamped this far inside each tile's empty margin (shadows.MARGIN_TEXELS), and taps
#: spread along a pixel's footprint are kept inside the tile (scene.frag).
PCF_REACH_TEXELS = 2.0
#: Texture unit of the albedo (every scene shader samples it).
ALBEDO_UNIT = 0
#: First texture unit of the depth maps; the floor's textures follow them.
SHADOW_UNIT = 1


def _limit(key: str, gl33: int, what: str) -> Any:
    """A limit's field: its glGet name, GL 3.3's guaranteed minimum (used where a context
    does not report it) and what it counts, for messages."""
    return field(metadata={"key": key, "gl33": gl33, "what": what})


@dataclass(frozen=True)
class GlLimits:
    """The context limits the renderer depends on (each field's metadata: `_limit`)."""

    #: Textures one fragment shader may sample.
    texture_units: int = _limit("GL_MAX_TEXTURE_IMAGE_UNITS", 16, "fragment texture units")
    #: The units textures can be bound to.
    combined_texture_units: int = _limit(
        "GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS", 48, "combined texture units"
    )
    #: The largest texture side in texels.
    max_texture_size: int = _limit("GL_MAX_TEXTURE_SIZE", 1024, "texture size")
    #: Varying components a fragment shader may read.
    fragment_inputs: int = _limit(
        "GL_MAX_FRAGMENT_INPUT_COMPONENTS", 128, "fragment input components"
    )
    #: GL_RENDERER, for messages.
    renderer: str = "unknown renderer"


def read_limits(ctx: moderngl.Context) -> GlLimits:
    """The context's limits (GL 3.3's minimums for any it does not report)."""
    info = ctx.info
    counts: dict[str, int] = {}
    for f in limit_fields():
        value = info.get(f.metadata["key"])
        counts[f.name] = int(value) if value is not None else f.metadata["gl33"]
    return GlLimits(**counts, renderer=str(info.get("GL_RENDERER", "unknown renderer")))


def limit_fields() -> list[Field[Any]]:
    """GlLimits' fields that are GL limits (all but `renderer`), in order."""
    return [f for f in fields(GlLimits) if f.metadata]


def mask_groups(lights: int) -> int:
    """Floor mask textures for `lights` lights."""
    return (lights + LIGHTS_PER_MASK - 1) // LIGHTS_PER_MASK


#: Fragment texture units the renderer needs at least: the albedo and every floor mask
#: (the depth maps share textures as tiles when units are short, so they need only one).
MIN_TEXTURE_UNITS = 1 + max(mask_groups(MAX_LIGHTS), 1)


def shadow_textures_max(limits: GlLimits) -> int:
    """Most depth-map textures one scene shader samples (beside the albedo)."""
    return max(1, min(MAX_LIGHTS, limits.texture_units - 1))


def floor_unit(limits: GlLimits) -> int:
    """First texture unit of the floor masks / floor light map (after the depth maps)."""
    return SHADOW_UNIT + shadow_textures_max(limits)


def combined_units_needed(limits: GlLimits) -> int:
    """Units the renderer binds at once: albedo, depth maps, floor masks."""
    return floor_unit(limits) + mask_groups(MAX_LIGHTS)


@dataclass(frozen=True)
class ShadowLayout:
    """How the lights' depth maps share textures: `per_texture` maps in each texture, as a
    `cols` x `rows` grid of tiles of the map size (1 x 1: a texture per light)."""

    #: Lights that get a depth map (all asked for, unless the limits capped them).
    lights: int
    per_texture: int
    cols: int
    rows: int
    #: Why lights were capped, naming the limits; "" when none were.
    note: str = ""

    @property
    def textures(self) -> int:
        return -(-self.lights // self.per_texture)

    def tile(self, light: int) -> tuple[int, int, int]:
        """(texture, column, row) of light `light`'s map."""
        texture, slot = divmod(light, self.per_texture)
        row, col = divmod(slot, self.cols)
        return texture, col, row


def shadow_layout(lights: int, size: int, limits: GlLimits) -> ShadowLayout:
    """The layout that gives `lights` lights `size`-texel depth maps within `limits`."""
    textures = shadow_textures_max(limits)
    per = max(1, -(-lights // textures))
    if per == 1:
        return ShadowLayout(lights, 1, 1, 1)
    across = _tiles_across(size, limits)
    note = ""
    if per > across * across:
        kept = textures * across * across
        smaller = size
        while smaller > 1 and textures * _tiles_across(smaller, limits) ** 2 < lights:
            smaller //= 2
        note = (
            f"shadows for {kept} of {lights} lights, the others are not drawn: this GL context "
            f"samples {limits.texture_units} textures per shader (GL_MAX_TEXTURE_IMAGE_UNITS, "
            f"one is the albedo) and holds {across * across} {size}-texel shadow map(s) per "
            f"texture (GL_MAX_TEXTURE_SIZE {limits.max_texture_size}); shadow_map_size "
            f"{smaller} keeps all {lights} ({limits.renderer})"
        )
        lights, per = kept, across * across
    cols = min(per, across)
    return ShadowLayout(lights, per, cols, math.ceil(per / cols), note)


def _tiles_across(size: int, limits: GlLimits) -> int:
    """`size`-texel maps side by side in the largest texture (at least one)."""
    return max(1, limits.max_texture_size // max(size, 1))
