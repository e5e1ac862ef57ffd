"""Write the mesh test corpus (tests/data/meshes/): files shaped like the ones users bring.

Each file stands for a kind of real-world file (a Blender OBJ with quads and a missing MTL,
an open organic model, a z-up STL from CAD, a GLB with an embedded texture, a PLY wound
inside-out, ...); tests/data/meshes/README.md lists them and what each one tests. Everything
is generated here, byte for byte deterministic: `python tools/make_test_meshes.py` rewrites
the folder, and a test checks the committed files are what this writes. The large input of
the mesh-load bench (600k triangles) is written by game/bench/mesh_load.py instead.
"""

from __future__ import annotations

import json
import math
import struct
import sys
import zipfile
import zlib
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

import shipped_meshes
from game import ROOT
from game.assets import meshgen, meshops
from shipped_meshes import uv_sphere

CORPUS = ROOT / "tests" / "data" / "meshes"


# --- shapes --------------------------------------------------------------------------------


def monkey_head(segments: int = 48, rings: int = 41) -> tuple[np.ndarray, np.ndarray]:
    """An open, organic head: a sphere with ears, snout and eye sockets, open at the crown
    and the neck; (positions, quads) wound counter-clockwise from outside, y up."""
    theta = np.linspace(0.16 * math.pi, 0.9 * math.pi, rings + 1)
    phi = np.linspace(0.0, 2 * math.pi, segments, endpoint=False)
    t, p = np.meshgrid(theta, phi, indexing="ij")

    def bump(t0: float, p0: float, width: float) -> NDArray[np.float64]:
        dp = np.angle(np.exp(1j * (p - p0)))
        height: NDArray[np.float64] = np.exp(-((t - t0) ** 2 + dp**2) / (2 * width**2))
        return height  # Any in numpy's stubs: meshgrid's grids are untyped

    r = 1.0 + 0.45 * (bump(0.42 * math.pi, 0.0, 0.16) + bump(0.42 * math.pi, math.pi, 0.16))
    r += 0.3 * bump(0.62 * math.pi, 0.5 * math.pi, 0.25)
    r -= 0.12 * (
        bump(0.42 * math.pi, 0.35 * math.pi, 0.09) + bump(0.42 * math.pi, 0.65 * math.pi, 0.09)
    )
    pos = np.stack([r * np.sin(t) * np.cos(p), r * np.cos(t), r * np.sin(t) * np.sin(p)], -1)
    idx = np.arange((rings + 1) * segments).reshape(rings + 1, segments)
    nxt = np.roll(idx, -1, axis=1)
    quads = np.stack([idx[:-1], nxt[:-1], nxt[1:], idx[1:]], axis=-1).reshape(-1, 4)
    return pos.reshape(-1, 3), quads


def eared_blob() -> tuple[np.ndarray, np.ndarray]:
    """A head with two long, thin, flat ears modelled as separate closed parts that pierce
    it (7,680 triangles): a grid decimator welds an ear's two sides into non-manifold fans
    that show as holes; an edge-collapse one must keep every part watertight."""
    head = shipped_meshes.icosphere(4, radius=1.0)
    parts = [(head.positions, head.faces)]
    for side in (-1.0, 1.0):
        ear = shipped_meshes.icosphere(3, radius=1.0)
        c, s = math.cos(0.35 * side), math.sin(0.35 * side)
        turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        p = (ear.positions * (0.3, 0.8, 0.01)) @ turn.T + (0.55 * side, 1.35, 0.0)
        parts.append((p, ear.faces))
    base = np.cumsum([0] + [len(p) for p, _ in parts[:-1]])
    pos = np.vstack([p for p, _ in parts])
    faces = np.vstack([f + b for (_, f), b in zip(parts, base, strict=True)])
    return pos, faces


def tower_z_up(segments: int = 32) -> meshgen.Geometry:
    """A pawn-like tower 2.2 units tall along +z (CAD's up), base radius 0.5."""
    profile = [(0.0, 0.0), (0.5, 0.0), (0.5, 0.2), (0.2, 0.35), (0.2, 1.6), (0.3, 1.7)]
    profile += [(0.3, 1.9), (0.0, 2.2)]
    g = shipped_meshes.lathe(profile, segments)
    turn = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # y up -> z up
    return meshgen.Geometry(g.positions @ turn.T, g.normals @ turn.T, g.uvs, g.faces)


