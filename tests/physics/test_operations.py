"""The system's operations and requests: speed, time scale, pause, steps, reset, mirroring."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from speed_settings import scale_ball_speed, set_time_scale

from game.config.schema import PARAMS
from game.systems.physics import PhysicsSystem, StepReport, total_energy

ROLLING = """
[simulation]
step_hz = 240
max_substeps = 8
stall_seconds = 3600
[ball]
radius = 0.05
position = [-1.0, 1.075]
velocity = [1.0, 0.0]
[[swing]]
kind = "fixed"
center = [0.0, 1.0]
board = [4.0, 0.05, 0.3]
corner_radius = 0.0
[[swing]]
kind = "pendulum"
mount = [4.0, 3.0]
rod_length = 1.0
angle = 20
board = [1.0, 0.05, 0.3]
"""


@pytest.fixture
def rolling(world_from):
    world = world_from(ROLLING)
    return world, PhysicsSystem(world)


def test_update_reports_steps_from_the_accumulator(rolling):
    world, physics = rolling
    total = 0
    for _ in range(90):
        report = physics.update(world, 1 / 60)
        assert isinstance(report, StepReport)
        total += report.steps
    assert total == world.clock.steps == 360
    assert world.clock.time == pytest.approx(1.5, abs=1e-12)
    assert world.clock.dropped_time == 0.0


def test_fractional_frames_leave_an_interpolation_alpha(rolling, world_from):
    world, physics = rolling
    dt = world.simulation.dt
    physics.update(world, 2.5 * dt)
    assert world.clock.steps == 2
    assert world.clock.alpha == pytest.approx(0.5)
    # previous = the pose before the last step (after the first), pose = after it.
    one = world_from(ROLLING)
    PhysicsSystem(one).advance(one, 1)
    for mine, after_one in zip(world.entities, one.entities, strict=True):
        assert mine.transform.previous == after_one.transform.pose
    assert world.swings[1].transform.previous != world.swings[1].transform.pose


def test_pendulum_state_is_mirrored_into_the_world(rolling):
    world, physics = rolling
    physics.advance(world, 48)
    swing = world.swings[1].swing
    body = physics.scene.swings[1].body
    assert swing.angle == body.angle and swing.omega == body.angular_velocity
    assert swing.omega < 0.0  # released at +20 deg, swinging back
    assert world.swings[0].swing.angle == 0.0  # fixed boards never move


def test_scale_ball_speed_scales_velocity_and_spin_now_and_for_respawns(rolling):
    world, physics = rolling
    physics.advance(world, 60)
    vx, vy = world.ball.ball.velocity
    omega = world.ball.ball.omega
    scale_ball_speed(physics, world, 2.0)
    assert world.simulation.ball_speed == 2.0
    assert world.ball.ball.velocity == pytest.approx((2 * vx, 2 * vy))
    assert world.ball.ball.omega == pytest.approx(2 * omega)
    physics.reset(world)
    assert world.ball.ball.velocity == pytest.approx((2.0, 0.0))  # spawn x multiplier


def test_ball_speed_field_changed_directly_is_applied_on_update(rolling):
    world, physics = rolling
    physics.advance(world, 60)
    vx, _ = world.ball.ball.velocity
    world.simulation = replace(world.simulation, ball_speed=0.5)
    physics.update(world, 0.0)
    assert world.ball.ball.velocity[0] == pytest.approx(vx / 2)


def test_ball_speed_is_clamped_below_the_tunnelling_limit(rolling):
    world, physics = rolling
    for _ in range(10):
        scale_ball_speed(physics, world, 10.0)
    assert world.simulation.ball_speed == 20.0  # the multiplier's own cap
    assert world.ball.ball.speed == pytest.approx(physics.speed_limit)
    scale_ball_speed(physics, world, float("nan"))  # not a number: refused
    assert world.simulation.ball_speed == 20.0
    scale_ball_speed(physics, world, -1.0)  # below the range: held at its least
    assert world.simulation.ball_speed == PARAMS["simulation.ball_speed"].lo


@pytest.mark.parametrize(
    ("value", "expected"), [(0.5, 0.5), (0.0, 0.01), (1e-9, 0.01), (10.0, 10.0), (50.0, 10.0)]
)
def test_set_time_scale_clamps(rolling, value, expected):
    world, physics = rolling
    set_time_scale(world, value)
    assert world.simulation.time_scale == expected


@pytest.mark.parametrize("scale", [0.01, 0.5, 3.0, 10.0])
def test_time_scale_multiplies_frame_time(rolling, scale):
    # At 240 Hz a 1/60 s frame is 4 steps; the cap of 8 grows with the scale (10x: 80), so
    # fast-forward is real and nothing is dropped.
    world, physics = rolling
    set_time_scale(world, scale)
    for _ in range(120):
        physics.update(world, 1 / 60)
    assert world.clock.time == pytest.approx(2.0 * scale, abs=world.simulation.dt)
    assert world.clock.dropped_time == 0.0


def test_fast_forward_hitch_is_still_capped(rolling):
    world, physics = rolling
    set_time_scale(world, 10.0)
    report = physics.update(world, 0.5)
    assert report.steps == 80
    assert report.dropped_time == pytest.approx(5.0 - 80 * world.simulation.dt)


def test_paused_clock_stops_time_but_requested_steps_run(rolling):
    world, physics = rolling
    world.clock.paused = True
    physics.update(world, 1.0)
    assert world.clock.steps == 0
    before = world.ball.transform.pose.x
    world.requests.steps = 5
    report = physics.update(world, 1.0)
    assert report.steps == 5 and world.clock.steps == 5 and world.requests.steps == 0
    assert world.ball.transform.pose.x > before
    physics.update(world, 1.0)
    assert world.clock.steps == 5


def test_reset_request_restores_the_initial_state(rolling, world_from):
    world, physics = rolling
    fresh = world_from(ROLLING)
    physics.update(world, 0.1)
    scale_ball_speed(physics, world, 1.0)
    world.requests.reset = True
    physics.update(world, 0.0)
    assert world.requests.reset is False
    assert world.clock.steps == 0 and world.clock.time == 0.0
    assert world.stats.runs_started == 1 and world.stats.respawns == 0
    for mine, theirs in zip(world.entities, fresh.entities, strict=True):
        assert mine.transform == theirs.transform
        assert mine.ball == theirs.ball and mine.swing == theirs.swing
    # and it runs on exactly as a fresh system would
    other = PhysicsSystem(fresh)
    physics.advance(world, 100)
    other.advance(fresh, 100)
    assert world.ball.transform.pose == fresh.ball.transform.pose


def test_respawn_at_the_start_when_the_ball_falls(rolling):
    world, physics = rolling
    physics.scene.ball.position = (10.0, 1.5)
    physics.advance(world, 1)
    assert world.stats.respawns == 1 and world.stats.runs_started == 2
    assert world.stats.last_event == "left"
    pose = world.ball.transform
    assert (pose.pose.x, pose.pose.y) == pytest.approx((-1.0, 1.075), abs=0.01)
    assert pose.previous == pose.pose  # no interpolation across the jump


def test_contacts_are_reported_only_with_the_debug_overlay(rolling):
    world, physics = rolling
    physics.advance(world, 10)
    assert world.contacts == []
    world.view = replace(world.view, physics_debug=True)
    physics.advance(world, 1)
    assert len(world.contacts) >= 1
    x, y, nx, ny = world.contacts[0]
    assert y == pytest.approx(1.025, abs=2e-3)
    assert abs(ny) == pytest.approx(1.0, abs=1e-6) and math.isfinite(nx)


def test_run_finishes_on_touching_the_last_swing(world_from):
    world = world_from(
        ROLLING.replace("velocity = [1.0, 0.0]", "velocity = [0.0, 0.0]").replace(
            "position = [-1.0, 1.075]", "position = [4.34, 2.5]"
        )
    )
    physics = PhysicsSystem(world)
    assert world.stats.runs_finished == 0
    physics.advance(world, 240)
    assert world.stats.runs_finished == 1 and physics.run_finished


def test_ball_less_scene_steps_swings(world_from):
    world = world_from(ROLLING[: ROLLING.index("[ball]")] + ROLLING[ROLLING.index("[[swing]]") :])
    physics = PhysicsSystem(world)
    physics.update(world, 0.25)
    assert world.ball is None and world.clock.steps == 8
    assert world.swings[1].swing.angle < math.radians(20)
    assert total_energy(world) > 0.0


def _twin_run(world, physics, world_from):
    """A second world of ROLLING and its physics, both advanced 50 steps beside `world`'s."""
    twin = world_from(ROLLING)
    other = PhysicsSystem(twin)
    physics.advance(world, 50)
    other.advance(twin, 50)
    return twin, other


