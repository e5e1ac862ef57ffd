"""Each run's measures against analytic truth or an independent count."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from game import DEFAULT_SCENE
from game.config import load_scene
from game.config.schema import BallConfig, SceneConfig, SimulationConfig, SwingConfig, SwingKind
from game.sweep.run import Point, Task, _Probe, compare, run_scene, run_task
from game.systems.physics import PhysicsSystem
from game.systems.physics.checks import crosses_line
from game.systems.physics.space import scene_slop
from game.world import build_world


def free_swing(step_hz: float, release: float, damping: float = 0.0) -> SceneConfig:
    swing = SwingConfig(
        kind=SwingKind.PENDULUM,
        mount=(0.0, 3.0),
        rod_length=1.0,
        angle=release,
        damping=damping,
        board=(1.0, 0.05, 0.3),
        mass=2.0,
    )
    return SceneConfig(simulation=SimulationConfig(step_hz=step_hz), swings=(swing,), floor=None)


@pytest.mark.parametrize("release", [30.0, 170.0])
@pytest.mark.parametrize("step_hz", [240.0, 960.0])
def test_energy_drift_of_a_free_swing_is_symplectic_eulers_wobble(
    step_hz: float, release: float
) -> None:
    """The stepper (angle first, then the rate from the new angle) keeps the modified energy
    H + (dt/2) m g R omega sin(phi) + O(dt^2): the energy departs from its start by at most
    (dt/2) m g R max|omega sin(phi)| over the orbit, where omega^2 = 2 m g R / I
    (cos(phi) - cos(A)). The measured worst departure must be that, to O(dt) relative."""
    scene = free_swing(step_hz, release)
    trace = run_scene(scene, 20.0)
    s = build_world(scene).swings[0].swing
    assert s is not None
    g, a = 9.81, math.radians(release)
    weight = s.cfg.mass * g * s.arm_length
    phis = [a * k / 20000 for k in range(20001)]
    top = max(
        abs(math.sin(p))
        * math.sqrt(max(0.0, 2 * weight / s.pivot_moment * (math.cos(p) - math.cos(a))))
        for p in phis
    )
    predicted = (0.5 / step_hz) * weight * top / (weight * (1 - math.cos(a)))
    assert trace.energy_drift is not None
    # The next term is O(dt) relative: dt sqrt(m g R / I) is 1.4 % at 240 Hz.
    tolerance = 0.5 * math.sqrt(weight / s.pivot_moment) / step_hz
    assert trace.energy_drift == pytest.approx(predicted, rel=tolerance)


def test_energy_drift_only_where_energy_is_conserved() -> None:
    assert run_scene(free_swing(240.0, 30.0, damping=0.5), 1.0).energy_drift is None
    with_ball = load_scene(DEFAULT_SCENE)
    assert run_scene(with_ball, 0.5).energy_drift is None


def test_error_against_4x_the_rate_is_first_order() -> None:
    """Symplectic Euler is first order: halving the step halves the error, and the error
    against a 4x finer run is 3/4 of the run's own error, so the ratio is 2 too."""
    errors = []
    for hz in (120.0, 240.0, 480.0):
        (row,) = run_task(Task((Point(0, free_swing(hz, 60.0)),), 5.0))
        assert row["ref_hz"] == 4 * hz and row["ref_window_s"] == 5.0
        errors.append(row["ref_angle_error_deg"])
    for coarse, fine in zip(errors, errors[1:], strict=False):
        assert coarse / fine == pytest.approx(2.0, rel=0.02)


def test_a_run_against_itself_has_no_error() -> None:
    trace = run_scene(load_scene(DEFAULT_SCENE), 1.0)
    same = compare(trace, trace, factor=1)
    assert same.position == 0.0 and same.angle == 0.0


def test_crossing_time_is_the_step_the_ball_first_touches_the_last_board() -> None:
    """Independently: step one at a time until the run tracker counts a finished run."""
    scene = load_scene(DEFAULT_SCENE)
    (row,) = run_task(Task((Point(0, scene),), 5.0, reference=False))
    world = build_world(scene)
    physics = PhysicsSystem(world)
    steps = 0
    while not world.stats.runs_finished:
        physics.advance(world, 1)
        steps += 1
    assert row["crossed"] and row["cross_time_s"] == steps / scene.simulation.step_hz


def resting_ball(depth: float) -> SceneConfig:
    """A ball at rest `depth` into the top of a flat fixed board."""
    board = SwingConfig(
        kind=SwingKind.FIXED, center=(0.0, 1.0), board=(2.0, 0.1, 0.3), corner_radius=0.01
    )
    ball = BallConfig(radius=0.05, mass=0.2, elasticity=0.0, position=(0.0, 1.1 - depth))
    sim = SimulationConfig(step_hz=240.0, stall_seconds=3600.0)
    return SceneConfig(simulation=sim, ball=ball, swings=(board,), floor=None)


