"""The ball-on-swing reference checked on its own, before anything is compared with it.

- Its two derivations agree: Lagrange's equations and each body's Newton-Euler equations
  give the same accelerations at any state.
- Its integration conserves the energy to 1e-10 of the release energy, and gives the same
  states with half the step.
- In the small-angle limit it moves in the normal modes derived in closed form
  (`BallOnSwing.normal_modes`): the swinging mode at its frequency, the other one (a ball
  running off a flat swing) growing as cosh.
- The positions-first stepper the simulation is measured against converges at first order.
"""

from __future__ import annotations

import math
import random
from dataclasses import replace

import pytest

from game.bench.reference import (
    COUPLED_CASES,
    BallOnSwing,
    CoupledCase,
    first_order,
    integrate,
)

NAMES = [c.name for c in COUPLED_CASES]
BY_NAME = {c.name: c for c in COUPLED_CASES}


@pytest.mark.parametrize("name", NAMES)
def test_lagrange_and_newton_euler_give_the_same_motion(name: str) -> None:
    rng = random.Random(12)
    base = BY_NAME[name].model()
    for _ in range(50):
        model = replace(base, tilt=rng.uniform(-0.5, 0.5))
        state = (
            rng.uniform(-1.0, 1.0),
            rng.uniform(-0.6, 0.6),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-2.0, 2.0),
        )
        phi_dd, s_dd = model.accelerations(state)
        phi_ne, s_ne, _, _ = model.newton_euler(state)
        assert phi_ne == pytest.approx(phi_dd, rel=1e-11, abs=1e-12)
        assert s_ne == pytest.approx(s_dd, rel=1e-11, abs=1e-12)


@pytest.mark.parametrize("name", NAMES)
def test_the_integration_conserves_energy_to_1e10(name: str) -> None:
    case = BY_NAME[name]
    model = case.model()
    start = case.initial()
    release = model.release_energy(start[0], start[1])
    assert release > 0.0
    times = [k / 60 for k in range(1, round(case.seconds * 60) + 1)]
    e0 = model.energy(start)
    drift = max(abs(model.energy(state) - e0) for state in integrate(model, start, times))
    assert drift < 1e-10 * release


def test_half_the_step_gives_the_same_states() -> None:
    case = BY_NAME["30 deg release"]
    model = case.model()
    times = [k / 10 for k in range(1, 23)]
    coarse = integrate(model, case.initial(), times, max_step=1 / 60)
    fine = integrate(model, case.initial(), times, max_step=1 / 120, tolerance=1e-14)
    for a, b in zip(coarse, fine, strict=True):
        assert max(abs(x - y) for x, y in zip(a, b, strict=True)) < 1e-11


def flat_model(case: CoupledCase) -> BallOnSwing:
    return replace(case, tilt=0.0).model()


@pytest.mark.parametrize(
    "name", ["light ball, heavy board, 10 deg", "heavy ball, light board, 10 deg"]
)
def test_small_swings_move_in_the_closed_form_normal_modes(name: str) -> None:
    model = flat_model(BY_NAME[name])
    (lam_swing, v_swing), (lam_run, v_run) = model.normal_modes()
    assert lam_swing > 0.0 > lam_run
    eps = 1e-5
    # The swinging mode: q = eps v cos(w t), for five periods or until the running mode,
    # seeded at 1e-13 by the integration, could have grown to 1e-9 (1e-4 of eps).
    w, g = math.sqrt(lam_swing), math.sqrt(-lam_run)
    period = 2 * math.pi / w
    span = min(5 * period, math.log(1e4) / g)
    times = [k * span / 1000 for k in range(1, 1001)]
    states = integrate(model, (eps * v_swing[0], eps * v_swing[1], 0.0, 0.0), times)
    for t, (phi, s, _, _) in zip(times, states, strict=True):
        assert phi == pytest.approx(eps * v_swing[0] * math.cos(w * t), abs=1e-3 * eps)
        assert s == pytest.approx(eps * v_swing[1] * math.cos(w * t), abs=1e-3 * eps)
    # ... at the closed-form frequency: phi's j-th zero crossing at (2j + 1) / 4 periods.
    crossings = [
        times[k - 1] + (times[k] - times[k - 1]) * a / (a - b)
        for k, ((a, *_), (b, *_)) in enumerate(zip(states, states[1:], strict=False), start=1)
        if (a < 0.0) != (b < 0.0)
    ]
    assert crossings
    for j, t in enumerate(crossings):
        assert t == pytest.approx((2 * j + 1) * period / 4, rel=1e-6)
    # The running mode: q = eps v cosh(g t), over three e-folds.
    times = [k * 3 / g / 300 for k in range(1, 301)]
    states = integrate(model, (eps * v_run[0], eps * v_run[1], 0.0, 0.0), times)
    for t, (phi, s, _, _) in zip(times, states, strict=True):
        grow = eps * math.cosh(g * t)
        assert phi == pytest.approx(v_run[0] * grow, rel=1e-3, abs=1e-3 * eps)
        assert s == pytest.approx(v_run[1] * grow, rel=1e-3, abs=1e-3 * eps)


def test_a_weightless_ball_rides_a_free_physical_pendulum() -> None:
    """The closed form's limit m -> 0: the board swings as the physical pendulum,
    w^2 = M g R / I_p, and the ball is driven by it. Its rolling equation, linearised,
    7/5 s'' - (b + 2/5 r) phi'' = -g phi, then gives s = B cos(w t) under phi = A cos(w t)
    with B / A = (g + (b + 2/5 r) w^2) / (7/5 w^2)."""
    case = CoupledCase("pendulum limit", ball_mass=1e-6, board_mass=2.0)
    model = flat_model(case)
    (lam, (dphi, ds)), _ = model.normal_modes()
    bare = case.board_mass * case.gravity * case.rod_length / model.pivot_moment
    assert lam == pytest.approx(bare, rel=1e-5)
    _, b = model.offsets(0.0)
    ratio = (case.gravity + (b + 0.4 * case.ball_radius) * bare) / (1.4 * bare)
    assert ds / dphi == pytest.approx(ratio, rel=1e-5)


def test_the_positions_first_stepper_converges_at_first_order() -> None:
    case = BY_NAME["30 deg release"]
    model = case.model()
    errors = []
    for hz in (240, 480, 960):
        n = round(2.0 * hz)
        ref = integrate(model, case.initial(), [(k + 1) / hz for k in range(n)])
        steps = first_order(model, case.initial(), 1 / hz, n)
        errors.append(max(abs(a[1] - b[1]) for a, b in zip(steps, ref, strict=True)))
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.1)
    assert errors[1] / errors[2] == pytest.approx(2.0, rel=0.1)
