"""Vertex-clustering decimation (Rossignac & Borrel 1993) in numpy: a coarse stand-in mesh.

Quadric decimation needs compiled extras; for shadow casters a uniform-grid clustering is
enough: every vertex snaps to the mean of its grid cell, collapsed triangles vanish.
"""

from __future__ import annotations

import numpy as np

from game.assets.meshops import pack_rows


def cluster_decimate(
    positions: np.ndarray, faces: np.ndarray, max_triangles: int
) -> tuple[np.ndarray, np.ndarray]:
    """Cluster vertices on ever coarser grids until at most `max_triangles` remain.

    Returns (positions, faces); the input is returned as is when already small enough.
    """
    if len(faces) <= max_triangles:
        return positions, faces
    lo = positions.min(axis=0)
    span = np.maximum(positions.max(axis=0) - lo, 1e-12)
    cells = 256
    best = (positions, faces)
    while cells >= 2:
        pos, tri = _cluster(positions, faces, lo, span, cells)
        if len(tri) >= 4:
            best = (pos, tri)
        if len(tri) <= max_triangles:
            return best
        cells = int(cells * 0.8)
    return best


def _cluster(
    positions: np.ndarray, faces: np.ndarray, lo: np.ndarray, span: np.ndarray, cells: int
) -> tuple[np.ndarray, np.ndarray]:
    """One clustering pass with `cells` cells along the longest axis (square cells)."""
    cell = span.max() / cells
    key = np.floor((positions - lo) / cell).astype(np.int64)
    _, cluster = np.unique(pack_rows(key), return_inverse=True)
    cluster = cluster.reshape(-1)
    count = int(cluster.max()) + 1
    sums = np.column_stack(
        [np.bincount(cluster, weights=positions[:, k], minlength=count) for k in range(3)]
    )
    centres = sums / np.bincount(cluster, minlength=count)[:, None]
    tri = cluster[faces]
    keep = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
    tri = tri[keep]
    # Two triangles over the same three clusters with the same winding are duplicates.
    if len(tri):
        idx = np.arange(3)[None, :] + np.argmin(tri, axis=1)[:, None]
        rolled = np.take_along_axis(tri, idx % 3, axis=1)
        _, first = np.unique(pack_rows(rolled), return_index=True)
        tri = tri[np.sort(first)]
    used, remap = np.unique(tri.reshape(-1), return_inverse=True)
    return centres[used], remap.reshape(-1, 3)