# --- writers -------------------------------------------------------------------------------


def _num(x: float) -> str:
    return f"{x:.6f}".rstrip("0").rstrip(".") if abs(x) >= 5e-7 else "0"


def _png(rgb_rows: list[list[tuple[int, int, int]]]) -> bytes:
    """A PNG (stored, not compressed: the bytes never depend on zlib's version)."""
    h, w = len(rgb_rows), len(rgb_rows[0])
    raw = b"".join(b"\0" + bytes(c for px in row for c in px) for row in rgb_rows)

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", ihdr)
        + chunk(b"IDAT", zlib.compress(raw, 0))
        + chunk(b"IEND", b"")
    )


#: 2 x 2 texture, top row first: blue, white over red, green. UV (0, 0) must sample red.
CHECKER = [[(0, 0, 255), (255, 255, 255)], [(255, 0, 0), (0, 255, 0)]]


def _stl_binary(tri: np.ndarray, header: bytes, count: int | None = None) -> bytes:
    """Binary STL of (T, 3, 3) triangles; `count` overrides the header's triangle count."""
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    n = np.cross(e1, e2)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
    rec = np.zeros(len(tri), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    rec["n"], rec["v"] = n, tri
    head = header.ljust(80, b" ")[:80]
    return head + struct.pack("<I", len(tri) if count is None else count) + rec.tobytes()


def _ply_binary(header_lines: list[str], body: bytes) -> bytes:
    header = "\n".join(["ply", "format binary_little_endian 1.0", *header_lines, "end_header"])
    return header.encode("ascii") + b"\n" + body


# --- corpus files --------------------------------------------------------------------------


def blender_box() -> bytes:
    """Blender 2.78's default cube export: quads, UVs, hard normals, an MTL that is absent."""
    v: list[tuple[float, float, float]] = [(1, -1, -1), (1, -1, 1), (-1, -1, 1), (-1, -1, -1)]
    v += [(1, 1, -0.999999)]
    v += [(0.999999, 1, 1.000001), (-1, 1, 1), (-1, 1, -1)]
    vt = [(0, 0), (1, 0), (1, 1), (0, 1)] * 2 + [(1, 0), (1, 1), (0, 1), (0, 0), (1, 0)]
    vt += [(0, 1), (0, 0), (1, 0), (1, 1), (1, 0), (1, 1), (0, 1)]
    vn = [(0, -1, 0), (0, 1, 0), (1, 0, 0), (-0.0, -0.0, 1), (-1, -0.0, -0.0), (0, 0, -1)]
    faces = [
        "1/1/1 2/2/1 3/3/1 4/4/1",
        "5/5/2 8/6/2 7/7/2 6/8/2",
        "1/1/3 5/9/3 6/10/3 2/11/3",
        "2/12/4 6/13/4 7/7/4 3/14/4",
        "3/15/5 7/16/5 8/17/5 4/4/5",
        "5/5/6 1/18/6 4/19/6 8/20/6",
    ]
    lines = ["# Blender v2.78 (sub 0) OBJ File: 'box.blend'", "# www.blender.org"]
    lines += ["mtllib box.mtl", "o Cube"]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in v]
    lines += [f"vt {u:.4f} {w:.4f}" for u, w in vt]
    lines += [f"vn {x:.4f} {y:.4f} {z:.4f}" for x, y, z in vn]
    lines += ["usemtl Material", "s off"] + [f"f {f}" for f in faces]
    return ("\n".join(lines) + "\n").encode("ascii")


def monkey() -> bytes:
    """The open head as Blender writes a model without UVs: quads with smooth normals."""
    pos, quads = monkey_head()
    tri = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    _, normals, _, _ = meshops.smooth_normals(pos, tri)
    lines = ["# Blender v2.62 (sub 0) OBJ File: ''", "# www.blender.org", "mtllib monkey.mtl"]
    lines += ["o Monkey"] + [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in pos]
    lines += [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in normals]
    lines += ["usemtl Material.002", "s 1"]
    lines += ["f " + " ".join(f"{i}//{i}" for i in q) for q in quads + 1]
    return ("\n".join(lines) + "\n").encode("ascii")


