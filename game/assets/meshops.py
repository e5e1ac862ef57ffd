"""Pure numpy operations on indexed triangle meshes: welding, normals, UVs, closedness.

Everything here works on plain arrays so the loader, the procedural generator and the
decimator share one implementation and none of them needs scipy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, overload

import numpy as np
from numpy.typing import NDArray

#: Positions closer than this fraction of the bounding-box diagonal count as one point.
WELD_TOLERANCE = 1e-5


#: What `unique1d` returns beside the values: indices, inverse or counts (platform ints).
_Ints = NDArray[np.intp]


@overload
def unique1d(a: np.ndarray) -> np.ndarray: ...
@overload
def unique1d(
    a: np.ndarray, *, return_index: Literal[True], return_inverse: Literal[True]
) -> tuple[np.ndarray, _Ints, _Ints]: ...
@overload
def unique1d(
    a: np.ndarray, *, return_index: Literal[True], return_counts: Literal[True]
) -> tuple[np.ndarray, _Ints, _Ints]: ...
@overload
def unique1d(a: np.ndarray, *, return_inverse: Literal[True]) -> tuple[np.ndarray, _Ints]: ...
def unique1d(
    a: np.ndarray,
    return_index: bool = False,
    return_inverse: bool = False,
    return_counts: bool = False,
) -> np.ndarray | tuple[np.ndarray, ...]:
    """`np.unique` of a 1-D array by sorting, same results (first-occurrence indices).

    numpy 2.3+ answers a plain `np.unique` with a hash table that is ~30x slower than a sort
    on millions of integers (1.5 s against 0.05 s for 3M here), and its sort path for
    index/inverse is slower than one stable argsort.
    """
    a = np.asarray(a).reshape(-1)
    extra = return_index or return_inverse or return_counts
    if extra and a.dtype.kind in "iu" and len(a) >= 1024:
        lo, hi = int(a.min()), int(a.max())
        if hi - lo < 4 * len(a):  # dense keys (vertex ids, labels): count, do not sort
            return _unique_dense(a, lo, hi - lo + 1, return_index, return_inverse, return_counts)
    order = np.argsort(a, kind="stable") if extra else None
    s = a[order] if order is not None else np.sort(a)
    flag = np.empty(len(s), dtype=bool)
    flag[:1] = True
    np.not_equal(s[1:], s[:-1], out=flag[1:])
    out = s[flag]
    if order is None:
        return out
    result = [out]
    if return_index:
        result.append(order[flag])
    if return_inverse:
        inverse = np.empty(len(a), dtype=np.int64)
        inverse[order] = np.cumsum(flag) - 1
        result.append(inverse)
    if return_counts:
        result.append(np.diff(np.append(np.flatnonzero(flag), len(s))))
    return tuple(result)


def _unique_dense(
    a: np.ndarray, lo: int, span: int, want_index: bool, want_inverse: bool, want_counts: bool
) -> tuple[np.ndarray, ...]:
    """`unique1d` for integers in a range not much wider than their count: O(n), no sort."""
    rel = (a - lo).astype(np.intp)
    counts = np.bincount(rel, minlength=span)
    present = counts > 0
    result: list[np.ndarray] = [(np.flatnonzero(present) + lo).astype(a.dtype)]
    if want_index:
        first = np.full(span, len(a), dtype=np.intp)
        np.minimum.at(first, rel, np.arange(len(a), dtype=np.intp))
        result.append(first[present])
    if want_inverse:
        result.append((np.cumsum(present) - 1)[rel])
    if want_counts:
        result.append(counts[present])
    return tuple(result)


def group_rows(cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(first, group) over equal rows of an (n, k) integer array: the first row of each
    group, ascending, and each row's group, numbered in that order (the rows' own order,
    no sort)."""
    _, first, inverse = unique_rows(cols)
    lead = np.zeros(len(cols), dtype=bool)
    lead[first] = True
    return np.flatnonzero(lead), (np.cumsum(lead) - 1)[first][inverse]


def weld_ids(positions: np.ndarray) -> np.ndarray:
    """Map each vertex to the id of the first vertex at (almost) the same position.

    Files split vertices at UV seams and hard edges; topology questions (closed? which faces
    meet at a corner?) must ignore those splits.
    """
    if len(positions) == 0:
        return np.zeros(0, dtype=np.int64)
    lo = positions.min(axis=0)
    diag = float(np.linalg.norm(positions.max(axis=0) - lo)) or 1.0
    first, group = group_rows(np.round((positions - lo) / (diag * WELD_TOLERANCE)).astype(np.int64))
    ids: np.ndarray = first[group]  # numpy types fancy indexing as Any
    return ids


