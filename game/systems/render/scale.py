"""Render scale: a fixed fraction of the output resolution, or one adjusted to hold a frame rate.

The automatic mode is fed a time per frame (RenderSystem feeds the wall time between frame
starts, which includes GPU work) and nudges the scale so it stays under the target period,
with a dead band so it does not oscillate. Frame cost on a fill-bound rasterizer grows with
the pixel count, i.e. with scale squared.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

MIN_SCALE = 0.5
MAX_SCALE = 1.0
#: Aim for this fraction of the frame budget, and only act outside +-BAND of it.
HEADROOM = 0.85
BAND = 0.15
#: Weight of the newest frame in the smoothed frame time.
SMOOTHING = 0.2
STEP = 0.05


def clamp_scale(scale: float) -> float:
    return min(MAX_SCALE, max(MIN_SCALE, float(scale)))


@dataclass
class AutoScale:
    """Holds `target_fps` by changing the render scale in steps of 0.05."""

    scale: float = 1.0
    smoothed_ms: float | None = None

    def current(self, fixed: float, auto: bool) -> float:
        return self.scale if auto else clamp_scale(fixed)

    def observe(self, frame_ms: float, target_fps: float) -> float:
        """Feed the last frame's time; returns the scale to use next."""
        if not math.isfinite(frame_ms) or target_fps <= 0:
            return self.scale
        self.smoothed_ms = (
            frame_ms
            if self.smoothed_ms is None
            else ((1 - SMOOTHING) * self.smoothed_ms + SMOOTHING * frame_ms)
        )
        budget = 1000.0 / target_fps * HEADROOM
        ratio = self.smoothed_ms / budget
        if ratio > 1 + BAND or ratio < 1 - BAND:
            # Pixels scale with scale^2: the scale that would just meet the budget.
            wanted = self.scale / math.sqrt(max(ratio, 1e-3))
            step = max(-STEP * 2, min(STEP, wanted - self.scale))
            new = clamp_scale(round((self.scale + step) / STEP) * STEP)
            if new != self.scale:
                self.scale = new
                self.smoothed_ms = None
        return self.scale

    def scaled_size(self, size: tuple[int, int], scale: float) -> tuple[int, int]:
        return max(1, round(size[0] * scale)), max(1, round(size[1] * scale))