def _cube_lines(size: float = 1.0) -> list[str]:
    h = size / 2
    corners = [(x * h, y * h, z * h) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    quads = [(1, 2, 4, 3), (5, 7, 8, 6), (1, 5, 6, 2), (3, 4, 8, 7), (1, 3, 7, 5), (2, 6, 8, 4)]
    lines = [f"v {_num(x)} {_num(y)} {_num(z)}" for x, y, z in corners]
    return lines + ["f " + " ".join(map(str, q)) for q in quads]


def latin1() -> bytes:
    """A cube from a tool that writes Latin-1: an accented comment and object name."""
    text = "# Modèle exporté par un logiciel français (Latin-1)\no Dé_à_jouer\n"
    return text.encode("latin-1") + ("\n".join(_cube_lines()) + "\n").encode("ascii")


def bom_crlf() -> bytes:
    """A triangular prism from a Windows tool: UTF-8 byte-order mark and CRLF line ends.
    Its first vertex is the only one at x = -1: lose it and every index shifts."""
    v = [(-1, 0, 0), (1, 0, 0), (1, 1, 0), (-1, 0, 1), (1, 0, 1), (1, 1, 1)]
    lines = [f"v {x} {y} {z}" for x, y, z in v]  # the BOM sits right before "v"
    lines += ["f 1 3 2", "f 4 5 6", "f 1 2 5 4", "f 2 3 6 5", "f 3 1 4 6", "# prism — with a BOM"]
    return b"\xef\xbb\xbf" + ("\r\n".join(lines) + "\r\n").encode("utf-8")


#: The wall with a doorway: 2 x 2 with a 0.6 x 1.2 doorway cut from the bottom edge.
WALL_OUTLINE = [(0, 0), (0.7, 0), (0.7, 1.2), (1.3, 1.2), (1.3, 0), (2, 0), (2, 2), (0, 2)]
#: A concave quad (a dart): the fan from its first corner would cover (0.5, 0.3).
DART = [(0, 0), (0.5, 0.6), (1, 0), (0.5, 1.2)]


def doorway() -> bytes:
    """One n-gon wall with a doorway, and a dart-shaped quad beside it, both non-convex."""
    lines = ["# non-convex faces: a wall with a doorway (8 corners) and a dart (4)", "o wall"]
    lines += [f"v {_num(x)} {_num(y)} 0" for x, y in WALL_OUTLINE]
    lines += ["f " + " ".join(str(i + 1) for i in range(len(WALL_OUTLINE)))]
    lines += ["o dart"] + [f"v {_num(x + 3)} {_num(y)} 0" for x, y in DART]
    lines += ["f -4 -3 -2 -1"]  # relative indices; a fan from the first corner is wrong
    return ("\n".join(lines) + "\n").encode("ascii")


def parts_obj() -> bytes:
    """Two materials: a textured square (UVs, map_Kd) and a red triangle without UVs."""
    lines = ["mtllib parts.mtl", "o painted"]
    lines += ["v 0 0 0", "v 1 0 0", "v 1 1 0", "v 0 1 0"]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1", "usemtl painted", "f 1/1 2/2 3/3 4/4"]
    lines += ["o plain", "v 2 0 0", "v 3 0 0", "v 2.5 1 0", "usemtl plain", "f -3 -2 -1"]
    return ("\n".join(lines) + "\n").encode("ascii")


def parts_mtl() -> bytes:
    lines = ["# two materials", "newmtl painted", "Kd 1.000000 1.000000 1.000000"]
    lines += ["map_Kd -s 1 1 1 checker.png", "", "newmtl plain", "Kd 0.8 0.1 0.1", "d 0.5"]
    return ("\n".join(lines) + "\n").encode("ascii")


def checker_png() -> bytes:
    return _png(CHECKER)


def quadrants_png(n: int = 16) -> bytes:
    """The checker's four colours in 16 x 16 blocks (32 x 32): a texture whose quadrant
    centres keep their colour under any filtering, so a picture test can read it back."""
    rows = [[c for c in row for _ in range(n)] for row in CHECKER for _ in range(n)]
    return _png(rows)


def painted_obj() -> bytes:
    """Three parts: a triangle with no material, a square textured by quadrants.png, and a
    triangle of Kd 0.8 0.1 0.1 (the MTL's colour and texture as a picture shows them)."""
    lines = ["mtllib painted.mtl", "o bare", "v -1.5 0 0", "v -0.5 0 0", "v -1 1 0"]
    lines += ["f 1 2 3", "o tiles", "v 0 0 0", "v 1 0 0", "v 1 1 0", "v 0 1 0"]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1", "usemtl tiles", "f 4/1 5/2 6/3 7/4"]
    lines += ["o red", "v 1.5 0 0", "v 2.5 0 0", "v 2 1 0", "usemtl red", "f 8 9 10"]
    return ("\n".join(lines) + "\n").encode("ascii")


def painted_mtl() -> bytes:
    lines = ["newmtl tiles", "Kd 1 1 1", "map_Kd quadrants.png", "", "newmtl red"]
    lines += ["Kd 0.8 0.1 0.1"]
    return ("\n".join(lines) + "\n").encode("ascii")


#: The strips PLY's vertices: a 4 x 3 grid in the x-y plane, facing +z.
STRIP_GRID = (4, 3)


def strips_ply() -> bytes:
    """Triangle strips as range scanners and old exporters write them (-1 restarts)."""
    cols, rows = STRIP_GRID
    verts = [(x, y, 0) for y in range(rows) for x in range(cols)]
    strip: list[int] = []
    for r in range(rows - 1):
        if strip:
            strip.append(-1)
        for c in range(cols):
            strip += [(r + 1) * cols + c, r * cols + c]
    lines = ["ply", "format ascii 1.0", "comment triangle strips, restart index -1"]
    lines += [f"element vertex {len(verts)}", "property float x", "property float y"]
    lines += ["property float z", "element tristrips 1", "property list int int vertex_indices"]
    lines += ["end_header"] + [f"{x} {y} {z}" for x, y, z in verts]
    lines += [f"{len(strip)} " + " ".join(map(str, strip))]
    return ("\n".join(lines) + "\n").encode("ascii")


def inside_out_ply() -> bytes:
    """A sphere wound inside-out whose normals point inward too (consistently wrong)."""
    g = uv_sphere(24, 12, 0.5)
    faces = g.faces[:, [0, 2, 1]]
    vert = np.zeros(len(g.positions), dtype=[("p", "<f4", 3), ("n", "<f4", 3)])
    vert["p"], vert["n"] = g.positions, -g.normals
    face = np.zeros(len(faces), dtype=[("k", "u1"), ("i", "<i4", 3)])
    face["k"], face["i"] = 3, faces
    header = [f"element vertex {len(vert)}"]
    header += [f"property float {c}" for c in ("x", "y", "z", "nx", "ny", "nz")]
    header += [f"element face {len(faces)}", "property list uchar int vertex_indices"]
    return _ply_binary(header, vert.tobytes() + face.tobytes())


def eared_blob_ply() -> bytes:
    pos, faces = eared_blob()
    face = np.zeros(len(faces), dtype=[("k", "u1"), ("i", "<i4", 3)])
    face["k"], face["i"] = 3, faces
    header = [f"element vertex {len(pos)}"] + [f"property float {c}" for c in "xyz"]
    header += [f"element face {len(faces)}", "property list uchar int vertex_indices"]
    return _ply_binary(header, pos.astype("<f4").tobytes() + face.tobytes())


def dangling_ply() -> bytes:
    """A face that points past the vertex list (vertex 9 of 4)."""
    lines = ["ply", "format ascii 1.0", "element vertex 4", "property float x"]
    lines += ["property float y", "property float z", "element face 2"]
    lines += ["property list uchar int vertex_indices", "end_header"]
    lines += ["0 0 0", "1 0 0", "0 1 0", "0 0 1", "3 0 1 2", "3 0 2 9"]
    return ("\n".join(lines) + "\n").encode("ascii")


def tower_stl() -> bytes:
    g = tower_z_up()
    return _stl_binary(g.positions[g.faces], b"SwingBall test corpus: z-up tower")


def zero_count_stl() -> bytes:
    """A binary STL whose header says 0 triangles though 12 follow (some exporters do)."""
    g = meshgen.box((1.0, 1.0, 1.0))
    return _stl_binary(g.positions[g.faces], b"solid count left at zero", count=0)


def wedge_ascii_stl() -> bytes:
    """ASCII STL, CRLF line ends: a closed wedge (5 faces, 8 triangles)."""
    v = np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (0, 1, 1)], float)
    tri = [(0, 2, 1), (3, 4, 5), (0, 1, 4), (0, 4, 3), (1, 2, 5), (1, 5, 4), (2, 0, 3)]
    tri += [(2, 3, 5)]
    lines = ["solid wedge"]
    for a, b, c in tri:
        lines += ["  facet normal 0 0 0", "    outer loop"]
        lines += [f"      vertex {x:g} {y:g} {z:g}" for x, y, z in v[[a, b, c]]]
        lines += ["    endloop", "  endfacet"]
    lines.append("endsolid wedge")
    return ("\r\n".join(lines) + "\r\n").encode("ascii")


