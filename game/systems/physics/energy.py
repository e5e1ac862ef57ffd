"""Total mechanical energy of the world (J), from the state physics writes into it.

Potential energy is m g y with y = 0 of the physics plane as the reference (the default
floor's height). Fixed boards never move and contribute nothing.
"""

from __future__ import annotations

import math

from game.world.components import BallBody, SwingBody
from game.world.world import World


def ball_energy_at(
    b: BallBody, g: float, y: float, angle: float, vx: float, vy: float, omega: float
) -> float:
    """The ball's energy with its body at height y turned `angle`, its centre of mass
    moving at (vx, vy), spinning at omega (J)."""
    kinetic = 0.5 * b.cfg.mass * (vx * vx + vy * vy) + 0.5 * b.moment * omega * omega
    if b.collider is not None:  # the centre of mass, off the mesh's centre
        cx, cy = b.collider.center
        y += cx * math.sin(angle) + cy * math.cos(angle)
    return kinetic + b.cfg.mass * g * y


def ball_energy(world: World) -> float:
    """Translational + rotational kinetic energy plus potential energy of the ball."""
    entity = world.ball
    if entity is None or entity.ball is None:
        return 0.0
    b = entity.ball
    pose = entity.transform.pose
    return ball_energy_at(b, world.simulation.gravity, pose.y, pose.angle, *b.velocity, b.omega)


def pendulum_energy(s: SwingBody, g: float, angle: float, omega: float) -> float:
    """A pendulum swing's energy at (angle, omega): rotational kinetic energy about the
    mount plus potential energy above its lowest point (J). The board's centre of mass is
    `arm_length` from the mount, `arm_phase` ahead of the rod (the rod length and 0 for a
    box)."""
    kinetic = 0.5 * s.pivot_moment * omega * omega
    return kinetic + s.cfg.mass * g * s.arm_length * (1.0 - math.cos(angle + s.arm_phase))


def resting_energy(s: SwingBody, g: float) -> float:
    """A pendulum's potential energy at rest, its lowest point, measured from y = 0 (J)."""
    return s.cfg.mass * g * (s.cfg.mount[1] - s.arm_length)


def one_swing_energy(s: SwingBody, g: float, angle: float, omega: float) -> float:
    """A pendulum's energy with potential measured from y = 0, as in the total (J)."""
    return pendulum_energy(s, g, angle, omega) + resting_energy(s, g)


def total_energy(world: World) -> float:
    """Ball plus every pendulum (rotational kinetic energy about the mount plus potential
    energy), J."""
    g = world.simulation.gravity
    pendulums = [s for s in world.swing_bodies if s.is_pendulum]
    return ball_energy(world) + sum(one_swing_energy(s, g, s.angle, s.omega) for s in pendulums)
