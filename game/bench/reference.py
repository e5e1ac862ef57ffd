"""Reference for the coupled system: a solid sphere rolling without slip on a pendulum board.

This is the truth the contact is measured against (tests, `swingball bench physics`). It
shares nothing with the simulation: no pymunk, no world, only the equations below,
integrated by Gragg-Bulirsch-Stoer extrapolation to about 1e-13 per step.

Geometry, exactly as the product models a swing: the rod hangs from the mount at angle phi
from straight down (counter-clockwise positive); the board's centre is `rod_length` R down
the rod and the board is turned a further `tilt` tau, so its direction is
theta = phi + tau, with unit vectors e_t = (cos theta, sin theta) along it and
e_n = (-sin theta, cos theta) out of its top face. The ball (mass m, radius r, moment
I_b = 2/5 m r^2) touches the top face with its centre at

    P = mount + a e_t + b e_n,    a = s - R sin tau,    b = h - R cos tau,    h = t/2 + r,

where s is the ball's position along the board from its centre and t the board thickness.
Rolling without slip at the contact gives the ball's spin omega_b = phi' - s'/r, so the two
coordinates (phi, s) describe everything. The board has mass M and moment I_p about the
mount. With P' = (s' - b phi') e_t + a phi' e_n:

    T = 1/2 I_p phi'^2 + 1/2 m ((s' - b phi')^2 + a^2 phi'^2) + 1/2 I_b (phi' - s'/r)^2
    V = M g R (1 - cos phi) + m g (a sin theta + b cos theta)     (+ m g y_mount)

and Lagrange's equations are, with M11 = I_p + I_b + m (a^2 + b^2), M12 = -m b - I_b / r,
M22 = m + I_b / r^2 = 7/5 m:

    M11 phi'' + M12 s'' = -2 m a s' phi' - M g R sin phi - m g (a cos theta - b sin theta)
    M12 phi'' + M22 s'' = m a phi'^2 - m g sin theta

`newton_euler` solves the same motion a second way (forces and torques on each body, the
contact force N e_n + F e_t unknown), which also gives the forces that say whether the
ball really stays on the board (N > 0) and rolls (|F| <= mu N).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from game.world.components import SwingBody

#: A state (phi, s, phi', s'): rad, m, rad/s, m/s.
State = tuple[float, float, float, float]

#: Bulirsch-Stoer: substep counts of the extrapolation table, and the tolerance per step
#: (absolute, on rad, m, rad/s and m/s alike; every state here is of order 1).
SEQUENCE = (2, 4, 6, 8, 10, 12, 14, 16, 18, 20)
TOLERANCE = 1e-13


@dataclass(frozen=True)
class BallOnSwing:
    """The physical parameters (SI units, angles in radians)."""

    gravity: float
    ball_mass: float
    ball_radius: float
    board_mass: float
    #: The board's moment of inertia about the mount.
    pivot_moment: float
    rod_length: float
    tilt: float
    board_thickness: float

    @property
    def ball_moment(self) -> float:
        return 0.4 * self.ball_mass * self.ball_radius**2

    @property
    def lift(self) -> float:
        """h: the ball centre's height above the board's mid-plane."""
        return self.board_thickness / 2 + self.ball_radius

    # ----------------------------------------------------------------------- geometry

    def offsets(self, s: float) -> tuple[float, float]:
        """(a, b): the ball centre from the mount along e_t and e_n."""
        return s - self.rod_length * math.sin(self.tilt), self.lift - self.rod_length * math.cos(
            self.tilt
        )

    def ball_centre(self, phi: float, s: float) -> tuple[float, float]:
        """The ball centre relative to the mount (m)."""
        a, b = self.offsets(s)
        th = phi + self.tilt
        c, n = math.cos(th), math.sin(th)
        return a * c - b * n, a * n + b * c

    def ball_velocity(self, state: State) -> tuple[float, float]:
        phi, s, w, v = state
        a, b = self.offsets(s)
        th = phi + self.tilt
        c, n = math.cos(th), math.sin(th)
        along, out = v - b * w, a * w
        return along * c - out * n, along * n + out * c

    def ball_spin(self, state: State) -> float:
        """omega_b = phi' - s'/r (rad/s): rolling without slip."""
        return state[2] - state[3] / self.ball_radius

    def on_board(self, phi: float, x: float, y: float) -> tuple[float, float]:
        """(s, height) of a ball centre at (x, y) from the mount, the board at rod angle phi:
        s along the board from its centre, height above the board's mid-plane (m). A ball
        `lift - height` deep has sunk that far into the board."""
        th = phi + self.tilt
        c, n = math.cos(th), math.sin(th)
        along, out = x * c + y * n, -x * n + y * c
        a0, b0 = self.offsets(0.0)
        return along - a0, out - b0 + self.lift

    def body_energy(
        self,
        ball: tuple[float, float, float, float, float],
        phi: float,
        omega: float,
    ) -> float:
        """The same energy as `energy`, from body states: the ball's (x, y, vx, vy, spin)
        (position from the mount) and the board's angle and rate (J). For a simulation's
        output, where the ball need not sit exactly on the board."""
        x, y, vx, vy, spin = ball
        m, g = self.ball_mass, self.gravity
        kinetic = 0.5 * m * (vx * vx + vy * vy) + 0.5 * self.ball_moment * spin * spin
        kinetic += 0.5 * self.pivot_moment * omega * omega
        swing = self.board_mass * g * self.rod_length * (1.0 - math.cos(phi))
        return kinetic + swing + m * g * y

    # ------------------------------------------------------------------------ dynamics

    def mass_matrix(self, s: float) -> tuple[float, float, float]:
        m, ib, r = self.ball_mass, self.ball_moment, self.ball_radius
        a, b = self.offsets(s)
        return self.pivot_moment + ib + m * (a * a + b * b), -m * b - ib / r, m + ib / (r * r)

    def accelerations(self, state: State) -> tuple[float, float]:
        """(phi'', s'') from Lagrange's equations."""
        phi, s, w, v = state
        m, g = self.ball_mass, self.gravity
        a, b = self.offsets(s)
        th = phi + self.tilt
        sin_th, cos_th = math.sin(th), math.cos(th)
        m11, m12, m22 = self.mass_matrix(s)
        q1 = (
            -2.0 * m * a * v * w
            - self.board_mass * g * self.rod_length * math.sin(phi)
            - m * g * (a * cos_th - b * sin_th)
        )
        q2 = m * a * w * w - m * g * sin_th
        det = m11 * m22 - m12 * m12
        return (q1 * m22 - q2 * m12) / det, (m11 * q2 - m12 * q1) / det

    def newton_euler(self, state: State) -> tuple[float, float, float, float]:
        """(phi'', s'', N, F) from each body's own equations; N e_n + F e_t is the board's
        force on the ball at the contact.

        Ball:  m P'' = N e_n + F e_t - m g y,  I_b omega_b' = r F.
        Board: I_p phi'' = -M g R sin phi - a N + (b - r) F (the ball's force back on it,
        at the contact point a e_t + (b - r) e_n from the mount).
        P'' = (s'' - b phi'' - a phi'^2) e_t + (2 s' phi' + a phi'' - b phi'^2) e_n.
        """
        phi, s, w, v = state
        m, g, r, ib = self.ball_mass, self.gravity, self.ball_radius, self.ball_moment
        a, b = self.offsets(s)
        th = phi + self.tilt
        # Unknowns x = (phi'', s'', N, F); rows: ball along e_t, along e_n, spin, board.
        rows = [
            [-m * b, m, 0.0, -1.0, m * a * w * w - m * g * math.sin(th)],
            [m * a, 0.0, -1.0, 0.0, -2.0 * m * v * w + m * b * w * w - m * g * math.cos(th)],
            [ib, -ib / r, 0.0, -r, 0.0],
            [
                self.pivot_moment,
                0.0,
                a,
                -(b - r),
                -self.board_mass * g * self.rod_length * math.sin(phi),
            ],
        ]
        x = _solve(rows)
        return x[0], x[1], x[2], x[3]

    def derivative(self, state: State) -> State:
        phi_dd, s_dd = self.accelerations(state)
        return state[2], state[3], phi_dd, s_dd

    def potential(self, phi: float, s: float) -> float:
        """V (J), zero with the board hanging straight down and the ball at the mount's
        height."""
        a, b = self.offsets(s)
        th = phi + self.tilt
        swing = self.board_mass * self.gravity * self.rod_length * (1.0 - math.cos(phi))
        return swing + self.ball_mass * self.gravity * (a * math.sin(th) + b * math.cos(th))

    def energy(self, state: State) -> float:
        phi, s, w, v = state
        m11, m12, m22 = self.mass_matrix(s)
        kinetic = 0.5 * m11 * w * w + m12 * w * v + 0.5 * m22 * v * v
        return kinetic + self.potential(phi, s)

    def release_energy(self, phi: float, s: float) -> float:
        """What a release from rest at (phi, s) puts in: V(phi, s) - V(0, s) (J)."""
        return self.potential(phi, s) - self.potential(0.0, s)

    # -------------------------------------------------------------- the small-angle limit

    def normal_modes(self) -> tuple[tuple[float, tuple[float, float]], ...]:
        """(lambda, (d phi, d s)) for both modes of the flat board (tilt 0) about phi = s = 0.

        Linearised, M q'' = -K q with M the mass matrix at s = 0 and
        K = [[M g R - m g b, m g], [m g, 0]] (the Hessian of V there). A mode q = v e^(i w t)
        has w^2 = lambda with det(K - lambda M) = 0:

            lambda^2 (M11 M22 - M12^2) - lambda (M22 K11 - 2 K12 M12) - K12^2 = 0.

        The product of the roots, -K12^2 / det M, is negative: one mode swings (lambda > 0),
        the other (lambda < 0) is the ball running off a flat swing at rate sqrt(-lambda).
        """
        if self.tilt != 0.0:
            raise ValueError("normal_modes: the closed form is for a flat board (tilt 0)")
        m, g = self.ball_mass, self.gravity
        _, b = self.offsets(0.0)
        m11, m12, m22 = self.mass_matrix(0.0)
        k11, k12 = self.board_mass * g * self.rod_length - m * g * b, m * g
        qa = m11 * m22 - m12 * m12
        qb = -(m22 * k11 - 2.0 * k12 * m12)
        qc = -k12 * k12
        root = math.sqrt(qb * qb - 4.0 * qa * qc)
        modes = []
        for lam in ((-qb + root) / (2.0 * qa), (-qb - root) / (2.0 * qa)):
            # (K - lambda M) v = 0, first row: (k11 - lam m11) dphi + (k12 - lam m12) ds = 0
            dphi, ds = k12 - lam * m12, -(k11 - lam * m11)
            norm = math.hypot(dphi, ds)
            modes.append((lam, (dphi / norm, ds / norm)))
        return tuple(modes)


