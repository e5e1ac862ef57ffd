"""The user's speed settings changed as the app's edits change them: the new value in the
world, held in its declared range; the physics applies it on its next update or advance."""

from __future__ import annotations

import math
from dataclasses import replace

from game.config.schema import PARAMS
from game.systems.physics import PhysicsSystem
from game.world import World


def scale_ball_speed(physics: PhysicsSystem, world: World, factor: float) -> None:
    """Multiply the ball-speed setting by `factor` (a finite factor above 0; others are
    ignored) and let the physics scale the ball's motion now."""
    if math.isfinite(factor) and factor > 0.0:
        speed = PARAMS["simulation.ball_speed"].clamp(world.simulation.ball_speed * factor)
        world.simulation = replace(world.simulation, ball_speed=speed)
        physics.advance(world, 0)


def set_time_scale(world: World, value: float) -> None:
    """Set the simulated seconds per wall second (a finite value; others are ignored)."""
    if math.isfinite(value):
        scale = PARAMS["simulation.time_scale"].clamp(value)
        world.simulation = replace(world.simulation, time_scale=scale)
