"""Edits of parameter values: stepping, setting from the panel, toggling."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from game.config.actions import Action
from game.config.params import Kind, Param
from game.config.schema import PARAMS, param_at
from game.world import chain, state
from game.world.components import Vec3
from game.world.edits.registry import Env, handles, steps
from game.world.world import World


@dataclass(frozen=True)
class Assign:
    """The value of the "set" action: these concrete paths all take `value`."""

    paths: tuple[str, ...]
    value: Any


def stable_unit(v: Vec3) -> Vec3:
    """v normalised to a fixed point of normalisation, so save-then-load keeps it exactly."""
    for _ in range(8):
        n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
        w = (v[0] / n, v[1] / n, v[2] / n)
        if w == v:
            break
        v = w
    return v


def clamp(value: float, lo: float, hi: float) -> float:
    return lo if value < lo else hi if value > hi else value


def step_paths(world: World, param: Param, paths: Sequence[str], steps: float) -> float:
    """Move each path's value by `steps` of the parameter's steps; the first's new value."""
    for path in paths:
        state.put(world, path, param.stepped(state.get(world, path), steps))
    return float(state.get(world, paths[0]))


@steps("simulation.ball_speed", "simulation.time_scale")
def _stepping(world: World, action: Action, param: Param, steps: float) -> str:
    """A stepping action on a value the world holds once (ball speed, time scale)."""
    value = step_paths(world, param, [param.path], steps)
    return f"{param.name} {param.format(value)}"


def _checked(param: Param, value: Any) -> Any:
    """A value for `param` as the loader would accept it (numbers held in range; not a
    finite number: Refused)."""
    kind = param.kind
    if kind is Kind.NUMBER:
        return chain.settled(param, value)
    if kind is Kind.BOOL:
        return bool(value)
    if kind is Kind.CHOICE:
        assert param.enum is not None
        return param.enum(value)
    if kind is Kind.COLOR:
        lo, hi = param.bounds
        return tuple(clamp(chain.finite(param, c), lo, hi) for c in value[:3])
    if kind is Kind.INTEGER and param.choices and value not in param.choices:
        raise ValueError(f"{param.path}: {value!r} is not one of {param.choices}")
    if kind is Kind.INTEGER:
        bounded = param.lo is not None and param.hi is not None
        return int(param.clamp(int(value))) if bounded else int(value)
    raise ValueError(f"{param.path} cannot be set directly")


@handles("set")
def _set(world: World, action: Action, value: Any, env: Env) -> str:
    if not isinstance(value, Assign):
        raise TypeError(f"set takes an Assign, not {value!r}")
    for path in value.paths:
        if path.startswith("swing[") and path.rpartition(".")[2] in state.SWING_KEYS:
            state.put(world, path, chain.checked_value(world, path, value.value))
        else:
            state.put(world, path, _checked(param_at(path), value.value))
    return ""


@handles("shadows", "gizmos", "shadow_debug", "physics_debug")
def _switch(world: World, action: Action, value: Any, env: Env) -> str:
    """A toggling key flips the render switch of its name."""
    return toggle(world, f"render.{action.name}")


def toggle(world: World, path: str) -> str:
    value = not state.get(world, path)
    state.put(world, path, value)
    return f"{PARAMS[path].name} {'on' if value else 'off'}"
