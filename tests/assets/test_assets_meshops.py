"""Mesh helpers against hand-checkable cases: row packing, welding, closedness, decimation."""

from __future__ import annotations

import numpy as np
from meshcheck import volume_of

import shipped_meshes
from game.assets import finders, meshgen, meshops
from game.assets.mesh import caster_mesh, decimate, load_mesh, rounded_board


def test_pack_rows_is_exact_for_narrow_and_wide_rows() -> None:
    rng = np.random.default_rng(3)
    for high in (10, 10**9):  # packs directly / must hash (8 columns of 30 bits overflow)
        rows = rng.integers(0, high, (2000, 8))
        rows[1000:] = rows[:1000]
        key = meshops.pack_rows(rows)
        _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
        np.testing.assert_array_equal(rows[first[inverse]], rows)
        assert len(first) == len(np.unique(rows, axis=0))


def test_pack_rows_is_exact_where_a_span_is_too_big_for_a_float() -> None:
    # One column spans 0.0 to 1.0's bit pattern (2**62 - 2**52 + 1 values, not a float64):
    # the others span 1, so the rows still pack into one int64 and need the exact span.
    one = int(np.array(1.0).view(np.int64))
    rows = np.array([[0, 0, 0], [0, one, 0], [0, one, 0], [0, 0, 0]], dtype=np.int64)
    first, group = meshops.group_rows(rows)
    assert first.tolist() == [0, 1] and group.tolist() == [0, 1, 1, 0]
    assert len(np.unique(meshops.pack_rows(rows))) == 2


def test_weld_merges_only_near_coincident_points() -> None:
    p = np.array([[0, 0, 0], [1, 0, 0], [1 + 1e-9, 0, 0], [0, 1, 0], [1, 0.001, 0]], float)
    ids = meshops.weld_ids(p)
    assert ids[1] == ids[2]
    assert len(set(ids.tolist())) == 4


def test_closedness_needs_every_edge_twice_and_consistent_winding() -> None:
    g = shipped_meshes.icosphere(1)
    assert meshops.is_closed(g.positions, g.faces)
    assert not meshops.is_closed(g.positions, g.faces[1:]), "a hole"
    flipped = g.faces.copy()
    flipped[0] = flipped[0, [0, 2, 1]]
    assert not meshops.is_closed(g.positions, flipped), "one face wound the other way"


def test_signed_volume_of_a_unit_cube_is_one() -> None:
    g = meshgen.box((1.0, 2.0, 3.0))
    assert volume_of(g.positions, g.faces) == 6.0


def test_decimation_keeps_the_shape(corpus) -> None:
    full = load_mesh(corpus / "monkey.obj")
    pos, faces = decimate(full.positions.astype(float), full.indices.astype(np.int64), 1000)
    assert 900 < len(faces) <= 1000
    # Edge collapse moves vertices to quadric-optimal points on the surface: every kept
    # vertex stays near one of the original ones.
    span = float((full.bounds[1] - full.bounds[0]).max())
    d = np.linalg.norm(pos[:, None, :] - full.positions[None, :, :], axis=2).min(axis=1)
    assert d.max() < span / 20


def test_large_user_mesh_caster_is_decimated_to_the_limit(corpus) -> None:
    full = load_mesh(corpus / "monkey.obj", (1.0, 1.0, 1.0))
    low = caster_mesh(corpus / "monkey.obj", (1.0, 1.0, 1.0))
    assert full.triangle_count == 3936 and low.triangle_count <= 2000
    np.testing.assert_allclose(low.bounds[0], full.bounds[0], atol=1e-6)
    np.testing.assert_allclose(low.bounds[1], full.bounds[1], atol=1e-6)
    assert any("quadric decimation" in n for n in low.notes)


def test_rounded_board_matches_its_size_and_stays_closed() -> None:
    for r in (0.0, 0.02, 0.3):
        m = rounded_board((1.2, 0.05, 0.3), r)
        assert m.closed
        np.testing.assert_allclose(m.bounds[1] - m.bounds[0], (1.2, 0.05, 0.3), rtol=1e-6)
    assert rounded_board((1.0, 0.06, 0.4), 0.02, "caster").triangle_count == 64


def test_finders_resolve_names_and_paths(tmp_path) -> None:
    from game import assets

    assert finders.find_texture("wood") == assets.WOOD_TEXTURE
    assert finders.find_mesh("ball") == assets.BALL_MESH
    (tmp_path / "mine.png").write_bytes(b"x")
    assert finders.find_texture("mine.png", base=tmp_path) == (tmp_path / "mine.png").resolve()
    for bad, problem in (("oak", "no shipped texture"), ("nope.png", "file not found")):
        try:
            finders.find_texture(bad, base=tmp_path)
        except finders.AssetError as exc:
            assert problem in exc.problem
        else:
            raise AssertionError(bad)


def test_unique1d_counting_path_matches_numpy() -> None:
    """Dense integer keys (vertex ids, labels) take a counting path with no sort; sparse
    ones the sorting path. Both must give np.unique's results exactly."""
    rng = np.random.default_rng(11)
    cases = [
        rng.integers(0, 3000, 5000),  # dense
        rng.integers(-70, 70, 4000),  # dense, negative
        rng.integers(0, 10**12, 5000),  # sparse
        np.repeat(np.arange(1500), 2)[::-1].copy(),  # dense, every key twice, descending
    ]
    for a in cases:
        for flags in [(True, False, False), (False, True, False), (False, False, True)] + [
            (True, True, True)
        ]:
            kwargs = dict(
                zip(("return_index", "return_inverse", "return_counts"), flags, strict=True)
            )
            ours, theirs = meshops.unique1d(a, **kwargs), np.unique(a, **kwargs)
            for x, y in zip(ours, theirs, strict=True):
                np.testing.assert_array_equal(np.asarray(x).reshape(-1), np.asarray(y).reshape(-1))


def test_group_rows_groups_exactly_equal_rows() -> None:
    rng = np.random.default_rng(5)
    floats = rng.normal(size=(3000, 3)).view(np.int64)  # bit patterns: spans overflow int64
    for rows in [rng.integers(0, 7, (3000, 8)), rng.integers(0, 10**9, (3000, 8)), floats]:
        rows = rows.copy()
        rows[1500:] = rows[:1500]
        first, inverse = meshops.group_rows(rows)
        np.testing.assert_array_equal(rows[first[inverse]], rows)
        assert len(first) == len(np.unique(rows, axis=0))
        assert np.all(first[inverse[first]] == first), "first is each group's first row"
