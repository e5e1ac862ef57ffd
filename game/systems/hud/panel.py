"""The editing panel: Dear ImGui widgets bound to the world, fed from pyglet events.

`Panel.feed_*` take pyglet events (window coordinates, y up) and report whether ImGui
wants them, so the app can keep captured input from moving the camera or firing hotkeys.
`Panel.frame` builds the widgets and `Panel.draw` renders them with `ImGuiRenderer`. Sliders,
checkboxes and combos are the widgets the parameters declare (`game.config.schema.PARAMS`),
over their declared range; every change goes through `Editor.perform`. Item rectangles are
recorded by name so tests can click them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import moderngl
import numpy as np
from imgui_bundle import imgui

from game.config.params import Param, Widget
from game.config.schema import MAX_LIGHTS, PARAMS, section_params
from game.systems.hud.imgui_renderer import ImGuiRenderer
from game.systems.hud.layout import PANEL_MARGIN, PANEL_WIDTH
from game.systems.hud.panel_chain import ChainSection
from game.systems.hud.panel_file import FileSection
from game.systems.hud.panel_history import HistorySection
from game.systems.hud.panel_plots import PlotsSection
from game.systems.hud.panel_view import view_section
from game.systems.render.profile import FrameProfile
from game.world import state
from game.world.components import Selection, Target
from game.world.edits import Assign, Editor, light_angles
from game.world.selection import (
    BACKGROUND,
    BALL,
    FLOOR,
    SWINGS,
    Refused,
    describe,
    material_paths,
    selected_materials,
)
from game.world.world import World

ITEM_WIDTH = 175
_SLIDERS = (Widget.SLIDER, Widget.LOG_SLIDER)
_MATERIAL_SLIDERS = tuple(p for p in section_params("material") if p.widget in _SLIDERS)
_SIMULATION_SLIDERS = tuple(p for p in section_params("simulation") if p.widget in _SLIDERS)
_RENDER_WIDGETS = tuple(
    p for p in PARAMS.values() if p.section == "render" and p.widget is not Widget.NONE
)
_PAUSED = PARAMS["clock.paused"]
_POWER = PARAMS["light.power"]
#: pyglet mouse button bits -> ImGui button index.
_BUTTONS = {1: 0, 4: 1, 2: 2}


def edited(value: float) -> float:
    """A value as ImGui edited it: the shortest decimal of its single-precision float, so a
    slider's 0.89 is saved as 0.89, not 0.8899999856948853."""
    return float(str(np.float32(value)))


def _key_map() -> dict[int, imgui.Key]:
    from pyglet.window import key

    k = imgui.Key
    table = {
        key.TAB: k.tab,
        key.LEFT: k.left_arrow,
        key.RIGHT: k.right_arrow,
        key.UP: k.up_arrow,
        key.DOWN: k.down_arrow,
        key.HOME: k.home,
        key.END: k.end,
        key.DELETE: k.delete,
        key.BACKSPACE: k.backspace,
        key.RETURN: k.enter,
        key.ENTER: k.keypad_enter,
        key.ESCAPE: k.escape,
        key.SPACE: k.space,
        key.LSHIFT: k.left_shift,
        key.RSHIFT: k.right_shift,
        key.LCTRL: k.left_ctrl,
        key.RCTRL: k.right_ctrl,
        key.LALT: k.left_alt,
        key.RALT: k.right_alt,
        key.PERIOD: k.period,
        key.MINUS: k.minus,
    }
    for letter in "ACVXYZ":
        table[getattr(key, letter)] = getattr(k, letter.lower())
    return table


