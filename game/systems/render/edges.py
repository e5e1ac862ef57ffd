"""The edges a picture shows, for geometric antialiasing (GPAA, antialias.py).

A mesh's edge table is built once (`EdgeTable.of`): each edge between welded vertices with
the faces on either side. Per frame `visible_edges` picks, for every instance of a mesh,
the edges whose two faces face opposite ways from the eye (silhouettes), the boundary edges
of open meshes, and creases (faces meeting at more than CREASE_DEGREES) with a face toward
the eye; smooth rounded surfaces shade continuously across their own edges and are left
alone. The facing test is done in model space (a point's side of a plane survives any
affine map), so scaled models need no normal matrix.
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
        both = f1 >= 0
        cos = np.einsum("ij,ij->i", normals[f0], normals[np.maximum(f1, 0)])
        crease = both & (cos < math.cos(math.radians(CREASE_DEGREES)))
        first = corner[starts]
        return cls(pos[first[:, 0]], pos[first[:, 1]], f0, f1, crease, normals, offsets)

    def __len__(self) -> int:
        return len(self.f0)


def visible_edges(
    table: EdgeTable, models: Sequence[np.ndarray], eye: np.ndarray, closed: bool
) -> np.ndarray:
    """World-space end points (K, 2, 3) of the edges that can show for each model matrix
    (instances of the mesh) seen from `eye`: silhouettes, boundaries, creases."""
    if not len(table) or not models:
        return np.zeros((0, 2, 3))
    m = np.asarray(models, dtype=np.float64)  # (N, 4, 4)
    eye_h = np.append(np.asarray(eye, dtype=np.float64), 1.0)
    eyes = np.linalg.solve(m, np.broadcast_to(eye_h, (len(m), 4))[..., None])[..., :3, 0]
    facing = table.normals @ eyes.T > table.offsets[:, None]  # (F, N)
    s0 = facing[table.f0]
    boundary = table.f1 < 0
    s1 = np.where(boundary[:, None], s0, facing[np.maximum(table.f1, 0)])
    crease = table.crease[:, None]
    shown = (s0 != s1) | boundary[:, None]
    shown |= crease & ((s0 & s1) if closed else True)
    edge, inst = np.nonzero(shown)
    rot, move = m[inst, :3, :3], m[inst, :3, 3]
    a = np.einsum("nij,nj->ni", rot, table.a[edge]) + move
    b = np.einsum("nij,nj->ni", rot, table.b[edge]) + move
    return np.stack([a, b], axis=1)
