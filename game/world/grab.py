"""What the mouse is holding: the plain data of a grab, which physics turns into a spring.

A grab is the Box2D testbed's mouse joint: a stiff, critically damped spring from a point
fixed on a body (`anchor`, in the body's own coordinates) to a point of the physics plane
(`target`, where the pointer is). The input system sets it through `Editor.perform(world,
"grab", Grab(...))` as the pointer moves and clears it (`None`) on release; the physics
system reads `World.grab` before every fixed step. It is one frozen value, so a recording
of the edits holds every target the physics saw, step for step.

Body coordinates: for the ball, metres from its centre in its turning frame; for a swing,
metres from its mount in the frame that turns with the rod (a pendulum at angle phi puts
anchor `a` at `mount + R(phi) a`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import Enum

Vec2 = tuple[float, float]

#: The spring's natural frequency (Hz) and damping ratio: the Box2D testbed's 5 Hz, but
#: critically damped (ratio 1) so the body settles on the pointer without overshoot.
FREQUENCY_HZ = 5.0
DAMPING_RATIO = 1.0
#: The spring's force is held under this multiple of the held body's weight (the Box2D
#: testbed's mouse joint: 1000 x mass with g = 10, i.e. 100 x the weight).
MAX_FORCE_PER_WEIGHT = 100.0


class Held(Enum):
    """Which kind of body a grab holds."""

    BALL = "ball"
    SWING = "swing"


@dataclass(frozen=True)
class Grab:
    """A spring from `anchor` on the held body to `target` in the plane."""

    held: Held
    #: The swing's index in travel order (0 for the ball).
    index: int
    anchor: Vec2
    target: Vec2
    frequency: float = FREQUENCY_HZ
    damping_ratio: float = DAMPING_RATIO
    #: Newtons; `max_force_for` gives the usual bound.
    max_force: float = math.inf

    def moved(self, target: Vec2) -> Grab:
        """The same grab with the pointer at `target`."""
        return replace(self, target=target)

    @property
    def finite(self) -> bool:
        """Whether every number is finite and the spring is a spring (frequency > 0)."""
        values = (*self.anchor, *self.target, self.frequency, self.damping_ratio)
        spring = self.frequency > 0.0 and self.damping_ratio >= 0.0 and self.max_force > 0.0
        return spring and all(math.isfinite(v) for v in values)


def max_force_for(mass: float, gravity: float) -> float:
    """The spring's force bound for a body of `mass` kg: MAX_FORCE_PER_WEIGHT x its weight
    (with at least 1 m/s^2 of gravity, so a weightless scene can still drag)."""
    return MAX_FORCE_PER_WEIGHT * mass * max(gravity, 1.0)
