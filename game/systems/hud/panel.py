"""The editing panel: Dear ImGui widgets bound to the world, fed from pyglet events.

`Panel.feed_*` take pyglet events (window coordinates, y up) and report whether ImGui
wants them, so the app can keep captured input from moving the camera or firing hotkeys.
`Panel.frame` draws its sections (functions of the `Widgets` toolkit they draw with) in
one window and `Panel.draw` renders them with `ImGuiRenderer`. Every change goes through
`Editor.attempt`; item rectangles are recorded by name so tests can click them.
"""

from __future__ import annotations

from collections.abc import Callable

import moderngl
from imgui_bundle import imgui

from game.systems.hud import panel_scene as scene
from game.systems.hud.imgui_renderer import ImGuiRenderer
from game.systems.hud.layout import PANEL_MARGIN, PANEL_WIDTH
from game.systems.hud.panel_chain import chain
from game.systems.hud.panel_file import FileSection
from game.systems.hud.panel_history import HistorySection
from game.systems.hud.panel_plots import PlotsSection
from game.systems.hud.widgets import Widgets
from game.systems.input.keymap import MOD_BITS
from game.world.edits import Editor
from game.world.world import World

ITEM_WIDTH = 175
#: pyglet mouse button bits -> ImGui button index.
_BUTTONS = {1: 0, 4: 1, 2: 2}
#: pyglet key name:ImGui key name, for every key ImGui is given.
_KEYS = (
    "TAB:tab LEFT:left_arrow RIGHT:right_arrow UP:up_arrow DOWN:down_arrow HOME:home END:end "
    "DELETE:delete BACKSPACE:backspace RETURN:enter ENTER:keypad_enter ESCAPE:escape SPACE:space "
    "LSHIFT:left_shift RSHIFT:right_shift LCTRL:left_ctrl RCTRL:right_ctrl LALT:left_alt "
    "RALT:right_alt PERIOD:period MINUS:minus A:a C:c V:v X:x Y:y Z:z"
)


