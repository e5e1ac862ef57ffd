"""The panel's Chain section: add or remove a swing, and the selected swing's layout.

Rod length, tilt, drive and damping are the sliders their parameters declare; the board's
size is one three-part slider over the declared range. Every change is a `set` through
`Editor.perform`, held in the loader's range (`game.world.chain.checked_value`), and the
physics rebuilds its space from it. The mount (a fixed board's centre) is moved in the view
(Alt + left drag on the board), and shown here.
"""

from __future__ import annotations

from imgui_bundle import imgui

from game.config.schema import MAX_SWINGS, PARAMS
from game.systems.hud.widgets import Widgets
from game.world.components import Target

#: The selected swing's sliders, in this order; pendulum-only ones are skipped on a fixed board.
SLIDERS = tuple(
    PARAMS[f"swing.{key}"] for key in ("rod_length", "tilt", "drive", "damping", "board")
)


def chain(ui: Widgets) -> None:
    """The Chain section of the panel."""
    if not ui.header("Chain", "chain:header"):
        return
    swings = ui.world.swing_bodies
    sel = ui.world.ui.selected
    index = sel.index if sel.target is Target.SWING and sel.index < len(swings) else None
    label = "add swing after this" if index is not None else "add swing at the end"
    ui.button("chain:add", label, "swing_add", say=True, disabled=len(swings) >= MAX_SWINGS)
    imgui.same_line()
    ui.button("chain:remove", "remove", "swing_remove", say=True, disabled=index is None)
    if index is None:
        imgui.text_disabled(f"{len(swings)} swings; select one to edit it")
        return
    s = swings[index]
    where = s.cfg.mount if s.is_pendulum else s.cfg.center
    kind = "pendulum, mount" if s.is_pendulum else "fixed board, centre"
    imgui.text(f"swing {index}: {kind} ({where[0]:.3f}, {where[1]:.3f})")
    for p in SLIDERS:
        if p.only is None or p.only == s.cfg.kind.value:
            ui.param(p, [f"swing[{index}].{p.key}"], f"chain:{p.key}")
