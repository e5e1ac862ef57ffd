"""The editing panel: Dear ImGui widgets bound to the world, fed from pyglet events.

`Panel.feed_*` take pyglet events (window coordinates, y up) and report whether ImGui
wants them, so the app can keep captured input from moving the camera or firing hotkeys.
`Panel.frame` builds the widgets (changing the world directly) and `Panel.draw` renders them
with `ImGuiRenderer`. Item rectangles are recorded by name so tests can click them.
"""

from __future__ import annotations

import math

import moderngl
from imgui_bundle import imgui

from game.config.schema import MAX_LIGHTS, SHADING_MODES
from game.systems.hud.imgui_renderer import ImGuiRenderer
from game.world import edits as actions
from game.world.selection import Refused, describe, selected_materials
from game.world.world import World

PANEL_WIDTH = 300
ITEM_WIDTH = 175
#: pyglet mouse button bits -> ImGui button index.
_BUTTONS = {1: 0, 4: 1, 2: 2}


def _key_map() -> dict[int, int]:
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

    def __init__(self, ctx: moderngl.Context, env: actions.Env | None = None) -> None:
        self.context = imgui.create_context()
        imgui.set_current_context(self.context)
        io = imgui.get_io()
        io.set_ini_filename("")  # no imgui.ini files left in the user's folder
        # No keyboard navigation: with it ImGui claims the keyboard whenever its window has
        # focus, and hotkeys would stop after any click on the panel.
        imgui.style_colors_dark()
        self.renderer = ImGuiRenderer(ctx)
        self.env = env or actions.Env()
        #: Messages from panel actions (refusals) for the app to show in the HUD.
        self.messages: list[str] = []
        self.rects: dict[str, tuple[float, float, float, float]] = {}
        self._keys = _key_map()
        self._height = 1
        self._drawn = False
        self._item_width = 0.0
        self._down: set[int] = set()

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
        """Build this frame's widgets; values the user changes go straight into the world."""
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
        imgui.set_next_window_pos(imgui.ImVec2(w - PANEL_WIDTH - 6, 6), imgui.Cond_.always)
        # As tall as its contents, at most the window: the scene stays visible below it.
        imgui.set_next_window_size_constraints(
            imgui.ImVec2(PANEL_WIDTH, 0), imgui.ImVec2(PANEL_WIDTH, max(h - 12, 1))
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
        self._lights(world)
        self._render(world)
        imgui.pop_item_width()
        imgui.end()
        imgui.render()
        self._drawn = True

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

    def _selection(self, world: World) -> None:
        if imgui.button("save scene"):
            world.requests.save = self.env.save_path
        self._rect("save")
        imgui.same_line()
        if imgui.button("screenshot"):
            world.requests.screenshot = self.env.screenshot_path()
        self._rect("screenshot")
        imgui.text(f"Editing: {describe(world)}")
        options = [("ball", "ball"), ("swings", "swings"), ("floor", "floor"), ("background", "bg")]
        for i, (sel, label) in enumerate(options):
            if i:
                imgui.same_line()
            if imgui.radio_button(label, world.ui.selected == sel):
                world.ui.selected = sel
            self._rect(f"select:{sel}")
        count = len(world.swings)
        if count:
            index = (
                int(world.ui.selected.split(":")[1])
                if world.ui.selected.startswith("swing:")
                else -1
            )
            changed, value = imgui.slider_int("one swing", max(index, 0), 0, count - 1)
            self._rect("swing")
            if changed:
                world.ui.selected = f"swing:{value}"

    def _material(self, world: World) -> None:
        if not imgui.collapsing_header("Material", imgui.TreeNodeFlags_.default_open):
            return
        try:
            materials = selected_materials(world)
        except Refused as refusal:
            imgui.text_disabled(refusal.message)
            return
        m = materials[0]
        for field, lo, hi, flags in (
            ("ka", 0.0, 1.0, 0),
            ("kd", 0.0, 1.0, 0),
            ("ks", 0.0, 1.0, 0),
            ("shininess", 1.0, 1000.0, imgui.SliderFlags_.logarithmic),
        ):
            changed, value = self._slider(
                field,
                field,
                getattr(m, field),
                lo,
                hi,
                "%.1f" if field == "shininess" else "%.2f",
                flags,
            )
            if changed:
                for each in materials:
                    setattr(each, field, value)
        options = [None, *self.env.textures]
        names = ["none", *(p.name for p in self.env.textures)]
        current = options.index(m.texture) if m.texture in options else -1
        if current < 0:  # a dropped file: show it as an extra entry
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
            imgui.end_combo()
        if chosen is not None:
            try:
                self.messages.append(actions.apply_texture(world, options[chosen], self.env))
            except Refused as refusal:
                self.messages.append(refusal.message)

    def _colour(self, label: str, holders: list[tuple[object, str]]) -> None:
        if not holders:
            return
        obj, attr = holders[0]
        color = getattr(obj, attr)
        name = f"colour:{label}"
        if imgui.color_button(f"##{name}", imgui.ImVec4(*color, 1.0)):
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
            imgui.end_popup()
            if changed:
                rgb = tuple(min(max(float(c), 0.0), 1.0) for c in value[:3])
                for o, a in holders:
                    setattr(o, a, rgb)

    def _colours(self, world: World) -> None:
        if not imgui.collapsing_header("Colours", imgui.TreeNodeFlags_.default_open):
            return
        if world.ball is not None:
            self._colour("ball", [(world.ball.material, "color")])
            imgui.same_line()
        self._colour("swings", [(s.material, "color") for s in world.swings])
        if world.floor is not None:
            self._colour("floor", [(world.floor.material, "color")])
            imgui.same_line()
        self._colour("background", [(world.render, "background")])

    def _simulation(self, world: World) -> None:
        if not imgui.collapsing_header("Simulation", imgui.TreeNodeFlags_.default_open):
            return
        lo, hi = actions.BALL_SPEED_RANGE
        changed, value = self._slider(
            "ball_speed",
            "ball speed",
            world.ball_speed,
            lo,
            hi,
            "x%.2f",
            imgui.SliderFlags_.logarithmic,
        )
        if changed:
            world.ball_speed = value
        lo, hi = actions.TIME_SCALE_RANGE
        changed, value = self._slider(
            "time_scale",
            "time scale",
            world.simulation.time_scale,
            lo,
            hi,
            "x%.3f",
            imgui.SliderFlags_.logarithmic,
        )
        if changed:
            world.simulation.time_scale = value
        changed, paused = imgui.checkbox("paused", world.clock.paused)
        self._rect("paused")
        if changed:
            world.clock.paused = paused
        imgui.same_line()
        if imgui.button("step"):
            actions.perform(world, "step", actions.Env())
        self._rect("step")
        imgui.same_line()
        if imgui.button("reset"):
            world.requests.reset = True
        self._rect("reset")

    def _lights(self, world: World) -> None:
        if not imgui.collapsing_header("Lights", imgui.TreeNodeFlags_.default_open):
            return
        remove = None
        for i, light in enumerate(world.lights):
            imgui.push_id(i)
            if imgui.radio_button(f"{i}", world.ui.light_index == i):
                world.ui.light_index = i
            self._rect(f"light:{i}:select")
            imgui.same_line()
            self._colour(f"#light {i}", [(light, "color")])
            imgui.same_line()
            imgui.set_next_item_width(110)
            lo, hi = 0.0, 5.0
            changed, power = self._slider(f"light:{i}:power", "##p", light.power, lo, hi, "%.2f")
            if changed:
                light.power = power
            imgui.same_line()
            az, el = actions.light_angles(light.direction)
            imgui.text(f"{math.degrees(az):.0f}/{math.degrees(el):.0f}")
            imgui.same_line()
            if imgui.small_button("x"):
                remove = i
            self._rect(f"light:{i}:remove")
            imgui.pop_id()
        if remove is not None:
            world.ui.light_index = remove
            actions.remove_light(world)
        imgui.begin_disabled(len(world.lights) >= MAX_LIGHTS)
        if imgui.button(f"add light ({len(world.lights)}/{MAX_LIGHTS})"):
            actions.add_light(world)
        self._rect("light_add")
        imgui.end_disabled()

    def _render(self, world: World) -> None:
        if not imgui.collapsing_header("Render"):
            return
        r = world.render
        modes = list(SHADING_MODES)
        changed, index = imgui.combo(
            "shading", modes.index(r.shading) if r.shading in modes else 0, modes
        )
        self._rect("shading")
        if changed:
            r.shading = modes[index]
        for attr, label in (
            ("shadows", "shadows"),
            ("gizmos", "light gizmos"),
            ("shadow_debug", "shadow maps"),
            ("physics_debug", "physics overlay"),
        ):
            changed, value = imgui.checkbox(label, getattr(r, attr))
            self._rect(attr)
            if changed:
                setattr(r, attr, value)
