"""The chain of swings and the hands on it: add and remove a swing, grab, move a mount."""

from __future__ import annotations

from typing import Any

from game.config.actions import Action
from game.world import chain, hands
from game.world.edits.env import Env
from game.world.edits.registry import handles, key
from game.world.world import World


@key("swing_add")
def _add(world: World, action: Action) -> str:
    return chain.add_swing(world)


@key("swing_remove")
def _remove(world: World, action: Action) -> str:
    return chain.remove_swing(world)


@handles("grab")
def _grab(world: World, value: Any, env: Env) -> str:
    return hands.grab(world, value)


@handles("move")
def _move(world: World, value: Any, env: Env) -> str:
    return hands.move(world, value)