def tower_3mf() -> bytes:
    """The tower as a 3MF package (z-up by specification; millimetres)."""
    g = tower_z_up()
    mm = g.positions * 10.0
    verts = "".join(f'<vertex x="{_num(x)}" y="{_num(y)}" z="{_num(z)}"/>' for x, y, z in mm)
    tris = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in g.faces)
    model = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<model unit="millimeter" xml:lang="en-US" '
        'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">'
        '<resources><object id="1" type="model"><mesh>'
        f"<vertices>{verts}</vertices><triangles>{tris}</triangles>"
        '</mesh></object></resources><build><item objectid="1"/></build></model>'
    )
    types = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
        '<Default Extension="rels" '
        'ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
        '<Default Extension="model" '
        'ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>'
    )
    rels = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
        '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
        'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>'
    )
    out = _BytesZip()
    for name, text in (("[Content_Types].xml", types), ("_rels/.rels", rels)):
        out.add(name, text)
    out.add("3D/3dmodel.model", model)
    return out.close()


class _BytesZip:
    """A zip archive in memory with fixed timestamps (deterministic bytes)."""

    def __init__(self) -> None:
        import io

        self._buf = io.BytesIO()
        self._zip = zipfile.ZipFile(self._buf, "w", zipfile.ZIP_STORED)

    def add(self, name: str, text: str) -> None:
        info = zipfile.ZipInfo(name, date_time=(2020, 1, 1, 0, 0, 0))
        self._zip.writestr(info, text.encode("utf-8"))

    def close(self) -> bytes:
        self._zip.close()
        return self._buf.getvalue()


