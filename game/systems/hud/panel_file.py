"""The panel's File section (the scene's file, a path field, open / save as / reload, watch)
and the unsaved-edits modal.

Every button goes through `Editor.perform` like the rest of the panel ("open_file",
"save_as", "reload", "watch", "answer"); the app serves the requests they make. Ctrl+O
(`Prompt.OPEN`) opens this section (closed at first, to keep the panel short) and puts the
keyboard in the path field.
"""

from __future__ import annotations

from pathlib import Path

from imgui_bundle import imgui

from game.systems.hud.widgets import Widgets
from game.world.components import Answer, Prompt
from game.world.history import History

MODAL = "Unsaved edits"


class FileSection:
    """The widgets' own state: the text of the path field; the scene's file and the open
    question's lines, given by the app each frame."""

    def __init__(self) -> None:
        self.path_text = ""
        self.scene_path: Path | None = None
        self.question: list[str] = []
        self._shown_for: object = None

    def draw(self, ui: Widgets) -> None:
        world, path = ui.world, self.scene_path
        if path != self._shown_for:  # a file was opened or saved: show its path
            self._shown_for = path
            self.path_text = "" if path is None else str(path)
        focus = world.ui.prompt is Prompt.OPEN
        if focus:
            imgui.set_next_item_open(True)
        if not ui.header("File", "file"):
            return
        history = ui.editor.env.history
        dirty = isinstance(history, History) and history.dirty
        name = "untitled" if path is None else path.name
        imgui.text(f"Scene: {name}{' *' if dirty else ''}")
        ui.rect("file:name")
        if focus:
            imgui.set_keyboard_focus_here()
        imgui.set_next_item_width(-1)
        entered, self.path_text = imgui.input_text(
            "##scene path", self.path_text, imgui.InputTextFlags_.enter_returns_true
        )
        ui.rect("file:path")
        if focus and imgui.is_item_active():
            world.ui.prompt = None  # the field has the keyboard (Esc leaves it)
        if entered:
            ui.attempt("open_file", self.path_text)
        ui.button("file:open", "open", "open_file", self.path_text)
        imgui.same_line()
        ui.button("file:save_as", "save as", "save_as", self.path_text)
        imgui.same_line()
        ui.button("file:reload", "reload", "reload")
        imgui.same_line()
        changed, watch = imgui.checkbox("watch", world.ui.watch)
        ui.rect("file:watch")
        if changed:
            ui.attempt("watch", watch, say=True)

    def modal(self, ui: Widgets) -> None:
        """Save / discard / cancel while `Prompt.UNSAVED` is open (drawn with or without the
        Edit window)."""
        asking = ui.world.ui.prompt is Prompt.UNSAVED
        if asking and not imgui.is_popup_open(MODAL):
            imgui.open_popup(MODAL)
        viewport = imgui.get_main_viewport()
        imgui.set_next_window_pos(viewport.get_center(), imgui.Cond_.always, imgui.ImVec2(0.5, 0.5))
        opened, _ = imgui.begin_popup_modal(
            MODAL, None, imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_move
        )
        if not opened:
            return
        if asking:
            for line in self.question:
                imgui.text(line)
            for answer in Answer:
                if answer is not Answer.SAVE:
                    imgui.same_line()
                ui.button(f"answer:{answer.value}", answer.value, "answer", answer)
        else:  # answered, or closed with Esc
            imgui.close_current_popup()
        imgui.end_popup()
