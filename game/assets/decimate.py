"""Low-detail stand-ins by quadric edge collapse (fast-simplification), topology kept.

Vertex clustering on a grid snaps thin features (a bunny's ear) into non-manifold fans that
show as holes; quadric decimation (Garland & Heckbert 1997) collapses one edge at a time and
keeps a closed surface closed; where a very thin part still folds, a gentler pass is tried.
Boundaries of open meshes are kept in place, so their outline does not shrink, unless the
border alone has more edges than the budget (a big open grid): then it is simplified too.
Seams (vertices split for UVs or hard edges) are welded first, or the decimator would tear
the surface apart along them.
"""

from __future__ import annotations

import numpy as np

from game.assets.meshops import topology, unique1d, weld_ids

#: fast-simplification's aggressiveness, tried in turn until the result adds no
#: non-manifold or boundary edges (a sheet thinner than the collapsed edges can fold at 7).
AGGRESSION = (7.0, 5.0, 3.0)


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
    before = _defects(tri)
    best: tuple[tuple[bool, bool, tuple[int, int]], np.ndarray, np.ndarray] | None = None
    # A border with more edges than the budget cannot be kept: do not try.
    for keep_border in (True, False) if before[1] < max_triangles // 2 else (False,):
        for aggression in AGGRESSION:
            out_pos, out_tri = fast_simplification.simplify(
                np.ascontiguousarray(pos, dtype=np.float64),
                np.ascontiguousarray(tri, dtype=np.int32),
                target_count=max_triangles,
                agg=aggression,
                preserve_border=keep_border,
            )
            out_tri = np.asarray(out_tri, dtype=np.int64)
            over = len(out_tri) > max_triangles
            defects = _defects(out_tri)
            worse = defects[0] > before[0] or defects[1] > before[1]
            score = (over, worse, defects)
            if best is None or score < best[0]:
                best = (score, out_pos, out_tri)
            # Over: a gentler pass removes less, only freeing the border can help. Neither
            # over nor worse: this is the best score so far, and good enough.
            if over or not worse:
                break
        if not (over or worse):
            break
    assert best is not None
    _, out_pos, out_tri = best
    used, remap = unique1d(out_tri.reshape(-1), return_inverse=True)
    return np.asarray(out_pos, dtype=np.float64)[used], remap.reshape(-1, 3)


def _defects(faces: np.ndarray) -> tuple[int, int]:
    """(non-manifold edges, boundary edges): what a stand-in must not add."""
    topo = topology(faces)
    return topo.nonmanifold_edges, topo.boundary_edges
