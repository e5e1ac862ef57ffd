"""A mesh's silhouette in the physics plane, as convex polygons a 2D physics engine collides.

The physics is planar (x right, y up) and every board is deeper than what rolls on it, so
a part of a mesh touches a board wherever it overlaps the board *seen along z*: the
silhouette is the projection of the mesh onto the x-y plane (what the camera sees from the
front), not its z = 0 slice, which would miss a spout or a handle off the middle plane.

`convex_hull` is scipy's Qhull on the projected vertices. `convex_pieces` is the union of
the projected triangles (shapely; of a closed mesh only those facing +z, which cover the
same silhouette in half the time), holes filled (a ring collides as a disc), split into
convex pieces by Chipmunk's approximate convex decomposition (pymunk.autogeometry) to
within `CONCAVITY` of the size.
`mass_properties` and `min_width` are the planar geometry the physics needs of them.
`sheet_slab` stands in for a silhouette with no area that a ball can still ride: a sheet
seen edge-on whose line is at most 45 degrees from level (a plane modelled without
thickness, lying flat) becomes a thin slab whose top is the drawn sheet.
"""

from __future__ import annotations

import math

import numpy as np

#: How deep a notch may be (a fraction of the silhouette's size) and still be closed over
#: by one convex piece: 0.2 % (0.24 mm on a 12 cm ball, 2.4 mm along a 1.2 m board).
CONCAVITY = 2e-3
#: Vertices closer than this fraction of the size to a straight line are dropped.
FLAT = 1e-5
#: Triangles and outline parts smaller than this fraction of the size, squared, are dropped.
GRID = 1e-6


def has_area(positions: np.ndarray, faces: np.ndarray) -> bool:
    """Whether the mesh covers any area seen along z (not a sheet seen edge-on)."""
    xy = np.asarray(positions, dtype=np.float64)[:, :2]
    size = float(np.ptp(xy, axis=0).max()) if len(xy) else 0.0
    area = np.abs(_triangle_areas(xy[np.asarray(faces)]))
    return bool(size > 0 and np.any(area > (GRID * size) ** 2))


def _triangle_areas(tri: np.ndarray) -> np.ndarray:
    """Signed areas of (m, 3, 2) triangles, positive counter-clockwise."""
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    area: np.ndarray = 0.5 * (e1[:, 0] * e2[:, 1] - e2[:, 0] * e1[:, 1])
    return area


#: A sheet's slab is this fraction of the sheet's length thick (2.4 cm under a 1.2 m sheet).
SLAB = 0.02


def sheet_slab(positions: np.ndarray) -> np.ndarray | None:
    """For points on one line seen along z (a sheet seen edge-on) at most 45 degrees from
    level, the slab under that line as a counter-clockwise quad, its top edge the line and
    `SLAB` of its length thick; None for a steeper line (nothing of it faces up) or a point."""
    xy = np.unique(np.asarray(positions, dtype=np.float64)[:, :2], axis=0)
    if len(xy) < 2:
        return None
    centre = xy.mean(axis=0)
    direction = np.linalg.svd(xy - centre, full_matrices=False)[2][0]
    if direction[0] < 0:
        direction = -direction
    if abs(direction[1]) > direction[0]:  # steeper than 45 degrees
        return None
    along = (xy - centre) @ direction
    a, b = centre + direction * along.min(), centre + direction * along.max()
    length = float(np.hypot(*(b - a)))
    if not length > 0:
        return None
    depth = np.array([-direction[1], direction[0]]) * SLAB * length  # along the normal, y > 0
    return np.array([a - depth, b - depth, b, a])


def convex_hull(positions: np.ndarray) -> np.ndarray:
    """The convex hull of the points' (x, y), counter-clockwise, (k, 2) float64."""
    from scipy.spatial import ConvexHull  # type: ignore[import-untyped]

    xy = np.unique(np.asarray(positions, dtype=np.float64)[:, :2], axis=0)
    ring = xy[ConvexHull(xy).vertices]  # counter-clockwise in 2D
    return _drop_flat(ring, FLAT * float(np.ptp(xy, axis=0).max()))


