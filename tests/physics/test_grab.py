"""The mouse joint (grab.py) against independent references: a held ball follows backward
Euler of a spring-damper, bounded by its force; a pushed swing follows the same spring on its
one degree of freedom and settles where the spring's torque balances gravity's."""

from __future__ import annotations

import math

import pytest

from game.systems.physics import PhysicsSystem
from game.world.edits import Editor
from game.world.grab import DAMPING_RATIO, FREQUENCY_HZ, MAX_FORCE_PER_WEIGHT, Grab, Held

#: A ball in free air; a fixed board far away only sets the speed cap (0.5 x (r + t/2)/dt
#: = 0.5 x 0.06 x 240 = 7.2 m/s), it is never touched.
FREE = """
[simulation]
step_hz = 240
stall_seconds = 3600
[ball]
radius = 0.05
mass = 0.2
position = [0.0, 5.0]
velocity = [0.0, 0.0]
[[swing]]
kind = "fixed"
center = [40.0, -40.0]
board = [1.0, 0.02, 0.3]
corner_radius = 0.0
"""

#: A free pendulum (no drive, no damping) hanging at rest, and no ball.
SWING = """
[simulation]
step_hz = 240
[[swing]]
kind = "pendulum"
mount = [0.0, 3.0]
rod_length = 1.0
angle = 0
board = [1.2, 0.06, 0.4]
corner_radius = 0.02
mass = 2.0
"""


def _free_ball_reference(x, v, target, h, g, steps):
    """Positions first, then backward Euler of x'' = -w^2 (x - t) - 2 zeta w x' - g: the
    recurrence a held ball must follow (no force bound reached)."""
    w = 2 * math.pi * FREQUENCY_HZ
    denom = 1 + 2 * DAMPING_RATIO * w * h + w * w * h * h
    out = []
    for _ in range(steps):
        x = (x[0] + h * v[0], x[1] + h * v[1])
        v = tuple(
            (v[i] - (g * h if i == 1 else 0.0) - h * w * w * (x[i] - target[i])) / denom
            for i in range(2)
        )
        out.append((x, v))
    return out


def _hold(editor, world, target, anchor=(0.0, 0.0)):
    editor.perform(world, "grab", Grab(Held.BALL, 0, anchor, target))


def test_a_held_ball_follows_the_spring_recurrence(world_from):
    world = world_from(FREE)
    physics, editor = PhysicsSystem(world), Editor()
    target = (0.05, 5.1)  # 11 cm away: the spring stays well under its force bound
    _hold(editor, world, target)
    h, g = world.simulation.dt, world.simulation.gravity
    expected = _free_ball_reference((0.0, 5.0), (0.0, 0.0), target, h, g, 480)
    for x, v in expected:
        physics.advance(world, 1)
        pose, vel = world.ball.transform.pose, world.ball.ball.velocity
        assert pose.x == pytest.approx(x[0], abs=1e-12)
        assert pose.y == pytest.approx(x[1], abs=1e-12)
        assert vel == pytest.approx(v, abs=1e-11)
    # Settled below the pointer by g / w^2 (1 cm), not swinging about it.
    sag = g / (2 * math.pi * FREQUENCY_HZ) ** 2
    assert world.ball.transform.pose.y == pytest.approx(target[1] - sag, abs=1e-6)
    assert world.ball.ball.speed < 1e-6