def _solve(rows: list[list[float]]) -> list[float]:
    """Gaussian elimination with partial pivoting on an augmented n x (n+1) matrix."""
    n = len(rows)
    for col in range(n):
        pivot = max(range(col, n), key=lambda i: abs(rows[i][col]))
        rows[col], rows[pivot] = rows[pivot], rows[col]
        for i in range(col + 1, n):
            f = rows[i][col] / rows[col][col]
            for j in range(col, n + 1):
                rows[i][j] -= f * rows[col][j]
    x = [0.0] * n
    for i in range(n - 1, -1, -1):
        x[i] = (rows[i][n] - sum(rows[i][j] * x[j] for j in range(i + 1, n))) / rows[i][i]
    return x


# ----------------------------------------------------------------------------- integration

Derivative = Callable[[State], State]


def _midpoint(f: Derivative, y: State, big_h: float, n: int) -> State:
    """Gragg's modified midpoint rule: n substeps over big_h (error even in big_h / n)."""
    h = big_h / n
    z0 = y
    d = f(z0)
    z1 = tuple(z0[i] + h * d[i] for i in range(4))
    for _ in range(n - 1):
        d = f(z1)  # type: ignore[arg-type]
        z0, z1 = z1, tuple(z0[i] + 2.0 * h * d[i] for i in range(4))  # type: ignore[assignment]
    d = f(z1)  # type: ignore[arg-type]
    return tuple(0.5 * (z1[i] + z0[i] + h * d[i]) for i in range(4))  # type: ignore[return-value]


