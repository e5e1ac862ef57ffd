"""Geometric checks of a step's outcome that the checking tools share (game.bench.soak, game.sweep).

The physics never calls them: they read the bodies after a step and judge it.
"""

from __future__ import annotations

import math

import pymunk


def crosses_line(
    cx: float, cy: float, angle: float, length: float, x0: float, y0: float, x1: float, y1: float
) -> bool:
    """Whether the move (x0, y0) -> (x1, y1) crosses the segment `length` long centred on
    (cx, cy) turned `angle` (a board's mid-line)."""
    c, s = math.cos(angle), math.sin(angle)
    ly0 = -(x0 - cx) * s + (y0 - cy) * c
    ly1 = -(x1 - cx) * s + (y1 - cy) * c
    if ly0 * ly1 >= 0.0:
        return False
    lx0 = (x0 - cx) * c + (y0 - cy) * s
    lx1 = (x1 - cx) * c + (y1 - cy) * s
    at = lx0 + (lx1 - lx0) * ly0 / (ly0 - ly1)
    return bool(abs(at) < length / 2)


def depth_into(ball_shapes: list[pymunk.Shape], board_shapes: list[pymunk.Shape]) -> float:
    """How deep (m) the ball's shapes overlap the board's now (0: apart or touching).

    A round ball: its radius less the signed distance from its centre to each board shape
    (pymunk's point query: negative inside). Other shapes: the deepest contact point of
    pymunk's collision test between the two (its binding asserts on a pair with none, so
    the bounding boxes are tested first and that case read as apart).
    """
    deepest = 0.0
    for a in ball_shapes:
        if isinstance(a, pymunk.Circle) and a.body is not None:
            centre = a.body.local_to_world(a.offset)
            depths = (a.radius - b.point_query(centre).distance for b in board_shapes)
            deepest = max([deepest, *depths])
            continue
        for b in board_shapes:
            if not a.bb.intersects(b.bb):
                continue
            try:
                points = a.shapes_collide(b).points
            except AssertionError:  # no contact point
                continue
            deepest = max([deepest, *(-point.distance for point in points)])
    return deepest
