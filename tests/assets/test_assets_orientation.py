"""Faces and normals face out together: inside-out files, stray flipped faces, open meshes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from meshcheck import CORPUS, edge_counts, face_normals, normals_agree, signed_volume

import shipped_meshes
from game.assets.mesh import load_mesh


def test_an_inside_out_ply_with_inward_normals_is_turned_out_whole() -> None:
    """Faces flipped and the file's normals flipped with them: lit near and far alike."""
    m = load_mesh(CORPUS / "inside_out.ply")
    assert m.closed and signed_volume(m) > 0
    radial = m.positions / np.linalg.norm(m.positions, axis=1, keepdims=True)
    # The file's (smooth, radial) normals are kept, only turned: no facets appear.
    np.testing.assert_allclose(np.einsum("ij,ij->i", m.normals, radial), 1.0, atol=1e-5)
    assert np.all(normals_agree(m))
    assert "faces wound inside-out: flipped" in m.notes
    assert "file normals pointed inward: turned to face out" in m.notes


def test_normals_that_agree_with_the_winding_are_kept_as_they_are() -> None:
    """blender_box's hard face normals: kept exactly (no smoothing, no recomputation)."""
    m = load_mesh(CORPUS / "blender_box.obj")
    fn = face_normals(m)
    per_corner = m.normals[m.indices].astype(np.float64)
    np.testing.assert_allclose(per_corner, np.repeat(fn[:, None, :], 3, axis=1), atol=1e-5)


def test_a_few_faces_wound_the_other_way_are_re_wound(tmp_path: Path) -> None:
    g = shipped_meshes.icosphere(2)
    faces = g.faces.copy()
    faces[::7] = faces[::7][:, [0, 2, 1]]  # 1 in 7 faces flipped
    path = tmp_path / "patchy.obj"
    _write_obj(path, g.positions, faces)
    m = load_mesh(path)
    assert m.closed and signed_volume(m) > 0
    assert np.all(normals_agree(m))
    radial = m.positions / np.linalg.norm(m.positions, axis=1, keepdims=True)
    assert np.all(np.einsum("ij,ij->i", face_normals(m), radial[m.indices[:, 0]]) > 0.9)
    assert f"{len(faces[::7])} faces wound against their neighbours: re-wound" in m.notes


def test_each_closed_part_faces_out_on_its_own(tmp_path: Path) -> None:
    """Two spheres in one file, one of them inside-out: only that one is turned."""
    g = shipped_meshes.icosphere(1)
    pos = np.vstack([g.positions, g.positions + (3.0, 0.0, 0.0)])
    faces = np.vstack([g.faces, g.faces[:, [0, 2, 1]] + len(g.positions)])
    path = tmp_path / "pair.obj"
    _write_obj(path, pos, faces)
    m = load_mesh(path)
    assert m.closed and np.all(normals_agree(m))
    centre = np.where(m.positions[:, :1] > 0, [1.5, 0, 0], [-1.5, 0, 0])  # centred pair
    out = m.positions - centre
    tri_out = out[m.indices].mean(axis=1)
    assert np.all(np.einsum("ij,ij->i", face_normals(m), tri_out) > 0)


def test_an_open_mesh_is_wound_to_match_its_file_normals(tmp_path: Path) -> None:
    """monkey.obj with every face reversed but its normals kept: the normals say where the
    front is, so the faces are turned back (the renderer lights back faces reversed)."""
    text = (CORPUS / "monkey.obj").read_text(encoding="ascii").split("\n")
    flipped = [
        "f " + " ".join(reversed(line[2:].split())) if line.startswith("f ") else line
        for line in text
    ]
    path = tmp_path / "monkey_flipped.obj"
    path.write_text("\n".join(flipped), encoding="ascii")
    original, m = load_mesh(CORPUS / "monkey.obj"), load_mesh(path)
    assert not m.closed and np.all(normals_agree(m))
    assert "faces wound against the file's normals: re-wound to match" in m.notes
    # Reversed quads split along the other diagonal, so compare directions, not triangles:
    # the head's faces point away from its middle, as the original's do.
    for mesh in (original, m):
        middle = mesh.positions[mesh.indices].astype(np.float64).mean(axis=1)
        assert np.mean(np.einsum("ij,ij->i", face_normals(mesh), middle) > 0) > 0.95


def test_an_open_mesh_without_normals_keeps_its_winding(tmp_path: Path) -> None:
    g = shipped_meshes.icosphere(2)
    keep = g.positions[g.faces].mean(axis=1)[:, 1] < 0.3  # cut the cap off: open
    for name, faces in (("bowl.obj", g.faces[keep]), ("bowl_in.obj", g.faces[keep][:, [0, 2, 1]])):
        _write_obj(tmp_path / name, g.positions, faces)
    a, b = load_mesh(tmp_path / "bowl.obj"), load_mesh(tmp_path / "bowl_in.obj")
    assert not a.closed and np.all(normals_agree(a)) and np.all(normals_agree(b))
    np.testing.assert_allclose(face_normals(a), -face_normals(b), atol=1e-6)
    assert edge_counts(a)[1] == 0


@pytest.mark.parametrize("scale", [(1.0, 1.0, 1.0), (-1.0, 1.0, 1.0)])
def test_a_mirrored_gltf_node_keeps_its_faces_outward(tmp_path: Path, scale) -> None:
    import json
    import struct

    data = (CORPUS / "two_parts.glb").read_bytes()
    size = struct.unpack("<I", data[12:16])[0]
    doc = json.loads(data[20 : 20 + size])
    doc["nodes"][1]["scale"] = [2.0 * scale[0], 1.0, 1.0]
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    rest = data[20 + size :]
    body = struct.pack("<I4s", len(text), b"JSON") + text + rest
    path = tmp_path / "mirrored.glb"
    path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    m = load_mesh(path)
    box = m.parts[1]
    sub = m.indices[box.first : box.first + box.count]
    tri = m.positions[sub].astype(np.float64)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    centre = m.positions[sub.reshape(-1)].mean(axis=0)
    assert np.all(np.einsum("ij,ij->i", n, tri.mean(axis=1) - centre) > 0)
    assert np.all(normals_agree(m))
    assert not any("inside-out" in note for note in m.notes), "transforms, not repairs"


def _write_obj(path: Path, positions: np.ndarray, faces: np.ndarray) -> None:
    lines = [f"v {x:.9f} {y:.9f} {z:.9f}" for x, y, z in positions]
    lines += [f"f {a} {b} {c}" for a, b, c in faces + 1]
    path.write_text("\n".join(lines) + "\n")