def test_revision_bump_without_physical_change_keeps_the_space(rolling, world_from):
    # Adding a light bumps world.revision; the trajectory must not notice.
    world, physics = rolling
    twin, other = _twin_run(world, physics, world_from)
    world.revision += 1
    physics.advance(world, 50)
    other.advance(twin, 50)
    assert world.ball.transform.pose == twin.ball.transform.pose


def test_a_material_edit_keeps_the_space(rolling, world_from):
    # A material only draws: the ball's and the swings' (held in their tables) changed, then
    # a revision bump (a light added), must leave the space and the trajectory as they were.
    world, physics = rolling
    twin, other = _twin_run(world, physics, world_from)
    space = physics.scene.space
    for entity in (world.ball, *world.swings):
        entity.material = replace(entity.material, ka=0.5, color=(0.1, 0.9, 0.2))
    assert world.ball.ball.cfg.material.ka == 0.5
    world.revision += 1
    physics.advance(world, 50)
    other.advance(twin, 50)
    assert physics.scene.space is space
    assert world.ball.transform.pose == twin.ball.transform.pose


def test_removing_the_ball_rebuilds_a_ball_less_space(rolling):
    world, physics = rolling
    physics.advance(world, 50)
    angle = world.swings[1].swing.angle
    world.entities = [e for e in world.entities if e.ball is None]
    world.revision += 1
    physics.advance(world, 1)
    assert physics.scene.ball is None
    assert world.swings[1].swing.angle != angle  # swings carry on from where they were
    assert abs(world.swings[1].swing.angle - angle) < 0.01
