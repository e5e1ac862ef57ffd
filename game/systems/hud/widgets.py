"""The panel's widget toolkit: Dear ImGui controls that edit the world through the editor.

A `Widgets` is bound to one `Editor`; each frame `begin` gives it the world to edit. Its
controls perform their change with `attempt` (one `Editor.attempt`; refusals are said in
the HUD) and record their rectangle in `rects` by name, so tests can click
them. `param` draws the widget a parameter declares (`game.config.schema.PARAMS`) over its
declared range and format. A panel section is a function drawing with a `Widgets`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from imgui_bundle import imgui

from game.config.params import Kind, Param, Widget
from game.config.schema import PARAMS
from game.world import state
from game.world.edits import Assign, Editor
from game.world.selection import Refused
from game.world.world import World

SLIDERS = (Widget.SLIDER, Widget.LOG_SLIDER)
#: An item's rectangle: (left, top, right, bottom) in window units, y down (ImGui's).
ItemRect = tuple[float, float, float, float]


def edited(value: float) -> float:
    """A value as ImGui edited it: the shortest decimal of its single-precision float, so a
    slider's 0.89 is saved as 0.89, not 0.8899999856948853."""
    return float(str(np.float32(value)))


class Widgets:
    """Controls bound to an editor; the rectangles of this frame's items."""

    def __init__(self, editor: Editor, say: Callable[[str], None]) -> None:
        self.editor = editor
        self._world: World | None = None
        #: Shows a message in the HUD: refusals, and outcomes asked to be said.
        self.say = say
        #: This frame's item rectangles, by name.
        self.rects: dict[str, ItemRect] = {}
        #: Close the open popup this frame (Esc).
        self.closing_popups = False

    def begin(self, world: World) -> None:
        """A new frame editing `world`."""
        self._world = world
        self.rects.clear()

    @property
    def world(self) -> World:
        """The world this frame's controls edit."""
        if self._world is None:
            raise RuntimeError("Widgets.begin(world) comes before the first control")
        return self._world

    # -- actions -------------------------------------------------------------------------
    def attempt(self, action: str, value: Any = None, say: bool = False) -> None:
        """Attempt an edit; refusals (and, with `say`, the outcome's message) go to the HUD."""
        result = self.editor.attempt(self.world, action, value)
        if isinstance(result, Refused) or (say and result.message):
            self.say(result.message)

    def seal_on_release(self) -> None:
        """The last item (a slider or picker) was let go: the next edit is a new history
        entry, so one drag is one undo step."""
        history = self.editor.env.history
        if imgui.is_item_deactivated() and history is not None:
            history.seal()

    def close_popup_if_asked(self) -> None:
        if self.closing_popups:
            imgui.close_current_popup()

    # -- rectangles ----------------------------------------------------------------------
    def rect(self, name: str, width: float | None = None, square: bool = False) -> None:
        """Record the last item's rectangle without the label on its right: `width` for a
        slider (its item width), `square` for a colour swatch."""
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        if square:
            width = hi.y - lo.y
        self.rects[name] = (lo.x, lo.y, hi.x if width is None else lo.x + width, hi.y)

    # -- controls ------------------------------------------------------------------------
    def header(self, label: str, name: str | None = None, default_open: bool = False) -> bool:
        """A collapsing header; whether its section is shown."""
        flags = imgui.TreeNodeFlags_.default_open if default_open else 0
        shown = imgui.collapsing_header(label, flags)
        if name is not None:
            self.rect(name)
        return shown

    def button(
        self,
        name: str,
        label: str,
        action: str,
        value: Any = None,
        say: bool = False,
        disabled: bool = False,
    ) -> None:
        """A button that attempts `action`; greyed out (and inert) while `disabled`."""
        imgui.begin_disabled(disabled)
        if imgui.button(label):
            self.attempt(action, value, say)
        self.rect(name)
        imgui.end_disabled()

    def radio(self, name: str, label: str, active: bool, action: str, value: Any) -> None:
        if imgui.radio_button(label, active):
            self.attempt(action, value)
        self.rect(name)

    def param(self, p: Param, paths: Sequence[str], name: str, label: str | None = None) -> None:
        """The parameter's declared widget, editing every path in `paths` at once."""
        label = p.name if label is None else label
        value = state.get(self.world, paths[0])
        changed, new = False, value
        width = imgui.calc_item_width() if p.widget in SLIDERS else None  # the frame's, no label
        if p.widget in SLIDERS:
            lo, hi = p.bounds
            flags = imgui.SliderFlags_.logarithmic if p.widget is Widget.LOG_SLIDER else 0
            if p.kind is Kind.VECTOR:
                changed, values = imgui.slider_float3(label, list(value), lo, hi, p.fmt, flags)
                new = tuple(min(max(float(v), lo), hi) for v in values)
            else:
                changed, new = imgui.slider_float(label, value, lo, hi, p.fmt, flags)
                new = p.settle(edited(new))
        elif p.widget is Widget.CHECKBOX:
            changed, new = imgui.checkbox(label, value)
        elif p.widget is Widget.COMBO:
            assert p.enum is not None
            members = list(p.enum)
            changed, index = imgui.combo(
                label, members.index(value), [str(m.value) for m in members]
            )
            new = members[index]
        self.rect(name, width)
        self.seal_on_release()
        if changed:
            self.attempt("set", Assign(tuple(paths), new))

    def params(self, *sections: str) -> None:
        """The declared widget of every parameter of `sections` that has one, in declaration
        order, each named by its key."""
        for p in PARAMS.values():
            if p.section in sections and p.widget is not Widget.NONE:
                self.param(p, [p.path], p.key)

    def colour(self, label: str, paths: Sequence[str]) -> None:
        """A swatch that opens a colour picker editing every path in `paths`; a label
        starting with "#" is shown only in the picker."""
        if not paths:
            return
        color = state.get(self.world, paths[0])
        name = f"colour:{label}"
        if imgui.color_button(f"##{name}", imgui.ImVec4(color[0], color[1], color[2], 1.0)):
            imgui.open_popup(name)
        self.rect(name, square=True)
        if not label.startswith("#"):
            imgui.same_line()
            imgui.text(label)
        if not imgui.begin_popup(name):
            return
        imgui.text(label.lstrip("#"))
        changed, value = imgui.color_picker3(
            f"##{name}:picker", list(color), imgui.ColorEditFlags_.no_side_preview
        )
        self.rect(f"{name}:picker")
        self.seal_on_release()
        self.close_popup_if_asked()
        imgui.end_popup()
        if changed:
            rgb = tuple(min(max(edited(c), 0.0), 1.0) for c in value[:3])
            self.attempt("set", Assign(tuple(paths), rgb))
