"""Independent checks on loaded meshes for the asset tests (plain numpy, not the loader's code)."""

from __future__ import annotations

import numpy as np

from game import ROOT
from game.assets.mesh import MeshData

#: Files shaped like the ones users bring, written by tools/make_test_meshes.py.
CORPUS = ROOT / "tests" / "data" / "meshes"


def welded(m: MeshData, decimals: int = 5) -> np.ndarray:
    """Triangles as ids of distinct positions (rounded), so UV/normal seams do not count."""
    key = np.round(m.positions.astype(np.float64), decimals)
    _, ids = np.unique(key, axis=0, return_inverse=True)
    return ids.reshape(-1)[m.indices.astype(np.int64)]


def edge_counts(m: MeshData) -> tuple[int, int]:
    """(boundary edges: used by one triangle, non-manifold edges: used by three or more)."""
    tri = welded(m)
    edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return int((counts == 1).sum()), int((counts > 2).sum())


def boundary_loops(m: MeshData) -> int:
    """How many closed loops the boundary edges form (holes and open rims)."""
    tri = welded(m)
    directed = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    und = np.sort(directed, axis=1)
    _, inverse, counts = np.unique(und, axis=0, return_inverse=True, return_counts=True)
    rim = directed[counts[inverse.reshape(-1)] == 1]
    parent = {int(v): int(v) for v in rim.reshape(-1)}

    def root(v: int) -> int:
        while parent[v] != v:
            parent[v] = parent[parent[v]]
            v = parent[v]
        return v

    for a, b in rim:
        parent[root(int(a))] = root(int(b))
    return len({root(v) for v in parent})


def signed_volume(m: MeshData) -> float:
    return volume_of(m.positions, m.indices.astype(np.int64))


def volume_of(positions: np.ndarray, faces: np.ndarray) -> float:
    """Volume enclosed by a closed mesh; positive when faces wind counter-clockwise outward."""
    tri = positions.astype(np.float64)[faces]
    return float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6)


def face_normals(m: MeshData) -> np.ndarray:
    tri = m.positions.astype(np.float64)[m.indices.astype(np.int64)]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def normals_agree(m: MeshData) -> np.ndarray:
    """Per triangle: does the mean of its vertex normals point the way its winding does?"""
    vn = m.normals.astype(np.float64)[m.indices.astype(np.int64)].sum(axis=1)
    return np.einsum("ij,ij->i", face_normals(m), vn) > 0


def covers(m: MeshData, point: tuple[float, float], axes: tuple[int, int] = (0, 1)) -> bool:
    """Whether any triangle, projected onto `axes`, contains `point` (strictly inside)."""
    tri = m.positions.astype(np.float64)[m.indices.astype(np.int64)][:, :, list(axes)]
    p = np.asarray(point, dtype=np.float64)

    def side(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return (b[:, 0] - a[:, 0]) * (p[1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (p[0] - a[:, 0])

    s = np.stack(
        [side(tri[:, 0], tri[:, 1]), side(tri[:, 1], tri[:, 2]), side(tri[:, 2], tri[:, 0])]
    )
    return bool(np.any(np.all(s > 1e-9, axis=0) | np.all(s < -1e-9, axis=0)))


def area(m: MeshData) -> float:
    tri = m.positions.astype(np.float64)[m.indices.astype(np.int64)]
    return float(
        np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1).sum() / 2
    )
