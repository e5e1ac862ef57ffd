"""Every user action: what fires it, what it edits, how far one firing moves it, its help.

This is the one catalogue of actions. Chords live in `config/keys.toml` (the user's file
overrides them) under `[keys]` for KEY actions and `[mouse]` for DRAG, CLICK and WHEEL
actions; VALUE actions are fired by the panel and by file drops with a value and have no
chord. A stepping action names the parameter it steps (`param`, a path of
`game.config.schema.PARAMS`) and how many of that parameter's steps one firing takes, so its
help line, the edit and the parameter's range come from the same declaration.

The order here is the order of the help overlay and of the README's key table.
`game.world.edits.Editor.perform(world, name, value)` runs any of them.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from game.config.schema import MATERIAL_TERMS, PARAMS


class Gesture(Enum):
    """How an action is fired, and so what value `perform` gets with it."""

    #: A key chord; no value.
    KEY = "key"
    #: A mouse drag; value (dx, dy) in window pixels (pan: (dx, dy, viewport height)).
    DRAG = "drag"
    #: A mouse click; value: what is under the pointer (a `Selection`).
    CLICK = "click"
    #: The wheel; value: wheel clicks (float).
    WHEEL = "wheel"
    #: The panel or a file drop; value as `Action.value` says.
    VALUE = "value"


class Where(Enum):
    """Where a mouse press must land for its action to take the gesture. Mouse actions of
    different places may share a chord: a press on a light's handle takes the HANDLE action,
    one on the ball or a swing the OBJECT action, anywhere else the ANYWHERE one."""

    ANYWHERE = "anywhere"
    #: The ball or a swing's board.
    OBJECT = "object"
    #: A handle drawn in the view: a light's gizmo arrow (while gizmos are shown).
    HANDLE = "handle"


@dataclass(frozen=True)
class Action:
    name: str
    #: Help line; `{step}` is the parameter's signed step ("+0.05", "x1.25"), `{amount}`
    #: the unsigned one with its unit ("5 degrees"), `{label}` the parameter's name.
    text: str = "{label} {step}"
    gesture: Gesture = Gesture.KEY
    #: The parameter a stepping action moves (declaring path, e.g. "material.ka").
    param: str | None = None
    #: Edit steps of `param` per firing (+1 / -1), or the action's own amount when it has
    #: no parameter (hue degrees, zoom clicks, ...).
    steps: float = 0.0
    #: A held key repeats it (after `REPEAT_DELAY`, `REPEAT_RATE` times a second).
    repeat: bool = False
    #: What `perform`'s value is, for actions that take one.
    value: str = ""
    #: Mouse actions: where the press must land (see `Where`).
    where: Where = Where.ANYWHERE

    @property
    def help(self) -> str:
        """The line the help overlay and the README show."""
        if self.param is None:
            return self.text.format(amount=self.steps)
        p = PARAMS[self.param]
        amount = ""
        if p.step is not None:
            amount = f"{abs(p.step * self.steps):g}" + (f" {p.unit}" if p.unit else "")
        step = p.step_text(self.steps) if self.steps else ""
        return self.text.format(label=p.name, step=step, amount=amount, default=p.default)


def _step(name: str, text: str, param: str | None, steps: float = 1.0) -> Action:
    """A key that moves `param` by `steps` of its steps (no `param`: the action's own
    amount), repeating while held."""
    return Action(name, text, param=param, steps=steps, repeat=True)


def _pair(
    up: str, down: str, param: str | None, text: str = "{label} {step}", steps: float = 1.0
) -> tuple[Action, Action]:
    """A key that moves `param` up by `steps` and its twin that moves it down as far."""
    return _step(up, text, param, steps), _step(down, text, param, -steps)


def _value(name: str, text: str, value: str, gesture: Gesture = Gesture.VALUE) -> Action:
    """An action fired with a value (`Action.value` says what it is)."""
    return Action(name, text, gesture, value=value)


_KEY = Gesture.KEY
_HOW_MANY = "None for one edit, or how many (the history list)"
_TIME = "simulation.time_scale"
_LIGHT = "light.direction"
_SCENE_PATH = "a scene path"
ALL_ACTIONS: tuple[Action, ...] = (
    Action("help", "show / hide this help"),
    Action("panel", "show / hide the editing panel"),
    Action("hud", "HUD: short / long / off"),
    Action("screenshot", "save a PNG screenshot"),
    Action("save", "save the scene to TOML (loads back with --config)"),
    Action("open", "open a scene file (type its path; or drop a .toml on the window)"),
    Action("reload", "load the scene file again (asks first if there are unsaved edits)"),
    Action("undo", "undo the last edit", repeat=True, value=_HOW_MANY),
    Action("redo", "redo the last undone edit", repeat=True, value=_HOW_MANY),
    Action("back", "close what is open (popup, question, help, panel), else quit"),
    Action("quit", "quit (asks first if there are unsaved edits)"),
    Action("pause", "pause / resume the simulation"),
    Action("step", "pause and advance one physics step", repeat=True),
    Action("reset", "reset the scene to its start"),
    *_pair("ball_faster", "ball_slower", "simulation.ball_speed"),
    Action("time_faster", "{label} {step} (fast forward)", param=_TIME, steps=1.0),
    Action("time_slower", "{label} {step} (slow motion)", param=_TIME, steps=-1.0),
    Action("time_normal", "{label} back to {default:g}", param=_TIME),
    Action("select_ball", "edit the ball"),
    Action("select_swings", "edit all swings"),
    Action("select_swing", "edit one swing (press again for the next)"),
    Action("select_background", "edit the background"),
    Action("select_floor", "edit the floor"),
    Action("select_light", "edit the selected light's colour"),
    Action("color_next", "next colour preset for the selection", steps=1),
    Action("color_prev", "previous colour preset for the selection", steps=-1),
    *_pair("hue_up", "hue_down", None, "hue {amount:+g} degrees", 15.0),
    *_pair("saturation_up", "saturation_down", None, "saturation {amount:+g}", 0.05),
    *_pair("value_up", "value_down", None, "value (brightness) {amount:+g}", 0.05),
    *(a for p in MATERIAL_TERMS for a in _pair(f"{p.key}_up", f"{p.key}_down", p.path)),
    Action("texture_next", "next shipped texture (or none)", steps=1),
    Action("texture_prev", "previous shipped texture (or none)", steps=-1),
    Action("light_add", "add a light (new direction and colour)"),
    _value(
        "light_remove",
        "remove the selected light",
        "None for the selected light, or a light's index (the panel)",
        _KEY,
    ),
    Action("light_next", "select the next light", steps=1),
    Action("light_prev", "select the previous light", steps=-1),
    _step("light_left", "turn the selected light {amount} left", _LIGHT, -1.0),
    _step("light_right", "turn the selected light {amount} right", _LIGHT),
    _step("light_up", "raise the selected light {amount} (steeper)", _LIGHT),
    _step("light_down", "lower the selected light {amount} (flatter)", _LIGHT, -1.0),
    *_pair("light_brighter", "light_dimmer", "light.power", "selected light's power {step}"),
    Action("light_color", "next colour preset for the selected light", steps=1),
    Action("shading", "next shading mode (flat / gouraud / phong)"),
    Action("shadows", "shadows on / off"),
    Action("shadow_quality", "next shadow quality (map size and PCF taps)"),
    Action("gizmos", "light gizmos on / off"),
    Action("shadow_debug", "shadow-map debug view on / off"),
    Action("physics_debug", "2D physics debug overlay on / off"),
    Action("follow", "follow camera on / off"),
    Action("view_chain", "view the whole chain (follow off)"),
    Action("view_front", "front view"),
    Action("view_side", "side view"),
    Action("view_top", "top view"),
    Action("focus", "frame the selection"),
    Action("swing_add", "add a swing after the selected one"),
    Action("swing_remove", "remove the selected swing"),
    Action("view_reset", "reset the camera to the scene's view"),
    Action("record_view", "put the camera view into the undo history"),
    _step("zoom_in", "zoom in", None),
    _step("zoom_out", "zoom out", None, -1.0),
    # -- the mouse -------------------------------------------------------------------------
    Action(
        "aim_light",
        "on a light's arrow (F7): aim that light",
        Gesture.DRAG,
        value="(light index, direction): the direction the drag ended at",
        where=Where.HANDLE,
    ),
    Action(
        "grab",
        "on the ball: grab, let go to throw; a swing: push",
        Gesture.DRAG,
        value="a Grab (what is held, where, the pointer's point in the plane), None to let go",
        where=Where.OBJECT,
    ),
    Action(
        "move",
        "on a swing: move its mount (fixed: centre)",
        Gesture.DRAG,
        value="(swing index, (x, y)): the mount or centre the drag ended at",
        where=Where.OBJECT,
    ),
    Action("orbit", "orbit the camera (from empty space)", Gesture.DRAG),
    Action("pan", "pan the camera", Gesture.DRAG),
    Action("zoom", "zoom the camera", Gesture.WHEEL),
    Action("pick", "select the object under the pointer", Gesture.CLICK),
    Action("turn_light", "turn the selected light", Gesture.DRAG),
    *(Action(p.key, f"{p.name} of the selection", Gesture.WHEEL, p.path) for p in MATERIAL_TERMS),
    # -- the panel and file drops ----------------------------------------------------------
    _value("select", "edit this", "a Selection"),
    _value("light_select", "select this light", "a light index"),
    _value(
        "set",
        "set parameters to a value",
        "an Assign: concrete paths and the value, held in the parameter's range",
    ),
    _value(
        "texture", "texture the selection with this image", "an image path, or None for no texture"
    ),
    _value("open_file", "open this scene file", _SCENE_PATH),
    _value("save_as", "save the scene to this file", _SCENE_PATH),
    _value(
        "watch", "reload the scene file whenever it changes on disk", "True to watch, False to stop"
    ),
    _value("answer", "answer the unsaved-edits question", "an Answer (save, discard, cancel)"),
)

#: Every action by name.
ACTIONS: dict[str, Action] = {a.name: a for a in ALL_ACTIONS}
KEY_ACTIONS: tuple[Action, ...] = tuple(a for a in ALL_ACTIONS if a.gesture is _KEY)
MOUSE_ACTIONS: tuple[Action, ...] = tuple(
    a for a in ALL_ACTIONS if a.gesture in (Gesture.DRAG, Gesture.CLICK, Gesture.WHEEL)
)
KEY_ACTION_NAMES: tuple[str, ...] = tuple(a.name for a in KEY_ACTIONS)
MOUSE_ACTION_NAMES: tuple[str, ...] = tuple(a.name for a in MOUSE_ACTIONS)
#: Key actions a held key repeats.
REPEATING = frozenset(a.name for a in KEY_ACTIONS if a.repeat)
