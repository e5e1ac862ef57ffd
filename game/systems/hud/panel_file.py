"""The panel's File section (the scene's file, a path field, open / save as / reload, watch)
and the unsaved-edits modal.

Every button goes through `Editor.perform` like the rest of the panel ("open_file",
"save_as", "reload", "watch", "answer"); the app serves the requests they make. Ctrl+O
(`Prompt.OPEN`) opens this section (closed at first, to keep the panel short) and puts the
keyboard in the path field.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from imgui_bundle import imgui

from game.world.components import Answer, Prompt
from game.world.history import History
from game.world.world import World

if TYPE_CHECKING:
    from game.systems.hud.panel import Panel

MODAL = "Unsaved edits"


class FileSection:
    """The widgets' own state: the text of the path field."""

    def __init__(self) -> None:
        self.path_text = ""
        self._shown_for: object = None

    def draw(self, panel: Panel, world: World) -> None:
        path = panel.scene_path
        if path != self._shown_for:  # a file was opened or saved: show its path
            self._shown_for = path
            self.path_text = "" if path is None else str(path)
        focus = world.ui.prompt is Prompt.OPEN
        if focus:
            imgui.set_next_item_open(True)
        shown = imgui.collapsing_header("File")
        panel._rect("file")
        if not shown:
            return
        history = panel.editor.env.history
        dirty = isinstance(history, History) and history.dirty
        name = "untitled" if path is None else path.name
        imgui.text(f"Scene: {name}{' *' if dirty else ''}")
        panel._rect("file:name")
        if focus:
            imgui.set_keyboard_focus_here()
        imgui.set_next_item_width(-1)
        entered, self.path_text = imgui.input_text(
            "##scene path", self.path_text, imgui.InputTextFlags_.enter_returns_true
        )
        panel._rect("file:path")
        if focus and imgui.is_item_active():
            world.ui.prompt = None  # the field has the keyboard (Esc leaves it)
        if entered:
            panel._do(world, "open_file", self.path_text)
        if imgui.button("open"):
            panel._do(world, "open_file", self.path_text)
        panel._rect("file:open")
        imgui.same_line()
        if imgui.button("save as"):
            panel._do(world, "save_as", self.path_text)
        panel._rect("file:save_as")
        imgui.same_line()
        if imgui.button("reload"):
            panel._do(world, "reload")
        panel._rect("file:reload")
        imgui.same_line()
        changed, watch = imgui.checkbox("watch", world.ui.watch)
        panel._rect("file:watch")
        if changed:
            panel._do(world, "watch", watch, say=True)

    def modal(self, panel: Panel, world: World) -> None:
        """Save / discard / cancel while `Prompt.UNSAVED` is open (drawn with or without the
        Edit window)."""
        asking = world.ui.prompt is Prompt.UNSAVED
        if asking and not imgui.is_popup_open(MODAL):
            imgui.open_popup(MODAL)
        viewport = imgui.get_main_viewport()
        imgui.set_next_window_pos(viewport.get_center(), imgui.Cond_.always, imgui.ImVec2(0.5, 0.5))
        opened, _ = imgui.begin_popup_modal(
            MODAL, None, imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_move
        )
        if not opened:
            return
        if not asking:  # answered, or closed with Esc
            imgui.close_current_popup()
            imgui.end_popup()
            return
        for line in panel.question:
            imgui.text(line)
        for answer in Answer:
            if answer is not Answer.SAVE:
                imgui.same_line()
            if imgui.button(answer.value):
                panel._do(world, "answer", answer)
            panel._rect(f"answer:{answer.value}")
        imgui.end_popup()
