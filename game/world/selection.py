"""What the user's selection (`world.ui.selected`, a `Selection`) refers to.

Materials, colour holders and names of the selection, and the scene-key paths of what it
holds (`swing[2].material.ka`), which is how edits address the values they change.
"""

from __future__ import annotations

from game.config.schema import MaterialConfig
from game.world.components import Entity, EntityKind, Selection, Target
from game.world.world import World

BALL = Selection(Target.BALL)
SWINGS = Selection(Target.SWINGS)
BACKGROUND = Selection(Target.BACKGROUND)
FLOOR = Selection(Target.FLOOR)
LIGHT = Selection(Target.LIGHT)


class Refused(Exception):  # noqa: N818 - a refusal, not a programming error
    """An action that cannot be done; its message is shown in the HUD and nothing changes."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


def selected_entities(world: World) -> list[Entity]:
    """The entities the selection names (empty for background and light)."""
    sel = world.ui.selected
    if sel.target is Target.SWINGS:
        return world.swings
    if sel.target is Target.SWING:
        return world.swings[sel.index : sel.index + 1] if sel.index >= 0 else []
    one = {Target.BALL: world.ball, Target.FLOOR: world.floor}.get(sel.target)
    return [one] if one is not None else []


def selected_materials(world: World) -> list[MaterialConfig]:
    """Materials of the selection; Refused when it has none (background, light, missing)."""
    entities = selected_entities(world)
    if not entities:
        raise _no_material(world)
    return [e.material for e in entities]


def material_paths(world: World, key: str) -> list[str]:
    """Paths of one material key of the selection ("swing[0].material.kd", ...); Refused
    when the selection has no material."""
    swings = world.swings
    owners = [
        f"swing[{swings.index(e)}]" if e.kind is EntityKind.SWING else e.kind.value
        for e in selected_entities(world)
    ]
    if not owners:
        raise _no_material(world)
    return [f"{owner}.material.{key}" for owner in owners]


def _no_material(world: World) -> Refused:
    """Why the selection has no material: what it names is not in the scene (a scene with
    no ball, no floor, no swings), else it is a thing without one (background, light)."""
    sel = world.ui.selected
    if sel.target is Target.SWING:
        return Refused(f"this scene has no swing {sel.index}")
    missing = {Target.BALL: "ball", Target.FLOOR: "floor", Target.SWINGS: "swings"}
    if sel.target in missing:
        return Refused(f"this scene has no {missing[sel.target]}")
    return Refused(f"{describe(world)} has no material")


def selected_light_index(world: World) -> int:
    """The selected light's index; Refused when there are no lights."""
    if not world.lights:
        raise Refused("there are no lights")
    return min(max(world.ui.light_index, 0), len(world.lights) - 1)


def color_paths(world: World) -> list[str]:
    """Paths of the colour(s) the selection holds."""
    target = world.ui.selected.target
    if target is Target.BACKGROUND:
        return ["scene.background"]
    if target is Target.LIGHT:
        return [f"light[{selected_light_index(world)}].color"]
    return material_paths(world, "color")


def describe(world: World) -> str:
    """A short human name for the selection: "the ball", "swing 2", "light 1"."""
    sel = world.ui.selected
    if sel.target is Target.SWING:
        return f"swing {sel.index}"
    if sel.target is Target.LIGHT:
        return f"light {world.ui.light_index}" if world.lights else "the light (none)"
    return "all swings" if sel.target is Target.SWINGS else f"the {sel.target.value}"