def bulirsch_stoer_step(f: Derivative, y: State, big_h: float, tolerance: float) -> State:
    """One step of big_h by Richardson extrapolation of the midpoint rule in (h/n)^2;
    split in halves until the last two table entries agree within `tolerance`."""
    table: list[list[State]] = []
    for k, n in enumerate(SEQUENCE):
        row = [_midpoint(f, y, big_h, n)]
        for j in range(1, k + 1):
            ratio = (n / SEQUENCE[k - j]) ** 2 - 1.0
            fine, coarse = row[j - 1], table[k - 1][j - 1]
            row.append(tuple(fine[i] + (fine[i] - coarse[i]) / ratio for i in range(4)))  # type: ignore[arg-type]
        table.append(row)
        if k >= 2:
            error = max(abs(row[k][i] - row[k - 1][i]) for i in range(4))
            if error < tolerance:
                return row[k]
    half = bulirsch_stoer_step(f, y, big_h / 2, tolerance)
    return bulirsch_stoer_step(f, half, big_h / 2, tolerance)


def integrate(
    model: BallOnSwing,
    state: State,
    times: Sequence[float],
    max_step: float = 1.0 / 60.0,
    tolerance: float = TOLERANCE,
) -> list[State]:
    """The state at each of `times` (ascending, from t = 0 at `state`)."""
    out: list[State] = []
    t, y = 0.0, state
    for target in times:
        span = target - t
        if span > 0.0:
            n = max(1, math.ceil(span / max_step - 1e-9))
            for _ in range(n):
                y = bulirsch_stoer_step(model.derivative, y, span / n, tolerance)
            t = target
        out.append(y)
    return out


