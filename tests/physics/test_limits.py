"""Hard limits: no tunnelling, frame hitches, a ball at rest."""

from __future__ import annotations

import math

import pytest
from speed_settings import scale_ball_speed

from game.systems.physics import PhysicsSystem
from game.systems.physics.ball import pass_through_speed


def drop_scene(
    step_hz: float = 240, vy: float = -100.0, max_substeps: int = 8, height: float = 2.0
) -> str:
    """A ball thrown down at a thin flat board (top surface at y = 1.025)."""
    return f"""
[simulation]
step_hz = {step_hz}
max_substeps = {max_substeps}
stall_seconds = 3600
[ball]
radius = 0.05
mass = 0.2
elasticity = 0.0
position = [0.0, {height}]
velocity = [0.0, {vy}]
[[swing]]
kind = "fixed"
center = [0.0, 1.0]
board = [2.0, 0.05, 0.3]
corner_radius = 0.01
elasticity = 0.0
"""


BOARD_TOP = 1.025


def lowest_ball_y(world, physics: PhysicsSystem, steps: int) -> float:
    low = math.inf
    for _ in range(steps):
        physics.advance(world, 1)
        low = min(low, world.ball.transform.pose.y)
    return low


@pytest.mark.parametrize("step_hz", [30, 240, 4000])
def test_ball_thrown_fast_never_passes_a_board(world_from, step_hz):
    world = world_from(drop_scene(step_hz))
    physics = PhysicsSystem(world)
    limit = pass_through_speed(0.05, 0.05, world.simulation.dt)
    assert physics.speed_limit == pytest.approx(0.5 * limit)
    assert world.ball.ball.speed <= physics.speed_limit  # the launch is clamped too
    low = lowest_ball_y(world, physics, round(3 * step_hz))
    assert low > BOARD_TOP  # rests on top (within the slop), never below
    assert world.stats.max_ball_speed < limit
    assert world.ball.transform.pose.y == pytest.approx(BOARD_TOP + 0.05, abs=2e-3)


def test_without_the_clamp_the_same_throw_tunnels(world_from):
    # The control: the clamp is what holds the ball, not luck in the geometry.
    world = world_from(drop_scene(240, vy=-60.0))
    physics = PhysicsSystem(world)
    physics.speed_limit = math.inf
    physics.scene.ball.velocity = (0.0, -60.0)
    assert lowest_ball_y(world, physics, 240) < 0.0


def test_user_push_is_held_under_the_limit(world_from):
    world = world_from(drop_scene(240, vy=-1.0))
    physics = PhysicsSystem(world)
    physics.advance(world, 1)
    scale_ball_speed(physics, world, 20.0)
    assert world.simulation.ball_speed == 20.0
    assert world.ball.ball.speed <= physics.speed_limit
    assert lowest_ball_y(world, physics, 480) > BOARD_TOP


def test_half_second_hitch_runs_capped_substeps_and_counts_dropped_time(world_from):
    world = world_from(drop_scene(240, vy=-5.0, height=1.5))
    physics = PhysicsSystem(world)
    dt = world.simulation.dt
    low = math.inf
    for _ in range(10):
        report = physics.update(world, 0.5)
        assert report.steps == 8
        assert report.dropped_time == pytest.approx(0.5 - 8 * dt)
        low = min(low, world.ball.transform.pose.y)
    assert world.clock.steps == 80
    assert world.clock.time == pytest.approx(80 * dt)
    assert world.clock.dropped_time == pytest.approx(10 * (0.5 - 8 * dt))
    assert low > BOARD_TOP
    assert 0.0 <= world.clock.alpha < 1.0


def test_hitch_with_a_high_cap_is_many_small_steps_not_one_long_one(world_from):
    world = world_from(drop_scene(240, vy=-5.0, height=1.5, max_substeps=1000))
    physics = PhysicsSystem(world)
    report = physics.update(world, 0.5)
    assert report.steps == 120 and report.dropped_time == 0.0
    assert world.ball.transform.pose.y > BOARD_TOP


def test_ball_resting_on_a_flat_fixed_board_stays_still(world_from):
    world = world_from(drop_scene(240, vy=0.0, height=BOARD_TOP + 0.05))
    physics = PhysicsSystem(world)
    start = world.ball.transform.pose.copy()
    physics.advance(world, 240 * 10)
    pose, ball = world.ball.transform.pose, world.ball.ball
    assert pose.x == pytest.approx(start.x, abs=1e-9)
    # Sinks into the board by at most the collision slop (2 % of the 5 cm radius).
    assert start.y - 0.001 - 1e-5 <= pose.y <= start.y
    assert ball.speed < 1e-6 and abs(ball.omega) < 1e-6
    assert world.stats.respawns == 0