# --- glTF ----------------------------------------------------------------------------------


class _Gltf:
    """Just enough of a glTF 2.0 writer: meshes of one primitive each, one buffer."""

    def __init__(self) -> None:
        self.bin = bytearray()
        self.doc: dict[str, Any] = {
            "asset": {"version": "2.0", "generator": "SwingBall tools/make_test_meshes.py"},
            "scene": 0,
            "scenes": [{"nodes": []}],
            "nodes": [],
            "meshes": [],
            "materials": [],
            "accessors": [],
            "bufferViews": [],
        }

    def _view(self, data: bytes, target: int | None = None) -> int:
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target is not None:
            view["target"] = target
        self.bin += data
        self.doc["bufferViews"].append(view)
        return len(self.doc["bufferViews"]) - 1

    def _accessor(self, a: np.ndarray, kind: str, target: int) -> int:
        comp = 5126 if a.dtype == np.float32 else 5125
        acc: dict[str, object] = {"bufferView": self._view(a.tobytes(), target)}
        acc["componentType"] = comp
        acc |= {"count": len(a), "type": kind}
        if kind == "VEC3" and a.dtype == np.float32:
            acc |= {"min": a.min(axis=0).tolist(), "max": a.max(axis=0).tolist()}
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def material(self, name: str, color: list[float], texture: int | None = None) -> int:
        pbr: dict[str, Any] = {"baseColorFactor": color, "metallicFactor": 0.0}
        if texture is not None:
            pbr["baseColorTexture"] = {"index": texture}
        self.doc["materials"].append({"name": name, "pbrMetallicRoughness": pbr})
        return len(self.doc["materials"]) - 1

    def image(self, png: bytes, uri: str | None = None) -> int:
        entry = {"uri": uri} if uri else {"bufferView": self._view(png), "mimeType": "image/png"}
        self.doc.setdefault("images", []).append(entry)
        self.doc.setdefault("samplers", [{}])
        self.doc.setdefault("textures", []).append({"source": len(self.doc["images"]) - 1})
        return len(self.doc["textures"]) - 1

    def mesh(self, g: meshgen.Geometry, material: int, uvs: bool, **node: object) -> None:
        attrs = {
            "POSITION": self._accessor(g.positions.astype(np.float32), "VEC3", 34962),
            "NORMAL": self._accessor(g.normals.astype(np.float32), "VEC3", 34962),
        }
        if uvs:  # glTF's v runs down the image: (0, 0) is its top-left corner
            gl = np.column_stack([g.uvs[:, 0], 1.0 - g.uvs[:, 1]]).astype(np.float32)
            attrs["TEXCOORD_0"] = self._accessor(gl, "VEC2", 34962)
        indices = self._accessor(g.faces.astype(np.uint32).reshape(-1), "SCALAR", 34963)
        prim = {"attributes": attrs, "indices": indices, "material": material}
        self.doc["meshes"].append({"primitives": [prim]})
        self.doc["nodes"].append({"mesh": len(self.doc["meshes"]) - 1, **node})
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)

    def glb(self) -> bytes:
        self.doc["buffers"] = [{"byteLength": len(self.bin)}]
        text = json.dumps(self.doc, separators=(",", ":")).encode("utf-8")
        text += b" " * (-len(text) % 4)
        data = bytes(self.bin) + b"\0" * (-len(self.bin) % 4)
        body = struct.pack("<I4s", len(text), b"JSON") + text
        body += struct.pack("<I4s", len(data), b"BIN\0") + data
        return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body

    def gltf(self, bin_uri: str) -> tuple[bytes, bytes]:
        self.doc["buffers"] = [{"byteLength": len(self.bin), "uri": bin_uri}]
        return json.dumps(self.doc, indent=1).encode("utf-8") + b"\n", bytes(self.bin)


