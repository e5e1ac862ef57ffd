"""Which handler does each action of `game.config.actions.ACTIONS`.

A handler registers on its action's name (`@handles`, or `@key` for an action that takes
no value); an action that steps a parameter (`Action.param` with `steps`, or the wheel on
it) is done by that parameter's stepper (`@steps`), so it is never named here. `seal`
checks that every action has exactly one handler.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from game.config.actions import ACTIONS, Action, Gesture
from game.world.edits.env import Env
from game.world.world import World

#: Does an action with its value: the HUD message; raises Refused if it cannot be done.
Handler = Callable[[World, Any, Env], str]
#: Does an action that takes no value (the action says its steps).
KeyHandler = Callable[[World, Action], str]
#: Moves a parameter by `steps` of its steps for `action`: the HUD message.
Stepper = Callable[[World, Action, float], str]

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


def handles(*names: str) -> Callable[[Handler], Handler]:
    """Register the decorated function as the handler of the actions `names`."""

    def register(handler: Handler) -> Handler:
        for name in names:
            _register(name, handler)
        return handler

    return register


def key(*names: str) -> Callable[[KeyHandler], KeyHandler]:
    """Register a handler of actions that take no value; it gets the fired action."""

    def register(run: KeyHandler) -> KeyHandler:
        for name in names:
            _register(name, _keyed(run, name))
        return run

    return register


def _keyed(run: KeyHandler, name: str) -> Handler:
    action = ACTIONS.get(name, Action(name, ""))  # an unknown name is refused on registering
    return lambda w, v, e: run(w, action)


def steps(*params: str) -> Callable[[Stepper], Stepper]:
    """Register the stepper of the parameters `params` (declaring paths)."""

    def register(stepper: Stepper) -> Stepper:
        for param in params:
            if param in STEPPERS:
                raise AssertionError(f"two steppers for {param!r}")
            STEPPERS[param] = stepper
        return stepper

    return register


def stepping(action: Action) -> bool:
    """Whether `action` steps a parameter: a key that moves it, or the wheel on it."""
    return action.param is not None and (action.steps != 0 or action.gesture is Gesture.WHEEL)


def _stepped(stepper: Stepper, action: Action) -> Handler:
    """Keys step by the action's steps, the wheel by its clicks."""
    if action.gesture is Gesture.WHEEL:
        return lambda w, v, e: stepper(w, action, float(v))
    return lambda w, v, e: stepper(w, action, action.steps)


def seal() -> None:
    """Give every stepping action its parameter's stepper, then check that every action
    has exactly one handler (AssertionError naming the ones without)."""
    for action in ACTIONS.values():
        if stepping(action):
            assert action.param is not None
            if action.param not in STEPPERS:
                raise AssertionError(
                    f"{action.name!r} steps {action.param!r}, which no stepper moves"
                )
            _register(action.name, _stepped(STEPPERS[action.param], action))
    missing = sorted(set(ACTIONS) - set(HANDLERS))
    if missing:
        raise AssertionError(f"actions without a handler: {missing}")
