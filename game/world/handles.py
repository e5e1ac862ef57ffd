"""Handles drawn in the view that the mouse can take: the light gizmos' arrows.

The arrows sit in a row across the top of the view (`game.world.gizmo_row`, which the
renderer draws them by), so where each one is on screen is a matter of the window's size
alone: its centre, and the reach of its tip whichever way it points.
"""

from __future__ import annotations

import math

from game.world.gizmo_row import arrow_spots


def handle_points(width: float, height: float, count: int) -> list[tuple[float, float, float]]:
    """(x, y, radius) in window pixels (y up from the bottom) of each of `count` arrows: the
    centre, and how far its tip reaches from it."""
    aspect = width / max(height, 1.0)
    return [
        ((x + 1.0) / 2 * width, (y + 1.0) / 2 * height, reach * height / 2)
        for x, y, reach in arrow_spots(count, aspect)
    ]


def handle_at(x: float, y: float, width: float, height: float, count: int) -> int | None:
    """The light whose arrow is under window point (x, y) (within its reach of its centre;
    the nearest centre wins), or None."""
    best, found = math.inf, None
    for i, (cx, cy, radius) in enumerate(handle_points(width, height, count)):
        d = math.hypot(x - cx, y - cy)
        if d <= radius and d < best:
            best, found = d, i
    return found
