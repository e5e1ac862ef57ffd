"""The app's own state: help, panel, HUD, screenshot, save, quit."""

from __future__ import annotations

from game.world.components import (
    HudMode,
)
from game.world.edits.env import Env
from game.world.world import World


def _toggle_ui(world: World, attr: str) -> str:
    setattr(world.ui, attr, not getattr(world.ui, attr))
    return ""


def _cycle_hud(world: World) -> str:
    modes = list(HudMode)
    world.ui.hud = modes[(modes.index(world.ui.hud) + 1) % len(modes)]
    return ""


def _screenshot(world: World, env: Env) -> str:
    world.requests.screenshot = env.screenshot_path()
    return ""


def _save(world: World, env: Env) -> str:
    world.requests.save = env.save_path
    return ""


def _quit(world: World) -> str:
    world.requests.quit = True
    return ""


def _back(world: World) -> str:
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
