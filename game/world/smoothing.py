"""Critically damped smoothing: a value that follows a goal fast, without overshoot or jitter.

The value obeys x'' = w^2 (goal - x) - 2 w x', a spring with exactly the damping that stops
it overshooting. `follow` steps it by the exact solution for a goal held over the step, so
it is stable for any frame time and lands the same after one long frame as after several
short ones (for a goal that does not move meanwhile). With `w`, the value covers 95 % of
a jump in the goal in about 4.74 / w seconds and never passes it.
"""

from __future__ import annotations

import math

from game.world.components import Vec3


def follow(x: float, v: float, goal: float, omega: float, dt: float) -> tuple[float, float]:
    """(value, rate) after `dt` seconds of following `goal` from value `x` at rate `v`."""
    if dt <= 0.0:
        return x, v
    e = x - goal
    j = v + omega * e
    decay = math.exp(-omega * dt)
    return goal + (e + j * dt) * decay, (v - omega * j * dt) * decay


def follow3(x: Vec3, v: Vec3, goal: Vec3, omega: float, dt: float) -> tuple[Vec3, Vec3]:
    """`follow` for each coordinate of a point."""
    out = [follow(x[i], v[i], goal[i], omega, dt) for i in range(3)]
    return (out[0][0], out[1][0], out[2][0]), (out[0][1], out[1][1], out[2][1])