def pack_rows(cols: np.ndarray) -> np.ndarray:
    """One int64 per row of an (n, k) integer array, equal exactly where rows are equal.

    1-D `np.unique` is many times faster than `np.unique(axis=0)`; mixed-radix packing makes
    row questions 1-D, hashing the rows where their product would overflow.
    """
    return unique_rows(cols)[0]


def unique_rows(cols: np.ndarray) -> tuple[np.ndarray, _Ints, _Ints]:
    """(key, first, inverse): `pack_rows`'s key and `unique1d`'s first and inverse of it.
    A hashed key needs that sort anyway (to check for collisions), so it is done once."""
    lo, hi = cols.min(axis=0), cols.max(axis=0)
    cols = cols - lo  # may wrap for huge values: the hash path handles them
    # The product of the spans in floating point (no overflow) says whether they pack; the
    # spans themselves are then taken in int64 (exact: a float rounds a span past 2**53).
    if float(np.prod(hi.astype(np.float64) - lo + 1)) < 2.0**62:
        key = np.ravel_multi_index(tuple(cols.T), tuple(hi - lo + 1)).astype(np.int64)
    else:
        # Too wide to pack: hash the rows, then check that rows sharing a hash are truly
        # equal, falling back to each row's rank in lexicographic order if any collide.
        key = _row_hash(cols)
        _, first, inverse = unique1d(key, return_index=True, return_inverse=True)
        if np.array_equal(cols[first[inverse]], cols):
            return key, first, inverse
        key = np.unique(cols, axis=0, return_inverse=True)[1].reshape(-1).astype(np.int64)
    _, first, inverse = unique1d(key, return_index=True, return_inverse=True)
    return key, first, inverse


def _row_hash(cols: np.ndarray) -> np.ndarray:
    """A 64-bit hash per row: each column mixed with splitmix64's finaliser (so values that
    differ only in their high bits, like float bit patterns, spread over all 64), then
    combined FNV-style. Wrapping arithmetic is intended."""
    h = np.full(len(cols), 0xCBF29CE484222325, dtype=np.uint64)
    with np.errstate(over="ignore"):
        for j in range(cols.shape[1]):
            x = cols[:, j].astype(np.int64).view(np.uint64)
            x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
            x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
            h = (h ^ (x ^ (x >> np.uint64(31)))) * np.uint64(0x100000001B3)
    return h.view(np.int64)


