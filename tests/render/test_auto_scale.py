"""The automatic render scale against a simulated clock: each frame costs a + b * scale^2 ms
with noise (a fill-bound frame: a fixed part, and a part per pixel drawn), the clock moves by
each frame's cost, and the controller is fed it as the app feeds it. No real timing."""

from __future__ import annotations

import numpy as np
import pytest

from game.systems.render.scale import OVER, STEP, AutoScale, scaled_size

TARGET = 60.0
BUDGET = 1000.0 / TARGET


def run(auto, cost, seconds, rng, noise=0.05, start=0.0):
    """Frames until `seconds` of simulated time; (time, scale) of each frame. `cost(t, s)`
    is the noiseless frame ms; each frame gets a relative gaussian noise and, one frame in
    50, a 3x spike (a collection, a page fault)."""
    t, out = start, []
    while t < start + seconds:
        s = auto.scale
        ms = cost(t, s) * (1.0 + noise * rng.standard_normal())
        if rng.random() < 0.02:
            ms *= 3.0
        out.append((t, s))
        auto.observe(ms, TARGET, lo=0.5, hi=1.0)
        t += ms / 1000.0
    return np.array(out)


def model(a, b):
    return lambda t, s: a + b * s * s


def best_scale(cost, lo=0.5):
    """The highest grid scale whose noiseless frame meets the budget."""
    fits = [s for s in np.arange(1.0, lo - 1e-9, -STEP) if cost(0.0, s) <= BUDGET]
    return round(float(fits[0]), 2) if fits else lo


@pytest.mark.parametrize("seed", range(5))
def test_a_steady_load_settles_without_pumping(seed):
    rng = np.random.default_rng(seed)
    cost = model(4.0, 22.0)  # 26 ms at 1.0: the budget is met near 0.7
    frames = run(AutoScale(), cost, 60.0, rng)
    steady = frames[frames[:, 0] > 1.0, 1]
    assert steady.std() <= 0.03
    settled = float(np.median(steady))
    # It meets the budget there, at most one step under the best scale that does (a step
    # up is taken only when it is predicted to stay under AIM of the budget).
    assert cost(0, settled) <= BUDGET
    assert best_scale(cost) - STEP - 1e-9 <= settled <= best_scale(cost)


@pytest.mark.parametrize("seed", range(5))
def test_a_machine_that_holds_the_target_at_full_scale_stays_there(seed):
    rng = np.random.default_rng(seed)
    frames = run(AutoScale(), model(3.0, 12.0), 60.0, rng)  # 15 ms at 1.0: 67 fps
    assert (frames[:, 1] == 1.0).all()


def test_a_vsynced_frame_that_meets_the_period_holds_the_scale():
    rng = np.random.default_rng(1)
    # The swap waits for the display: every frame that fits measures the period itself.
    frames = run(AutoScale(), lambda t, s: BUDGET, 30.0, rng, noise=0.01)
    assert (frames[:, 1] == 1.0).all()


@pytest.mark.parametrize("seed", range(5))
def test_a_load_step_settles_within_a_second(seed):
    """2 lights, then 8 more at t = 10 s: the frame's per-pixel part grows by 70 %."""
    rng = np.random.default_rng(seed)
    two, ten = model(3.0, 16.0), model(4.0, 28.0)
    auto = AutoScale()
    before = run(auto, two, 10.0, rng)
    t0 = before[-1, 0] + 0.001
    after = run(auto, ten, 20.0, rng, start=t0)
    changes = after[1:, 0][np.diff(after[:, 1]) != 0]
    last_change = changes[-1] - t0 if len(changes) else 0.0
    assert last_change <= 1.0
    final = after[-1, 1]
    assert ten(0, final) <= BUDGET * (1 + OVER) and final < before[-1, 1]
    # ...and back up when the lights go, one step at a time: within a step of where it was
    # 3 s later (noise may let it take one step more than before; that one meets the budget
    # too).
    t1 = after[-1, 0] + 0.001
    back = run(auto, two, 10.0, rng, start=t1)
    later = back[back[:, 0] >= t1 + 3.0, 1]
    assert (np.abs(later - before[-1, 1]) <= STEP + 1e-9).all()
    assert all(two(0, s) <= BUDGET for s in later)


def test_a_budget_it_cannot_meet_holds_the_lowest_scale():
    rng = np.random.default_rng(3)
    frames = run(AutoScale(), model(30.0, 40.0), 20.0, rng)  # 40 ms even at 0.5
    assert frames[-1, 1] == 0.5 and (frames[frames[:, 0] > 1.0, 1] == 0.5).all()


def test_bounds_hold_and_a_moved_bound_is_obeyed_at_once():
    auto = AutoScale()
    for _ in range(100):
        auto.observe(200.0, TARGET, lo=0.3, hi=0.9)
    assert auto.scale == 0.3
    auto.observe(200.0, TARGET, lo=0.6, hi=0.9)
    assert auto.scale == 0.6
    auto.observe(1.0, TARGET, lo=0.2, hi=0.4)  # the highest scale below the current one
    assert auto.scale == 0.4
    for _ in range(300):
        auto.observe(1.0, TARGET, lo=0.25, hi=1.0)
    assert auto.scale == 1.0
    for bad in (float("nan"), float("inf"), 0.0, -5.0):
        auto.observe(bad, TARGET)
    assert auto.scale == 1.0


def test_scaled_size_rounds_and_keeps_a_pixel():
    assert scaled_size((1280, 720), 0.5) == (640, 360)
    assert scaled_size((1280, 720), 0.7) == (896, 504)
    assert scaled_size((3, 1), 0.25) == (1, 1)
