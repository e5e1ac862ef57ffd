"""The renderer's modes as enums: how one draw reads its shadows (the shaders'
SHADOW_PATH) and which level of detail a mesh is drawn at."""

from __future__ import annotations

from enum import Enum, IntEnum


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


def enum_defines(prefix: str, members: type[Enum]) -> dict[str, str]:
    """`<prefix>_<NAME>` -> the member's position, for every member of an enum the shaders
    switch on (a ShadowPath's position is its value), so they compare names, not numbers."""
    return {f"{prefix}_{m.name}": str(i) for i, m in enumerate(members)}


def mode_define(prefix: str, member: Enum) -> str:
    """The value of the define `prefix` that selects `member` (`SHADING_PHONG`)."""
    return f"{prefix}_{member.name}"
