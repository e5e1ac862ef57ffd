"""Reduced-coordinate swings against the exact physical pendulum."""

from __future__ import annotations

import math
from itertools import pairwise

import pytest

from game.bench.reference import agm, exact_period
from game.config.schema import SimulationConfig
from game.systems.physics import PhysicsSystem, total_energy

#: The scenes here leave gravity at the schema's default (m/s²).
G = SimulationConfig.gravity


def record(world, physics: PhysicsSystem, seconds: float) -> tuple[list[float], list[float]]:
    """The first swing's angle and the world's energy after every step."""
    swing = world.swings[0].swing
    angles, energies = [], []
    for _ in range(round(seconds * world.simulation.step_hz)):
        physics.advance(world, 1)
        angles.append(swing.angle)
        energies.append(total_energy(world))
    return angles, energies


def mean_period(angles: list[float], dt: float) -> float:
    """Mean time between upward zero crossings, each located by linear interpolation."""
    crossings = [
        (k - 1 + -a0 / (a1 - a0)) * dt
        for k, (a0, a1) in enumerate(pairwise(angles), start=1)
        if a0 < 0.0 <= a1
    ]
    return (crossings[-1] - crossings[0]) / (len(crossings) - 1)


def peaks(angles: list[float]) -> list[float]:
    """Each maximum of the angle, refined by a parabola through three samples."""
    found = []
    for y0, y1, y2 in zip(angles, angles[1:], angles[2:], strict=False):
        if y1 >= y0 and y1 > y2:
            curvature = y0 - 2 * y1 + y2
            found.append(y1 - (y0 - y2) ** 2 / (8 * curvature))
    return found


def test_agm_elliptic_period_matches_known_values(swing_world):
    assert agm(1.0, math.sqrt(2) / 2) == pytest.approx(0.8472130847939790, rel=1e-15)
    swing = swing_world(1e-6).swings[0].swing
    small = (
        2 * math.pi * math.sqrt(swing.pivot_moment / (swing.cfg.mass * G * swing.cfg.rod_length))
    )
    assert exact_period(swing, G, 1e-6) == pytest.approx(small, rel=1e-12)
    # Series T/T0 = 1 + k^2/4 + 9 k^4/64 + ... with k = sin(amplitude / 2), at 20 deg.
    k2 = math.sin(math.radians(10)) ** 2
    series = 1 + k2 / 4 + 9 * k2**2 / 64 + 25 * k2**3 / 256 + 1225 * k2**4 / 16384
    assert exact_period(swing, G, math.radians(20)) / small == pytest.approx(series, rel=1e-7)


@pytest.mark.slow
@pytest.mark.parametrize("amplitude_deg", [5.0, 170.0])
def test_free_swing_keeps_exact_period_and_amplitude_for_600_s(swing_world, amplitude_deg):
    world = swing_world(amplitude_deg)
    physics = PhysicsSystem(world)
    angles, energies = record(world, physics, 600.0)
    dt = world.simulation.dt
    exact = exact_period(world.swings[0].swing, G, math.radians(amplitude_deg))
    # The bar: period within 0.01 %, amplitude within 0.01 deg over 600 s.
    assert mean_period(angles, dt) == pytest.approx(exact, rel=1e-4)
    tops = [math.degrees(p) for p in peaks(angles)]
    assert len(tops) >= int(600 / exact) - 1
    assert max(abs(top - amplitude_deg) for top in tops) < 0.01
    # No drift: symplectic Euler's energy error is an O(dt) wobble within each swing, so the
    # mean energy over the first ten whole periods and over the last ten agree closely.
    ups = [k for k, (a0, a1) in enumerate(pairwise(angles)) if a0 < 0.0 <= a1]
    first = energies[ups[0] : ups[10]]
    last = energies[ups[-11] : ups[-1]]
    scale = 2.0 * G * 1.0  # m g R: the swing's potential energy per unit (1 - cos)
    assert abs(sum(last) / len(last) - sum(first) / len(first)) < 1e-6 * scale
    assert max(abs(e - energies[0]) for e in energies) < 0.01 * scale


def test_board_stays_pinned_at_its_mount(swing_world):
    world = swing_world(120.0)
    physics = PhysicsSystem(world)
    physics.advance(world, 2400)
    body = physics.scene.swings[0].body
    assert math.dist(body.position, world.swings[0].swing.cfg.mount) < 1e-9
    swing = world.swings[0].swing
    pose = world.swings[0].transform.pose
    assert (pose.x, pose.y, pose.angle) == pytest.approx(
        (
            swing.cfg.rod_length * math.sin(swing.angle),
            3.0 - swing.cfg.rod_length * math.cos(swing.angle),
            swing.angle + swing.tilt,
        )
    )


def test_damping_decays_amplitude_at_half_the_rate(swing_world):
    # d(omega)/dt = -c omega: energy decays as exp(-c t), a small amplitude as exp(-c t / 2).
    c = 0.2
    world = swing_world(2.0, damping=c)
    physics = PhysicsSystem(world)
    angles, _ = record(world, physics, 20.0)
    tops = peaks(angles)
    period = exact_period(world.swings[0].swing, G, math.radians(2.0))
    t_last = len(tops) * period
    expected = math.radians(2.0) * math.exp(-c * t_last / 2)
    assert tops[-1] == pytest.approx(expected, rel=0.02)


@pytest.mark.parametrize("start_deg", [1.0, 25.0])
def test_drive_pumps_swing_to_its_amplitude(swing_world, start_deg):
    world = swing_world(start_deg, damping=1.0, drive=10.0)
    physics = PhysicsSystem(world)
    angles, _ = record(world, physics, 40.0)
    tops = [math.degrees(p) for p in peaks(angles[-round(5 / world.simulation.dt) :])]
    assert tops and all(top == pytest.approx(10.0, abs=0.1) for top in tops)
