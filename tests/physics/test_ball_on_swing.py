"""A ball rolling on a swinging board against the independent reference.

The reference (game/bench/reference.py, checked by
test_ball_on_swing_reference.py) is the two-degree-of-freedom Lagrangian of a solid sphere
rolling without slip on a pendulum board, integrated to about 1e-13 a step. Each case is
written as a scene file, loaded by the real loader and run by `simulate` with every step
sampled. Ball and board start at rest, the ball at the depth the contact holds it (half the
slop, 3 um), undamped, undriven, elasticity 0.

At the default 240 Hz, over the time the ball's contact stays on the board's flat top:
- sink: deeper than 0 (never off the board) and never deeper than the slop;
- energy: drift within 0.5 % of the release energy over the first second, read with each
  step's velocities averaged with the previous step's (the velocities of a positions-first
  stepper belong half a step after its positions; the average removes that O(dt) wobble);
- the position along the board within 1.5x the error of the same positions-first stepper
  with exact contact (`reference.first_order`), the swing angle within 0.2 deg, and both
  errors at least 25 % smaller at 480 Hz.
Sharper: stepping positions first from rest, the simulation lags the truth by half a step
(a few mm at 1 m/s, the bulk of the errors above). Read against the reference half a step
earlier, what is left is the contact's own error: within 0.1 mm and 0.005 deg, where pymunk's
contact alone was 0.18-10.5 mm off (docs/physics.md).
"""

from __future__ import annotations

import functools
import math
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import pytest

from game.bench.reference import (
    COUPLED_CASES,
    BallOnSwing,
    CoupledCase,
    first_order,
    integrate,
)
from game.commands.simulate import simulate
from game.config import load_scene
from game.systems.physics import PhysicsSystem
from game.systems.physics.space import scene_slop
from game.world import World, build_world

BY_NAME = {c.name: c for c in COUPLED_CASES}
NAMES = list(BY_NAME)
#: Ball and board friction (their product, 1.0, is the contact's): far above what rolling
#: needs in any case here (test_the_reference_rolls_in_contact).
FRICTION = 1.0


def mount(case: CoupledCase) -> tuple[float, float]:
    return (0.0, case.rod_length + 1.0)


def case_toml(case: CoupledCase, step_hz: float, depth: float, **swing: float) -> str:
    """The case as a scene file; `depth`: how far the ball starts sunk into the board."""
    model = case.model()
    phi, s, _, _ = case.initial()
    x, y = model.ball_centre(phi, s)
    th = phi + model.tilt
    mx, my = mount(case)
    bx, by = mx + x + depth * math.sin(th), my + y - depth * math.cos(th)
    extra = "".join(f"{key} = {value!r}\n" for key, value in swing.items())
    return f"""
[simulation]
step_hz = {step_hz}
gravity = {case.gravity}
stall_speed = 0.0
stall_seconds = 3600
[ball]
radius = {case.ball_radius}
mass = {case.ball_mass}
friction = {FRICTION}
elasticity = 0.0
position = [{bx!r}, {by!r}]
[[swing]]
kind = "pendulum"
mount = [{mx}, {my}]
rod_length = {case.rod_length}
angle = {case.release}
board = [{case.board[0]}, {case.board[1]}, {case.board[2]}]
corner_radius = {case.corner_radius}
tilt = {case.tilt}
mass = {case.board_mass}
friction = {FRICTION}
elasticity = 0.0
{extra}"""


def case_world(
    case: CoupledCase, step_hz: float, depth: float | None = None, **swing: float
) -> World:
    """The case's world, the ball `depth` into the board (default: the contact's holding
    depth, half the slop)."""
    with tempfile.TemporaryDirectory() as folder:
        if depth is None:
            probe = Path(folder) / "probe.toml"
            probe.write_text(case_toml(case, step_hz, 0.0, **swing), encoding="utf-8")
            depth = scene_slop(build_world(load_scene(probe))) / 2
        path = Path(folder) / "case.toml"
        path.write_text(case_toml(case, step_hz, depth, **swing), encoding="utf-8")
        return build_world(load_scene(path))


@dataclass(frozen=True)
class Step:
    """One sample of the simulation, in the reference's terms."""

    phi: float
    s: float
    sink: float
    ball: tuple[float, float, float, float, float]
    omega: float


def run_case(case: CoupledCase, step_hz: int) -> tuple[list[Step], float]:
    """Every step of the case through `simulate` (step 0 is the start); and the slop."""
    world = case_world(case, step_hz)
    physics = PhysicsSystem(world)
    samples, _ = simulate(world, physics, case.seconds, step_hz)
    model = case.model()
    mx, my = mount(case)
    steps = []
    for sample in samples:
        b, sw = sample["ball"], sample["swings"][0]
        phi = math.radians(sw["angle"])
        x, y = b["x"] - mx, b["y"] - my
        s, height = model.on_board(phi, x, y)
        ball = (x, y, b["vx"], b["vy"], b["omega"])
        steps.append(Step(phi, s, model.lift - height, ball, sw["omega"]))
    return steps, scene_slop(world)


