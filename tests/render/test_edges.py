"""GPAA's edge search (`EdgeBatch.visible`) against a search written the other way round:
each instance's faces transformed to world space, each edge of each instance tested in a
plain loop, meshes one after another. Closed meshes with creases, a smooth rounded one and an
open one with boundaries, several instances each, seen from eyes all around."""

from __future__ import annotations

import numpy as np
import pytest

from game.assets.meshgen import box, rounded_box
from game.systems.render.edges import EdgeBatch, EdgeTable


def open_tent() -> tuple[np.ndarray, np.ndarray]:
    """Two sloped quads meeting at a ridge, no floor: boundary edges all round, a crease."""
    pos = np.array(
        [[-1, 0, -1], [1, 0, -1], [1, 0, 1], [-1, 0, 1], [0, 1, -1], [0, 1, 1]], dtype=float
    )
    faces = np.array([[0, 4, 5], [0, 5, 3], [1, 2, 5], [1, 5, 4]])
    return pos, faces


def meshes() -> list[tuple[np.ndarray, np.ndarray, bool]]:
    board = rounded_box((1.2, 0.05, 0.3), 0.04, 0.01)
    cube = box((0.3, 0.3, 0.3))
    return [
        (board.positions, board.faces, True),
        (cube.positions, cube.faces, True),
        (*open_tent(), False),
    ]


def model(rng: np.random.Generator) -> np.ndarray:
    """A rotation, a positive scale per axis and a move."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    m = np.eye(4)
    m[:3, :3] = q @ np.diag(rng.uniform(0.5, 2.0, 3))
    m[:3, 3] = rng.uniform(-1, 1, 3)
    return m


def reference(groups, eye: np.ndarray) -> np.ndarray:
    """Edges shown, in world space, by a per-edge loop over world-space faces."""
    out = []
    for positions, faces, closed, table, models in groups:
        for e in range(len(table)):
            for m in models:
                world = positions @ m[:3, :3].T + m[:3, 3]

                def faces_eye(f: int, world: np.ndarray = world, faces=faces) -> bool:
                    v0, v1, v2 = world[faces[f]]
                    return float(np.cross(v1 - v0, v2 - v0) @ (eye - v0)) > 0.0

                boundary = table.f1[e] < 0
                s0 = faces_eye(table.f0[e])
                s1 = s0 if boundary else faces_eye(table.f1[e])
                crease = bool(table.crease[e])
                if s0 != s1 or boundary or (crease and (s0 and s1 if closed else True)):
                    ends = np.stack([table.a[e], table.b[e]]) @ m[:3, :3].T + m[:3, 3]
                    out.append(ends)
    return np.array(out).reshape(-1, 2, 3)


@pytest.mark.parametrize("seed", range(6))
def test_batch_finds_the_edges_a_per_edge_search_finds(seed):
    rng = np.random.default_rng(seed)
    groups = []
    for (positions, faces, closed), n in zip(meshes(), (3, 2, 2), strict=True):
        table = EdgeTable.of(positions, faces)
        groups.append((positions, faces, closed, table, [model(rng) for _ in range(n)]))
    batch = EdgeBatch.of(
        [g[3] for g in groups], [len(g[4]) for g in groups], [g[2] for g in groups]
    )
    models = np.array([m for g in groups for m in g[4]])
    for _ in range(8):
        eye = rng.normal(size=3) * 6.0
        want = reference(groups, eye)
        got = batch.visible(models, eye)
        assert got.shape == want.shape
        np.testing.assert_allclose(got, want, atol=1e-9)
    # Silhouettes of closed meshes are found, and the open tent's boundary always.
    assert len(want) > 0


def test_batch_is_kept_only_for_the_same_tables_and_counts():
    positions, faces, _ = meshes()[1]
    table = EdgeTable.of(positions, faces)
    batch = EdgeBatch.of([table], [2], [True])
    assert batch.fits([table], [2], [True])
    assert not batch.fits([table], [3], [True])
    assert not batch.fits([EdgeTable.of(positions, faces)], [2], [True])  # another table
    assert not batch.fits([table], [2], [False])
    empty = EdgeBatch.of([], [], [])
    assert empty.visible(np.zeros((0, 4, 4)), np.zeros(3)).shape == (0, 2, 3)