def test_the_spring_pulls_with_bounded_force_and_never_teleports(world_from):
    world = world_from(FREE)
    physics, editor = PhysicsSystem(world), Editor()
    h, g, m = world.simulation.dt, world.simulation.gravity, 0.2
    _hold(editor, world, (3.0, 5.0))  # 3 m away
    limit = MAX_FORCE_PER_WEIGHT * m * g
    assert world.grab.max_force == pytest.approx(limit)
    before = world.ball.ball.velocity
    physics.advance(world, 1)
    after = world.ball.ball.velocity
    # The first step is the bound's full pull, along -(v + C k / (c + h k)): toward the
    # pointer, tipped up by what gravity adds to v over the step.
    ax, ay = (after[0] - before[0]) / h, (after[1] - before[1]) / h + g
    assert math.hypot(ax, ay) == pytest.approx(limit / m, rel=1e-9)
    w = 2 * math.pi * FREQUENCY_HZ
    feedback = w * w / (2 * DAMPING_RATIO * w + h * w * w)
    assert ay / ax == pytest.approx(g * h / (3.0 * feedback), rel=1e-9)
    # It moved by no more than one step at that speed: no jump to the pointer.
    assert world.ball.transform.pose.x < 1e-9  # positions move first, with v = 0
    physics.advance(world, 1)
    assert world.ball.transform.pose.x == pytest.approx(h * after[0], rel=1e-12)
    for _ in range(239):
        physics.advance(world, 1)
        v = world.ball.ball.velocity
        assert world.ball.ball.speed <= physics.speed_limit + 1e-12
    assert world.ball.transform.pose.x == pytest.approx(3.0, abs=0.02)
    assert world.ball.ball.speed < 0.05 and v[0] > -0.05  # arrived, no overshoot back


def test_release_throws_with_the_spring_velocity_held_under_the_cap(world_from):
    for speed in (2.0, 30.0):  # under the 7.2 m/s cap, and far over it
        world = world_from(FREE)
        physics, editor = PhysicsSystem(world), Editor()
        cap = physics.speed_limit
        assert cap == pytest.approx(7.2)
        point = [0.0, 5.0]
        _hold(editor, world, tuple(point))
        for _ in range(60):  # one second of a pointer moving right at `speed`
            point[0] += speed / 60
            _hold(editor, world, tuple(point))
            physics.update(world, 1 / 60)
        editor.perform(world, "grab", None)
        assert world.grab is None
        v = world.ball.ball.velocity
        if speed < cap:
            # The pointer moves in 60 Hz jumps; the velocity at a jump is 2.3 % under the
            # mean (the 5 Hz spring's ripple, docs/app.md): within 3 %.
            assert v[0] == pytest.approx(speed, rel=0.03)
            assert abs(v[1]) < 0.01 * speed
        else:
            assert math.hypot(*v) == pytest.approx(cap, rel=1e-12)
            assert v[0] > 0.999 * cap
        physics.advance(world, 1)  # let go: free flight from there, still held under the cap
        after = world.ball.ball.velocity
        if speed < cap:
            assert after[0] == v[0] and after[1] == pytest.approx(v[1] - 9.81 / 240, rel=1e-12)
        else:
            assert math.hypot(*after) == pytest.approx(cap, rel=1e-12)


def test_an_off_centre_grab_turns_the_ball(world_from):
    world = world_from(FREE)
    physics, editor = PhysicsSystem(world), Editor()
    # Held by its right edge and pulled up: the edge goes to the pointer and the ball turns
    # (it swings about that point, a pendulum the spring at its pivot does not damp).
    _hold(editor, world, (0.05, 5.5), anchor=(0.05, 0.0))
    physics.advance(world, 960)
    turned, far = 0.0, 0.0
    for _ in range(240):
        physics.advance(world, 1)
        pose = world.ball.transform.pose
        edge = (pose.x + 0.05 * math.cos(pose.angle), pose.y + 0.05 * math.sin(pose.angle))
        far = max(far, math.dist(edge, (0.05, 5.5)))
        turned = max(turned, abs(pose.angle))
        assert pose.y < 5.5  # hanging below the point it is held by
    assert far < 0.02 and turned > 0.5


