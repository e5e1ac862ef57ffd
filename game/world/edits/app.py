"""The app's own state: help, panel, HUD, screenshot, save, quit."""

from __future__ import annotations

from typing import Any

from game.config.actions import Action
from game.world.components import (
    HudMode,
)
from game.world.edits.env import Env
from game.world.edits.registry import handles, key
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
