"""The panel's History section: undo, redo, record the camera view, and the list of edits.

Clicking an entry moves there (that many undos or redos, one `perform`); the current
position is highlighted and the saved one marked. Everything goes through `Editor.perform`.
"""

from __future__ import annotations

from imgui_bundle import imgui

from game.systems.hud.widgets import Widgets
from game.world.history import History

#: Rows of the list shown before it scrolls.
ROWS = 5


class HistorySection:
    """Draws the History section; remembers the position shown, to scroll to a new one."""

    def __init__(self) -> None:
        self._position = -1

    def draw(self, ui: Widgets) -> None:
        history = ui.editor.env.history
        if not isinstance(history, History) or not ui.header("History", default_open=True):
            return
        ui.button("history:undo", "undo", "undo", say=True, disabled=not history.can_undo)
        imgui.same_line()
        ui.button("history:redo", "redo", "redo", say=True, disabled=not history.can_redo)
        imgui.same_line()
        ui.button("history:view", "record view", "record_view", say=True)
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
                ui.rect(f"history:{i}")
            if here and moved:
                imgui.set_scroll_here_y()
        imgui.end_child()
        if target is not None:  # that many undos, or redos
            back = target < history.position
            ui.attempt("undo" if back else "redo", abs(history.position - target), say=True)