class Panel:
    """ImGui context, renderer and the widgets of the editing panel."""

    def __init__(self, ctx: moderngl.Context, editor: Editor | None = None) -> None:
        self.context = imgui.create_context()
        imgui.set_current_context(self.context)
        io = imgui.get_io()
        io.set_ini_filename("")  # no imgui.ini files left in the user's folder
        # No keyboard navigation: with it ImGui claims the keyboard whenever its window has
        # focus, and hotkeys would stop after any click on the panel.
        imgui.style_colors_dark()
        self.renderer = ImGuiRenderer(ctx)
        self.editor = editor or Editor()
        #: Messages from panel actions (refusals) for the app to show in the HUD.
        self.messages: list[str] = []
        self.rects: dict[str, tuple[float, float, float, float]] = {}
        self._keys = _key_map()
        self._height = 1
        self._drawn = False
        self._item_width = 0.0
        self._down: set[int] = set()
        #: The scene's file and the open question's lines, set by the app each frame.
        self.scene_path: Path | None = None
        self.question: list[str] = []
        self.file = FileSection()
        self.history_view = HistorySection()
        self._close_popups = False
        self.chain = ChainSection()
        self.plots = PlotsSection()
        #: The app's frame profile, drawn in the Plots section (None: not shown).
        self.profile: FrameProfile | None = None

    # -- capture -------------------------------------------------------------------------
    @property
    def wants_mouse(self) -> bool:
        imgui.set_current_context(self.context)
        return self._drawn and imgui.get_io().want_capture_mouse

    @property
    def wants_keyboard(self) -> bool:
        imgui.set_current_context(self.context)
        return self._drawn and (
            imgui.get_io().want_capture_keyboard or imgui.get_io().want_text_input
        )

    # -- events (pyglet coordinates: y up from the bottom) --------------------------------
    def feed_motion(self, x: float, y: float) -> bool:
        imgui.set_current_context(self.context)
        imgui.get_io().add_mouse_pos_event(x, self._height - y)
        return self.wants_mouse

    def feed_button(self, x: float, y: float, button: int, down: bool, modifiers: int = 0) -> bool:
        wanted = self.wants_mouse
        self._feed_modifiers(modifiers)
        self.feed_motion(x, y)
        if button in _BUTTONS:
            imgui.get_io().add_mouse_button_event(_BUTTONS[button], down)
        return wanted

    def feed_scroll(self, x: float, y: float, scroll_x: float, scroll_y: float) -> bool:
        imgui.set_current_context(self.context)
        imgui.get_io().add_mouse_wheel_event(scroll_x, scroll_y)
        return self.wants_mouse

    def feed_key(self, symbol: int, modifiers: int, down: bool) -> bool:
        imgui.set_current_context(self.context)
        io = imgui.get_io()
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
        io.add_key_event(imgui.Key.mod_shift, bool(modifiers & 1))
        io.add_key_event(imgui.Key.mod_ctrl, bool(modifiers & 2))
        io.add_key_event(imgui.Key.mod_alt, bool(modifiers & 4))

    def feed_text(self, text: str) -> bool:
        imgui.set_current_context(self.context)
        for ch in text:
            imgui.get_io().add_input_character(ord(ch))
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
        imgui.set_current_context(self.context)
        io = imgui.get_io()
        w, h = max(window_size[0], 1), max(window_size[1], 1)
        self._height = h
        io.display_size = imgui.ImVec2(w, h)
        io.display_framebuffer_scale = imgui.ImVec2(
            framebuffer_size[0] / w, framebuffer_size[1] / h
        )
        io.delta_time = max(dt, 1e-4)
        imgui.new_frame()
        self.rects.clear()
        if world.ui.show_panel:  # else only the unsaved-edits question is drawn
            self._edit_window(world, w, h)
        self.file.modal(self, world)
        self._close_popups = False
        imgui.render()
        self._drawn = True

    def _edit_window(self, world: World, w: int, h: int) -> None:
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
        self._selection(world)
        self._material(world)
        self._colours(world)
        self._simulation(world)
        view_section(self, world)
        self._lights(world)
        self._render(world)
        self.chain.draw(self, world)
        self.plots.draw(self, world)
        self.history_view.draw(self, world)
        self.file.draw(self, world)
        imgui.pop_item_width()
        imgui.end()

    def close_popups(self) -> bool:
        """Close the open popup (colour picker, texture list) on the next frame; False if
        none is open. Esc does this before it closes anything else."""
        imgui.set_current_context(self.context)
        flags = imgui.PopupFlags_.any_popup_id | imgui.PopupFlags_.any_popup_level
        if not self._drawn or not imgui.is_popup_open("", flags):
            return False
        self._close_popups = True
        return True

    def _seal(self) -> None:
        """A slider or picker was let go: the next edit is a new history entry."""
        history = self.editor.env.history
        if history is not None:
            history.seal()

    def draw(self, framebuffer_size: tuple[int, int]) -> None:
        imgui.set_current_context(self.context)
        self.renderer.render(imgui.get_draw_data(), framebuffer_size)

    def hide(self) -> None:
        """Stop capturing input while the panel is not shown, and forget held keys."""
        if self._drawn:
            imgui.set_current_context(self.context)
            imgui.get_io().clear_events_queue()
            imgui.get_io().clear_input_keys()
            self._down.clear()
        self._drawn = False

    def release(self) -> None:
        imgui.set_current_context(self.context)
        self.renderer.release()
        self.plots.release()
        imgui.destroy_context(self.context)

    # -- widgets -------------------------------------------------------------------------
    def _rect(self, name: str, frame_only: bool = False, square: bool = False) -> None:
        """Record the last item's rectangle without the label on its right: `frame_only` for a
        slider (its item width), `square` for a colour swatch."""
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        right = hi.x
        if frame_only:
            right = lo.x + self._item_width
        elif square:
            right = lo.x + (hi.y - lo.y)
        self.rects[name] = (lo.x, lo.y, right, hi.y)

    def _slider(
        self, name: str, label: str, value: float, lo: float, hi: float, fmt: str, flags: int = 0
    ) -> tuple[bool, float]:
        self._item_width = imgui.calc_item_width()
        changed, value = imgui.slider_float(label, value, lo, hi, fmt, flags)
        self._rect(name, frame_only=True)
        return changed, min(max(value, lo), hi)

    def _do(self, world: World, action: str, value: Any = None, say: bool = False) -> None:
        """Attempt an edit; refusals (and, with `say`, the outcome's message) go to the HUD."""
        result = self.editor.attempt(world, action, value)
        if isinstance(result, Refused) or (say and result.message):
            self.messages.append(result.message)

    def _widget(
        self, world: World, p: Param, paths: Sequence[str], name: str, label: str | None = None
    ) -> None:
        """The parameter's declared widget, editing every path in `paths` at once."""
        label = p.name if label is None else label
        value = state.get(world, paths[0])
        changed, new = False, value
        if p.widget in (Widget.SLIDER, Widget.LOG_SLIDER):
            lo, hi = p.bounds
            flags = imgui.SliderFlags_.logarithmic if p.widget is Widget.LOG_SLIDER else 0
            changed, new = self._slider(name, label, value, lo, hi, p.fmt, flags)
            new = p.settle(edited(new))
        elif p.widget is Widget.CHECKBOX:
            changed, new = imgui.checkbox(label, value)
            self._rect(name)
        elif p.widget is Widget.COMBO:
            assert p.enum is not None
            members = list(p.enum)
            changed, index = imgui.combo(
                label, members.index(value), [str(m.value) for m in members]
            )
            self._rect(name)
            new = members[index]
        if imgui.is_item_deactivated():
            self._seal()
        if changed:
            self._do(world, "set", Assign(tuple(paths), new))

    def _selection(self, world: World) -> None:
        if imgui.button("save scene"):
            self._do(world, "save")
        self._rect("save")
        imgui.same_line()
        if imgui.button("screenshot"):
            self._do(world, "screenshot")
        self._rect("screenshot")
        imgui.text(f"Editing: {describe(world)}")
        options = [(BALL, "ball"), (SWINGS, "swings"), (FLOOR, "floor"), (BACKGROUND, "bg")]
        for i, (sel, label) in enumerate(options):
            if i:
                imgui.same_line()
            if imgui.radio_button(label, world.ui.selected == sel):
                self._do(world, "select", sel)
            self._rect(f"select:{sel.target.value}")
        count = len(world.swings)
        if count:
            selected = world.ui.selected
            index = selected.index if selected.target is Target.SWING else 0
            changed, value = imgui.slider_int("one swing", index, 0, count - 1)
            self._rect("swing")
            if changed:
                self._do(world, "select", Selection.swing(value))

    def _material(self, world: World) -> None:
        if not imgui.collapsing_header("Material", imgui.TreeNodeFlags_.default_open):
            return
        try:
            materials = selected_materials(world)
        except Refused as refusal:
            imgui.text_disabled(refusal.message)
            return
        for p in _MATERIAL_SLIDERS:
            self._widget(world, p, material_paths(world, p.key), p.key, p.key)
        m = materials[0]
        options: list[Path | None] = [None, *self.editor.env.textures]
        names = ["none", *(p.name for p in self.editor.env.textures)]
        current = options.index(m.texture) if m.texture in options else -1
        if current < 0 and m.texture is not None:  # a dropped file: show it as an extra entry
            options.append(m.texture)
            names.append(m.texture.name)
            current = len(options) - 1
        chosen = None
        opened = imgui.begin_combo("texture", names[current])
        self._rect("texture")
        if opened:
            for index, name in enumerate(names):
                if imgui.selectable(name, index == current)[0] and index != current:
                    chosen = index
                self._rect(f"texture:{name}")
            if self._close_popups:
                imgui.close_current_popup()
            imgui.end_combo()
        if chosen is not None:
            self._do(world, "texture", options[chosen], say=True)

    def _colour(self, world: World, label: str, paths: Sequence[str]) -> None:
        if not paths:
            return
        color = state.get(world, paths[0])
        name = f"colour:{label}"
        if imgui.color_button(f"##{name}", imgui.ImVec4(color[0], color[1], color[2], 1.0)):
            imgui.open_popup(name)
        self._rect(name, square=True)
        if not label.startswith("#"):
            imgui.same_line()
            imgui.text(label)
        if imgui.begin_popup(name):
            imgui.text(label.lstrip("#"))
            self._item_width = 0.0
            changed, value = imgui.color_picker3(
                f"##{name}:picker", list(color), imgui.ColorEditFlags_.no_side_preview
            )
            self._rect(f"{name}:picker")
            if imgui.is_item_deactivated():
                self._seal()
            if self._close_popups:
                imgui.close_current_popup()
            imgui.end_popup()
            if changed:
                rgb = tuple(min(max(edited(c), 0.0), 1.0) for c in value[:3])
                self._do(world, "set", Assign(tuple(paths), rgb))

    def _colours(self, world: World) -> None:
        if not imgui.collapsing_header("Colours", imgui.TreeNodeFlags_.default_open):
            return
        if world.ball is not None:
            self._colour(world, "ball", ["ball.material.color"])
            imgui.same_line()
        swings = [f"swing[{i}].material.color" for i in range(len(world.swings))]
        self._colour(world, "swings", swings)
        if world.floor is not None:
            self._colour(world, "floor", ["floor.material.color"])
            imgui.same_line()
        self._colour(world, "background", ["scene.background"])

    def _simulation(self, world: World) -> None:
        if not imgui.collapsing_header("Simulation", imgui.TreeNodeFlags_.default_open):
            return
        for p in _SIMULATION_SLIDERS:
            self._widget(world, p, [p.path], p.key)
        self._widget(world, _PAUSED, [_PAUSED.path], "paused")
        imgui.same_line()
        if imgui.button("step"):
            self._do(world, "step")
        self._rect("step")
        imgui.same_line()
        if imgui.button("reset"):
            self._do(world, "reset")
        self._rect("reset")

    def _lights(self, world: World) -> None:
        if not imgui.collapsing_header("Lights", imgui.TreeNodeFlags_.default_open):
            return
        remove = None
        for i, light in enumerate(world.lights):
            imgui.push_id(i)
            if imgui.radio_button(f"{i}", world.ui.light_index == i):
                self._do(world, "light_select", i)
            self._rect(f"light:{i}:select")
            imgui.same_line()
            self._colour(world, f"#light {i}", [f"light[{i}].color"])
            imgui.same_line()
            imgui.set_next_item_width(110)
            self._widget(world, _POWER, [f"light[{i}].power"], f"light:{i}:power", "##p")
            imgui.same_line()
            az, el = light_angles(light.direction)
            imgui.text(f"{math.degrees(az):.0f}/{math.degrees(el):.0f}")
            imgui.same_line()
            if imgui.small_button("x"):
                remove = i
            self._rect(f"light:{i}:remove")
            imgui.pop_id()
        if remove is not None:
            self._do(world, "light_remove", remove)
        imgui.begin_disabled(len(world.lights) >= MAX_LIGHTS)
        if imgui.button(f"add light ({len(world.lights)}/{MAX_LIGHTS})"):
            self._do(world, "light_add")
        self._rect("light_add")
        imgui.end_disabled()

    def _render(self, world: World) -> None:
        shown = imgui.collapsing_header("Render")
        self._rect("render:header")
        if not shown:
            return
        for p in _RENDER_WIDGETS:
            self._widget(world, p, [p.path], p.key)
