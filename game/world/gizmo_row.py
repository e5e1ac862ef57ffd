"""Where the light gizmos sit in the view: a row of arrows across its top, one per light.

Shared by the renderer, which draws the arrows, the HUD, which labels them with their
light's number, and the mouse, which takes them. Positions are normalised device
coordinates (-1..1, y up) of the 3D view, so they hold for any viewport; `handle_points`
puts them in a window's pixels.
"""

from __future__ import annotations

import math

#: Arrow length and spacing as fractions of the visible height at the row's distance.
ARROW_LENGTH = 0.12
SPACING = 0.14
#: The row sits this far in front of the camera, this far up (fraction of half-height).
DISTANCE = 4.0
HEIGHT = 0.72


def spacing_and_size(count: int, height: float, aspect: float) -> tuple[float, float]:
    """(spacing between arrows, size factor) for `count` arrows in a view `height` tall
    (at the row's distance): they shrink once the row would be wider than 90 % of it."""
    spacing = min(SPACING * height, 0.9 * height * aspect / max(count, 1))
    return spacing, min(1.0, spacing / (SPACING * height))


def arrow_spots(count: int, aspect: float) -> list[tuple[float, float, float]]:
    """(x, y, reach) in NDC per arrow: its centre and how far (NDC y units) its tip and tail
    can reach from there, whichever way it points."""
    height = 2 * DISTANCE * math.tan(math.radians(45.0) / 2)  # cancels out in NDC
    spacing, size = spacing_and_size(count, height, aspect)
    step = spacing / (height / 2 * aspect)
    reach = ARROW_LENGTH * size  # half the arrow's length over the half-height
    return [(((i - (count - 1) / 2) * step), HEIGHT, reach) for i in range(count)]


def handle_points(width: float, height: float, count: int) -> list[tuple[float, float, float]]:
    """(x, y, radius) in window pixels (y up from the bottom) of each of `count` arrows: the
    centre, and how far its tip reaches from it."""
    aspect = width / max(height, 1.0)
    return [
        ((x + 1.0) / 2 * width, (y + 1.0) / 2 * height, reach * height / 2)
        for x, y, reach in arrow_spots(count, aspect)
    ]
