"""The shipped scene: deterministic, and an hour of runs without a person."""

from __future__ import annotations

import math
import time

import pytest

from game import DEFAULT_SCENE
from game.config import load_scene
from game.systems.physics import PhysicsSystem
from game.systems.physics.ball import pass_through_speed
from game.world import World, build_world


def state(world: World) -> tuple:
    ball = world.ball
    return (
        (ball.transform.pose, ball.ball.velocity, ball.ball.omega),
        tuple((s.swing.angle, s.swing.omega) for s in world.swings),
        world.stats.runs_started,
        world.stats.runs_finished,
    )


def test_same_config_gives_the_same_trajectory_bit_for_bit():
    trajectories = []
    for _ in range(2):
        world = build_world(load_scene(DEFAULT_SCENE))
        physics = PhysicsSystem(world)
        samples = []
        for _ in range(120):
            physics.update(world, 1 / 24)
            samples.append(state(world))
        trajectories.append(samples)
    assert trajectories[0] == trajectories[1]
    assert trajectories[0][0] != trajectories[0][-1]


@pytest.mark.slow
def test_hour_soak_keeps_the_ball_travelling_the_chain():
    world = build_world(load_scene(DEFAULT_SCENE))
    physics = PhysicsSystem(world)
    floor = world.config.floor
    half_width = floor.size[0] / 2
    centre = world.floor.transform.pose.x
    started = time.perf_counter()
    for _minute in range(60):
        physics.advance(world, round(60 * world.simulation.step_hz))
        pose, velocity = world.ball.transform.pose, world.ball.ball.velocity
        assert all(math.isfinite(v) for v in (pose.x, pose.y, pose.angle, *velocity))
        # Inside the scene: above the floor, over it, below a few metres up.
        assert floor.y <= pose.y <= 6.0 and abs(pose.x - centre) <= half_width
        for entity in world.swings:
            s = entity.swing
            assert math.isfinite(s.angle) and math.isfinite(s.omega)
            assert abs(s.angle) < math.radians(30)  # driven at 5 deg, never wound up
    wall = time.perf_counter() - started
    stats = world.stats
    ended = stats.runs_started - (0 if physics.run_finished else 1)
    assert world.clock.time >= 3600.0
    assert ended >= 500  # about one run every 3 s
    assert stats.runs_finished / ended >= 0.99
    ball = world.ball.ball
    limit = pass_through_speed(
        ball.cfg.radius, min(s.swing.cfg.board[1] for s in world.swings), world.simulation.dt
    )
    assert stats.max_ball_speed < limit
    print(
        f"soak: {stats.runs_finished}/{ended} runs reached the last board, "
        f"{physics.respawn_reasons}, max speed {stats.max_ball_speed:.2f} m/s, "
        f"wall {wall:.1f} s"
    )
