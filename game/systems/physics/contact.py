"""The ball's contact with a swinging board: centred on the coming step, held inside the slop.

pymunk moves every body first, in a straight line with the velocity it has, and then solves
the contacts so that their relative velocity is zero at the new positions. On a board that
turns, a velocity tangent to the surface *now* leaves it during the next straight move by
1/2 a dt^2, where a is how fast the contact's relative velocity changes while no body changes
speed (the turning board's centripetal and Coriolis terms): the ball sinks into a board that
turns towards it, lifts off one turning away (the contact flickers), and the contact forces
that bend the ball's path act half a step late, which slows the ball along the board at
first order in dt.

After the solver, `ContactHold.post_solve` sets the relative velocity of a ball resting or
rolling on the flat face of a swinging board to -1/2 dt a instead, normal and tangential
(rolling): the velocity is then tangent to the surface half way through the coming move, as
the true motion's mean velocity over that step is, so the move stays on the surface to
O(dt^3) and the contact forces are centred on it. It also holds the ball at half the slop:
a ball above that depth is pulled back down within the next move (pymunk's bias only
pushes, so a touching ball would drift off by rounding and fall for a step, g dt^2 deep),
and what a step leaves over (under 1 um at 240 Hz) stays inside the slop. The correction is
one impulse pair at the contact point, on the ball and on the board, so momentum and angular
momentum are kept; it never lets the step's contact force pull, nor leave the friction cone.
An impact (the first step of a contact that takes more than two steps of gravity to stop)
keeps the solver's restitution. Fixed boards do not turn and are left to pymunk.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk


@dataclass(frozen=True)
class Face:
    """What the correction needs to know of a swinging board's collider."""

    #: The board's turn against its body's rotation (rad).
    tilt: float
    #: The board's centre from the body (the mount) in body coordinates (m).
    centre: tuple[float, float]
    half_thickness: float
    #: How far from the centre the flat faces reach (m): beyond, the rounded corners.
    flat: float
    #: The contact's friction coefficient (the product of ball and board values).
    friction: float


class ContactHold:
    """The post-solve correction for the ball's contacts with swinging boards."""

    def __init__(self, slop: float, radius: float, faces: dict[pymunk.Shape, Face]) -> None:
        #: The depth (m) the ball is held at: half the space's collision slop.
        self.depth = slop / 2
        #: The (round) ball's radius (m).
        self.radius = radius
        self.faces = faces
        #: Gravity (m/s^2): set with the space's (space.configure_space).
        self.gravity = 0.0
        #: Steps corrected so far, and steps left to the solver (bouncing, leaving).
        self.applied = 0
        self.skipped = 0

    def post_solve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        """Called by pymunk after the solver, for each ball-swing contact."""
        ball_shape, board_shape = arbiter.shapes
        face = self.faces.get(board_shape)
        ball, board = ball_shape.body, board_shape.body
        if face is None or ball is None or board is None:
            return
        xa, ya = ball.position
        xb, yb = board.position
        phi = board.angle
        c, s = math.cos(phi), math.sin(phi)
        cx, cy = face.centre
        th = phi + face.tilt
        tx, ty = math.cos(th), math.sin(th)
        # The ball centre from the board's centre, along the board and out of its top face.
        rx, ry = xa - xb - (cx * c - cy * s), ya - yb - (cx * s + cy * c)
        along, out = rx * tx + ry * ty, ry * tx - rx * ty
        if abs(along) > face.flat:
            return  # on a rounded corner
        # n: out of the face the ball is on; t with n = perp(t), so n' = -w t and t' = w n.
        nx, ny = (-ty, tx) if out > 0.0 else (ty, -tx)
        tx, ty = ny, -nx
        r = self.radius
        gap = abs(out) - face.half_thickness - r
        dt = space.current_time_step
        w = board.angular_velocity
        va, vb = ball.velocity, board.velocity
        dvx, dvy = va.x - vb.x, va.y - vb.y
        wa = ball.angular_velocity
        # Lever arms to the contact: the ball's surface point, the board's face point.
        r1x, r1y = -r * nx, -r * ny
        r2x, r2y = xa - xb - (r + gap) * nx, ya - yb - (r + gap) * ny
        vrx = dvx - wa * r1y + w * r2y
        vry = dvy + wa * r1x - w * r2x
        vn = vrx * nx + vry * ny
        vt = vrx * tx + vry * ty
        # The contact's inverse mass matrix for impulses along n and t.
        ima, imb = 1.0 / ball.mass, 1.0 / board.mass
        iia, iib = 1.0 / ball.moment, 1.0 / board.moment
        a_n, a_t = r1x * ny - r1y * nx, r1x * ty - r1y * tx
        b_n, b_t = r2x * ny - r2y * nx, r2x * ty - r2y * tx
        k_nn = ima + imb + a_n * a_n * iia + b_n * b_n * iib
        k_tt = ima + imb + a_t * a_t * iia + b_t * b_t * iib
        k_nt = a_n * a_t * iia + b_n * b_t * iib
        total = arbiter.total_impulse  # on the ball, this step
        pressed = total.x * nx + total.y * ny
        rubbed = total.x * tx + total.y * ty
        g_dt = self.gravity * dt
        if vn > g_dt or (arbiter.is_first_contact and pressed * k_nn > 2.0 * g_dt):
            self.skipped += 1  # bouncing, or an impact: the solver's restitution stands
            return
        # The relative velocity's rates of change with every body's velocity frozen.
        rate_n = -2.0 * w * (dvx * tx + dvy * ty) - w * w * ((xa - xb) * nx + (ya - yb) * ny)
        rate_t = w * (dvx * nx + dvy * ny)
        target_n = -0.5 * dt * rate_n
        if gap > -self.depth:
            target_n += (-self.depth - gap) / dt
        dn, dtn = target_n - vn, -0.5 * dt * rate_t - vt
        det = k_nn * k_tt - k_nt * k_nt
        jn = (k_tt * dn - k_nt * dtn) / det
        jt = (k_nn * dtn - k_nt * dn) / det
        if abs(rubbed + jt) > face.friction * (pressed + jn):
            jn, jt = dn / k_nn, 0.0  # slipping (or it would): the normal direction alone
        if pressed + jn < 0.0:
            self.skipped += 1  # leaving: the board may push, never pull
            return
        jx, jy = jn * nx + jt * tx, jn * ny + jt * ty
        ball.apply_impulse_at_world_point((jx, jy), (xa + r1x, ya + r1y))
        board.apply_impulse_at_world_point((-jx, -jy), (xb + r2x, yb + r2y))
        self.applied += 1
