"""Polygons to triangles that cover exactly the polygon, convex or not.

A fan from the first corner is right only for convex polygons: a wall with a doorway, or an
L-shaped quad, gets triangles outside the outline (z-fighting, filled holes). Triangles pass
through; quads take whichever diagonal lies inside; convex n-gons are fanned; the rest go
to earcut (mapbox-earcut) in the polygon's best-fit plane. All of it vectorised by corner
count, except earcut, which runs once per non-convex n-gon (rare in real files).
"""

from __future__ import annotations

from typing import cast

import numpy as np
from numpy.typing import NDArray


def triangulate(
    positions: np.ndarray, corners: np.ndarray, counts: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Triangles of polygons given as runs of corners.

    `corners` (C,) are vertex indices into `positions`, polygon p owning the next
    `counts[p]` of them (counts >= 3). Returns (triangles (T, 3) as indices into `corners`,
    so per-corner data such as UV indices can follow; polygon (T,) each triangle comes
    from), in polygon order, each triangle wound like its polygon.
    """
    counts = np.asarray(counts, dtype=np.int64)
    starts = np.cumsum(counts) - counts
    if len(counts) and np.all(counts == 3):  # the common case: nothing to do
        tri = starts[:, None] + np.arange(3)
        return tri, np.arange(len(counts))
    tris, owners = [], []
    for n in np.unique(counts):
        polys = np.flatnonzero(counts == n)
        ring = starts[polys][:, None] + np.arange(n)  # (k, n) corner indices
        if n == 3:
            t, o = ring, polys
        elif n == 4:
            t, o = _quads(positions[corners[ring]], ring), np.repeat(polys, 2)
        else:
            t, o = _ngons(positions[corners[ring]], ring, polys)
        tris.append(t)
        owners.append(o)
    tri = np.concatenate(tris).reshape(-1, 3)
    owner = np.concatenate(owners)
    order = np.argsort(owner, kind="stable")
    return tri[order], owner[order]


def newell_normals(ring: np.ndarray) -> np.ndarray:
    """(k, 3) area-weighted normals of (k, n, 3) polygons (Newell's method: robust for
    non-planar and non-convex polygons)."""
    nxt = np.roll(ring, -1, axis=1)
    axes = ((1, 2), (2, 0), (0, 1))  # n_x sums (y - y') (z + z') over the edges, and so on
    return np.stack(
        [
            ((ring[..., i] - nxt[..., i]) * (ring[..., j] + nxt[..., j])).sum(axis=1)
            for i, j in axes
        ],
        axis=1,
    )


def _quads(p: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """Split each quad along the diagonal 0-2 unless that puts a triangle outside it (the
    quad is concave at corner 1 or 3), then along 1-3."""
    normal = newell_normals(p)
    a, b, c, d = p[:, 0], p[:, 1], p[:, 2], p[:, 3]

    def facing(u: np.ndarray, v: np.ndarray, w: np.ndarray) -> NDArray[np.float64]:
        # numpy's stubs type einsum's result as Any; rows of float64 dot float64 are float64.
        return cast("NDArray[np.float64]", np.einsum("ij,ij->i", np.cross(v - u, w - u), normal))

    other = (facing(a, b, c) <= 0) | (facing(a, c, d) <= 0)
    other &= (facing(b, c, d) > 0) & (facing(b, d, a) > 0)
    first = np.where(other[:, None], ring[:, [1, 2, 3]], ring[:, [0, 1, 2]])
    second = np.where(other[:, None], ring[:, [1, 3, 0]], ring[:, [0, 2, 3]])
    return np.stack([first, second], axis=1).reshape(-1, 3)


def _ngons(p: np.ndarray, ring: np.ndarray, polys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Fan the convex polygons; earcut the others (fan where earcut gives up)."""
    k, n = ring.shape
    normal = newell_normals(p)
    turn = np.cross(np.roll(p, -1, axis=1) - p, np.roll(p, -2, axis=1) - np.roll(p, -1, axis=1))
    convex = np.all(np.einsum("knj,kj->kn", turn, normal) >= 0, axis=1)
    fan = np.stack([np.zeros(n - 2, int), np.arange(1, n - 1), np.arange(2, n)], axis=1)
    local = np.broadcast_to(fan, (k, n - 2, 3)).copy()
    for i in np.flatnonzero(~convex):
        cut = _earcut(p[i], normal[i])
        if cut is not None:
            local[i] = cut
    tri = np.take_along_axis(ring[:, None, :], local.reshape(k, -1)[:, None, :], axis=2)
    return tri.reshape(-1, 3), np.repeat(polys, n - 2)


def _earcut(p: np.ndarray, normal: np.ndarray) -> np.ndarray | None:
    """(n - 2, 3) local corner indices wound like the polygon, or None (degenerate,
    self-intersecting: earcut returns fewer triangles)."""
    import mapbox_earcut

    length = float(np.linalg.norm(normal))
    if length == 0.0:
        return None
    z = normal / length
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    flat = np.column_stack([p @ x, p @ y])  # counter-clockwise about the normal
    rings = np.array([len(p)], dtype=np.uint32)
    out = np.asarray(mapbox_earcut.triangulate_float64(flat, rings), dtype=np.int64)
    if len(out) != 3 * (len(p) - 2):
        return None
    tri = out.reshape(-1, 3)
    e1, e2 = flat[tri[:, 1]] - flat[tri[:, 0]], flat[tri[:, 2]] - flat[tri[:, 0]]
    wrong = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] < 0
    tri[wrong] = tri[wrong][:, [0, 2, 1]]
    return tri
