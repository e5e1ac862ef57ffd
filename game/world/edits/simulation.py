"""The simulation clock: pause, step, reset, time scale."""

from __future__ import annotations

from game.config.actions import Action
from game.config.schema import PARAMS
from game.world.edits.registry import key
from game.world.world import World


@key("time_normal")
def _time_normal(world: World, action: Action) -> str:
    param = PARAMS["simulation.time_scale"]
    world.simulation.time_scale = param.default
    return f"{param.name} {param.format(param.default)}"


@key("pause")
def _pause(world: World, action: Action) -> str:
    world.clock.paused = not world.clock.paused
    return "paused" if world.clock.paused else "running"


@key("step")
def _step_once(world: World, action: Action) -> str:
    world.clock.paused = True
    world.requests.steps += 1
    return "step"


@key("reset")
def _reset(world: World, action: Action) -> str:
    world.requests.reset = True
    world.revision += 1
    return "reset"
