"""The simulation clock: pause, step, reset, time scale."""

from __future__ import annotations

from game.config.schema import PARAMS
from game.world.world import World


def _time_normal(world: World) -> str:
    param = PARAMS["simulation.time_scale"]
    world.simulation.time_scale = param.default
    return f"{param.name} {param.format(param.default)}"


def _pause(world: World) -> str:
    world.clock.paused = not world.clock.paused
    return "paused" if world.clock.paused else "running"


def _step_once(world: World) -> str:
    world.clock.paused = True
    world.requests.steps += 1
    return "step"


def _reset(world: World) -> str:
    world.requests.reset = True
    world.revision += 1
    return "reset"
