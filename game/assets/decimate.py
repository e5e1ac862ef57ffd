"""Low-detail stand-ins by quadric edge collapse (fast-simplification), topology kept.

Vertex clustering on a grid snaps thin features (a bunny's ear) into non-manifold fans that
show as holes; quadric decimation (Garland & Heckbert 1997) collapses one edge at a time and
keeps a closed surface closed. Boundaries of open meshes are kept in place, so their outline
does not shrink. Seams (vertices split for UVs or hard edges) are welded first, or the
decimator would tear the surface apart along them.
"""

from __future__ import annotations

import numpy as np

from game.assets.meshops import unique1d, weld_ids


def decimate(
    positions: np.ndarray, faces: np.ndarray, max_triangles: int
) -> tuple[np.ndarray, np.ndarray]:
    """(positions, faces) of at most about `max_triangles` triangles; the input, welded,
    when it is already that small. Output faces keep the input's winding."""
    import fast_simplification  # type: ignore[import-untyped]

    ids = weld_ids(positions)
    keep, compact = unique1d(ids, return_inverse=True)
    pos = positions[keep]
    tri = compact.reshape(-1)[faces]
    tri = tri[(tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])]
    if len(tri) <= max_triangles:
        return pos, tri
    out_pos, out_tri = fast_simplification.simplify(
        np.ascontiguousarray(pos, dtype=np.float64),
        np.ascontiguousarray(tri, dtype=np.int32),
        target_count=max_triangles,
        preserve_border=True,
    )
    out_tri = np.asarray(out_tri, dtype=np.int64)
    used, remap = unique1d(out_tri.reshape(-1), return_inverse=True)
    return np.asarray(out_pos, dtype=np.float64)[used], remap.reshape(-1, 3)
