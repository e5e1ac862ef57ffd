"""The user's speed settings changed through the app's own edit (the panel's `set` action):
the value held in its declared range, a value that is not a finite number refused; the
physics applies the new setting on its next update or advance."""

from __future__ import annotations

from game.systems.physics import PhysicsSystem
from game.world import World
from game.world.edits import Assign, Editor


def scale_ball_speed(physics: PhysicsSystem, world: World, factor: float) -> None:
    """Set the ball-speed multiplier to `factor` times its value and let the physics scale
    the ball's motion now."""
    Editor().attempt(
        world, "set", Assign(("simulation.ball_speed",), world.simulation.ball_speed * factor)
    )
    physics.advance(world, 0)


def set_time_scale(world: World, value: float) -> None:
    """Set the simulated seconds per wall second."""
    Editor().attempt(world, "set", Assign(("simulation.time_scale",), value))
