"""The panel's History section: undo, redo, record the camera view, and the list of edits.

Clicking an entry moves there (that many undos or redos, one `perform`); the current
position is highlighted and the saved one marked. Everything goes through `Editor.perform`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from imgui_bundle import imgui

from game.world.history import History
from game.world.world import World

if TYPE_CHECKING:
    from game.systems.hud.panel import Panel

#: Rows of the list shown before it scrolls.
ROWS = 5


class HistorySection:
    def __init__(self) -> None:
        self._position = -1

    def draw(self, panel: Panel, world: World) -> None:
        history = panel.editor.env.history
        if not isinstance(history, History):
            return
        if not imgui.collapsing_header("History", imgui.TreeNodeFlags_.default_open):
            return
        imgui.begin_disabled(not history.can_undo)
        if imgui.button("undo"):
            panel._do(world, "undo", say=True)
        panel._rect("history:undo")
        imgui.end_disabled()
        imgui.same_line()
        imgui.begin_disabled(not history.can_redo)
        if imgui.button("redo"):
            panel._do(world, "redo", say=True)
        panel._rect("history:redo")
        imgui.end_disabled()
        imgui.same_line()
        if imgui.button("record view"):
            panel._do(world, "record_view", say=True)
        panel._rect("history:view")
        height = ROWS * imgui.get_text_line_height_with_spacing()
        imgui.begin_child("history list", imgui.ImVec2(-1, height), imgui.ChildFlags_.borders)
        moved = history.position != self._position
        self._position = history.position
        target = None
        for i in range(len(history.entries) + 1):
            label = "(as loaded)" if i == 0 else history.entries[i - 1].label
            if i and history.entries[i - 1].count > 1:
                label += f"  x{history.entries[i - 1].count}"
            if i == history.saved_at:
                label += "  [saved]"
            here = i == history.position
            if imgui.selectable(f"{label}##{i}", here)[0] and not here:
                target = i
            if imgui.is_item_visible():  # rows scrolled out of the list have no rectangle
                panel._rect(f"history:{i}")
            if here and moved:
                imgui.set_scroll_here_y()
        imgui.end_child()
        if target is not None and target < history.position:
            panel._do(world, "undo", history.position - target, say=True)
        elif target is not None:
            panel._do(world, "redo", target - history.position, say=True)
