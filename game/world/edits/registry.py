"""Which handler does each action of `game.config.actions.ACTIONS`, and what handlers get.

A handler registers on its actions' names with `@handles` (decorating a function, or
called with a lambda); it gets the action as fired, so one handler serves several. An action
that steps a parameter (`Action.param` with `steps`, or the wheel on it) is done by that
parameter's stepper (`@steps`), so it is never named here. `seal` checks that every action
has exactly one handler. `Env` is what handlers need from outside the world.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

from game.config.actions import ACTIONS, Action, Gesture
from game.config.params import Param
from game.config.schema import PARAMS
from game.world.world import World

if TYPE_CHECKING:  # the history imports the edits
    from game.world.history import History


@dataclass
class Env:
    """What actions need from outside the world: shipped textures, an image check, file names,
    and the undo history (None: undo and redo are refused).

    `check_image` raises `game.errors.AssetError` for a file that cannot be used as a texture.
    """

    textures: Sequence[Path] = ()
    check_image: Callable[[Path], object] = lambda path: None
    screenshot_path: Callable[[], Path] = lambda: Path("screenshot.png")
    save_path: Path = Path("saved_scene.toml")
    history: History | None = None


#: Does an action: gets it as fired, its value (None for a key) and the env; returns the HUD
#: message, raises Refused if it cannot be done.
Handler = Callable[[World, Action, Any, Env], str]
#: Moves the parameter `action` steps by `steps` of its steps: the HUD message.
Stepper = Callable[[World, Action, Param, float], str]

H = TypeVar("H", bound=Handler)
S = TypeVar("S", bound=Stepper)

#: Each action's handler by name.
HANDLERS: dict[str, Handler] = {}
#: Each stepped parameter's stepper by declaring path ("material.ka").
STEPPERS: dict[str, Stepper] = {}


def _register(name: str, handler: Handler) -> None:
    if name not in ACTIONS:
        raise AssertionError(f"a handler for {name!r}, which is no action")
    if name in HANDLERS:
        raise AssertionError(f"two handlers for {name!r}")
    HANDLERS[name] = handler


def handles(*names: str) -> Callable[[H], H]:
    """Register the decorated function as the handler of the actions `names`."""

    def register(handler: H) -> H:
        for name in names:
            _register(name, handler)
        return handler

    return register


def steps(*params: str) -> Callable[[S], S]:
    """Register the stepper of the parameters `params` (declaring paths): the handler of
    every action that steps one of them."""

    def register(stepper: S) -> S:
        for param in params:
            if param in STEPPERS:
                raise AssertionError(f"two steppers for {param!r}")
            STEPPERS[param] = stepper
        for action in ACTIONS.values():
            if stepping(action) and action.param in params:
                _register(action.name, _step)
        return stepper

    return register


def stepping(action: Action) -> bool:
    """Whether `action` steps a parameter: a key that moves it, or the wheel on it."""
    return action.param is not None and (action.steps != 0 or action.gesture is Gesture.WHEEL)


def _step(world: World, action: Action, value: Any, env: Env) -> str:
    """A stepping action: keys step by the action's steps, the wheel by its clicks."""
    assert action.param is not None
    steps = float(value) if action.gesture is Gesture.WHEEL else action.steps
    return STEPPERS[action.param](world, action, PARAMS[action.param], steps)


def seal() -> None:
    """Check that every action has exactly one handler (AssertionError naming the ones
    without: a stepping one among them steps a parameter no stepper moves)."""
    missing = sorted(set(ACTIONS) - set(HANDLERS))
    if missing:
        raise AssertionError(f"actions without a handler: {missing}")
