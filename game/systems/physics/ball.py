"""The ball: a solid sphere as a pymunk circle, and the speed at which it could tunnel."""

from __future__ import annotations

import pymunk

from game.world.components import BallBody, Pose


def build_ball(ball: BallBody, pose: Pose) -> tuple[pymunk.Body, pymunk.Circle]:
    """Body (moment 2/5 m r^2, not pymunk's disk moment) and circle in the ball's state."""
    body = pymunk.Body(ball.mass, ball.moment)
    body.position = (pose.x, pose.y)
    body.angle = pose.angle
    body.velocity = ball.velocity
    body.angular_velocity = ball.omega
    shape = pymunk.Circle(body, ball.radius)
    shape.friction = ball.friction
    shape.elasticity = ball.elasticity
    return body, shape


def pass_through_speed(radius: float, collider_thickness: float, dt: float) -> float:
    """The lowest speed (m/s) at which the ball can cross a board's mid-plane in one step.

    Chipmunk has no continuous collision: a ball moving (r + t/2)/dt or faster can start a
    step outside a board of thickness t and end it past its middle, then be pushed out
    through the far side.
    """
    return (radius + collider_thickness / 2) / dt