def _swing_reference(phi, omega, anchor, target, h, model, steps):
    """One degree of freedom: the spring along the grab point's path (effective mass I / r^2)
    by Sherman-Morrison of the soft constraint, positions first like pymunk."""
    w = 2 * math.pi * FREQUENCY_HZ
    inertia, tps = model.pivot_moment, model.torque_per_sin
    mount = model.mount
    for _ in range(steps):
        phi += h * omega
        omega1 = omega - tps * math.sin(phi) * h
        c, s = math.cos(phi), math.sin(phi)
        r = (c * anchor[0] - s * anchor[1], s * anchor[0] + c * anchor[1])
        u = (-r[1], r[0])
        m_eff = inertia / (r[0] ** 2 + r[1] ** 2)
        k, damp = m_eff * w * w, 2 * m_eff * DAMPING_RATIO * w
        gamma = 1 / (h * (damp + h * k))
        err = (mount[0] + r[0] - target[0], mount[1] + r[1] - target[1])
        b = (
            omega1 * u[0] + err[0] * k / (damp + h * k),
            omega1 * u[1] + err[1] * k / (damp + h * k),
        )
        omega = omega1 - (u[0] * b[0] + u[1] * b[1]) / (inertia * gamma + u[0] ** 2 + u[1] ** 2)
    return phi, omega


def test_a_pushed_swing_follows_the_spring_and_settles_where_torques_balance(world_from):
    world = world_from(SWING)
    physics, editor = PhysicsSystem(world), Editor()
    s = world.swings[0].swing
    anchor = (0.0, -1.0)  # the board's centre, in the rod's frame
    target = (0.3, 2.1)
    editor.perform(world, "grab", Grab(Held.SWING, 0, anchor, target))
    h = world.simulation.dt

    class Model:
        pivot_moment = s.pivot_moment
        torque_per_sin = s.cfg.mass * world.simulation.gravity * s.cfg.rod_length / s.pivot_moment
        mount = s.cfg.mount

    phi, omega = 0.0, 0.0
    for _ in range(4):
        phi, omega = _swing_reference(phi, omega, anchor, target, h, Model, 60)
        physics.advance(world, 60)
        assert s is world.swings[0].swing
        assert world.swings[0].swing.angle == pytest.approx(phi, abs=1e-10)
        assert world.swings[0].swing.omega == pytest.approx(omega, abs=1e-9)
    physics.advance(world, 2400)
    phi = world.swings[0].swing.angle
    # At rest the spring's torque k |r| (r x (t - p)) / |r|^2-scaled balances m g R sin phi:
    # with k = (I / R^2) w^2 and the board centre at distance R = 1 from the mount.
    w = 2 * math.pi * FREQUENCY_HZ
    k = s.pivot_moment * w * w
    p = (math.sin(phi), 3.0 - math.cos(phi))
    r = (p[0], p[1] - 3.0)
    spring = k * (r[0] * (target[1] - p[1]) - r[1] * (target[0] - p[0]))
    gravity = s.cfg.mass * world.simulation.gravity * s.cfg.rod_length * math.sin(phi)
    assert spring == pytest.approx(gravity, rel=1e-6)
    assert 0.25 < phi < math.atan2(0.3, 0.9) + 1e-9  # toward the pointer, short of it
    assert world.swings[0].swing.omega == pytest.approx(0.0, abs=1e-8)
    # The mount held where it is; let go, the swing swings freely from there.
    body = physics.scene.swings[0].body
    assert math.dist(tuple(body.position), (0.0, 3.0)) < 1e-9
    editor.perform(world, "grab", None)
    physics.advance(world, 120)
    assert world.swings[0].swing.omega < -0.1  # falling back toward hanging down


def test_grabs_are_deterministic_and_ignore_fixed_boards(world_from):
    from game.world.selection import Refused

    runs = []
    for _ in range(2):
        world = world_from(FREE)
        physics, editor = PhysicsSystem(world), Editor()
        for i in range(30):
            _hold(editor, world, (0.1 * i, 5.0 + 0.05 * math.sin(i)))
            physics.update(world, 1 / 60)
        editor.perform(world, "grab", None)
        physics.update(world, 0.5)
        b = world.ball
        runs.append((b.transform.pose, b.ball.velocity, b.ball.omega, world.clock.steps))
        with pytest.raises(Refused, match="fixed board"):
            editor.perform(world, "grab", Grab(Held.SWING, 0, (0.0, 0.0), (1.0, 1.0)))
    assert runs[0] == runs[1]