@functools.cache
def reference(name: str, step_hz: int) -> list[tuple[float, float, float, float]]:
    """The reference every half step of `step_hz` from t = 0 (index 2k: step k)."""
    case = BY_NAME[name]
    n = round(case.seconds * step_hz)
    return integrate(case.model(), case.initial(), [k / (2 * step_hz) for k in range(2 * n + 1)])


@dataclass(frozen=True)
class Comparison:
    window: float  #: s the ball's contact stays on the flat top (capped at the case's seconds)
    position: float  #: m, worst error along the board
    angle: float  #: deg, worst swing angle error
    stepper_position: float  #: the same for the positions-first stepper with exact contact
    stepper_angle: float
    lagless_position: float  #: against the reference half a step earlier
    lagless_angle: float
    energy_drift: float  #: worst |E - E(0)| over the first second / release energy
    deepest: float  #: m
    shallowest: float  #: m
    slop: float  #: m


def worst(pairs) -> float:
    return max(abs(a - b) for a, b in pairs)


@functools.cache
def compare(name: str, step_hz: int) -> Comparison:
    case = BY_NAME[name]
    model = case.model()
    steps, slop = run_case(case, step_hz)
    ref = reference(name, step_hz)
    n = len(steps) - 1
    # The window: steps 1..k while the reference's contact point is on the flat top.
    k = next((i for i in range(1, n + 1) if abs(ref[2 * i][1]) >= case.flat), n + 1) - 1
    on = range(1, k + 1)
    stepper = [case.initial(), *first_order(model, case.initial(), 1.0 / step_hz, n)]
    release = model.release_energy(math.radians(case.release), case.start)
    e0 = energy(model, steps[0], steps[0])
    second = range(1, min(k, step_hz) + 1)
    return Comparison(
        window=k / step_hz,
        position=worst((steps[i].s, ref[2 * i][1]) for i in on),
        angle=math.degrees(worst((steps[i].phi, ref[2 * i][0]) for i in on)),
        stepper_position=worst((stepper[i][1], ref[2 * i][1]) for i in on),
        stepper_angle=math.degrees(worst((stepper[i][0], ref[2 * i][0]) for i in on)),
        lagless_position=worst((steps[i].s, ref[2 * i - 1][1]) for i in on),
        lagless_angle=math.degrees(worst((steps[i].phi, ref[2 * i - 1][0]) for i in on)),
        energy_drift=max(abs(energy(model, steps[i - 1], steps[i]) - e0) for i in second) / release,
        deepest=max(steps[i].sink for i in on),
        shallowest=min(steps[i].sink for i in on),
        slop=slop,
    )


def energy(model: BallOnSwing, before: Step, after: Step) -> float:
    """The energy at `after`'s positions with the rates averaged over the two steps."""
    x, y = after.ball[:2]
    vx, vy, spin = ((before.ball[i] + after.ball[i]) / 2 for i in (2, 3, 4))
    return model.body_energy((x, y, vx, vy, spin), after.phi, (before.omega + after.omega) / 2)


# ----------------------------------------------------------------------------- the cases


@pytest.mark.parametrize("name", NAMES)
def test_the_reference_rolls_in_contact(name: str) -> None:
    """The comparison is fair: in the reference the board presses on the ball (N > 0) and
    rolling needs less than half the friction the scene gives it."""
    case = BY_NAME[name]
    model = case.model()
    window = compare(name, 240).window
    assert window > 0.9  # a second or more on the board: the energy bar has its full second
    for state in reference(name, 240)[: 2 * round(window * 240) + 1 : 8]:
        _, _, normal, friction = model.newton_euler(state)
        assert normal > 0.0
        assert abs(friction) < FRICTION * FRICTION * normal / 2


def test_the_long_case_rocks_for_over_20_s_and_the_tilted_one_rolls_uphill() -> None:
    long_case = COUPLED_CASES[-1]
    assert compare(long_case.name, 240).window >= 20.0
    # Rocking: the ball runs back and forth along the board, not off it.
    s = [state[1] for state in reference(long_case.name, 240)]
    turns = sum(1 for a, b, c in zip(s, s[1:], s[2:], strict=False) if (b - a) * (c - b) < 0)
    assert turns >= 5
    tilted = BY_NAME["tilted, rolling uphill"]
    model = tilted.model()
    ref = reference(tilted.name, 240)
    # For its first 0.4 s the board's right end is the higher one and the ball rolls up
    # towards it, 4.6 cm, before the swing turns the slope over.
    for phi, _, _, v in ref[1 : 2 * 96 + 1 : 8]:
        assert math.sin(phi + model.tilt) > 0.0 and v > 0.0
    assert ref[2 * 96][1] - ref[0][1] > 0.04


@pytest.mark.parametrize("name", NAMES)
def test_the_ball_never_sinks_past_the_slop_nor_leaves_the_board(name: str) -> None:
    c = compare(name, 240)
    assert c.slop == pytest.approx(6e-6)  # 1e-4 x the 6 cm ball and board (docs/physics.md)
    assert 0.0 < c.shallowest <= c.deepest <= c.slop