def convex_pieces(
    positions: np.ndarray, faces: np.ndarray, closed: bool = False
) -> tuple[np.ndarray, ...]:
    """The silhouette of a triangle mesh (its faces projected onto x-y) as convex
    counter-clockwise polygons, (k, 2) float64 each; () for a mesh seen edge-on. `closed`:
    the mesh is watertight and wound counter-clockwise from outside, so the faces turned
    toward +z alone cover the silhouette."""
    import shapely  # type: ignore[import-untyped]
    from pymunk import autogeometry

    xy = np.asarray(positions, dtype=np.float64)[:, :2]
    size = float(np.ptp(xy, axis=0).max())
    if not size > 0:
        return ()
    tri = xy[np.asarray(faces)]
    signed = _triangle_areas(tri)
    tiny = (GRID * size) ** 2
    tri = tri[signed > tiny if closed else np.abs(signed) > tiny]  # edge-on ones cover nothing
    if len(tri) == 0:
        return ()
    union = shapely.union_all(shapely.polygons(tri))
    pieces: list[np.ndarray] = []
    for polygon in getattr(union, "geoms", [union]):
        if polygon.geom_type != "Polygon" or polygon.is_empty or polygon.area <= tiny:
            continue
        outline = shapely.Polygon(polygon.exterior).simplify(FLAT * size)
        ring = _ccw(np.asarray(outline.exterior.coords, dtype=np.float64)[:-1])
        loop = [tuple(p) for p in ring] + [tuple(ring[0])]
        for hull in autogeometry.convex_decomposition(loop, CONCAVITY * size):
            piece = np.asarray([tuple(p) for p in hull], dtype=np.float64)
            if len(piece) > 1 and np.array_equal(piece[0], piece[-1]):
                piece = piece[:-1]
            piece = _drop_flat(_ccw(piece), FLAT * size)
            if len(piece) >= 3 and _signed_area(piece) > 0:
                pieces.append(piece)
    return tuple(pieces)


def _signed_area(ring: np.ndarray) -> float:
    if len(ring) < 3:
        return 0.0
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _ccw(ring: np.ndarray) -> np.ndarray:
    """The ring counter-clockwise: reversed if it runs clockwise."""
    return ring[::-1] if _signed_area(ring) < 0 else ring


def _drop_flat(ring: np.ndarray, tolerance: float) -> np.ndarray:
    """A convex ring without vertices closer than `tolerance` to the line of their
    neighbours (collinear points confuse nothing, but cost collision time)."""
    keep = list(range(len(ring)))
    while len(keep) > 3:
        for k in range(len(keep)):
            a, b, c = ring[keep[k - 1]], ring[keep[k]], ring[keep[(k + 1) % len(keep)]]
            d = c - a
            length = math.hypot(d[0], d[1])
            if length == 0 or abs(d[0] * (b - a)[1] - d[1] * (b - a)[0]) / length < tolerance:
                del keep[k]
                break
        else:  # no vertex left to drop
            break
    return ring[keep]


def min_width(ring: np.ndarray) -> float:
    """The convex polygon's minimum width: the narrowest gap between two parallel lines
    that hold it (the largest distance of a vertex from the line of an edge, least over
    edges)."""
    ring = np.asarray(ring, dtype=np.float64)
    edges = np.roll(ring, -1, axis=0) - ring
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    ok = lengths > 0
    rel = ring[None, :, :] - ring[:, None, :]  # vertex j from edge start i
    cross = edges[:, None, 0] * rel[:, :, 1] - edges[:, None, 1] * rel[:, :, 0]
    heights = np.abs(cross).max(axis=1)[ok] / lengths[ok]
    return float(heights.min()) if len(heights) else 0.0


def mass_properties(pieces: tuple[np.ndarray, ...]) -> tuple[float, np.ndarray, float]:
    """(area, centroid, polar second moment of area about the centroid) of the pieces as
    one uniform lamina (pieces do not overlap): multiply the last by mass / area for the
    moment of inertia."""
    area = 0.0
    first = np.zeros(2)
    polar = 0.0  # about the origin
    for ring in pieces:
        x, y = ring[:, 0], ring[:, 1]
        x1, y1 = np.roll(x, -1), np.roll(y, -1)
        cross = x * y1 - x1 * y
        area += 0.5 * float(cross.sum())
        first += np.array([np.sum((x + x1) * cross), np.sum((y + y1) * cross)]) / 6.0
        polar += float(np.sum((x * x + x * x1 + x1 * x1 + y * y + y * y1 + y1 * y1) * cross)) / 12.0
    if area <= 0:
        return 0.0, np.zeros(2), 0.0
    centroid = first / area
    return area, centroid, polar - area * float(centroid @ centroid)
