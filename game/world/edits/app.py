"""The app's own state and its files: overlays, the HUD, screenshots, open, save, reload,
watch, the unsaved-edits question, undo and redo, quitting."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from game.config.actions import Action
from game.world.components import Answer, HudMode, Prompt
from game.world.edits.registry import Env, handles
from game.world.selection import Refused
from game.world.world import World

if TYPE_CHECKING:
    from game.world.history import History


@handles("help", "panel")
def _toggle_ui(world: World, action: Action, value: Any, env: Env) -> str:
    """Show or hide the overlay of the action's name (`UiState.show_help`, `show_panel`)."""
    attr = f"show_{action.name}"
    setattr(world.ui, attr, not getattr(world.ui, attr))
    return ""


@handles("hud")
def _cycle_hud(world: World, action: Action, value: Any, env: Env) -> str:
    modes = list(HudMode)
    world.ui.hud = modes[(modes.index(world.ui.hud) + 1) % len(modes)]
    return ""


@handles("back")
def _back(world: World, action: Action, value: Any, env: Env) -> str:
    """Close the innermost open thing: a question, the help, the panel; else ask to quit.
    (The app closes the panel's popups before this is fired.)"""
    ui = world.ui
    if ui.prompt is not None:
        ui.prompt, ui.prompt_text = None, ""
        return "cancelled"
    if ui.show_help:
        ui.show_help = False
    elif ui.show_panel:
        ui.show_panel = False
    else:
        world.requests.quit = True
    return ""


def history_of(env: Env) -> History:
    if env.history is None:
        raise Refused("there is no undo history here")
    return env.history


def _count(value: Any) -> int:
    """How many steps an undo or redo takes: None means one."""
    count = 1 if value is None else int(value)
    if count < 1:
        raise ValueError(f"undo and redo take a count >= 1, not {value!r}")
    return count


def _scene_path(value: Any) -> Path:
    text = "" if value is None else str(value).strip()
    if not text:
        raise Refused("no file name given")
    return Path(text).expanduser().resolve()


@handles("open")
def _open(world: World, action: Action, value: Any, env: Env) -> str:
    world.ui.prompt, world.ui.prompt_text = Prompt.OPEN, ""
    return ""


@handles("watch")
def _watch(world: World, action: Action, value: Any, env: Env) -> str:
    world.ui.watch = bool(value)
    return "watching the scene file" if world.ui.watch else "not watching the scene file"


@handles("answer")
def _answer(world: World, action: Action, value: Any, env: Env) -> str:
    """Save, discard or cancel: the app serves the first two and then does what was asked."""
    answer = Answer(value)
    if answer is Answer.CANCEL:
        world.ui.prompt = None
        return "cancelled"
    world.requests.answer = answer
    return ""


#: The request to the app each action makes: (`Requests` field, its value from the action's
#: value and the env). Opening a file also closes the question that asked for it.
_REQUESTS: dict[str, tuple[str, Callable[[Any, Env], Any]]] = {
    "screenshot": ("screenshot", lambda value, env: env.screenshot_path()),
    "save": ("save", lambda value, env: env.save_path),
    "save_as": ("save", lambda value, env: _scene_path(value)),
    "open_file": ("open", lambda value, env: _scene_path(value)),
    "reload": ("reload", lambda value, env: True),
    "quit": ("quit", lambda value, env: True),
}


@handles(*_REQUESTS)
def _request(world: World, action: Action, value: Any, env: Env) -> str:
    field, make = _REQUESTS[action.name]
    setattr(world.requests, field, make(value, env))
    if field == "open":
        world.ui.prompt, world.ui.prompt_text = None, ""
    return ""


handles("undo")(lambda world, action, value, env: history_of(env).undo(world, _count(value)))
handles("redo")(lambda world, action, value, env: history_of(env).redo(world, _count(value)))
handles("record_view")(lambda world, action, value, env: history_of(env).record_view(world))
