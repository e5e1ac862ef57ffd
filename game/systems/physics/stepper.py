"""Fixed-step accumulator: frame time in, a whole number of physics steps out.

A frame hitch never becomes one long step (which could tunnel the ball through a board);
beyond `max_substeps` per frame the remaining time is dropped and counted.
"""

from __future__ import annotations

import math

#: Slack so that an accumulator holding exactly k steps (up to rounding) yields k.
_EPSILON = 1e-9


def take_steps(
    owed: float, elapsed: float, dt: float, max_substeps: int
) -> tuple[int, float, float]:
    """Add `elapsed` simulated seconds to the `owed` ones; return (steps to run now, seconds
    dropped, seconds still owed: less than one step)."""
    if not math.isfinite(elapsed) or elapsed < 0.0:
        elapsed = 0.0
    owed += elapsed
    steps = int(owed / dt + _EPSILON)
    dropped = 0.0
    if steps > max_substeps:
        dropped = (steps - max_substeps) * dt
        steps = max_substeps
    return steps, dropped, max(0.0, owed - steps * dt - dropped)
