"""Reading what users' tools write: encodings, polygons, strips, formats, and clear refusals."""

from __future__ import annotations

import re
import struct
import zipfile
from pathlib import Path

import numpy as np
import pytest
from meshcheck import CORPUS, area, covers, edge_counts, face_normals, signed_volume

from game.assets.mesh import load_mesh
from game.errors import AssetError

# --- text ----------------------------------------------------------------------------------


def test_a_latin1_file_loads_like_its_utf8_twin(tmp_path: Path) -> None:
    data = (CORPUS / "latin1.obj").read_bytes()
    assert b"\xe8" in data, "the file really holds a Latin-1 byte"
    twin = tmp_path / "utf8.obj"
    twin.write_bytes(data.decode("latin-1").encode("utf-8"))
    a, b = load_mesh(CORPUS / "latin1.obj"), load_mesh(twin)
    assert a.triangle_count == 12 and a.closed
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.indices, b.indices)


def test_a_bom_and_crlf_lose_no_vertex(tmp_path: Path) -> None:
    m = load_mesh(CORPUS / "bom_crlf.obj")
    assert (CORPUS / "bom_crlf.obj").read_bytes().startswith(b"\xef\xbb\xbf")
    # The prism's first vertex is the only one at x = -1: with it lost, nothing is.
    assert m.bounds[0][0] == pytest.approx(-1.0) and m.bounds[1][0] == pytest.approx(1.0)
    assert m.triangle_count == 8 and m.closed
    assert signed_volume(m) == pytest.approx(1.0, rel=1e-6)  # triangle area 1 x depth 1
    plain = tmp_path / "plain.obj"
    plain.write_bytes((CORPUS / "bom_crlf.obj").read_bytes()[3:].replace(b"\r\n", b"\n"))
    np.testing.assert_array_equal(load_mesh(plain).positions, m.positions)


