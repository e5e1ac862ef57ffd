"""A ball on a fixed board against analytic truth: rolling, slipping, energy."""

from __future__ import annotations

import math

import pytest

from game.config.schema import SimulationConfig
from game.systems.physics import PhysicsSystem, total_energy

#: The scenes here leave gravity at the schema's default (m/s²).
G = SimulationConfig.gravity


def along_slope(world, theta: float) -> float:
    pose = world.ball.transform.pose
    return pose.x * math.cos(theta) - (pose.y - 1.0) * math.sin(theta)


def measured_acceleration(world, physics: PhysicsSystem, theta: float) -> float:
    """Second difference of the distance travelled over two equal intervals (s'' = a)."""
    hz = int(world.simulation.step_hz)
    physics.advance(world, hz // 2)  # let the contact settle into the slop
    n = hz // 4
    s1 = along_slope(world, theta)
    physics.advance(world, n)
    s2 = along_slope(world, theta)
    physics.advance(world, n)
    s3 = along_slope(world, theta)
    return (s3 - 2 * s2 + s1) / (n / hz) ** 2


@pytest.mark.parametrize("theta_deg", [5.0, 10.0, 20.0, 30.0])
@pytest.mark.parametrize("step_hz", [60, 240])
def test_rolling_acceleration_is_five_sevenths_g_sin_theta(ball_board, theta_deg, step_hz):
    # A solid sphere rolling without slipping: a = g sin(theta) / (1 + I/(m r^2)) = 5/7 g sin.
    # A thick board keeps the pass-through speed cap (r + t/2)/dt x 0.5 above the ball's
    # speed even at 60 Hz, so the clamp never acts here.
    world = ball_board(theta_deg, step_hz=step_hz, thickness=0.25)
    physics = PhysicsSystem(world)
    assert physics.speed_limit > 4.0
    theta = math.radians(theta_deg)
    a = measured_acceleration(world, physics, theta)
    # Exact to 1e-13 at 5-30 deg (docs/physics.md); the disk moment (1/2 m r^2)
    # would be 6.7 % slow.
    assert a == pytest.approx(5 / 7 * G * math.sin(theta), rel=1e-4)
    ball = world.ball.ball
    assert -ball.omega * ball.cfg.radius == pytest.approx(ball.speed, rel=1e-4)  # no slip


def test_ball_body_has_solid_sphere_moment(ball_board):
    world = ball_board(10.0)
    physics = PhysicsSystem(world)
    ball = world.ball.ball
    assert physics.scene.ball.moment == pytest.approx(0.4 * ball.cfg.mass * ball.cfg.radius**2)


@pytest.mark.parametrize("theta_deg", [15.0, 19.0, 20.0, 25.0])
def test_slip_threshold_is_two_sevenths_tan_theta(ball_board, theta_deg):
    # Friction is the product of the two shapes' coefficients (0.1 here): the ball rolls
    # while mu >= (2/7) tan(theta) (threshold 19.29 deg) and slides above it with
    # a = g (sin - mu cos).
    mu = 0.1
    world = ball_board(theta_deg, mu_ball=math.sqrt(mu), mu_board=math.sqrt(mu))
    physics = PhysicsSystem(world)
    theta = math.radians(theta_deg)
    a = measured_acceleration(world, physics, theta)
    ball = world.ball.ball
    rolls = mu >= 2 / 7 * math.tan(theta)
    assert rolls == (theta_deg < 19.29)
    if rolls:
        assert a == pytest.approx(5 / 7 * G * math.sin(theta), rel=1e-4)
        assert -ball.omega * ball.cfg.radius == pytest.approx(ball.speed, rel=1e-4)
    else:
        sliding = math.sin(theta) - mu * math.cos(theta)
        assert a == pytest.approx(G * sliding, rel=1e-4)
        # Kinetic friction spins the ball up at r w' = 5/2 mu g cos(theta) < v'.
        spin = 2.5 * mu * math.cos(theta) / sliding
        assert -ball.omega * ball.cfg.radius / ball.speed == pytest.approx(spin, rel=1e-3)


def test_rolling_ball_conserves_energy(ball_board):
    # Rolling without slipping dissipates nothing. Symplectic Euler moves the ball with the
    # velocity before each step's gravity kick, so the energy read after a step runs ahead
    # by exactly 1/2 m_eff a v dt (m_eff = 7/5 m); a lossy contact would fall behind.
    world = ball_board(10.0)
    physics = PhysicsSystem(world)
    physics.advance(world, 120)
    ball = world.ball.ball
    before, v_before = total_energy(world), ball.speed
    physics.advance(world, 240)
    after, v_after = total_energy(world), ball.speed
    a = 5 / 7 * G * math.sin(math.radians(10.0))
    lag = 0.5 * 1.4 * ball.cfg.mass * a * world.simulation.dt
    assert after - before == pytest.approx(lag * (v_after - v_before), rel=0.01)
