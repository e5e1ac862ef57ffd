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
    vx, vy = b.velocity  # of the centre of mass
    kinetic = 0.5 * b.mass * (vx * vx + vy * vy) + 0.5 * b.moment * b.omega * b.omega
    pose = entity.transform.pose
    y = pose.y
    if b.collider is not None:  # the centre of mass, off the mesh's centre
        cx, cy = b.collider.center
        y += cx * math.sin(pose.angle) + cy * math.cos(pose.angle)
    return kinetic + b.mass * world.simulation.gravity * y


def pendulum_energy(s: SwingBody, g: float, angle: float, omega: float) -> float:
    """A pendulum swing's energy at (angle, omega): rotational kinetic energy about the
    mount plus potential energy above its lowest point (J). The board's centre of mass is
    `arm_length` from the mount, `arm_phase` ahead of the rod (the rod length and 0 for a
    box)."""
    kinetic = 0.5 * s.pivot_moment * omega * omega
    if s.collider is not None:
        angle += s.arm_phase
    return kinetic + s.mass * g * s.arm_length * (1.0 - math.cos(angle))


def swing_energy(world: World) -> float:
    """Rotational kinetic energy about the mount plus potential energy of every pendulum."""
    g = world.simulation.gravity
    total = 0.0
    for entity in world.swings:
        s = entity.swing
        if s is None or not s.is_pendulum:
            continue
        lowest_y = s.mount[1] - s.arm_length
        total += pendulum_energy(s, g, s.angle, s.omega) + s.mass * g * lowest_y
    return total


def total_energy(world: World) -> float:
    """Ball plus swings, J."""
    return ball_energy(world) + swing_energy(world)
