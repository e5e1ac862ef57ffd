"""Fixed-step accumulator: frame time in, a whole number of physics steps out.

A frame hitch never becomes one long step (which could tunnel the ball through a board);
beyond `max_substeps` per frame the remaining time is dropped and counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Slack so that an accumulator holding exactly k steps (up to rounding) yields k.
_EPSILON = 1e-9


@dataclass
class FixedStepper:
    """Time owed to the simulation, in simulated seconds less than one step after `take`."""

    accumulator: float = 0.0

    def take(self, elapsed: float, dt: float, max_substeps: int) -> tuple[int, float]:
        """Add `elapsed` simulated seconds; return (steps to run now, seconds dropped)."""
        if not math.isfinite(elapsed) or elapsed < 0.0:
            elapsed = 0.0
        self.accumulator += elapsed
        steps = int(self.accumulator / dt + _EPSILON)
        dropped = 0.0
        if steps > max_substeps:
            dropped = (steps - max_substeps) * dt
            steps = max_substeps
        self.accumulator = max(0.0, self.accumulator - steps * dt - dropped)
        return steps, dropped

    def alpha(self, dt: float) -> float:
        """Leftover fraction of a step, for the renderer to interpolate by (0..1)."""
        return min(1.0, self.accumulator / dt)
