"""The live plots' ring buffers: what the physics writes there is what it reports, they wrap
round, they hold still while paused, and the period measured from them is the exact one."""

from __future__ import annotations

import math

import numpy as np
import pytest

from game import DEFAULT_SCENE
from game.bench.reference import exact_period as agm_period
from game.config import load_scene
from game.systems.physics import PhysicsSystem
from game.systems.physics.energy import ball_energy, one_swing_energy, total_energy
from game.world import build_world
from game.world.plots import SAMPLE_HZ, amplitude, exact_period, period, stride_for


def _reported(world):
    """(time, ball speed, ball energy, swing energies, total, angles) from the world."""
    g = world.simulation.gravity
    swings = [e.swing for e in world.swings]
    energies = [one_swing_energy(s, g, s.angle, s.omega) if s.is_pendulum else 0.0 for s in swings]
    angles = [s.angle if s.is_pendulum else s.tilt for s in swings]
    return (
        world.clock.time,
        world.ball.ball.speed,
        ball_energy(world),
        energies,
        total_energy(world),
        angles,
    )


def _latest(buffer):
    i = (buffer.head - 1) % buffer.capacity
    return (
        buffer.time[i],
        buffer.speed[i],
        buffer.ball_energy[i],
        list(buffer.swing_energy[:, i]),
        buffer.total_energy[i],
        list(buffer.angle[:, i]),
    )


def test_each_sample_is_what_the_physics_reports_at_that_step():
    world = build_world(load_scene(DEFAULT_SCENE))
    physics = PhysicsSystem(world)
    buffer = world.plots
    stride = stride_for(world.simulation.step_hz)
    assert stride == 4 and buffer.swings == len(world.swings)
    for n in range(1, 400):  # 6.6 s: the ball crosses boards, respawns, the swings swing
        physics.advance(world, stride)
        assert buffer.count == n
        assert _latest(buffer) == _reported(world)  # bit for bit
    # The ball did something worth plotting.
    assert world.stats.runs_started >= 1 and buffer.speed[: buffer.count].max() > 2.0


def test_the_buffer_wraps_round_keeping_the_last_minute():
    world = build_world(load_scene(DEFAULT_SCENE))
    physics = PhysicsSystem(world)
    buffer = world.plots
    stride = buffer.stride
    log = []
    extra = 500
    for _ in range(buffer.capacity + extra):
        physics.advance(world, stride)
        log.append(_reported(world))
    assert buffer.count == buffer.capacity and buffer.head == extra % buffer.capacity
    every = buffer.window_slice(math.inf)[1]  # every sample, oldest first
    times = buffer.time[every]
    dt = stride / world.simulation.step_hz
    assert times[-1] == world.clock.time
    assert np.allclose(np.diff(times), dt, rtol=0, atol=1e-9)
    assert times[-1] - times[0] == pytest.approx(60.0, abs=1e-9)
    # Oldest first, they are the last `capacity` samples the physics reported.
    kept = log[-buffer.capacity :]
    assert list(buffer.speed[every]) == [r[1] for r in kept]
    assert list(buffer.total_energy[every]) == [r[4] for r in kept]
    assert [list(c) for c in buffer.angle[:, every].T] == [r[5] for r in kept]
    window, index = buffer.window_slice(10.0)
    assert window[-1] - window[0] == pytest.approx(10.0, abs=dt)
    assert list(buffer.speed[index]) == [r[1] for r in kept[-len(index) :]]


def test_paused_plots_hold_still_and_go_on_after():
    world = build_world(load_scene(DEFAULT_SCENE))
    physics = PhysicsSystem(world)
    buffer = world.plots
    physics.advance(world, 400)
    held = (buffer.head, buffer.count, buffer.time.copy(), buffer.angle.copy())
    buffer.view.paused = True
    physics.advance(world, 400)
    assert (buffer.head, buffer.count) == held[:2]
    assert np.array_equal(buffer.time, held[2]) and np.array_equal(buffer.angle, held[3])
    buffer.view.paused = False
    physics.advance(world, buffer.stride)
    assert buffer.count == held[1] + 1 and _latest(buffer) == _reported(world)
    physics.reset(world)
    assert buffer.count == 0  # the clock starts again: so do the plots


def test_the_plots_follow_a_chain_that_grows():
    from game.world.edits import Editor
    from game.world.selection import BALL

    world = build_world(load_scene(DEFAULT_SCENE))
    physics = PhysicsSystem(world)
    world.plots.view.window = 30.0
    world.ui.selected = BALL
    Editor().perform(world, "swing_add")
    physics.advance(world, 8)
    assert world.plots.swings == 6 and world.plots.view.window == 30.0
    assert _latest(world.plots) == _reported(world)


FREE_SWING = """
[simulation]
step_hz = 240
[[swing]]
kind = "pendulum"
mount = [0.0, 3.0]
rod_length = 0.9
angle = {angle}
board = [1.2, 0.06, 0.4]
corner_radius = 0.02
mass = 2.0
"""


@pytest.mark.parametrize("angle", [5.0, 45.0, 120.0])
def test_the_measured_period_of_a_free_swing_is_the_exact_one(angle, world_from):
    """Bar: 2e-5 of the period. The physics' own period error at 240 Hz is 6.4e-6 at
    170 degrees (docs/physics.md; here 6.9e-6, 6.3e-6 and 3.0e-6 at 5, 45 and 120 degrees).
    The measurement adds little: a zero crossing interpolated linearly between samples
    1/60 s apart errs only at third order (the angle has no curvature where it crosses
    zero), and the period is the mean over the ~30 periods of the window. The amplitude
    (largest sample over the last period, refined by a parabola) is the swing's own to
    5e-5: symplectic Euler holds the turning points to second order in w dt (0.014), 2e-5
    of the release angle here; it moves the exact period by less than 1e-5."""
    world = world_from(FREE_SWING.format(angle=angle))
    physics = PhysicsSystem(world)
    physics.advance(world, 240 * 60)
    buffer = world.plots
    s = world.swings[0].swing
    times, index = buffer.window_slice(60.0)
    angles = buffer.angle[0, index]
    measured = period(times, angles)
    found = amplitude(times, angles, measured)
    assert found == pytest.approx(math.radians(angle), rel=5e-5)
    g = world.simulation.gravity
    exact = exact_period(s.pivot_moment, s.cfg.mass * g * s.cfg.rod_length, found)
    assert exact == pytest.approx(agm_period(s, g, found), rel=1e-13)  # scipy's K = the AGM's
    assert measured == pytest.approx(exact, rel=2e-5)
    assert SAMPLE_HZ * (times[-1] - times[0]) == pytest.approx(3600, abs=1)
