"""The panel's Chain section: add or remove a swing, and the selected swing's layout.

Rod length, tilt, drive and damping are the sliders their parameters declare; the board's
size is one three-part slider over the declared range. Every change is a `set` through
`Editor.perform`, held in the loader's range (`game.world.chain.checked_value`), and the
physics rebuilds its space from it. The mount (a fixed board's centre) is moved in the view
(Alt + left drag on the board), and shown here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from imgui_bundle import imgui

from game.config.schema import MAX_SWINGS, PARAMS
from game.world.components import Target
from game.world.edits import Assign
from game.world.world import World

if TYPE_CHECKING:
    from game.systems.hud.panel import Panel

#: The selected swing's sliders, in this order; pendulum-only ones are skipped on a fixed board.
SLIDERS = tuple(PARAMS[f"swing.{key}"] for key in ("rod_length", "tilt", "drive", "damping"))
BOARD = PARAMS["swing.board"]


class ChainSection:
    """Draws the Chain section of the panel."""

    def draw(self, panel: Panel, world: World) -> None:
        opened = imgui.collapsing_header("Chain")
        panel._rect("chain:header")
        if not opened:
            return
        swings = world.swings
        sel = world.ui.selected
        index = sel.index if sel.target is Target.SWING and sel.index < len(swings) else None
        imgui.begin_disabled(len(swings) >= MAX_SWINGS)
        label = "add swing after this" if index is not None else "add swing at the end"
        if imgui.button(label):
            panel._do(world, "swing_add", say=True)
        panel._rect("chain:add")
        imgui.end_disabled()
        imgui.same_line()
        imgui.begin_disabled(index is None)
        if imgui.button("remove"):
            panel._do(world, "swing_remove", say=True)
        panel._rect("chain:remove")
        imgui.end_disabled()
        if index is None:
            imgui.text_disabled(f"{len(swings)} swings; select one to edit it")
            return
        s = swings[index].swing
        assert s is not None
        where = s.cfg.mount if s.is_pendulum else s.cfg.center
        kind = "pendulum, mount" if s.is_pendulum else "fixed board, centre"
        imgui.text(f"swing {index}: {kind} ({where[0]:.3f}, {where[1]:.3f})")
        for p in SLIDERS:
            if p.only is None or p.only == s.cfg.kind.value:
                panel._widget(world, p, [f"swing[{index}].{p.key}"], f"chain:{p.key}")
        self._board(panel, world, index)

    def _board(self, panel: Panel, world: World, index: int) -> None:
        path = f"swing[{index}].board"
        s = world.swings[index].swing
        assert s is not None
        lo, hi = BOARD.bounds
        changed, value = imgui.slider_float3(
            BOARD.name, list(s.cfg.board), lo, hi, BOARD.fmt, imgui.SliderFlags_.logarithmic
        )
        panel._item_width = imgui.calc_item_width()
        panel._rect("chain:board", frame_only=True)
        if imgui.is_item_deactivated():
            panel._seal()  # let go: the next change of the board is its own undo entry
        if changed:
            board = tuple(min(max(float(v), lo), hi) for v in value)
            panel._do(world, "set", Assign((path,), board))
