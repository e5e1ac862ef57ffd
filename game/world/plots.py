"""The live plots' data: fixed-size ring buffers the physics fills, and what is read from them.

`PlotBuffer` holds the last `capacity` samples of the simulated time, the ball's speed and
energy, each swing's energy and angle and the total energy, in numpy arrays allocated once.
The physics writes one sample every `stride` fixed steps (about `SAMPLE_HZ` a second) into
the slot at `head` and advances it, wrapping round; nothing is allocated per sample and
nothing is simulated again to draw a plot. While `paused` the physics leaves the buffer
alone, so the plots hold still and can be read at leisure.

`period` measures a swing's period from the buffer: the times its angle crosses zero going
up, each interpolated linearly between the two samples around it. Near a crossing the angle
has no curvature (phi'' = -(mgR/I) sin phi = 0 there), so the interpolation's error is of
third order in the sample spacing (see docs/app.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Samples a simulated second (the physics writes every round(step_hz / SAMPLE_HZ) steps).
SAMPLE_HZ = 60.0
#: The longest window the plots show (s) and the choices offered.
MAX_WINDOW = 60.0
WINDOWS: tuple[float, ...] = (10.0, 20.0, 30.0, 60.0)


def stride_for(step_hz: float) -> int:
    """Fixed steps between samples for a physics rate."""
    return max(1, round(step_hz / SAMPLE_HZ))


def capacity_for(step_hz: float) -> int:
    """Samples needed for MAX_WINDOW seconds at this physics rate (plus one, so a full
    window spans MAX_WINDOW exactly)."""
    return math.ceil(MAX_WINDOW * step_hz / stride_for(step_hz)) + 1


@dataclass
class PlotView:
    """What the panel chose: which window to show and whether the plots are held."""

    window: float = 20.0
    paused: bool = False


class PlotBuffer:
    """Ring buffers of the plotted quantities: one row per swing for the per-swing ones."""

    def __init__(self, capacity: int, swings: int, stride: int) -> None:
        self.capacity = capacity
        self.stride = stride
        self.swings = swings
        self.time = np.zeros(capacity)
        self.speed = np.zeros(capacity)
        self.ball_energy = np.zeros(capacity)
        self.total_energy = np.zeros(capacity)
        #: Shape (swings, capacity): each swing's row is contiguous (what ImPlot reads).
        self.swing_energy = np.zeros((swings, capacity))
        #: Rod angle from hanging straight down (rad); a fixed board's tilt.
        self.angle = np.zeros((swings, capacity))
        self.view = PlotView()
        self.clear()

    def fits(self, capacity: int, swings: int, stride: int) -> bool:
        return (self.capacity, self.swings, self.stride) == (capacity, swings, stride)

    def clear(self) -> None:
        """Forget every sample (a reset: the clock starts again at 0)."""
        #: Where the next sample goes, and how many slots hold samples.
        self.head = 0
        self.count = 0
        #: Steps until the next sample (the physics counts it down).
        self.countdown = self.stride

    def advance(self) -> None:
        """The slot at `head` has been written: move on (wrapping) and count it."""
        self.head = (self.head + 1) % self.capacity
        if self.count < self.capacity:
            self.count += 1
        self.countdown = self.stride

    def window_slice(self, seconds: float) -> tuple[np.ndarray, np.ndarray]:
        """(times, sample indices oldest first) of the samples within the last `seconds`."""
        if self.count == 0:
            return np.zeros(0), np.zeros(0, dtype=np.int64)
        start = (self.head - self.count) % self.capacity
        index = (start + np.arange(self.count)) % self.capacity
        times = self.time[index]
        keep = times >= times[-1] - seconds
        return times[keep], index[keep]


def period(times: np.ndarray, angles: np.ndarray) -> float | None:
    """The mean period (s) between the first and last upward zero crossings (each
    interpolated linearly); None with fewer than two crossings."""
    before, after = angles[:-1], angles[1:]
    up = np.nonzero((before < 0.0) & (after >= 0.0))[0]
    t0, t1 = times[up], times[up + 1]
    crossings = t0 + (t1 - t0) * (-before[up] / (after[up] - before[up]))
    if len(crossings) < 2:
        return None
    return float((crossings[-1] - crossings[0]) / (len(crossings) - 1))


def amplitude(times: np.ndarray, angles: np.ndarray, span: float) -> float:
    """The largest |angle| (rad) over the last `span` seconds of the samples, refined by the
    parabola through the largest sample and its neighbours (the samples are evenly spaced;
    the bare largest sample would be low by up to (w dt / 2)^2 / 2 of the amplitude)."""
    if len(angles) == 0:
        return 0.0
    first = int(np.searchsorted(times, times[-1] - span))
    size = np.abs(angles[first:])
    i = int(np.argmax(size))
    peak = float(size[i])
    if 0 < i < len(size) - 1:
        y0, y1, y2 = float(size[i - 1]), peak, float(size[i + 1])
        curve = (y0 + y2 - 2.0 * y1) / 2.0
        if curve < 0.0:
            slope = (y2 - y0) / 2.0
            peak = y1 - slope * slope / (4.0 * curve)
    return peak


def exact_period(pivot_moment: float, weight_moment: float, amplitude: float) -> float | None:
    """The period (s) of a physical pendulum of moment `pivot_moment` about its pivot and
    weight moment m g R swinging to `amplitude` (rad): T = 4 K(k) sqrt(I / (m g R)),
    k = sin(amplitude / 2), K the complete elliptic integral of the first kind (scipy takes
    m = k^2). None at or past the top (it goes round: no period of swinging)."""
    from scipy.special import ellipk  # type: ignore[import-untyped]  # only when plotted

    if weight_moment <= 0.0 or not abs(amplitude) < math.pi:
        return None
    k = math.sin(abs(amplitude) / 2)
    return float(4.0 * ellipk(k * k) * math.sqrt(pivot_moment / weight_moment))
