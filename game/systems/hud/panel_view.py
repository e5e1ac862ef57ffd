"""The editing panel's View section: the follow camera and the views, as buttons.

Built by `game.systems.hud.panel.Panel` each frame; every button performs the same
action as its key (`game.config.actions`), through the panel's editor.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from imgui_bundle import imgui

from game.config.schema import PARAMS
from game.world.world import World

if TYPE_CHECKING:
    from game.systems.hud.panel import Panel

_FOLLOW = PARAMS["camera.follow"]
#: (button label, action), one row of buttons each.
VIEW_BUTTONS = (
    (("whole chain", "view_chain"), ("focus", "focus"), ("reset", "view_reset")),
    (("front", "view_front"), ("side", "view_side"), ("top", "view_top")),
)


def view_section(panel: Panel, world: World) -> None:
    """The follow checkbox and the view buttons; refusals go to the HUD."""
    if not imgui.collapsing_header("View", imgui.TreeNodeFlags_.default_open):
        return
    panel._widget(world, _FOLLOW, [_FOLLOW.path], "follow")
    for row in VIEW_BUTTONS:
        for i, (label, action) in enumerate(row):
            if i:
                imgui.same_line()
            if imgui.button(label):
                panel._do(world, action, say=True)
            panel._rect(f"view:{action}")