def test_text_mesh_formats_with_latin1_bytes_are_read(tmp_path: Path) -> None:
    """OFF and ASCII STL go through trimesh: a non-UTF-8 byte must not reach its encoding
    guesser (which needs a package that is not installed)."""
    off = tmp_path / "tri.off"
    off.write_bytes(b"OFF\n# caf\xe9\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    assert load_mesh(off).triangle_count == 1
    stl = tmp_path / "wedge.stl"
    stl.write_bytes(
        (CORPUS / "wedge_ascii.stl").read_bytes().replace(b"solid wedge", b"solid caf\xe9", 1)
    )
    assert load_mesh(stl).triangle_count == 8


# --- polygons ------------------------------------------------------------------------------


def test_non_convex_polygons_cover_exactly_their_outline(make_test_meshes) -> None:
    DART, WALL_OUTLINE = make_test_meshes.DART, make_test_meshes.WALL_OUTLINE
    m = load_mesh(CORPUS / "doorway.obj")
    assert m.triangle_count == (len(WALL_OUTLINE) - 2) + (len(DART) - 2)
    wall, dart = _polygon_area(WALL_OUTLINE), _polygon_area(DART)
    assert wall == pytest.approx(4.0 - 0.6 * 1.2)
    # Triangles that stay inside the outline add up to its area; a fan would overlap.
    assert area(m) == pytest.approx(wall + dart, rel=1e-6)  # float32 positions
    # Centred positions: the wall spans x 0..2 of the file, the dart x 3..4.
    shift = np.array([2.0, 1.0])  # the bounding box centre of both (x 0..4, y 0..2)
    assert not covers(m, tuple(np.array([1.0, 0.6]) - shift)), "the doorway stays open"
    assert not covers(m, tuple(np.array([3.5, 0.3]) - shift)), "the dart's notch stays open"
    assert covers(m, tuple(np.array([0.35, 1.0]) - shift)), "the wall itself is there"


def _polygon_area(points: list[tuple[float, float]]) -> float:
    p = np.asarray(points, dtype=np.float64)
    return float(
        0.5 * abs(np.dot(p[:, 0], np.roll(p[:, 1], -1)) - np.dot(p[:, 1], np.roll(p[:, 0], -1)))
    )


def test_triangle_strips_read_with_consistent_winding(make_test_meshes) -> None:
    m = load_mesh(CORPUS / "strips.ply")
    cols, rows = make_test_meshes.STRIP_GRID
    assert m.triangle_count == 2 * (cols - 1) * (rows - 1)
    assert area(m) == pytest.approx((cols - 1) * (rows - 1))
    # The grid lies in the x-y plane: every triangle faces +z, none flipped by the strip's
    # alternating order.
    np.testing.assert_allclose(face_normals(m)[:, 2], 1.0, atol=1e-9)
    boundary, nonmanifold = edge_counts(m)
    assert nonmanifold == 0 and boundary == 2 * ((cols - 1) + (rows - 1))


def _mixed_ply(order: str, vertices_said: int = 8) -> bytes:
    """A unit cube as a binary PLY of three quads and six triangles, as Blender writes a
    mesh of quads and triangles: its face lists differ in length."""
    corners = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1)]
    triangles = [(2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    endian = {"<": "little", ">": "big"}[order]
    header = (
        f"ply\nformat binary_{endian}_endian 1.0\nelement vertex {vertices_said}\n"
        "property float x\nproperty float y\nproperty float z\nelement face 9\n"
        "property list uchar int vertex_indices\nend_header\n"
    )
    body = b"".join(struct.pack(order + "3f", *c) for c in corners)
    body += b"".join(struct.pack(f"{order}B{len(f)}i", len(f), *f) for f in quads + triangles)
    return header.encode() + body


@pytest.mark.parametrize("order", ["<", ">"])
def test_a_binary_ply_of_quads_and_triangles_is_read(tmp_path: Path, order: str) -> None:
    path = tmp_path / "mixed.ply"
    path.write_bytes(_mixed_ply(order))
    m = load_mesh(path)
    assert m.triangle_count == 12 and m.closed
    assert signed_volume(m) == pytest.approx(1.0)


def test_a_binary_ply_of_mixed_faces_that_lies_about_its_vertices_is_refused(
    tmp_path: Path,
) -> None:
    path = tmp_path / "lying.ply"
    path.write_bytes(_mixed_ply("<", vertices_said=9))
    with pytest.raises(AssetError) as err:
        load_mesh(path)
    assert err.value.problem == "cannot be read as PLY: the file is corrupt or truncated"


# --- STL, 3MF, glTF ------------------------------------------------------------------------


def test_a_binary_stl_whose_header_says_zero_is_read_by_its_size() -> None:
    data = (CORPUS / "zero_count.stl").read_bytes()
    assert data.startswith(b"solid") and struct.unpack("<I", data[80:84])[0] == 0
    m = load_mesh(CORPUS / "zero_count.stl")
    assert m.triangle_count == 12 and m.closed
    assert "the header says 0 triangles, the file holds 12: read those" in m.notes


def test_ascii_stl_and_3mf_read_the_same_shape_as_binary_stl() -> None:
    stl, three = load_mesh(CORPUS / "tower.stl"), load_mesh(CORPUS / "tower.3mf")
    assert stl.triangle_count == three.triangle_count and stl.closed and three.closed
    # The 3MF is in millimetres, 10 file units per STL unit: read in metres, 1/100 the size.
    np.testing.assert_allclose(
        three.bounds[1] - three.bounds[0], (stl.bounds[1] - stl.bounds[0]) / 100, rtol=1e-5
    )
    assert "units: millimeter, scaled to metres" in three.notes
    wedge = load_mesh(CORPUS / "wedge_ascii.stl")
    assert wedge.closed and signed_volume(wedge) == pytest.approx(0.5)


def test_gltf_node_transforms_apply_to_positions_and_normals() -> None:
    m = load_mesh(CORPUS / "two_parts.glb")
    box = m.parts[1]
    rows = m.indices[box.first : box.first + box.count].reshape(-1)
    pos, normals = m.positions[rows], m.normals[rows]
    # The unit box's node is stretched 2 x along x: 2 x 1 x 1 after the transform.
    np.testing.assert_allclose(pos.max(axis=0) - pos.min(axis=0), (2, 1, 1), atol=1e-6)
    # The file's axis-aligned normals stay axis-aligned and unit (inverse transpose).
    np.testing.assert_allclose(np.abs(normals).max(axis=1), 1.0, atol=1e-6)
    assert not any("normals computed" in n for n in m.notes), "glTF normals are kept"


# --- refusals ------------------------------------------------------------------------------


def _truncated_glb(path: Path) -> None:
    data = (CORPUS / "two_parts.glb").read_bytes()
    path.write_bytes(data[: len(data) // 2])


def _3mf_with_a_nan(path: Path, value: str) -> None:
    """The tower's 3MF with its third vertex's x written as `value`."""
    with zipfile.ZipFile(CORPUS / "tower.3mf") as z:
        parts = {name: z.read(name) for name in z.namelist()}
    model = parts["3D/3dmodel.model"].decode()
    at = [m.start() for m in re.finditer('<vertex x="', model)][2] + len('<vertex x="')
    parts["3D/3dmodel.model"] = (model[:at] + value + model[model.index('"', at) :]).encode()
    with zipfile.ZipFile(path, "w") as z:
        for name, data in parts.items():
            z.writestr(name, data)


BAD = {
    "face past the vertex list (PLY)": (
        "dangling.ply",
        lambda p: p.write_bytes((CORPUS / "dangling.ply").read_bytes()),
        "a face refers to vertex 9, but the file has 4 vertices",
    ),
    "face past the vertex list (OBJ)": (
        "dangling.obj",
        lambda p: p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\nf 1 2 9\n"),
        "line 6: a face refers to vertex 9, but the file has 3 vertices",
    ),
    "relative index before the first vertex (OBJ)": (
        "relative.obj",
        lambda p: p.write_text("v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n"),
        "line 3: a face refers to vertex -3, but the file has 3 vertices",
    ),
    "bad face corner (OBJ)": (
        "corner.obj",
        lambda p: p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x3\nf 1 2 3\n"),
        "line 4: face corner 'x3' is not v, v/vt, v//vn or v/vt/vn",
    ),
    "bad number (OBJ)": (
        "number.obj",
        lambda p: p.write_text("v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n"),
        "line 2: 'zero' is not a number",
    ),
    "truncated GLB": ("cut.glb", _truncated_glb, "truncated: the GLB header says"),
    "GLB magic missing": ("fake.glb", lambda p: p.write_bytes(b"GLTF" + bytes(40)), "not a GLB"),
    "glTF that is not JSON": ("fake.gltf", lambda p: p.write_bytes(b"\x89PNG..."), "not a glTF"),
    "truncated binary STL": (
        "cut.stl",
        lambda p: p.write_bytes((CORPUS / "tower.stl").read_bytes()[:1000]),
        "truncated or not an STL file: the header says 384 triangles",
    ),
    "random bytes as STL": (
        "noise.stl",
        lambda p: p.write_bytes(np.random.default_rng(7).bytes(999)),
        "STL",
    ),
    "PLY without a header": ("noise.ply", lambda p: p.write_bytes(b"\xff" * 64), "not a PLY"),
    "NaN vertex (3MF)": (
        "nan.3mf",
        lambda p: _3mf_with_a_nan(p, "nan"),
        "vertex 3 has a NaN or infinite coordinate",
    ),
    "infinite vertex (3MF)": (
        "inf.3mf",
        lambda p: _3mf_with_a_nan(p, "1e999"),
        "vertex 3 has a NaN or infinite coordinate",
    ),
    "3MF that is not a zip": ("noise.3mf", lambda p: p.write_bytes(b"\xe9" * 64), "3MF"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_broken_files_are_refused_with_what_is_wrong(tmp_path: Path, case: str) -> None:
    name, write, words = BAD[case]
    path = tmp_path / name
    write(path)
    with pytest.raises(AssetError) as err:
        load_mesh(path)
    assert words in err.value.problem
    assert err.value.file == str(path)
    _assert_plain(err.value.problem)


def _assert_plain(problem: str) -> None:
    """No Python exception names or tracebacks in a message meant for a user."""
    for leak in ("Error:", "Exception", "Traceback", "No module", "object has no"):
        assert leak not in problem, problem


@pytest.mark.parametrize("suffix", [".obj", ".stl", ".ply", ".off", ".glb", ".gltf", ".3mf"])
@pytest.mark.parametrize("seed", range(12))
def test_random_bytes_give_a_plain_refusal(tmp_path: Path, suffix: str, seed: int) -> None:
    rng = np.random.default_rng(seed)
    path = tmp_path / f"noise{suffix}"
    path.write_bytes(rng.bytes(int(rng.integers(1, 400))))
    # Noise is no mesh in any of these formats: it is refused, in plain words.
    with pytest.raises(AssetError) as err:
        load_mesh(path)
    assert err.value.file == str(path)
    _assert_plain(err.value.problem)
