"""Every action's handler, checked against the catalogue at import."""

from __future__ import annotations

from collections.abc import Callable

from game.config.actions import ACTIONS, Gesture
from game.world import chain, framing, hands
from game.world.edits.app import _back, _cycle_hud, _quit, _save, _screenshot, _toggle_ui
from game.world.edits.camera import (
    _focus,
    _follow,
    _orbit,
    _pan,
    _reset_view,
    _view_chain,
    _view_preset,
    _zoom,
)
from game.world.edits.colours import _hsv_step, _preset_color
from game.world.edits.files import (
    _answer,
    _count,
    _open,
    _open_file,
    _reload,
    _save_as,
    _watch,
    history_of,
)
from game.world.edits.lights import (
    _add_light,
    _aim_light,
    _cycle_light,
    _light_color,
    _light_power,
    _remove_light,
    _select_light,
    _turn_drag,
    _turn_key,
)
from game.world.edits.materials import _cycle_texture, _material_step, apply_texture
from game.world.edits.registry import HANDLERS, Handler
from game.world.edits.render import _shading, _shadow_quality
from game.world.edits.selecting import _select_next_swing, select
from game.world.edits.simulation import _pause, _reset, _step_once, _time_normal
from game.world.edits.values import _set, _stepping, toggle
from game.world.selection import (
    BACKGROUND,
    BALL,
    FLOOR,
    LIGHT,
    SWINGS,
)
from game.world.world import World


def _key(run: Callable[[World], str]) -> Handler:
    """A handler for an action that takes no value."""
    return lambda w, v, e: run(w)


HANDLERS.update(
    {
        "help": _key(lambda w: _toggle_ui(w, "show_help")),
        "panel": _key(lambda w: _toggle_ui(w, "show_panel")),
        "hud": _key(_cycle_hud),
        "screenshot": lambda w, v, e: _screenshot(w, e),
        "save": lambda w, v, e: _save(w, e),
        "quit": _key(_quit),
        "back": _key(_back),
        "open": _key(_open),
        "reload": _key(_reload),
        "undo": lambda w, v, e: history_of(e).undo(w, _count(v)),
        "redo": lambda w, v, e: history_of(e).redo(w, _count(v)),
        "record_view": lambda w, v, e: history_of(e).record_view(w),
        "open_file": _open_file,
        "save_as": _save_as,
        "watch": _watch,
        "answer": _answer,
        "pause": _key(_pause),
        "step": _key(_step_once),
        "reset": _key(_reset),
        "ball_faster": _key(lambda w: _stepping(w, "ball_faster")),
        "ball_slower": _key(lambda w: _stepping(w, "ball_slower")),
        "time_faster": _key(lambda w: _stepping(w, "time_faster")),
        "time_slower": _key(lambda w: _stepping(w, "time_slower")),
        "time_normal": _key(_time_normal),
        "select_ball": _key(lambda w: select(w, BALL)),
        "select_swings": _key(lambda w: select(w, SWINGS)),
        "select_swing": _key(_select_next_swing),
        "select_background": _key(lambda w: select(w, BACKGROUND)),
        "select_floor": _key(lambda w: select(w, FLOOR)),
        "select_light": _key(lambda w: select(w, LIGHT)),
        "color_next": _key(lambda w: _preset_color(w, 1)),
        "color_prev": _key(lambda w: _preset_color(w, -1)),
        "hue_up": _key(lambda w: _hsv_step(w, 0, "hue_up")),
        "hue_down": _key(lambda w: _hsv_step(w, 0, "hue_down")),
        "saturation_up": _key(lambda w: _hsv_step(w, 1, "saturation_up")),
        "saturation_down": _key(lambda w: _hsv_step(w, 1, "saturation_down")),
        "value_up": _key(lambda w: _hsv_step(w, 2, "value_up")),
        "value_down": _key(lambda w: _hsv_step(w, 2, "value_down")),
        "texture_next": lambda w, v, e: _cycle_texture(w, 1, e),
        "texture_prev": lambda w, v, e: _cycle_texture(w, -1, e),
        "light_add": _add_light,
        "light_remove": _remove_light,
        "light_next": _key(lambda w: _cycle_light(w, 1)),
        "light_prev": _key(lambda w: _cycle_light(w, -1)),
        "light_left": _key(lambda w: _turn_key(w, "light_left")),
        "light_right": _key(lambda w: _turn_key(w, "light_right")),
        "light_up": _key(lambda w: _turn_key(w, "light_up")),
        "light_down": _key(lambda w: _turn_key(w, "light_down")),
        "light_brighter": _key(lambda w: _light_power(w, "light_brighter")),
        "light_dimmer": _key(lambda w: _light_power(w, "light_dimmer")),
        "light_color": _key(_light_color),
        "shading": _key(_shading),
        "shadows": _key(lambda w: toggle(w, "render.shadows")),
        "shadow_quality": _key(_shadow_quality),
        "gizmos": _key(lambda w: toggle(w, "render.gizmos")),
        "shadow_debug": _key(lambda w: toggle(w, "render.shadow_debug")),
        "physics_debug": _key(lambda w: toggle(w, "render.physics_debug")),
        "follow": _key(_follow),
        "view_chain": _key(_view_chain),
        "view_front": _key(lambda w: _view_preset(w, framing.ViewPreset.FRONT)),
        "view_side": _key(lambda w: _view_preset(w, framing.ViewPreset.SIDE)),
        "view_top": _key(lambda w: _view_preset(w, framing.ViewPreset.TOP)),
        "focus": _key(_focus),
        "view_reset": _key(_reset_view),
        "zoom_in": _key(lambda w: _zoom(w, ACTIONS["zoom_in"].steps)),
        "zoom_out": _key(lambda w: _zoom(w, ACTIONS["zoom_out"].steps)),
        # the mouse
        "orbit": _orbit,
        "pan": _pan,
        "zoom": lambda w, v, e: _zoom(w, float(v)),
        "pick": select,
        "turn_light": _turn_drag,
        "aim_light": _aim_light,
        "grab": lambda w, v, e: hands.grab(w, v),
        "move": lambda w, v, e: hands.move(w, v),
        "swing_add": _key(chain.add_swing),
        "swing_remove": _key(chain.remove_swing),
        # the panel and file drops
        "select": select,
        "light_select": _select_light,
        "set": _set,
        "texture": apply_texture,
    }
)


def _material_handler(name: str) -> Handler:
    """Keys step the selection's material by the action's steps, the wheel by its clicks."""
    action = ACTIONS[name]
    assert action.param is not None
    key = action.param.removeprefix("material.")
    if action.gesture is Gesture.WHEEL:
        return lambda w, v, e: _material_step(w, key, float(v))
    return lambda w, v, e: _material_step(w, key, action.steps)


for _action in ACTIONS.values():
    if _action.param is not None and _action.param.startswith("material."):
        HANDLERS[_action.name] = _material_handler(_action.name)


if set(HANDLERS) != set(ACTIONS):  # every declared action is done here, and nothing else
    raise AssertionError(sorted(set(HANDLERS) ^ set(ACTIONS)))