def _square() -> meshgen.Geometry:
    """A unit square in x-y facing +z, UV (0, 0) at its lower-left corner."""
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    return meshgen.Geometry(
        pos, np.tile([0.0, 0.0, 1.0], (4, 1)), pos[:, :2].copy(), np.array([[0, 1, 2], [0, 2, 3]])
    )


def two_parts_glb() -> bytes:
    """Part 0: a square with UVs and an embedded PNG base-colour texture. Part 1: a box
    with a base colour only and no UVs, its node translated and stretched (the normals must
    follow the inverse transpose)."""
    w = _Gltf()
    tex = w.image(checker_png())
    w.mesh(_square(), w.material("painted", [1.0, 1.0, 1.0, 1.0], tex), uvs=True)
    box = meshgen.box((1.0, 1.0, 1.0))
    w.mesh(
        box,
        w.material("plain", [0.2, 0.4, 0.9, 1.0]),
        uvs=False,
        translation=[3.0, 0.0, 0.0],
        scale=[2.0, 1.0, 1.0],
    )
    return w.glb()


def painted_glb() -> bytes:
    """A square textured by an embedded quadrants.png and a box of base colour
    (0.2, 0.4, 0.9), linear as glTF says: the picture must show its sRGB encoding."""
    w = _Gltf()
    tex = w.image(quadrants_png())
    w.mesh(_square(), w.material("tiles", [1.0, 1.0, 1.0, 1.0], tex), uvs=True)
    box = meshgen.box((1.0, 1.0, 1.0))
    w.mesh(box, w.material("blue", [0.2, 0.4, 0.9, 1.0]), uvs=False, translation=[2.0, 0.5, 0.0])
    return w.glb()


def teapot() -> meshgen.Geometry:
    """A teapot-like pot (y up): a wide-based body, a spout rising to the right above the lid,
    a handle on the left; three closed parts that overlap, as modellers build them. Laid
    on its right side it rests on the body's rim and the spout's tip (its centre of mass
    lies between them)."""
    body = shipped_meshes.lathe(
        [(0.0, 0.0), (0.5, 0.0), (0.5, 0.05), (0.42, 0.45), (0.25, 0.62), (0.0, 0.64)], 32
    )
    spout = shipped_meshes.lathe([(0.0, 0.0), (0.09, 0.0), (0.05, 0.7), (0.0, 0.7)], 16)
    tip = math.radians(-25.0)  # the spout's axis leans 25 degrees right of up
    turn = np.array([[math.cos(tip), -math.sin(tip), 0.0], [math.sin(tip), math.cos(tip), 0.0]])
    turn = np.vstack([turn, [0.0, 0.0, 1.0]])
    spout = meshgen.Geometry(
        spout.positions @ turn.T + [0.3, 0.25, 0.0], spout.normals @ turn.T, spout.uvs, spout.faces
    )
    handle = shipped_meshes.translated(meshgen.box((0.12, 0.4, 0.08)), (-0.55, 0.35, 0.0))
    return shipped_meshes.merge([body, spout, handle])


