"""What the user's selection (`world.ui.selected`) refers to: materials, a colour, a name."""

from __future__ import annotations

from game.world.components import Entity, Material
from game.world.world import World

#: Selections that are not a single swing.
SELECTIONS: tuple[str, ...] = ("ball", "swings", "background", "floor", "light")


class Refused(Exception):  # noqa: N818 - a refusal, not a programming error
    """An action that cannot be done; its message is shown in the HUD and nothing changes."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


def swing_index(selected: str) -> int | None:
    """N for "swing:N", else None."""
    if selected.startswith("swing:"):
        try:
            return int(selected.split(":", 1)[1])
        except ValueError:
            return None
    return None


def selected_entities(world: World) -> list[Entity]:
    """The entities the selection names (empty for background and light)."""
    sel = world.ui.selected
    if sel == "ball":
        return [world.ball] if world.ball is not None else []
    if sel == "swings":
        return world.swings
    if sel == "floor":
        return [world.floor] if world.floor is not None else []
    index = swing_index(sel)
    swings = world.swings
    if index is not None and 0 <= index < len(swings):
        return [swings[index]]
    return []


def selected_materials(world: World) -> list[Material]:
    """Materials of the selection; Refused when it has none (background, light, missing)."""
    entities = selected_entities(world)
    if not entities:
        raise Refused(f"{describe(world)} has no material")
    return [e.material for e in entities]


def selected_light_index(world: World) -> int:
    """The selected light's index; Refused when there are no lights."""
    if not world.lights:
        raise Refused("there are no lights")
    return min(max(world.ui.light_index, 0), len(world.lights) - 1)


def color_holders(world: World) -> list[tuple[object, str]]:
    """(object, attribute) pairs holding the selection's colour."""
    sel = world.ui.selected
    if sel == "background":
        return [(world.render, "background")]
    if sel == "light":
        return [(world.lights[selected_light_index(world)], "color")]
    return [(m, "color") for m in selected_materials(world)]


def describe(world: World) -> str:
    """A short human name for the selection: "the ball", "swing 2", "light 1"."""
    sel = world.ui.selected
    index = swing_index(sel)
    if index is not None:
        return f"swing {index}"
    if sel == "light":
        return f"light {world.ui.light_index}" if world.lights else "the light (none)"
    if sel == "swings":
        return "all swings"
    return f"the {sel}"
