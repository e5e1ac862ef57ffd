"""Low-detail stand-ins keep the silhouette: closed stays closed, open rims stay where they are."""

from __future__ import annotations

import numpy as np
import pytest
from meshcheck import CORPUS, boundary_loops, edge_counts, signed_volume

from game.assets.mesh import CASTER_MAX_TRIANGLES, caster_mesh, load_mesh


def test_a_closed_blob_with_thin_ears_stays_watertight() -> None:
    """Grid clustering welds an ear's two sides into fans that show as holes at normal
    viewing sizes; edge collapse keeps every edge shared by exactly two triangles."""
    full = load_mesh(CORPUS / "eared_blob.ply", (1.0, 1.0, 1.0))
    low = caster_mesh(CORPUS / "eared_blob.ply", (1.0, 1.0, 1.0))
    assert full.triangle_count == 7680 and full.closed
    assert low.triangle_count <= CASTER_MAX_TRIANGLES < full.triangle_count
    assert edge_counts(low) == (0, 0), "no boundary (holes) and no non-manifold edges"
    assert low.closed and signed_volume(low) > 0
    # The shape survives: volume within 3 %, and the ears' tips are still there.
    assert signed_volume(low) == pytest.approx(signed_volume(full), rel=0.03)
    ear = full.positions[np.argmax(full.positions[:, 1])]
    assert np.linalg.norm(low.positions - ear, axis=1).min() < 0.03


def test_an_open_mesh_keeps_its_rims() -> None:
    full = load_mesh(CORPUS / "monkey.obj", (1.0, 1.0, 1.0))
    low = caster_mesh(CORPUS / "monkey.obj", (1.0, 1.0, 1.0))
    assert low.triangle_count <= CASTER_MAX_TRIANGLES < full.triangle_count
    assert boundary_loops(full) == boundary_loops(low) == 2, "crown and neck openings"
    assert edge_counts(low)[1] == 0
    # Rim vertices are not moved: the caster's outline is the full mesh's.
    rim_full = _rim_points(full)
    rim_low = _rim_points(low)
    d = np.linalg.norm(rim_low[:, None, :] - rim_full[None, :, :], axis=2).min(axis=1)
    assert d.max() < 1e-5


def _rim_points(m) -> np.ndarray:
    from meshcheck import welded

    tri = welded(m)
    edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    uniq, counts = np.unique(edges, axis=0, return_counts=True)
    ids = np.unique(uniq[counts == 1])
    key = np.round(m.positions.astype(np.float64), 5)
    _, first = np.unique(key, axis=0, return_index=True)
    _, inverse = np.unique(key, axis=0, return_inverse=True)
    lookup = {int(inverse.reshape(-1)[i]): i for i in first}
    return m.positions[[lookup[int(i)] for i in ids]].astype(np.float64)


def test_small_meshes_are_their_own_caster() -> None:
    full = load_mesh(CORPUS / "tower.stl")
    low = caster_mesh(CORPUS / "tower.stl")
    assert full.triangle_count <= CASTER_MAX_TRIANGLES
    np.testing.assert_array_equal(low.positions, full.positions)
