"""Render scale: the 3D scene drawn at a fraction of the view's width and height, then
upscaled; fixed, or chosen frame by frame to hold a frame rate (dynamic resolution).

`AutoScale` is fed the app's whole frame time (physics, render, HUD, panel, the swap: the
wall time from one frame's start to the next) and moves the scale on a grid of STEP
between a lowest and a highest scale. On a fill-bound rasterizer a frame costs
a + b * scale^2: the scale that meets the budget is predicted from that with a = 0, which
makes a step down too small where a > 0 (the next decision takes the rest) and a step up's
predicted cost an upper bound (a step up costs at most what scale^2 predicts).

Hysteresis, so the scale does not pump:
- each decision takes the median of WINDOW frames measured at the current scale, the
  SETTLE frames right after a change left out (a resize reallocates the targets);
- down only when that median is over the budget by more than OVER (in two decisions in a
  row, or in one by more than FAR_OVER), straight to the scale predicted to meet AIM of
  the budget;
- up one STEP at a time, only when the step's predicted cost (scale^2, an upper bound)
  stays under AIM of the budget in UP_AFTER decisions in a row. A step up can therefore
  not be undone by the next decision, except by a real change of load.
With vsync the swap waits for the display, so a frame that meets the period measures the
period: it is inside the band, and the scale holds.
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass, field

from game.config.schema import MIN_RENDER_SCALE

#: The lowest scale any setting allows, and the highest.
MIN_SCALE = MIN_RENDER_SCALE
MAX_SCALE = 1.0
#: The grid the automatic scale moves on.
STEP = 0.05
#: Frames measured per decision (their median), and frames skipped after a change.
WINDOW = 8
SETTLE = 1
#: Decisions in a row that must find room for a step up before it is taken (noise alone
#: rarely passes twice).
UP_AFTER = 2
#: Down when the median frame is over the budget by more than this fraction: at once when
#: it is over by more than FAR_OVER, else when the decision before found it over as well.
OVER = 0.10
FAR_OVER = 0.30
#: The fraction of the budget a step down aims at and a step up must stay under.
AIM = 0.90


def clamp_scale(scale: float, lo: float = MIN_SCALE, hi: float = MAX_SCALE) -> float:
    return min(hi, max(lo, float(scale)))


def _grid(scale: float) -> float:
    """The grid value at or below `scale`."""
    return round(math.floor(scale / STEP + 1e-6) * STEP, 6)


def scaled_size(size: tuple[int, int], scale: float) -> tuple[int, int]:
    """The pixels a view of `size` is drawn at for `scale` (at least one each way)."""
    return max(1, round(size[0] * scale)), max(1, round(size[1] * scale))


@dataclass
class AutoScale:
    """Holds a target frame rate by moving the render scale (module docstring)."""

    scale: float = MAX_SCALE
    _samples: list[float] = field(default_factory=list)
    _skip: int = 0
    _room: int = 0
    _over: int = 0

    def reset(self, scale: float) -> None:
        """Start again from `scale`, with nothing measured."""
        self._change(float(scale))
        self._skip = 0

    def observe(
        self, frame_ms: float, target_fps: float, lo: float = 0.5, hi: float = MAX_SCALE
    ) -> float:
        """Feed one frame's whole time (ms) at the current scale; returns the scale for the
        next frame, within lo..hi (hi wins where they cross)."""
        hi = clamp_scale(hi)
        lo = min(clamp_scale(lo), hi)
        if not lo <= self.scale <= hi:  # the bounds were changed: start inside them
            self._change(clamp_scale(self.scale, lo, hi))
            return self.scale
        if not (math.isfinite(frame_ms) and frame_ms > 0 and target_fps > 0):
            return self.scale
        if self._skip > 0:
            self._skip -= 1
            return self.scale
        self._samples.append(frame_ms)
        if len(self._samples) < WINDOW:
            return self.scale
        ms = statistics.median(self._samples)
        self._samples.clear()
        budget = 1000.0 / target_fps
        new = self.scale
        up = min(hi, _grid(self.scale + STEP))
        over = ms > budget * (1 + OVER) and self.scale > lo
        self._over = self._over + 1 if over else 0
        room = not over and self.scale < hi and ms * (up / self.scale) ** 2 < AIM * budget
        self._room = self._room + 1 if room else 0
        if over and (self._over >= 2 or ms > budget * (1 + FAR_OVER)):
            wanted = self.scale * math.sqrt(AIM * budget / ms)
            new = max(lo, min(_grid(wanted), _grid(self.scale - STEP + 1e-9)))
        elif self._room >= UP_AFTER:
            new = up
        if new != self.scale:
            self._change(new)
        return self.scale

    def _change(self, scale: float) -> None:
        self.scale = scale
        self._samples.clear()
        self._skip, self._room, self._over = SETTLE, 0, 0
