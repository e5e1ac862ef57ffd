"""Scene files and the undo history."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from game.config.actions import Action
from game.world.components import (
    Answer,
    Prompt,
)
from game.world.edits.env import Env, HistoryHooks
from game.world.edits.registry import handles, key
from game.world.selection import (
    Refused,
)
from game.world.world import World


@handles("undo")
def _undo(world: World, value: Any, env: Env) -> str:
    return history_of(env).undo(world, _count(value))


@handles("redo")
def _redo(world: World, value: Any, env: Env) -> str:
    return history_of(env).redo(world, _count(value))


@handles("record_view")
def _record_view(world: World, value: Any, env: Env) -> str:
    return history_of(env).record_view(world)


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
