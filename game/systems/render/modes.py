"""The renderer's modes as enums: how one draw reads its shadows (the shaders'
SHADOW_PATH) and which level of detail a mesh is drawn at."""

from __future__ import annotations

from enum import Enum, IntEnum

from game.config.schema import ToneMap


class ShadowPath(IntEnum):
    """How one draw reads its shadows; the value is the shaders' SHADOW_PATH.

    programs.py defines SHADOW_PATH_<NAME> for each member in every shader, so the GLSL
    compares against names (`#if SHADOW_PATH == SHADOW_PATH_DEPTH_MAPS`), not numbers."""

    #: No shadow look-ups: shadows off, no lights, or surfaces no caster can reach.
    NONE = 0
    #: One depth map per light (sampler2DShadow, hardware compare).
    DEPTH_MAPS = 1
    #: The floor's per-light floor-space visibility masks (shadows.FloorMasks).
    FLOOR_MASKS = 2
    #: The floor's top face from the floor light map (floor_light.FloorLight).
    FLOOR_LIGHT = 3


class MeshDetail(Enum):
    """A mesh's level of detail; the values are game.assets.mesh's `lod` names."""

    FULL = "full"
    #: The low-poly variant: the shadow casters, and small or distant objects.
    CASTER = "caster"


def shadow_path_defines() -> dict[str, str]:
    """`SHADOW_PATH_<NAME>` -> its number, for every ShadowPath member."""
    return {f"SHADOW_PATH_{path.name}": str(int(path)) for path in ShadowPath}


def tone_map_defines() -> dict[str, str]:
    """`TONE_MAP_<NAME>` -> its number, for every ToneMap member (shaders/output.glsl)."""
    return {f"TONE_MAP_{tm.name}": str(i) for i, tm in enumerate(ToneMap)}


def tone_map_define(tone_map: ToneMap) -> str:
    """The value of TONE_MAP that selects `tone_map`."""
    return f"TONE_MAP_{ToneMap(tone_map).name}"
