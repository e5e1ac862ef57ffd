"""Render and simulation settings: shading, shadows, switches, the clock and its speed."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from game.config.actions import Action
from game.config.schema import PARAMS, ShadingMode
from game.world import state
from game.world.edits.registry import Env, handles
from game.world.world import World

#: (shadow map size, PCF taps) from cheapest to finest; (512, 4) is the schema's default
#: setting. Costs and errors of each: bench/shadows.md.
SHADOW_QUALITY: tuple[tuple[int, int], ...] = ((512, 1), (512, 4), (1024, 4), (2048, 9))


@handles("shadow_quality")
def _shadow_quality(world: World, action: Action, value: Any, env: Env) -> str:
    r = world.render
    here = [i for i, q in enumerate(SHADOW_QUALITY) if q == (r.shadow_map_size, r.pcf)]
    index = (here[0] + 1) % len(SHADOW_QUALITY) if here else 0
    size, pcf = SHADOW_QUALITY[index]
    world.render = replace(r, shadow_map_size=size, pcf=pcf)
    return f"shadows {size}px, {pcf} taps"


@handles("shading")
def _shading(world: World, action: Action, value: Any, env: Env) -> str:
    modes = list(ShadingMode)
    current = world.render.shading
    world.render = replace(world.render, shading=modes[(modes.index(current) + 1) % len(modes)])
    return f"shading {world.render.shading}"


@handles("time_normal")
def _time_normal(world: World, action: Action, value: Any, env: Env) -> str:
    param = PARAMS["simulation.time_scale"]
    state.put(world, param.path, param.default)
    return f"{param.name} {param.format(param.default)}"


@handles("pause")
def _pause(world: World, action: Action, value: Any, env: Env) -> str:
    world.clock.paused = not world.clock.paused
    return "paused" if world.clock.paused else "running"


@handles("step")
def _step_once(world: World, action: Action, value: Any, env: Env) -> str:
    world.clock.paused = True
    world.requests.steps += 1
    return "step"


@handles("reset")
def _reset(world: World, action: Action, value: Any, env: Env) -> str:
    world.requests.reset = True
    world.revision += 1
    return "reset"