def first_order(model: BallOnSwing, state: State, dt: float, steps: int) -> list[State]:
    """The same motion stepped like pymunk steps bodies, but with the contact exact:
    positions first with the old rates, then the rates from the new positions
    (symplectic Euler in (phi, s)). Returns the state after each step."""
    out: list[State] = []
    phi, s, w, v = state
    for _ in range(steps):
        phi, s = phi + w * dt, s + v * dt
        phi_dd, s_dd = model.accelerations((phi, s, w, v))
        w, v = w + phi_dd * dt, v + s_dd * dt
        out.append((phi, s, w, v))
    return out


# ----------------------------------------------------------------------------------- cases


@dataclass(frozen=True)
class CoupledCase:
    """A ball released at rest on a pendulum board released at rest (SI units, degrees as a
    scene file writes them). The contact is measured on these by the tests and the bench."""

    name: str
    ball_mass: float = 0.25
    ball_radius: float = 0.06
    board_mass: float = 2.0
    board: tuple[float, float, float] = (1.2, 0.06, 0.4)
    corner_radius: float = 0.02
    rod_length: float = 1.0
    tilt: float = 0.0
    release: float = 10.0
    #: Where the ball starts along the board, from its centre (m).
    start: float = 0.0
    seconds: float = 3.0
    gravity: float = 9.81

    def model(self) -> BallOnSwing:
        length, thickness, _ = self.board
        pivot = self.board_mass * (length**2 + thickness**2) / 12.0
        pivot += self.board_mass * self.rod_length**2
        return BallOnSwing(
            gravity=self.gravity,
            ball_mass=self.ball_mass,
            ball_radius=self.ball_radius,
            board_mass=self.board_mass,
            pivot_moment=pivot,
            rod_length=self.rod_length,
            tilt=math.radians(self.tilt),
            board_thickness=thickness,
        )

    def initial(self) -> State:
        return math.radians(self.release), self.start, 0.0, 0.0

    @property
    def flat(self) -> float:
        """How far from the board's centre its flat top reaches (m): the comparison ends
        when the ball's contact gets there."""
        return self.board[0] / 2 - self.corner_radius


#: Light ball / heavy board and the reverse, 10 and 30 degree releases, centre and off
#: centre, a tilted board the release sends the ball up, and a long, heavy swing a light
#: ball rocks on for over 20 s.
COUPLED_CASES: tuple[CoupledCase, ...] = (
    CoupledCase("light ball, heavy board, 10 deg", ball_mass=0.25, board_mass=5.0),
    CoupledCase("heavy ball, light board, 10 deg", ball_mass=2.0, board_mass=0.5),
    CoupledCase("30 deg release", release=30.0),
    CoupledCase("off centre", start=0.3),
    CoupledCase("tilted, rolling uphill", tilt=-10.0, release=30.0),
    CoupledCase(
        "light ball rocking on a long swing",
        ball_mass=0.05,
        board_mass=10.0,
        board=(2.0, 0.06, 0.4),
        rod_length=5.0,
        seconds=25.0,
    ),
)


def agm(a: float, b: float) -> float:
    """Arithmetic-geometric mean (converges quadratically)."""
    for _ in range(64):
        if abs(a - b) <= 1e-15 * a:
            break
        a, b = (a + b) / 2, math.sqrt(a * b)
    return (a + b) / 2


def exact_period(swing: SwingBody, gravity: float, amplitude: float) -> float:
    """Exact period (s) of the swing as a physical pendulum released at `amplitude` (rad).

    T = 4 K(k) sqrt(I / (m g R)) with k = sin(amplitude / 2) and the complete elliptic
    integral K(k) = pi / (2 AGM(1, sqrt(1 - k^2))).
    """
    k = math.sin(abs(amplitude) / 2)
    big_k = math.pi / (2 * agm(1.0, math.sqrt(1.0 - k * k)))
    return (
        4
        * big_k
        * math.sqrt(swing.pivot_moment / (swing.cfg.mass * gravity * swing.cfg.rod_length))
    )
