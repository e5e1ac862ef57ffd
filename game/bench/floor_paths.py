"""The floor's shadow path forced, for the benches and tests that compare the three.

The product picks it itself (`RenderSystem._floor_path`): the floor light map for a matte
floor, per-light floor masks for a shiny one. `FloorPathRenderer` can also draw a matte
floor with the masks, or any floor with the depth maps like every other receiver.
"""

from __future__ import annotations

from enum import Enum

from game.systems.render import RenderSystem, ShadowPath
from game.systems.render.items import DrawItem, FloorPlane


class FloorShadows(Enum):
    """How the floor gets its shadows."""

    #: As the product: the floor light map for a matte floor (ks = 0), masks for a shiny one.
    AUTO = "auto"
    #: Per-light floor masks (four lights per texture) whatever the floor's material.
    MASKS = "masks"
    #: The depth maps, like every other receiver.
    MAPS = "maps"


class FloorPathRenderer(RenderSystem):
    """The renderer with the floor's shadow path forced to `floor_shadows`."""

    def __init__(
        self, *args: object, floor_shadows: FloorShadows = FloorShadows.AUTO, **kw: object
    ) -> None:
        if not isinstance(floor_shadows, FloorShadows):
            raise TypeError(f"floor_shadows must be a FloorShadows, not {floor_shadows!r}")
        super().__init__(*args, **kw)  # type: ignore[arg-type]
        self.floor_shadows = floor_shadows

    def _floor_path(
        self, items: list[DrawItem], floor: FloorPlane | None, shadows: bool
    ) -> ShadowPath:
        path = super()._floor_path(items, floor, shadows)
        if path in (ShadowPath.NONE, ShadowPath.DEPTH_MAPS):
            return path
        if self.floor_shadows is FloorShadows.MAPS:
            return ShadowPath.DEPTH_MAPS
        if self.floor_shadows is FloorShadows.MASKS:
            return ShadowPath.FLOOR_MASKS
        return path