def teapot_obj() -> bytes:
    g = teapot()
    lines = ["# a teapot-like pot: body, spout and handle"]
    lines += [f"v {_num(x)} {_num(y)} {_num(z)}" for x, y, z in g.positions]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in g.faces]
    return ("\n".join(lines) + "\n").encode("ascii")


def _bare_obj(g: meshgen.Geometry, comment: str) -> bytes:
    """v and f records only, as many exporters write a plain shape."""
    lines = [f"# {comment}"]
    lines += [f"v {_num(x)} {_num(y)} {_num(z)}" for x, y, z in g.positions]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in g.faces]
    return ("\n".join(lines) + "\n").encode("ascii")


def tall_column() -> meshgen.Geometry:
    """A column 2.0 tall and 0.6 wide (y up): base, shaft and capital, a flat top."""
    profile = [(0.0, 0.0), (0.3, 0.0), (0.3, 0.1), (0.22, 0.2), (0.22, 1.8), (0.3, 1.9)]
    return shipped_meshes.lathe([*profile, (0.3, 2.0), (0.0, 2.0)], 24)


def flat_dish() -> meshgen.Geometry:
    """A dish 1.0 across and 0.035 thick, its top gently domed: 28 times wider than tall."""
    profile = [(0.0, 0.0), (0.5, 0.0), (0.5, 0.015), (0.3, 0.03), (0.0, 0.035)]
    return shipped_meshes.lathe(profile, 32)


def long_cigar() -> meshgen.Geometry:
    """An ellipsoid 4.0 long along x, 0.25 tall and 0.35 deep."""
    return shipped_meshes.scaled(uv_sphere(32, 12), np.array([4.0, 0.25, 0.35]))


def external_gltf() -> tuple[bytes, bytes]:
    """A .gltf with its buffer and its base-colour texture in files beside it."""
    w = _Gltf()
    tex = w.image(b"", uri="checker.png")
    w.mesh(_square(), w.material("external", [1.0, 0.5, 0.5, 1.0], tex), uvs=True)
    return w.gltf("external.bin")


# --- the folder ----------------------------------------------------------------------------


def corpus() -> dict[str, Callable[[], bytes]]:
    """File name -> the bytes it holds."""
    ext = external_gltf()
    return {
        "blender_box.obj": blender_box,
        "monkey.obj": monkey,
        "latin1.obj": latin1,
        "bom_crlf.obj": bom_crlf,
        "doorway.obj": doorway,
        "parts.obj": parts_obj,
        "parts.mtl": parts_mtl,
        "checker.png": checker_png,
        "strips.ply": strips_ply,
        "inside_out.ply": inside_out_ply,
        "eared_blob.ply": eared_blob_ply,
        "dangling.ply": dangling_ply,
        "tower.stl": tower_stl,
        "zero_count.stl": zero_count_stl,
        "wedge_ascii.stl": wedge_ascii_stl,
        "tower.3mf": tower_3mf,
        "two_parts.glb": two_parts_glb,
        "quadrants.png": quadrants_png,
        "painted.obj": painted_obj,
        "painted.mtl": painted_mtl,
        "painted.glb": painted_glb,
        "teapot.obj": teapot_obj,
        "tall_column.obj": lambda: _bare_obj(tall_column(), "a column, 2.0 tall and 0.6 wide"),
        "flat_dish.obj": lambda: _bare_obj(flat_dish(), "a dish, 1.0 across and 0.035 thick"),
        "long_cigar.obj": lambda: _bare_obj(long_cigar(), "an ellipsoid 4.0 x 0.25 x 0.35"),
        "external.gltf": lambda: ext[0],
        "external.bin": lambda: ext[1],
    }


def main() -> int:
    CORPUS.mkdir(parents=True, exist_ok=True)
    for name, make in corpus().items():
        data = make()
        (CORPUS / name).write_bytes(data)
        print(f"{(CORPUS / name).relative_to(ROOT)}: {len(data) / 1024:.1f} KiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
