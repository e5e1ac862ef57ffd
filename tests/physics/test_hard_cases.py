"""The default scene pushed to the edges the loader accepts: it must stay finite and in place."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from speed_settings import set_time_scale

from game import DEFAULT_SCENE
from game.config import SceneConfig, load_scene
from game.systems.physics import PhysicsSystem
from game.world import build_world


def with_rods(cfg: SceneConfig, rod: float) -> SceneConfig:
    """Same boards at the same rest positions, hung on rods of length `rod`."""
    return replace(
        cfg,
        swings=tuple(
            replace(s, mount=(s.mount[0], s.mount[1] - s.rod_length + rod), rod_length=rod)
            if s.kind == "pendulum"
            else s
            for s in cfg.swings
        ),
    )


def variant(name: str) -> SceneConfig:
    cfg = load_scene(DEFAULT_SCENE)
    sim = cfg.simulation
    return {
        "ball 100x heavy": replace(cfg, ball=replace(cfg.ball, mass=cfg.ball.mass * 100)),
        "ball 100x heavy, 30 Hz": replace(
            cfg,
            ball=replace(cfg.ball, mass=cfg.ball.mass * 100),
            simulation=replace(sim, step_hz=30.0),
        ),
        "rods 5 cm": with_rods(cfg, 0.05),
        "rods 20 m": with_rods(cfg, 20.0),
        "30 Hz": replace(cfg, simulation=replace(sim, step_hz=30.0)),
        "4000 Hz": replace(cfg, simulation=replace(sim, step_hz=4000.0, max_substeps=100)),
    }[name]


def assert_sane(world, physics: PhysicsSystem) -> None:
    pose, velocity = world.ball.transform.pose, world.ball.ball.velocity
    assert all(math.isfinite(v) for v in (pose.x, pose.y, pose.angle, *velocity))
    assert -6.0 < pose.x < 6.0 and 0.0 <= pose.y < 8.0
    for entity in world.swings:
        s = entity.swing
        # (a 25 kg ball can throw a 2 kg swing past horizontal: physics, not a fault)
        assert math.isfinite(s.angle) and math.isfinite(s.omega) and abs(s.omega) < 50.0
    for entity, model in zip(world.swings, physics.scene.swings, strict=True):
        if entity.swing.is_pendulum:  # still pinned at its mount
            assert math.dist(model.body.position, entity.swing.cfg.mount) < 1e-6


@pytest.mark.parametrize(
    "name",
    ["ball 100x heavy", "ball 100x heavy, 30 Hz", "rods 5 cm", "rods 20 m", "30 Hz", "4000 Hz"],
)
def test_extreme_scenes_stay_finite_and_in_the_scene(name):
    world = build_world(variant(name))
    physics = PhysicsSystem(world)
    hz = round(world.simulation.step_hz)
    for _ in range(60 if hz < 1000 else 10):
        physics.advance(world, hz // 2)
        assert_sane(world, physics)
        physics.update(world, 1 / 3)  # and a hitch every half second
        assert_sane(world, physics)
    assert world.stats.runs_started >= 1


@pytest.mark.parametrize(("scale", "hitch"), [(0.01, 0.5), (10.0, 0.5), (1.0, 5.0)])
def test_time_scales_and_long_hitches(scale, hitch):
    world = build_world(load_scene(DEFAULT_SCENE))
    physics = PhysicsSystem(world)
    set_time_scale(world, scale)
    cap = world.simulation.max_substeps * max(1, math.ceil(scale))
    for _ in range(40):
        report = physics.update(world, hitch)
        assert report.steps <= cap
        assert_sane(world, physics)
    # Every simulated second owed is either stepped or counted as dropped.
    owed = 40 * hitch * scale
    clock = world.clock
    assert clock.time + clock.dropped_time == pytest.approx(owed, abs=world.simulation.dt)
