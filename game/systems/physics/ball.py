"""The ball: a solid sphere as a pymunk circle (or its mesh's convex pieces), and the speed
at which it could tunnel."""

from __future__ import annotations

import pymunk

from game.world.components import BallBody, Pose


def build_ball(ball: BallBody, pose: Pose) -> tuple[pymunk.Body, list[pymunk.Shape]]:
    """Body and shapes in the ball's state: a circle with the solid sphere's moment
    2/5 m r^2 (not pymunk's disk moment), or the collider's convex pieces with its centre
    of mass and moment. The body's position is the mesh's centre (the pose the renderer
    draws), its centre of gravity the collider's centre of mass."""
    body = pymunk.Body(ball.cfg.mass, ball.moment)
    if ball.collider is not None:
        body.center_of_gravity = ball.collider.center
    body.position = (pose.x, pose.y)
    body.angle = pose.angle
    body.velocity = ball.velocity
    body.angular_velocity = ball.omega
    shapes: list[pymunk.Shape]
    if ball.collider is None:
        shapes = [pymunk.Circle(body, ball.cfg.radius)]
    else:
        shapes = [pymunk.Poly(body, list(piece)) for piece in ball.collider.pieces]
    for shape in shapes:
        shape.friction = ball.cfg.friction
        shape.elasticity = ball.cfg.elasticity
    return body, shapes


def pass_through_speed(half_width: float, collider_thickness: float, dt: float) -> float:
    """The lowest speed (m/s) at which the ball can cross a board's mid-plane in one step.

    Chipmunk has no continuous collision: a ball moving (r + t/2)/dt or faster can start a
    step outside a board of thickness t and end it past its middle, then be pushed out
    through the far side. For a ball that is not round, r is half its narrowest width (it
    is at least that thick whichever way it meets the board), and t is the thinnest piece
    of any board.
    """
    return (half_width + collider_thickness / 2) / dt