@pytest.mark.parametrize("name", NAMES)
def test_energy_drifts_less_than_half_a_percent_in_a_second(name: str) -> None:
    assert compare(name, 240).energy_drift < 0.005


@pytest.mark.parametrize("name", NAMES)
def test_position_and_angle_track_the_reference(name: str) -> None:
    c = compare(name, 240)
    assert c.position <= 1.5 * c.stepper_position
    assert c.angle < 0.2


@pytest.mark.parametrize("name", NAMES)
def test_errors_fall_with_the_step_rate(name: str) -> None:
    coarse, fine = compare(name, 240), compare(name, 480)
    assert fine.position <= 0.75 * coarse.position
    assert fine.angle <= 0.75 * coarse.angle


@pytest.mark.parametrize("name", NAMES)
def test_past_the_half_step_lag_the_contact_is_exact_to_a_tenth_of_a_mm(name: str) -> None:
    c = compare(name, 240)
    # The half-step lag is 1/2 v dt: 2 mm at 1 m/s, most of `position` above.
    assert c.lagless_position < min(1e-4, c.position / 4)
    assert c.lagless_angle < 0.005


def test_the_same_case_twice_is_bit_identical() -> None:
    case = replace(COUPLED_CASES[1], seconds=1.0)
    first, _ = run_case(case, 240)
    second, _ = run_case(case, 240)
    assert first == second


# ---------------------------------------------------------------- rolling radius, resting


@pytest.mark.parametrize("release", [5.0, -5.0])
def test_rolling_radius_on_a_board_swinging_at_the_drive_amplitude(release: float) -> None:
    """A ball set down touching a -8 deg board that swings at its 5 deg drive amplitude
    (damping 0.8/s, as in the default scene) rolls down it: its speed along the board over
    its spin, both relative to the board, stays the ball's radius to 0.2 %. (With pymunk's
    contact alone the ball lost and regained the turning board, and this ratio was 0.67 %
    off for the 5 deg release.)"""
    case = CoupledCase("rolling radius", rod_length=0.8, tilt=-8.0, release=release, start=-0.5)
    world = case_world(case, 240, depth=0.0, damping=0.8, drive=5.0)
    physics = PhysicsSystem(world)
    model = case.model()
    mx, my = mount(case)
    ball, swing = world.ball, world.swings[0].swing
    assert ball is not None and ball.ball is not None and swing is not None
    radii = []
    for _ in range(240 * 3):
        physics.advance(world, 1)
        p, b = ball.transform.pose, ball.ball
        x, y = p.x - mx, p.y - my
        s, _ = model.on_board(swing.angle, x, y)
        if abs(s) >= case.flat:
            break
        th, w = swing.angle + model.tilt, swing.omega
        # The ball centre's velocity relative to the board point under it, along the board.
        along = (b.velocity[0] + w * y) * math.cos(th) + (b.velocity[1] - w * x) * math.sin(th)
        if abs(along) > 0.05:
            radii.append(-along / (b.omega - w))
    assert len(radii) > 100  # it crossed most of the board
    assert max(abs(rho / case.ball_radius - 1.0) for rho in radii) < 0.002


def flat_board_toml(drop: float) -> str:
    """A 6 cm ball `drop` m above (negative: sunk into) a flat fixed board."""
    return f"""
[simulation]
stall_speed = 0.0
stall_seconds = 3600
[ball]
radius = 0.06
mass = 0.25
elasticity = 0.05
position = [0.0, {1.0 + 0.03 + 0.06 + drop!r}]
[[swing]]
kind = "fixed"
center = [0.0, 1.0]
board = [1.2, 0.06, 0.4]
tilt = 0.0
elasticity = 0.05
"""


@pytest.mark.parametrize("drop", [0.0, -3e-6, 0.005])
def test_a_ball_at_rest_on_a_fixed_board_stays_put(world_from, drop: float) -> None:
    """Touching, 3 um in, or dropped from 5 mm: after a second to land, the ball moves less
    than 1 um in 10 s and sits within the slop."""
    world = world_from(flat_board_toml(drop))
    physics = PhysicsSystem(world)
    physics.advance(world, 240)
    pose = world.ball.transform.pose
    start = (pose.x, pose.y)
    for _ in range(10):
        physics.advance(world, 240)
        pose = world.ball.transform.pose
        assert math.dist(start, (pose.x, pose.y)) < 1e-6
    assert -1e-12 <= 1.09 - pose.y <= scene_slop(world)


def test_a_ball_at_rest_on_a_hanging_swing_stays_put() -> None:
    """A swing hanging at rest with the ball at rest on its middle: the contact hold acts
    every step, and nothing moves by 1 um in 10 s."""
    case = CoupledCase("at rest", release=0.0)
    world = case_world(case, 240)
    physics = PhysicsSystem(world)
    ball, swing = world.ball, world.swings[0].swing
    assert ball is not None and swing is not None
    start = (ball.transform.pose.x, ball.transform.pose.y)
    physics.advance(world, 2400)
    pose = ball.transform.pose
    assert math.dist(start, (pose.x, pose.y)) < 1e-6
    assert abs(swing.angle) < 1e-9
    assert physics.scene.hold.applied >= 2400
