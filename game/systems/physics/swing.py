"""Swings as reduced-coordinate pendulums (and fixed boards as static rounded boxes).

A pendulum's body sits at its mount, pinned there, with the board's moment about the pivot;
the board shape hangs `rod_length` down the rod. Gravity acts only as the torque
-m g R sin(phi) inside the body's velocity function, so the single degree of freedom is
integrated symplectically and a free swing keeps its energy (the textbook body-at-the-board
plus PivotJoint leaks 30-98 % of it in 600 s, docs/physics.md).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import pymunk
from pymunk import Vec2d

from game.assets.meshgen import board_radius
from game.world.components import SwingBody

#: The pinned body's mass is this multiple of the board's: the pin joint then carries all the
#: linear load and contact impulses only turn the board, as for a real rigid pendulum.
PIN_MASS_FACTOR = 1.0e6


@dataclass
class SwingParams:
    """What the velocity function reads each step; `set_gravity` refreshes the derived terms."""

    mass: float
    #: Mount to the board's centre of mass (m): the rod length for a box.
    rod_length: float
    pivot_moment: float
    damping: float
    drive: float
    #: The angle (rad) the centre of mass leads the rod by (0 for a box).
    phase: float = 0.0
    #: m g R / I: the angular acceleration per unit sin(phi).
    torque_per_sin: float = 0.0
    #: m g R: the potential energy per unit (1 - cos(phi)).
    weight_moment: float = 0.0
    #: Pendulum energy (J, rest = 0) of a swing at amplitude `drive`.
    target_energy: float = 0.0
    #: Torque (N m) from the user's hand for the coming step (grab.py sets it, 0 otherwise).
    push_torque: float = 0.0

    def set_gravity(self, gravity: float) -> None:
        self.weight_moment = self.mass * gravity * self.rod_length
        self.torque_per_sin = self.weight_moment / self.pivot_moment
        self.target_energy = self.weight_moment * (1.0 - math.cos(self.drive))


def make_velocity_func(params: SwingParams) -> Callable[[pymunk.Body, Vec2d, float, float], None]:
    """The swing's integrator: gravity torque, the hand's torque, per-swing damping and the
    drive pump.

    Damping and pump act as one exponential rate on omega: -damping when undriven; with a
    drive, damping * clamp((E* - E)/E*, -1, 1), an energy-shaping feedback that relaxes
    the swing's energy E to that of the drive amplitude E* at about the damping rate.
    """

    sin, cos, exp = math.sin, math.cos, math.exp
    phase = params.phase

    def velocity_func(body: pymunk.Body, gravity: Vec2d, damping: float, dt: float) -> None:
        phi = body.angle if phase == 0.0 else body.angle + phase
        omega = body.angular_velocity - params.torque_per_sin * sin(phi) * dt
        if params.push_torque != 0.0:
            omega += params.push_torque / params.pivot_moment * dt
        if params.damping > 0.0:
            rate = -params.damping
            target = params.target_energy
            if target > 0.0:
                energy = 0.5 * params.pivot_moment * omega * omega + params.weight_moment * (
                    1.0 - cos(phi)
                )
                rate = params.damping * max(-1.0, min(1.0, (target - energy) / target))
            omega *= exp(rate * dt)
        body.angular_velocity = omega

    return velocity_func


@dataclass
class SwingModel:
    """One swing's pymunk objects: the rounded box (one shape) or the outline's pieces."""

    body: pymunk.Body
    shapes: list[pymunk.Poly]
    params: SwingParams | None
    joint: pymunk.PivotJoint | None


def _board_shapes(
    body: pymunk.Body, swing: SwingBody, center: tuple[float, float], rotation: float
) -> list[pymunk.Poly]:
    """The rounded box, or the outline's pieces, placed at `center` turned by `rotation`
    in the body's coordinates. pymunk grows a Poly by its radius, so the box is the board
    shrunk by its corner radius (`board_radius`)."""
    if swing.collider is not None:
        pieces, radius = swing.collider.pieces, 0.0
    else:
        length, thickness, _ = swing.cfg.board
        radius = board_radius(swing.cfg.board, swing.cfg.corner_radius)
        hx, hy = length / 2 - radius, thickness / 2 - radius
        pieces = (((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)),)
    c, s = math.cos(rotation), math.sin(rotation)
    shapes = [
        pymunk.Poly(
            body,
            [(center[0] + x * c - y * s, center[1] + x * s + y * c) for x, y in p],
            radius=radius,
        )
        for p in pieces
    ]
    for shape in shapes:
        shape.friction = swing.cfg.friction
        shape.elasticity = swing.cfg.elasticity
    return shapes


def build_swing(swing: SwingBody, static_body: pymunk.Body) -> SwingModel:
    """pymunk body, board shape (and pin) for one swing, in its current state.

    A pendulum's params hold no gravity yet: `SwingParams.set_gravity` must be called
    before the first step (space.configure_space does).
    """
    if not swing.is_pendulum:
        body = pymunk.Body(body_type=pymunk.Body.STATIC)
        body.position = swing.cfg.center
        body.angle = swing.tilt
        return SwingModel(body, _board_shapes(body, swing, (0.0, 0.0), 0.0), None, None)
    params = SwingParams(
        mass=swing.cfg.mass,
        rod_length=swing.arm_length,
        pivot_moment=swing.pivot_moment,
        damping=swing.cfg.damping,
        drive=swing.drive,
        phase=swing.arm_phase,
    )
    body = pymunk.Body(swing.cfg.mass * PIN_MASS_FACTOR, swing.pivot_moment)
    body.position = swing.cfg.mount
    body.angle = swing.angle
    body.angular_velocity = swing.omega
    body.velocity_func = make_velocity_func(params)
    shapes = _board_shapes(body, swing, (0.0, -swing.cfg.rod_length), swing.tilt)
    joint = pymunk.PivotJoint(static_body, body, swing.cfg.mount)
    joint.collide_bodies = False
    return SwingModel(body, shapes, params, joint)
