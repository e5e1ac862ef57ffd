"""The mouse joint: a stiff, damped spring from a point on a body to the pointer's point.

Box2D's mouse joint as a soft constraint (Catto, "Soft Constraints", GDC 2011), solved once
a step for the one body it holds, and applied as a force (and torque) for pymunk to
integrate with gravity. With the spring's natural frequency w and damping ratio zeta on an
effective mass m, stiffness k = m w^2 and damping c = 2 m zeta w; over a step h the
constraint's softness is gamma = 1 / (h (c + h k)) and its position feedback
k / (c + h k). The impulse on the anchor point is

    lambda = -(K + gamma I)^-1 (v_p + C k / (c + h k)),   |lambda| <= max_force h,

with K the point's inverse-mass matrix, v_p its velocity and C = p - target its offset. That
is backward Euler of the spring-damper, so it is stable at any stiffness and rate, and a
held body settles on the pointer without overshoot when zeta = 1 (it hangs g / w^2 below it,
1 cm at 5 Hz, as in Box2D). pymunk moves positions before it integrates velocities, so
p, v_p and K are taken at the pose the body will have when the force acts (x + h v), with
gravity's pull over the step included in v_p: a free ball follows exactly that recurrence.

The ball is held as a free body (mass m, moment I about its centre). A swing is the pinned
pendulum of `swing.py`: only its angle moves, so K = r_perp r_perp^T / I_pivot and the
effective mass along the grab is I_pivot / |r|^2; its torque goes through the swing's
velocity function (`SwingParams.push_torque`), the only place its angular velocity changes.
"""

from __future__ import annotations

import math

import pymunk

from game.systems.physics.swing import SwingModel
from game.world.grab import Grab

Vec2 = tuple[float, float]

#: A swing's grab point closer to the mount than this (m) is taken at this distance, so the
#: effective mass I / r^2 stays finite.
MIN_LEVER = 0.01


def _impulse(
    grab: Grab, h: float, inv_mass: float, inv_moment: float, mass: float, r: Vec2, p: Vec2, v: Vec2
) -> Vec2:
    """The soft constraint's impulse (N s) on the anchor point `r` from the centre, at `p`
    moving at `v`, held under max_force h."""
    w = 2.0 * math.pi * grab.frequency
    k = mass * w * w
    damp = 2.0 * mass * grab.damping_ratio * w
    gamma = 1.0 / (h * (damp + h * k))
    feedback = k / (damp + h * k)
    rx, ry = r
    k11 = inv_mass + inv_moment * ry * ry + gamma
    k12 = -inv_moment * rx * ry
    k22 = inv_mass + inv_moment * rx * rx + gamma
    cx, cy = p[0] - grab.target[0], p[1] - grab.target[1]
    bx, by = v[0] + feedback * cx, v[1] + feedback * cy
    det = k11 * k22 - k12 * k12
    lx = -(k22 * bx - k12 * by) / det
    ly = -(k11 * by - k12 * bx) / det
    most = grab.max_force * h
    size = math.hypot(lx, ly)
    if size > most:
        lx, ly = lx * most / size, ly * most / size
    return lx, ly


def pull_ball(body: pymunk.Body, grab: Grab, h: float, gravity: float) -> None:
    """Set the force and torque on the ball for the coming step (pymunk clears them after).

    The anchor is from the body's origin (the drawn centre); the force acts at the centre of
    gravity (off the origin for a mesh collider), so the lever is taken from there."""
    gx, gy = body.center_of_gravity
    c, s = math.cos(body.angle), math.sin(body.angle)
    x, y = body.position
    x, y = x + c * gx - s * gy, y + s * gx + c * gy  # the centre of gravity, in the world
    vx, vy = body.velocity
    omega = body.angular_velocity
    # The pose the velocities will be integrated at: positions move first.
    x, y = x + h * vx, y + h * vy
    angle = body.angle + h * omega
    vy += -gravity * h
    c, s = math.cos(angle), math.sin(angle)
    ax, ay = grab.anchor[0] - gx, grab.anchor[1] - gy
    rx, ry = c * ax - s * ay, s * ax + c * ay
    point_v = (vx - omega * ry, vy + omega * rx)
    mass, moment = body.mass, body.moment
    lx, ly = _impulse(grab, h, 1.0 / mass, 1.0 / moment, mass, (rx, ry), (x + rx, y + ry), point_v)
    body.force = (lx / h, ly / h)
    body.torque = (rx * ly - ry * lx) / h


def push_swing(model: SwingModel, grab: Grab, h: float) -> None:
    """Set the torque the swing's velocity function adds in the coming step."""
    params = model.params
    if params is None:
        return
    body = model.body
    omega = body.angular_velocity
    phi = body.angle + h * omega
    omega -= params.torque_per_sin * math.sin(phi + params.phase) * h
    c, s = math.cos(phi), math.sin(phi)
    ax, ay = grab.anchor
    rx, ry = c * ax - s * ay, s * ax + c * ay
    lever = math.hypot(rx, ry)
    if lever < MIN_LEVER:
        params.push_torque = 0.0
        return
    mx, my = body.position
    moment = params.pivot_moment
    r, p, v = (rx, ry), (mx + rx, my + ry), (-omega * ry, omega * rx)
    lx, ly = _impulse(grab, h, 0.0, 1.0 / moment, moment / (lever * lever), r, p, v)
    params.push_torque = (rx * ly - ry * lx) / h
