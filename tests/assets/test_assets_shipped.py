"""The shipped meshes and textures: present, well-formed, outward-facing, and sized on demand."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from meshcheck import volume_of

import shipped_meshes
import texgen
from game import assets
from game.assets import meshgen, meshops
from game.assets.image import load_image
from game.assets.mesh import MeshData, caster_mesh, load_mesh
from game.world import build


def _f64(m: MeshData) -> tuple[np.ndarray, np.ndarray]:
    return m.positions.astype(np.float64), m.indices.astype(np.int64)


def test_world_builder_names_the_same_files() -> None:
    assert build.BALL_MESH == assets.BALL_MESH
    assert build.BOARD_MESH == assets.BOARD_MESH
    assert build.FLOOR_MESH == assets.FLOOR_MESH


@pytest.mark.parametrize("path", assets.SHIPPED_MESHES, ids=lambda p: p.name)
def test_shipped_mesh_is_closed_outward_and_well_formed(path) -> None:
    m = load_mesh(path)
    assert m.positions.dtype == np.float32 and m.positions.shape[1] == 3
    assert m.normals.shape == m.positions.shape and m.uvs.shape == (len(m.positions), 2)
    assert m.indices.dtype == np.uint32 and m.indices.max() < len(m.positions)
    assert m.positions.flags.c_contiguous and not m.positions.flags.writeable
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-5)
    assert m.closed, "shipped meshes are watertight so the renderer may cull back faces"
    pos, faces = _f64(m)
    assert volume_of(pos, faces) > 0
    # Winding agrees with the normals on every triangle (both face outward).
    fn, _ = meshops.face_normals(pos, faces)
    agree = np.einsum("ij,ij->i", fn, m.normals[faces].sum(axis=1))
    assert np.all(agree > 0)
    # Centred on the bounding box.
    np.testing.assert_allclose(m.bounds[0] + m.bounds[1], 0.0, atol=1e-6)
    assert m.notes == (), "shipped files need no repair"


@pytest.mark.parametrize("path", assets.SHIPPED_MESHES, ids=lambda p: p.name)
def test_requested_size_is_met_exactly(path) -> None:
    size = (0.3, 1.7, 2.5)
    m = load_mesh(path, size)
    extent = m.positions.max(axis=0) - m.positions.min(axis=0)
    np.testing.assert_allclose(extent, size, rtol=1e-6)
    np.testing.assert_allclose(m.bounds[1] - m.bounds[0], size, rtol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-5)


def test_ball_is_a_unit_sphere_with_radial_normals_and_poles_on_y() -> None:
    m = load_mesh(assets.BALL_MESH)
    r = np.linalg.norm(m.positions, axis=1)
    np.testing.assert_allclose(r, 0.5, atol=1e-6)
    np.testing.assert_allclose(m.normals, m.positions / r[:, None], atol=1e-5)
    assert m.triangle_count <= 2500
    pos, faces = _f64(m)
    # A 48x24 UV sphere holds a known fraction of the ball's volume (analytic polyhedron bound).
    assert 0.985 < volume_of(pos, faces) / (math.pi / 6) < 1.0
    pole = m.positions[np.argmax(m.positions[:, 1])]
    np.testing.assert_allclose(pole, [0, 0.5, 0], atol=1e-6)
    # v is 1 at the +y pole and 0 at the -y pole; u covers the full turn.
    top = m.positions[:, 1] > 0.4999
    assert np.all(m.uvs[top, 1] > 0.999) and np.all(m.uvs[m.positions[:, 1] < -0.4999, 1] < 1e-3)
    assert m.uvs[:, 0].min() == pytest.approx(0, abs=1e-6)
    assert m.uvs[:, 0].max() == pytest.approx(1, abs=1e-6)


def test_board_is_a_rounded_box_with_grain_along_x() -> None:
    size = shipped_meshes.BOARD_DESIGN_SIZE
    m = load_mesh(assets.BOARD_MESH, size)
    assert m.closed and m.triangle_count <= 1500
    pos, faces = _f64(m)
    box_volume = size[0] * size[1] * size[2]
    r, e = shipped_meshes.BOARD_CORNER_RADIUS, shipped_meshes.BOARD_EDGE_RADIUS
    volume = volume_of(pos, faces)
    # Rounding removes material: less than the box, more than the box minus its corner and
    # edge-rounding allowances (each bounded by the square-minus-quarter-circle area).
    assert volume < box_volume
    cut = (4 - math.pi) * (r * r * size[1] + 2 * e * e * (size[0] + size[2]))
    assert volume > box_volume - cut
    # Corners are rounded: no vertex sits at a sharp corner of the bounding box.
    corner = np.abs(m.positions) / (np.asarray(size) / 2)
    assert not np.any(np.all(corner > 0.999, axis=1))
    # Top face: u follows x and v follows z, so a texture's u-aligned grain runs along x.
    top = m.normals[:, 1] > 0.999
    x, z, uv = m.positions[top, 0], m.positions[top, 2], m.uvs[top]
    assert np.corrcoef(x, uv[:, 0])[0, 1] > 0.999
    assert abs(np.corrcoef(z, uv[:, 1])[0, 1]) > 0.999


def test_casters_are_low_poly_with_the_same_bounds() -> None:
    for path, size in (
        (assets.BALL_MESH, (0.12, 0.12, 0.12)),
        (assets.BOARD_MESH, (1.0, 0.06, 0.4)),
        (assets.ROD_MESH, (0.01, 1.2, 0.01)),
    ):
        full, low = load_mesh(path, size), caster_mesh(path, size)
        assert low.lod == "caster" and low.closed
        assert low.triangle_count <= full.triangle_count // 2
        np.testing.assert_allclose(low.bounds[0], full.bounds[0], atol=1e-6)
        np.testing.assert_allclose(low.bounds[1], full.bounds[1], atol=1e-6)
    assert caster_mesh(assets.BALL_MESH).triangle_count == 320
    assert load_mesh(assets.BALL_MESH, lod="caster").triangle_count == 320
    mount = caster_mesh(assets.MOUNT_MESH)
    assert mount.closed and mount.triangle_count == 48 < load_mesh(assets.MOUNT_MESH).triangle_count
    np.testing.assert_allclose(mount.bounds[1], load_mesh(assets.MOUNT_MESH).bounds[1], atol=1e-6)


def test_loads_are_cached_per_path_and_size() -> None:
    a = load_mesh(assets.BOARD_MESH, (1.0, 0.06, 0.4))
    assert load_mesh(assets.BOARD_MESH, (1.0, 0.06, 0.4)) is a
    assert load_mesh(assets.BOARD_MESH, (2.0, 0.06, 0.4)) is not a


def test_an_edited_file_is_reloaded(tmp_path) -> None:
    import os

    path = tmp_path / "tri.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    first = load_mesh(path, [1.0, 1.0, 1.0])  # a list works too (no quick cache)
    assert load_mesh(path) is load_mesh(path)
    path.write_text("v 0 0 0\nv 2 0 0\nv 0 1 0\nv 2 1 0\nf 1 2 3\nf 2 4 3\n")
    os.utime(path, ns=(1, 10**18))  # a new mtime even on coarse-clock file systems
    again = load_mesh(path)
    assert again.triangle_count == 2 and first.triangle_count == 1
    np.testing.assert_allclose(again.bounds[1] - again.bounds[0], (2, 1, 0))


def test_interleaved_buffer_layout() -> None:
    m = load_mesh(assets.FLOOR_MESH, (10.0, 0.04, 4.0))
    buf = m.interleaved()
    assert buf.shape == (len(m.positions), 8) and buf.dtype == np.float32
    np.testing.assert_array_equal(buf[:, :3], m.positions)
    np.testing.assert_array_equal(buf[:, 6:], m.uvs)


def test_floor_top_uvs_repeat_the_documented_number_of_times() -> None:
    m = load_mesh(assets.FLOOR_MESH, (10.0, 0.04, 4.0))
    top = m.normals[:, 1] > 0.999
    span = m.uvs[top].max(axis=0) - m.uvs[top].min(axis=0)
    np.testing.assert_allclose(span, meshgen.FLOOR_UV_TILES)


def test_arrow_points_along_minus_z() -> None:
    m = load_mesh(assets.ARROW_MESH)
    np.testing.assert_allclose(m.bounds[1] - m.bounds[0], shipped_meshes.ARROW_SIZE, atol=1e-6)
    tip = m.positions[np.argmin(m.positions[:, 2])]
    np.testing.assert_allclose(tip[:2], 0.0, atol=1e-6)  # a single point on the axis
    wide = m.positions[np.abs(m.positions[:, 0]) > 0.1]
    assert wide[:, 2].max() < 0  # the head's wide rim is on the -z half


#: The mount's pivot (the axle's axis) from its bounding-box centre, as documented.
MOUNT_PIVOT = (0.0, -0.02, 0.0)


def test_mount_axle_is_at_the_documented_pivot() -> None:
    m = load_mesh(assets.MOUNT_MESH)
    np.testing.assert_allclose(m.bounds[1] - m.bounds[0], shipped_meshes.MOUNT_SIZE, atol=1e-6)
    lowest = m.positions[:, 1].min()
    # The axle (radius 0.02) is the lowest part: its axis sits 0.02 above the bottom.
    assert lowest + 0.02 == pytest.approx(MOUNT_PIVOT[1], abs=1e-6)


@pytest.mark.parametrize("path", assets.SHIPPED_TEXTURES, ids=lambda p: p.name)
def test_shipped_textures_load(path) -> None:
    img = load_image(path)
    assert img.width in (256, 512) and img.height in (256, 512)
    assert path.stat().st_size < 200 * 1024
    assert img.rgba[..., :3].std() > 5, "a texture, not a flat colour"


#: How far apart a fresh generation's numbers may be from the committed ones, in units in the
#: last place: numpy's arctan2 and arcsin (the ball caster's UVs) take other SIMD paths on
#: other CPUs (AVX2 against AVX-512), whose results differ in the last bit or two.
ULPS = 2


def _differing_numbers(fresh: str, stored: str) -> tuple[np.ndarray, np.ndarray]:
    """The words in which two OBJ texts differ, as numbers; the texts must be the same but
    for those (every keyword, index, comment and line break alike)."""
    fresh_words, stored_words = re.split(r"(\s+)", fresh), re.split(r"(\s+)", stored)
    assert len(fresh_words) == len(stored_words)
    pairs = [(a, b) for a, b in zip(fresh_words, stored_words, strict=True) if a != b]
    number = re.compile(r"-?\d+\.\d+(e-?\d+)?")
    assert all(number.fullmatch(a) and number.fullmatch(b) for a, b in pairs), pairs[:3]
    return np.array([float(a) for a, _ in pairs]), np.array([float(b) for _, b in pairs])


def test_shipped_files_match_the_generator() -> None:
    """The committed files are what tools/make_assets.py writes today, number for number up
    to the CPU's last bits."""
    assert set(shipped_meshes.MESHES) == set(assets.SHIPPED_MESHES)
    assert set(shipped_meshes.CASTERS) == set(assets.SHIPPED_CASTERS.values())
    for path in [*shipped_meshes.MESHES, *shipped_meshes.CASTERS]:
        _, text = shipped_meshes.shipped(path)
        fresh, stored = _differing_numbers(text, path.read_text("ascii"))
        gap = np.abs(fresh - stored) / np.spacing(np.maximum(np.abs(fresh), np.abs(stored)))
        assert np.all(gap <= ULPS), f"{path.name}: run `make assets`"


def test_shipped_textures_match_the_generator() -> None:
    """Decoded pixels of the committed PNGs equal a fresh generation (after the palette)."""
    from PIL import Image

    for path, make in texgen.TEXTURES.items():
        fresh = make()
        with Image.open(path) as im:
            stored = np.asarray(im.convert("RGB"), dtype=np.int16)
        assert stored.shape == fresh.shape, path.name
        # A 96-colour palette rounds each pixel to its nearest entry: small mean error.
        assert np.abs(stored - fresh).mean() < 4, f"{path.name}: run `make assets`"