def face_normals(positions: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit face normals (counter-clockwise winding faces outward) and face areas."""
    tri = positions[faces]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(cross, axis=1)
    return cross / np.where(length > 0, length, 1.0)[:, None], 0.5 * length


def corner_angles(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """The interior angle at each corner of each triangle, (M, 3) radians."""
    p0, p1, p2 = positions[faces[:, 0]], positions[faces[:, 1]], positions[faces[:, 2]]
    # Edge k runs from corner k to corner k + 1; corner k lies between edge k and the
    # reversed edge k - 1. Each edge's length is computed once.
    edges = (p1 - p0, p2 - p1, p0 - p2)
    length = [np.sqrt(np.einsum("ij,ij->i", e, e)) for e in edges]
    angles = np.empty(faces.shape, dtype=np.float64)
    for k in range(3):
        cos = -np.einsum("ij,ij->i", edges[k], edges[k - 1])
        cos /= np.maximum(length[k] * length[k - 1], 1e-300)
        angles[:, k] = np.arccos(np.clip(cos, -1.0, 1.0))
    return angles


def smooth_normals(
    positions: np.ndarray,
    faces: np.ndarray,
    crease_degrees: float | None = None,
    welded: np.ndarray | None = None,
    fn: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Angle-weighted vertex normals, blended across vertices at the same position.

    Weighting each face by its corner angle (Thürmer & Wüthrich 1998) keeps a normal
    independent of how a flat region is triangulated. With `crease_degrees`, faces meeting at
    a corner at a sharper angle than that do not blend, so a cube stays a cube; such corners
    get one vertex per distinct normal. Returns (positions, normals, faces, source), where
    source[i] is the input vertex that output vertex i copies. `welded` (`weld_ids`) and
    `fn` (unit face normals) may be passed when the caller has them already.
    """
    if fn is None:
        fn, _ = face_normals(positions, faces)
    if welded is None:
        welded = weld_ids(positions)
    corners = faces.reshape(-1)
    corner_group = welded[corners]
    corner_fn = np.repeat(fn, 3, axis=0)  # each corner's face normal
    contribution = corner_fn * corner_angles(positions, faces).reshape(-1)[:, None]
    group_sum = _sum_rows(corner_group, contribution, len(positions))
    if crease_degrees is not None:
        # A corner whose faces all lie within half the crease angle of one direction needs
        # no pairwise test (any two of them are within the crease angle): sum the group.
        centre = _unit_or(group_sum, np.tile([0.0, 1.0, 0.0], (len(positions), 1)))
        half = np.cos(np.radians(crease_degrees / 2))
        near = np.einsum("ij,ij->i", corner_fn, centre[corner_group]) >= half
        sharp_group = np.bincount(corner_group[~near], minlength=len(positions)) > 0
        sharp = np.flatnonzero(sharp_group[corner_group])
    if crease_degrees is None or not len(sharp):  # one normal per vertex, no corner copies
        summed = group_sum[welded]
        length = np.linalg.norm(summed, axis=1)
        if np.all(length > 1e-12):
            normals = summed / length[:, None]
        else:  # unused vertices, or faces that cancel: their own face's normal, or +y
            fallback = np.tile(np.array([0.0, 1.0, 0.0]), (len(positions), 1))
            fallback[corners] = corner_fn
            normals = _unit_or(summed, fallback)
        return positions, normals, faces, np.arange(len(positions))
    summed = group_sum[corner_group]
    pairs = _group_pairs(corner_group[sharp], max_pairs=50_000_000)
    if pairs is None:
        return smooth_normals(positions, faces, None, welded, fn)
    a, b = sharp[pairs[0]], sharp[pairs[1]]
    agree = np.einsum("ij,ij->i", fn[a // 3], fn[b // 3]) >= np.cos(np.radians(crease_degrees))
    summed[sharp] = _sum_rows(a[agree], contribution[b[agree]], len(corner_group))[sharp]
    normals = _unit_or(summed, corner_fn)
    return positions[corners], normals, np.arange(len(corners)).reshape(-1, 3), corners


def _group_pairs(group: np.ndarray, max_pairs: int) -> tuple[np.ndarray, np.ndarray] | None:
    """All (i, j) index pairs with group[i] == group[j] (i == j included), or None if huge."""
    order = np.argsort(group, kind="stable")
    _, starts, sizes = unique1d(group[order], return_index=True, return_counts=True)
    if int((sizes.astype(np.int64) ** 2).sum()) > max_pairs:
        return None
    size_of = np.repeat(sizes, sizes)
    start_of = np.repeat(starts, sizes)
    a_sorted = np.repeat(np.arange(len(order)), size_of)
    block_start = np.repeat(np.cumsum(size_of) - size_of, size_of)
    b_sorted = np.repeat(start_of, size_of) + (np.arange(len(a_sorted)) - block_start)
    return order[a_sorted], order[b_sorted]


def _sum_rows(index: np.ndarray, rows: np.ndarray, count: int) -> np.ndarray:
    """out[i] = sum of rows[index == i] (np.add.at, but bincount is ~10x faster)."""
    return np.column_stack(
        [np.bincount(index, weights=rows[:, k], minlength=count) for k in range(rows.shape[1])]
    )


def _unit_or(vectors: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(vectors, axis=1)
    good = length > 1e-12
    out = fallback.astype(np.float64)
    out[good] = vectors[good] / length[good, None]
    return out


def dedupe_vertices(
    positions: np.ndarray, normals: np.ndarray, uvs: np.ndarray, faces: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Merge vertices whose position, normal and UV are all identical; drop unused ones.
    Vertices keep the input's order (the first of each merged group stands for it).

    Values are compared to 1e-7; positions to 1e-5 of the mesh's extent where that is finer
    (under 1 cm in metres: `weld_ids`' tolerance; a part a micrometre across would otherwise
    merge into one point), and coarser where 1e-7 steps of a coordinate overflow an int64."""
    used = unique1d(faces)
    pos = positions[used]
    span, reach = float(np.ptp(pos, axis=0).max()), float(np.abs(pos).max())
    per_unit = max(1e7, 1.0 / (WELD_TOLERANCE * span)) if span > 0 else 1e7
    per_unit = min(per_unit, 2.0**60 / reach) if reach > 0 else per_unit
    rows = np.hstack([pos * per_unit, normals[used] * 1e7, uvs[used] * 1e7])
    first, group = group_rows(np.round(rows).astype(np.int64))
    remap = np.full(len(positions), -1, dtype=np.int64)
    remap[used] = group
    kept = used[first]
    return positions[kept], normals[kept], uvs[kept], remap[faces]


def box_uvs(
    positions: np.ndarray,
    normals: np.ndarray,
    faces: np.ndarray,
    extents: np.ndarray | None = None,
    fn: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Box (cube) projection: each face is projected along the axis its normal is closest to.

    +-y faces map (x, z), +-z faces map (x, y), +-x faces map (z, y), so a texture's u runs
    along x wherever it can (wood grain along a board's length). Coordinates are divided by
    the largest extent (or per axis by `extents` when given), so texels stay square. Vertices
    whose faces pick different axes are split (seams); normals are copied, shading stays
    smooth. Returns (positions, normals, uvs, faces). `fn`: the unit face normals, when the
    caller has them.
    """
    lo = positions.min(axis=0)
    scale = (
        np.full(3, float(np.ptp(positions, axis=0).max()) or 1.0)
        if extents is None
        else np.where(extents > 0, extents, 1.0)
    )
    if fn is None:
        fn, _ = face_normals(positions, faces)
    axis = np.argmax(np.abs(fn), axis=1)
    # One vertex per (vertex, axis) pair the corners use.
    key, inverse = unique1d(faces.reshape(-1) * 3 + np.repeat(axis, 3), return_inverse=True)
    vert, ax = np.divmod(key, 3)
    uv_axes = np.array([[2, 1], [0, 2], [0, 1]])[ax]
    uvs = np.take_along_axis((positions[vert] - lo) / scale, uv_axes, axis=1)
    return positions[vert], normals[vert], uvs, inverse.reshape(-1, 3)


def is_closed(positions: np.ndarray, faces: np.ndarray) -> bool:
    """True when, ignoring seams, every edge is shared by exactly two consistently wound faces."""
    if len(faces) == 0:
        return False
    topo = topology(weld_ids(positions)[faces])
    return not topo.rim.any() and bool(topo.agree.all())


@dataclass
class Topology:
    """Edge structure of a triangle soup, seams ignored (vertices welded by position)."""

    #: Face pairs sharing an edge that exactly two faces share (manifold edges).
    pairs: np.ndarray  # (E, 2) face indices
    #: Whether each pair runs the shared edge in opposite directions (consistent winding).
    agree: np.ndarray  # (E,) bool
    #: Faces on a boundary, non-manifold or collapsed edge: their part cannot be closed.
    rim: np.ndarray  # (M,) bool
    boundary_edges: int
    nonmanifold_edges: int


def topology(welded_faces: np.ndarray) -> Topology:
    """Edges of (M, 3) faces given in welded vertex ids."""
    m = len(welded_faces)
    frm = welded_faces.reshape(-1)
    to = welded_faces[:, [1, 2, 0]].reshape(-1)
    face = np.repeat(np.arange(m), 3)
    collapsed = frm == to
    n = np.int64(max(int(welded_faces.max(initial=0)) + 1, 1))
    key = np.minimum(frm, to) * n + np.maximum(frm, to)
    key[collapsed] = -1 - np.arange(int(collapsed.sum()))  # each its own (boundary) edge
    order = np.argsort(key, kind="stable")
    _, start, count = unique1d(key[order], return_index=True, return_counts=True)
    two = start[count == 2]
    e1, e2 = order[two], order[two + 1]
    rim = np.zeros(m, dtype=bool)
    odd = np.repeat(count != 2, count)
    rim[face[order[odd]]] = True
    rim[face[collapsed]] = True
    return Topology(
        pairs=np.column_stack([face[e1], face[e2]]),
        agree=frm[e1] != frm[e2],
        rim=rim,
        boundary_edges=int((count == 1).sum()),
        nonmanifold_edges=int((count > 2).sum()),
    )
