"""The action registry: every catalogued action has exactly one handler, and a handler
registered twice or for a name that is no action is refused."""

from __future__ import annotations

from typing import Any

import pytest

from game.config.actions import ACTIONS, Action
from game.world.edits import Editor, Env, Refused
from game.world.edits.registry import HANDLERS, STEPPERS, handles, stepping
from game.world.world import World


def _noop(world: World, action: Action, value: Any, env: Env) -> str:
    return ""


def test_every_action_has_one_handler() -> None:
    assert set(HANDLERS) == set(ACTIONS)


def test_every_stepping_action_is_done_by_its_parameters_stepper() -> None:
    stepped = {a.param for a in ACTIONS.values() if stepping(a)}
    assert stepped == set(STEPPERS)
    assert {"simulation.ball_speed", "simulation.time_scale", "light.power"} <= stepped
    assert {"light.direction", "material.ka", "material.shininess"} <= stepped


def test_a_second_handler_is_refused() -> None:
    before = dict(HANDLERS)
    with pytest.raises(AssertionError, match="two handlers for 'pause'"):
        handles("pause")(_noop)
    with pytest.raises(AssertionError, match="two handlers for 'ka_up'"):
        handles("ka_up")(_noop)
    assert before == HANDLERS


def test_a_handler_for_no_action_is_refused() -> None:
    with pytest.raises(AssertionError, match="'no_such_action', which is no action"):
        handles("no_such_action")(_noop)
    assert "no_such_action" not in HANDLERS


def test_attempt_returns_the_outcome_or_the_refusal(world: World, editor: Editor) -> None:
    done = editor.attempt(world, "pause")
    assert not isinstance(done, Refused) and done.message == "paused" and done.changes
    refused = editor.attempt(world, "light_select", 99)
    assert isinstance(refused, Refused) and refused.message == "no light 99"