def test_impact_depth_and_resting_sink() -> None:
    """The first step moves nothing (the ball starts at rest): the overlap found is the
    depth it was placed at. Pushed out, it rests at the collision slop."""
    trace = run_scene(resting_ball(0.002), 1.0)
    assert trace.impact == pytest.approx(0.002, abs=1e-12)
    slop = scene_slop(build_world(resting_ball(0.002)))
    assert trace.sink == pytest.approx(slop, rel=1e-3)
    assert trace.tunnels == 0 and trace.first_end is None


def thin_board_shot() -> SceneConfig:
    """A fast ball aimed down at a 1 cm fixed board: at 60 Hz it moves 25 cm a step."""
    board = SwingConfig(
        kind=SwingKind.FIXED, center=(0.0, 1.0), board=(2.0, 0.01, 0.3), corner_radius=0.0
    )
    ball = BallConfig(radius=0.02, mass=0.2, position=(0.0, 1.5), velocity=(0.0, -15.0))
    return SceneConfig(
        simulation=SimulationConfig(step_hz=60.0), ball=ball, swings=(board,), floor=None
    )


@pytest.mark.parametrize("capped", [True, False])
def test_tunnelling_is_counted(capped: bool) -> None:
    """With the speed cap the ball cannot cross the board in a step; with the cap lifted it
    passes straight through, and the probe counts it."""
    world = build_world(thin_board_shot())
    physics = PhysicsSystem(world)
    if not capped:
        physics.speed_limit = math.inf
        ball = physics.scene.ball
        assert ball is not None
        ball.velocity = (0.0, -15.0)
    probe = _Probe(physics, world, conservative=False)
    physics.probe = probe
    physics.advance(world, 30)
    assert (probe.trace.tunnels > 0) is not capped


def test_crossing_a_mid_line() -> None:
    assert crosses_line(0.0, 0.0, 0.0, 2.0, 0.5, 0.1, 0.5, -0.1)
    assert not crosses_line(0.0, 0.0, 0.0, 2.0, 1.5, 0.1, 1.5, -0.1)  # past its end
    assert not crosses_line(0.0, 0.0, 0.0, 2.0, 0.5, 0.2, 0.5, 0.1)  # stays above
    # Turned 90 degrees: the mid-line is vertical.
    assert crosses_line(0.0, 0.0, math.pi / 2, 2.0, -0.1, 0.5, 0.1, 0.5)


def test_a_step_rate_task_shares_its_runs() -> None:
    """60 Hz's reference is the 240 Hz point: the task runs 60, 240 and 960 Hz once each."""
    scene = load_scene(DEFAULT_SCENE)
    points = tuple(
        Point(i, replace(scene, simulation=replace(scene.simulation, step_hz=hz)))
        for i, hz in enumerate((60.0, 240.0))
    )
    rows = run_task(Task(points, 1.0))
    alone = run_task(Task((points[0],), 1.0))
    assert [r["ref_hz"] for r in rows] == [240.0, 960.0]
    keep = [k for k in rows[0] if k != "wall_s"]
    assert {k: rows[0][k] for k in keep} == {k: alone[0][k] for k in keep}


def test_speed_cap_is_the_pass_through_limit() -> None:
    """speed_safety (0.5) x (r + t/2) / dt: 0.5 x (0.02 + 0.005) x 60 = 0.75 m/s; the ball
    launched at 15 m/s is held under it, and gravity takes it past between two caps."""
    trace = run_scene(thin_board_shot(), 0.5)
    assert trace.speed_cap == pytest.approx(0.75, rel=1e-12)
    assert trace.top_speed is not None
    assert trace.speed_cap < trace.top_speed <= trace.speed_cap + 9.81 / 60 + 1e-9
    assert run_scene(free_swing(240.0, 30.0), 0.1).speed_cap is None


def test_compare_worst_when_and_rms_on_known_paths() -> None:
    """Run samples k = 0..9 at 10 Hz against a 40 Hz reference kept every 4th step: a ball
    3 mm off throughout except 40 mm off at the run's 5th step."""
    from array import array

    from game.sweep.run import Trace

    run = Trace(10.0, 10, array("d", [0.0] * 10), array("d", [0.0] * 10), [])
    off = [0.003] * 10
    off[4] = 0.04
    ref = Trace(40.0, 40, array("d", off), array("d", [0.0] * 10), [], stride=4)
    cmp = compare(run, ref)
    assert cmp.steps == 10 and cmp.window == 1.0
    assert cmp.position == 0.04 and cmp.position_at == 0.5
    assert cmp.position_rms == pytest.approx(math.sqrt((9 * 0.003**2 + 0.04**2) / 10))
    assert cmp.angle is None