class Panel:
    """ImGui context, renderer and the widgets of the editing panel."""

    def __init__(self, ctx: moderngl.Context, editor: Editor, say: Callable[[str], None]) -> None:
        from pyglet.window import key  # pyglet's window module, once a panel is made

        self.context = imgui.create_context()
        self._io().set_ini_filename("")  # no imgui.ini files left in the user's folder
        # No keyboard navigation: with it ImGui claims the keyboard whenever its window has
        # focus, and hotkeys would stop after any click on the panel.
        imgui.style_colors_dark()
        self.renderer = ImGuiRenderer(ctx)
        #: The toolkit, saying refusals in the HUD with `say`; this frame's item rectangles
        #: by name are its own.
        self.ui = Widgets(editor, say)
        self.rects = self.ui.rects
        #: pyglet key symbol -> ImGui key, for the keys the panel's fields and lists use.
        pairs = (item.split(":") for item in _KEYS.split())
        self._keys = {getattr(key, pyglet): getattr(imgui.Key, name) for pyglet, name in pairs}
        self._height = 1
        self._drawn = False
        self._down: set[int] = set()
        #: The app gives the File section the scene's file and the open question's lines,
        #: and the Plots section its frame profile, each frame.
        self.file = FileSection()
        self.plots = PlotsSection()
        #: The Edit window's sections, top to bottom.
        self.sections: list[Callable[[Widgets], None]] = [
            scene.selection,
            scene.material,
            scene.colours,
            scene.simulation,
            scene.view,
            scene.lights,
            scene.render,
            chain,
            self.plots.draw,
            HistorySection().draw,
            self.file.draw,
        ]

    def _io(self) -> imgui.IO:
        """The panel's ImGui context made the current one, and its IO."""
        imgui.set_current_context(self.context)
        return imgui.get_io()

    # -- capture -------------------------------------------------------------------------
    @property
    def wants_mouse(self) -> bool:
        return self._io().want_capture_mouse and self._drawn

    @property
    def wants_keyboard(self) -> bool:
        io = self._io()
        return (io.want_capture_keyboard or io.want_text_input) and self._drawn

    # -- events (pyglet coordinates: y up from the bottom) --------------------------------
    def feed_motion(self, x: float, y: float) -> bool:
        self._io().add_mouse_pos_event(x, self._height - y)
        return self.wants_mouse

    def feed_button(self, x: float, y: float, button: int, down: bool, modifiers: int = 0) -> bool:
        wanted = self.wants_mouse
        self._feed_modifiers(modifiers)
        self.feed_motion(x, y)
        if button in _BUTTONS:
            imgui.get_io().add_mouse_button_event(_BUTTONS[button], down)
        return wanted

    def feed_scroll(self, x: float, y: float, scroll_x: float, scroll_y: float) -> bool:
        self._io().add_mouse_wheel_event(scroll_x, scroll_y)
        return self.wants_mouse

    def feed_key(self, symbol: int, modifiers: int, down: bool) -> bool:
        io = self._io()
        self._feed_modifiers(modifiers)
        if symbol in self._keys:
            io.add_key_event(self._keys[symbol], down)
            if down:
                self._down.add(symbol)
            else:
                self._down.discard(symbol)
        return self.wants_keyboard

    def release_key(self, symbol: int, modifiers: int) -> None:
        """Pass a key release on only if ImGui saw the press."""
        if symbol in self._down:
            self.feed_key(symbol, modifiers, False)

    def _feed_modifiers(self, modifiers: int) -> None:
        io = imgui.get_io()
        for name, bit in MOD_BITS.items():  # imgui.Key.mod_shift, mod_ctrl, mod_alt
            io.add_key_event(getattr(imgui.Key, f"mod_{name.lower()}"), bool(modifiers & bit))

    def feed_text(self, text: str) -> bool:
        io = self._io()
        for ch in text:
            io.add_input_character(ord(ch))
        return self.wants_keyboard

    # -- frame ---------------------------------------------------------------------------
    def frame(
        self,
        world: World,
        dt: float,
        window_size: tuple[int, int],
        framebuffer_size: tuple[int, int],
    ) -> None:
        """Build this frame's widgets; values the user changes are performed as edits."""
        io = self._io()
        w, h = max(window_size[0], 1), max(window_size[1], 1)
        self._height = h
        io.display_size = imgui.ImVec2(w, h)
        io.display_framebuffer_scale = imgui.ImVec2(
            framebuffer_size[0] / w, framebuffer_size[1] / h
        )
        io.delta_time = max(dt, 1e-4)
        imgui.new_frame()
        self.ui.begin(world)
        if world.ui.show_panel:  # else only the unsaved-edits question is drawn
            self._edit_window(w, h)
        self.file.modal(self.ui)
        self.ui.closing_popups = False
        imgui.render()
        self._drawn = True

    def _edit_window(self, w: int, h: int) -> None:
        imgui.set_next_window_pos(
            imgui.ImVec2(w - PANEL_WIDTH - PANEL_MARGIN, PANEL_MARGIN), imgui.Cond_.always
        )
        # As tall as its contents, at most the window: the scene stays visible below it.
        imgui.set_next_window_size_constraints(
            imgui.ImVec2(PANEL_WIDTH, 0), imgui.ImVec2(PANEL_WIDTH, max(h - 2 * PANEL_MARGIN, 1))
        )
        flags = (
            imgui.WindowFlags_.no_collapse
            | imgui.WindowFlags_.no_move
            | imgui.WindowFlags_.always_auto_resize
        )
        imgui.begin("Edit", None, flags)
        imgui.push_item_width(ITEM_WIDTH)  # leaves room for labels even beside a scroll bar
        pos, size = imgui.get_window_pos(), imgui.get_window_size()
        self.rects["window"] = (pos.x, pos.y, pos.x + size.x, pos.y + size.y)
        for section in self.sections:
            section(self.ui)
        imgui.pop_item_width()
        imgui.end()

    def close_popups(self) -> bool:
        """Close the open popup (colour picker, texture list) on the next frame; False if
        none is open. Esc does this before it closes anything else."""
        imgui.set_current_context(self.context)
        flags = imgui.PopupFlags_.any_popup_id | imgui.PopupFlags_.any_popup_level
        if not self._drawn or not imgui.is_popup_open("", flags):
            return False
        self.ui.closing_popups = True
        return True

    def draw(self, framebuffer_size: tuple[int, int]) -> None:
        imgui.set_current_context(self.context)
        self.renderer.render(imgui.get_draw_data(), framebuffer_size)

    def hide(self) -> None:
        """Stop capturing input while the panel is not shown, and forget held keys."""
        if self._drawn:
            io = self._io()
            io.clear_events_queue()
            io.clear_input_keys()
            self._down.clear()
        self._drawn = False

    def release(self) -> None:
        imgui.set_current_context(self.context)
        self.renderer.release()
        self.plots.release()
        imgui.destroy_context(self.context)
