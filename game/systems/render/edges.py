"""The edges a picture shows, for geometric antialiasing (GPAA, antialias.py).

A mesh's edge table is built once (`EdgeTable.of`): each edge between welded vertices with
the faces on either side. Per frame `EdgeBatch.visible` picks, for every instance of every
mesh, the edges whose two faces face opposite ways from the eye (silhouettes), the boundary
edges of open meshes, and creases (faces meeting at more than CREASE_DEGREES) with a face
toward the eye; smooth rounded surfaces shade continuously across their own edges and are
left alone. The facing test is done in model space (a point's side of a plane survives any
affine map), so scaled models need no normal matrix. All the frame's meshes are searched in
one go (every face and edge of every instance laid out in one array), as a search of one
mesh costs tens of microseconds of fixed numpy work whatever its size.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from game.assets.meshops import face_normals, weld_ids

#: Faces meeting at a larger angle than this show a shading edge.
CREASE_DEGREES = 30.0


@dataclass(frozen=True)
class EdgeTable:
    """Edges of one mesh: end points `a`, `b` (E, 3), the faces either side (`f1` = -1 on a
    boundary or where more than two faces meet), crease flags, and the faces' planes."""

    a: np.ndarray
    b: np.ndarray
    f0: np.ndarray
    f1: np.ndarray
    crease: np.ndarray
    normals: np.ndarray
    offsets: np.ndarray

    @classmethod
    def of(cls, positions: np.ndarray, indices: np.ndarray) -> EdgeTable:
        pos = np.asarray(positions, dtype=np.float64)
        faces = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
        normals, _ = face_normals(pos, faces)
        offsets = np.einsum("ij,ij->i", normals, pos[faces[:, 0]])
        welded = weld_ids(pos)[faces]
        ends = np.stack([welded, welded[:, [1, 2, 0]]], axis=-1).reshape(-1, 2)
        corner = np.stack([faces, faces[:, [1, 2, 0]]], axis=-1).reshape(-1, 2)
        face = np.repeat(np.arange(len(faces)), 3)
        keep = ends[:, 0] != ends[:, 1]
        ends, corner, face = ends[keep], corner[keep], face[keep]
        lo, hi = ends.min(axis=1), ends.max(axis=1)
        key = lo * np.int64(len(pos) + 1) + hi
        order = np.argsort(key, kind="stable")
        key, corner, face = key[order], corner[order], face[order]
        starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
        counts = np.diff(np.r_[starts, len(key)])
        f0 = face[starts]
        f1 = np.where(counts == 2, face[np.minimum(starts + 1, len(face) - 1)], -1)
        cos = np.einsum("ij,ij->i", normals[f0], normals[np.maximum(f1, 0)])
        crease = (f1 >= 0) & (cos < math.cos(math.radians(CREASE_DEGREES)))
        first = corner[starts]
        return cls(pos[first[:, 0]], pos[first[:, 1]], f0, f1, crease, normals, offsets)

    def __len__(self) -> int:
        return len(self.f0)


@dataclass(frozen=True)
class EdgeBatch:
    """Meshes' edge tables, each with a number of instances, laid out for one search of all
    of them (`visible`): a row for every (face, instance) and every (edge, instance), mesh
    after mesh, edge-major within a mesh (the order `visible` gives its edges in)."""

    tables: tuple[EdgeTable, ...]
    counts: tuple[int, ...]
    closed: tuple[bool, ...]
    #: Per (face, instance): the face's plane and the instance's index among all models.
    normals: np.ndarray
    offsets: np.ndarray
    face_instance: np.ndarray
    #: Per (edge, instance): its faces' rows above (the same row twice on a boundary), the
    #: instance, whether it shows whatever the facing (boundaries, open meshes' creases)
    #: and whether it shows when both faces face the eye (closed meshes' creases).
    f0: np.ndarray
    f1: np.ndarray
    edge_instance: np.ndarray
    always: np.ndarray
    front_crease: np.ndarray
    a: np.ndarray
    b: np.ndarray

    @classmethod
    def of(
        cls, tables: Sequence[EdgeTable], counts: Sequence[int], closed: Sequence[bool]
    ) -> EdgeBatch:
        # One tuple of the fields below `closed` per table, in their order.
        parts: list[tuple[np.ndarray, ...]] = []
        rows = first = 0
        for table, n, shut in zip(tables, counts, closed, strict=True):
            faces = len(table.normals)
            inst = first + np.arange(n)
            boundary = table.f1 < 0
            other = np.where(boundary, table.f0, table.f1)
            parts.append(
                (
                    np.repeat(table.normals, n, axis=0),
                    np.repeat(table.offsets, n),
                    np.tile(inst, faces),
                    rows + (table.f0[:, None] * n + np.arange(n)).ravel(),
                    rows + (other[:, None] * n + np.arange(n)).ravel(),
                    np.tile(inst, len(table)),
                    np.repeat(boundary | (table.crease & (not shut)), n),
                    np.repeat(table.crease & shut & ~boundary, n),
                    np.repeat(table.a, n, axis=0),
                    np.repeat(table.b, n, axis=0),
                )
            )
            rows += faces * n
            first += n
        if not parts:  # no tables: empty columns, the vectors (0, 3)
            parts = [tuple(np.zeros((0, 3) if k in (0, 8, 9) else 0) for k in range(10))]
        dtypes = ("f8", "f8", "i8", "i8", "i8", "i8", "?", "?", "f8", "f8")
        columns = zip(*parts, strict=True)
        arrays = (np.concatenate(c).astype(d) for c, d in zip(columns, dtypes, strict=True))
        return cls(tuple(tables), tuple(counts), tuple(closed), *arrays)

    def fits(
        self, tables: Sequence[EdgeTable], counts: Sequence[int], closed: Sequence[bool]
    ) -> bool:
        """Whether this batch is the one `of` would lay out for these arguments."""
        return (
            len(tables) == len(self.tables)
            and all(t is u for t, u in zip(tables, self.tables, strict=True))
            and tuple(counts) == self.counts
            and tuple(closed) == self.closed
        )

    def visible(self, models: np.ndarray, eye: np.ndarray) -> np.ndarray:
        """World-space end points (K, 2, 3) of the edges that can show seen from `eye`
        (silhouettes, boundaries, creases), for each mesh's instances' `models` (M, 4, 4:
        the meshes' instances in the batch's order)."""
        if not len(self.f0):
            return np.zeros((0, 2, 3))
        m = np.asarray(models, dtype=np.float64)
        eye_h = np.append(np.asarray(eye, dtype=np.float64), 1.0)
        eyes = np.linalg.solve(m, np.broadcast_to(eye_h, (len(m), 4))[..., None])[..., :3, 0]
        e = eyes[self.face_instance]
        n = self.normals
        facing = n[:, 0] * e[:, 0] + n[:, 1] * e[:, 1] + n[:, 2] * e[:, 2] > self.offsets
        s0, s1 = facing[self.f0], facing[self.f1]
        k = np.flatnonzero((s0 != s1) | self.always | (self.front_crease & s0 & s1))
        inst = self.edge_instance[k]
        rot, move = m[inst, :3, :3], m[inst, :3, 3]
        ends = [np.einsum("nij,nj->ni", rot, end[k]) + move for end in (self.a, self.b)]
        return np.stack(ends, axis=1)
