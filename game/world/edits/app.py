"""The app's own state and its files: overlays, the HUD, screenshots, open, save, reload,
watch, the unsaved-edits question, undo and redo, quitting."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from game.config.actions import Action
from game.world.components import Answer, HudMode, Prompt
from game.world.edits.registry import Env, HistoryHooks, handles, key
from game.world.selection import Refused
from game.world.world import World

#: The overlays the "help" and "panel" actions show and hide.
_SHOWN = {"help": "show_help", "panel": "show_panel"}


@key(*_SHOWN)
def _toggle_ui(world: World, action: Action) -> str:
    attr = _SHOWN[action.name]
    setattr(world.ui, attr, not getattr(world.ui, attr))
    return ""


@key("hud")
def _cycle_hud(world: World, action: Action) -> str:
    modes = list(HudMode)
    world.ui.hud = modes[(modes.index(world.ui.hud) + 1) % len(modes)]
    return ""


@handles("screenshot")
def _screenshot(world: World, value: Any, env: Env) -> str:
    world.requests.screenshot = env.screenshot_path()
    return ""


@handles("save")
def _save(world: World, value: Any, env: Env) -> str:
    world.requests.save = env.save_path
    return ""


@key("quit")
def _quit(world: World, action: Action) -> str:
    world.requests.quit = True
    return ""


@key("back")
def _back(world: World, action: Action) -> str:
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


def history_of(env: Env) -> HistoryHooks:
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


@key("open")
def _open(world: World, action: Action) -> str:
    world.ui.prompt, world.ui.prompt_text = Prompt.OPEN, ""
    return ""


@handles("open_file")
def _open_file(world: World, value: Any, env: Env) -> str:
    world.ui.prompt, world.ui.prompt_text = None, ""
    world.requests.open = _scene_path(value)
    return ""


@key("reload")
def _reload(world: World, action: Action) -> str:
    world.requests.reload = True
    return ""


@handles("save_as")
def _save_as(world: World, value: Any, env: Env) -> str:
    world.requests.save = _scene_path(value)
    return ""


@handles("watch")
def _watch(world: World, value: Any, env: Env) -> str:
    world.ui.watch = bool(value)
    return "watching the scene file" if world.ui.watch else "not watching the scene file"


@handles("answer")
def _answer(world: World, value: Any, env: Env) -> str:
    """Save, discard or cancel: the app serves the first two and then does what was asked."""
    answer = Answer(value)
    if answer is Answer.CANCEL:
        world.ui.prompt = None
        return "cancelled"
    world.requests.answer = answer
    return ""


handles("undo")(lambda world, value, env: history_of(env).undo(world, _count(value)))
handles("redo")(lambda world, value, env: history_of(env).redo(world, _count(value)))
handles("record_view")(lambda world, value, env: history_of(env).record_view(world))
