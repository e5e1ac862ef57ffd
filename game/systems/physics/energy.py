"""Total mechanical energy of the world (J), from the state physics writes into it.

Potential energy is m g y with y = 0 of the physics plane as the reference (the default
floor's height). Fixed boards never move and contribute nothing.
"""

from __future__ import annotations

import math

from game.world.components import SwingBody
from game.world.world import World


def ball_energy(world: World) -> float:
    """Translational + rotational kinetic energy plus potential energy of the ball."""
    entity = world.ball
    if entity is None or entity.ball is None:
        return 0.0
    b = entity.ball
    vx, vy = b.velocity
    kinetic = 0.5 * b.mass * (vx * vx + vy * vy) + 0.5 * b.moment * b.omega * b.omega
    return kinetic + b.mass * world.simulation.gravity * entity.transform.pose.y


def pendulum_energy(s: SwingBody, g: float, angle: float, omega: float) -> float:
    """A pendulum swing's energy at (angle, omega): rotational kinetic energy about the
    mount plus potential energy above its lowest point (J)."""
    kinetic = 0.5 * s.pivot_moment * omega * omega
    return kinetic + s.mass * g * s.rod_length * (1.0 - math.cos(angle))


def swing_energy(world: World) -> float:
    """Rotational kinetic energy about the mount plus potential energy of every pendulum."""
    g = world.simulation.gravity
    total = 0.0
    for entity in world.swings:
        s = entity.swing
        if s is None or not s.is_pendulum:
            continue
        lowest_y = s.mount[1] - s.rod_length
        total += pendulum_energy(s, g, s.angle, s.omega) + s.mass * g * lowest_y
    return total


def total_energy(world: World) -> float:
    """Ball plus swings, J."""
    return ball_energy(world) + swing_energy(world)
