"""Mesh files to parts: OBJ by our own reader, STL, PLY, OFF, glTF/GLB and 3MF through trimesh.

What trimesh gets is checked and cleaned first (text decoded, headers checked against the
file's size), so a broken file is refused with what is wrong with it, never with the text of
an exception from inside a library. glTF node transforms are applied here, normals with
them, so the file's own normals survive (trimesh's scene flattening recomputes them).
"""

from __future__ import annotations

import functools
import io
import json
import logging
import struct
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from game.assets import FORMAT_NAMES, SUFFIXES, materials
from game.assets.meshdata import RawMesh, RawPart
from game.assets.objfile import read_obj
from game.assets.textfile import as_utf8
from game.errors import AssetError

log = logging.getLogger(__name__)


def read_mesh(file: Path, max_triangles: int) -> RawMesh:
    suffix = file.suffix.lower()
    if suffix not in SUFFIXES:
        raise AssetError(
            file,
            f"unsupported mesh format {file.suffix or '(no extension)'!r}, "
            f"expected one of {', '.join(SUFFIXES)}",
        )
    try:
        data = file.read_bytes()
    except OSError as exc:
        raise AssetError(file, f"cannot be read ({exc.strerror or exc})") from None
    if suffix == ".obj":
        return read_obj(file, data, max_triangles)
    read = {".stl": _stl, ".ply": _ply, ".off": _off, ".3mf": _scene_file}.get(suffix, _gltf)
    try:
        with _quiet():
            return read(file, data)
    except AssetError:
        raise
    except MemoryError:
        raise AssetError(file, "too large to load into memory") from None
    except Exception:  # trimesh raises many types for bad files: say what it means
        log.debug("trimesh could not read %s", file, exc_info=True)
        raise AssetError(
            file, f"cannot be read as {FORMAT_NAMES[suffix]}: the file is corrupt or truncated"
        ) from None


@contextmanager
def _quiet() -> Iterator[None]:
    """Silence trimesh's log chatter (missing textures, fallbacks) and numpy warnings."""
    import warnings

    logger = logging.getLogger("trimesh")
    level = logger.level
    logger.setLevel(logging.CRITICAL)
    try:
        with warnings.catch_warnings(action="ignore"), np.errstate(all="ignore"):
            yield
    finally:
        logger.setLevel(level)


# --- STL -----------------------------------------------------------------------------------


def _stl(file: Path, data: bytes) -> RawMesh:
    from trimesh.exchange import stl

    notes: list[str] = []
    if _is_ascii_stl(data):
        loaded = stl.load_stl_ascii(io.BytesIO(as_utf8(data)))
    else:
        loaded = stl.load_stl_binary(io.BytesIO(_binary_stl(file, data, notes)))
    return RawMesh([_part_of(loaded)], notes)


def _is_ascii_stl(data: bytes) -> bool:
    """ASCII STL starts with `solid` and says `facet`; binary files may start with `solid`
    too (a header is 80 free bytes), but their size then matches their triangle count."""
    if data[:1024].lstrip()[:5].lower() != b"solid" or b"facet" not in data[:4096].lower():
        return False
    return not (len(data) >= 84 and len(data) == 84 + 50 * _stl_count(data))


def _stl_count(data: bytes) -> int:
    return int(struct.unpack("<I", data[80:84])[0])


def _binary_stl(file: Path, data: bytes, notes: list[str]) -> bytes:
    """The bytes with a header count that matches the file, or an AssetError."""
    if len(data) < 84:
        raise AssetError(
            file, f"not an STL file: {len(data)} bytes, less than a binary STL's 84-byte header"
        )
    said = _stl_count(data)
    held, rest = divmod(len(data) - 84, 50)
    if said == held and rest == 0:
        count = said
    elif said < held and said > 0:
        count = said  # trailing bytes after the triangles: read what the header says
        notes.append(f"{len(data) - 84 - 50 * said} bytes after the last triangle ignored")
    elif rest == 0 and held > 0:
        count = held  # some exporters write 0 (or garbage) into the count
        notes.append(f"the header says {said:,} triangles, the file holds {held:,}: read those")
    else:
        raise AssetError(
            file,
            f"truncated or not an STL file: the header says {said:,} triangles "
            f"({84 + 50 * said:,} bytes), the file has {len(data):,} bytes",
        )
    if count == 0:
        raise AssetError(file, "no faces: the STL file holds no triangles")
    return data[:80] + struct.pack("<I", count) + data[84 : 84 + 50 * count]


# --- PLY -----------------------------------------------------------------------------------


def _ply(file: Path, data: bytes) -> RawMesh:
    from trimesh.exchange import ply

    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise AssetError(file, "not a PLY file: no 'ply ... end_header' header")
    notes: list[str] = []
    header = data[:end]
    if not header.isascii():  # trimesh decodes the header as UTF-8, line by line
        header = bytes(b if b < 128 else 63 for b in header)  # same length: offsets hold
        notes.append("not ASCII: header comments read with '?' for other characters")
    body = header + data[end:]
    lists: dict[str, list[NDArray[np.int64]]] = {}
    try:
        loaded = ply.load_ply(io.BytesIO(body), skip_materials=True)
    except ValueError:
        split = _binary_ply_lists(body)  # trimesh reads lists of one length only
        if split is None:
            raise
        body, lists = split
        loaded = ply.load_ply(io.BytesIO(body), skip_materials=True)
    raw = loaded.get("metadata", {}).get("_ply_raw", {})
    polygons = lists["face"] if "face" in lists else _ply_lists(raw, "face")
    if polygons is not None:
        loaded["faces"] = _polygon_faces(np.asarray(loaded["vertices"]), polygons)
    elif loaded.get("faces") is None or not len(loaded.get("faces", ())):
        strips = lists["tristrips"] if "tristrips" in lists else _ply_lists(raw, "tristrips")
        if strips is None:
            vertices = len(loaded.get("vertices", ()))
            raise AssetError(file, f"no faces: {vertices} vertices but no triangles")
        loaded["faces"] = _strip_faces(strips)
    return RawMesh([_part_of(loaded)], notes)


def _ply_lists(raw: dict[str, Any], element: str) -> list[NDArray[np.int64]] | None:
    """The vertex-index lists of a PLY element (faces, strips) as trimesh read them."""
    entry = raw.get(element)
    if not entry or not entry.get("length"):
        return None
    data = entry.get("data")
    names = ("vertex_indices", "vertex_index")
    if isinstance(data, dict):
        lists = next((data[n] for n in names if n in data), None)
    elif isinstance(data, np.ndarray) and data.dtype.names:
        name = next((n for n in names if n in data.dtype.names), data.dtype.names[0])
        lists = data[name]
        if lists.dtype.names:  # (count, indices) pairs from a fixed-size binary list
            lists = lists[lists.dtype.names[-1]]
    else:
        return None
    if lists is None:
        return None
    triangles = isinstance(lists, np.ndarray) and lists.dtype != object and lists.shape[1:] == (3,)
    if triangles and element == "face":
        return None  # all triangles: trimesh's faces are right as they are
    return [np.asarray(r, dtype=np.int64).reshape(-1) for r in lists]


#: PLY's scalar types as numpy's.
_PLY_TYPES = {"char": "i1", "uchar": "u1", "short": "i2", "ushort": "u2", "int": "i4"}
_PLY_TYPES |= {"uint": "u4", "float": "f4", "double": "f8", "int8": "i1", "uint8": "u1"}
_PLY_TYPES |= {"int16": "i2", "uint16": "u2", "int32": "i4", "uint32": "u4"}
_PLY_TYPES |= {"float32": "f4", "float64": "f8"}


def _binary_ply_lists(body: bytes) -> tuple[bytes, dict[str, list[NDArray[np.int64]]]] | None:
    """A binary PLY whose lists differ in length from item to item (quads and triangles
    in one face element, as Blender writes them), which trimesh cannot read: the file
    without its elements that hold lists, for trimesh, and those elements' vertex-index
    lists (`_ply_lists`' pick of a list), read here. None where the file is no such
    PLY, or its size does not match its header (truncated), or it reads as lists of
    fewer than 3 vertices."""
    start = body.find(b"\n", body.find(b"end_header")) + 1
    lines = body[:start].decode("ascii", "replace").splitlines()
    fmt = next((ln.split() for ln in lines if ln.startswith("format ")), [])
    order = {"binary_little_endian": "<", "binary_big_endian": ">"}.get(fmt[1] if fmt[1:] else "")
    elements: list[tuple[str, int, list[list[str]], list[str]]] = []
    kept: list[str] = []
    try:
        for line in lines:
            words = line.split()
            if words[:1] == ["element"]:
                elements.append((words[1], int(words[2]), [], [line]))
            elif words[:1] == ["property"] and elements:
                elements[-1][2].append(words[1:])
                elements[-1][3].append(line)
            elif not elements or words[:1] == ["end_header"]:
                kept.append(line)
        if order is None or start == 0:
            return None
        fixed, lists, at = [], {}, start
        for name, count, props, text in elements:
            if not any(p[0] == "list" for p in props):
                size = (
                    count
                    * np.dtype(
                        [(f"p{i}", order + _PLY_TYPES[p[0]]) for i, p in enumerate(props)]
                    ).itemsize
                )
                fixed.append(body[at : at + size])
                kept[-1:-1] = text
                at += size
                continue
            if name not in ("face", "tristrips"):
                return None
            lists[name], at = _read_lists(body, at, count, props, order)
    except (KeyError, IndexError, ValueError, TypeError, struct.error):
        return None
    if at != len(body):
        return None
    return ("\n".join(kept) + "\n").encode("ascii") + b"".join(fixed), lists


def _read_lists(
    body: bytes, at: int, count: int, props: list[list[str]], order: str
) -> tuple[list[NDArray[np.int64]], int]:
    """`count` items of a binary PLY element from offset `at`: the vertex-index lists (the
    list named vertex_indices or vertex_index, else the first), and the offset after."""
    names = [p[-1] for p in props]
    pick = next((names.index(n) for n in ("vertex_indices", "vertex_index") if n in names), None)
    if pick is None:
        pick = next(i for i, p in enumerate(props) if p[0] == "list")
    steps: list[tuple[struct.Struct | None, int]] = []  # (a list's count, item size)
    for p in props:
        if p[0] == "list":
            length = struct.Struct(order + np.dtype(_PLY_TYPES[p[1]]).char)
            steps.append((length, np.dtype(_PLY_TYPES[p[2]]).itemsize))
        else:
            steps.append((None, np.dtype(_PLY_TYPES[p[0]]).itemsize))
    starts: list[int] = []
    lengths: list[int] = []
    only = steps[0][0] if len(steps) == 1 else None
    if only is not None:  # the usual face element, its one list: the loop at its leanest
        unpack, step, size = only.unpack_from, only.size, steps[0][1]
        for _ in range(count):
            (n,) = unpack(body, at)
            starts.append(at + step)
            lengths.append(n)
            at += step + n * size
    else:  # each item's properties in turn
        for _ in range(count):
            for i, (counter, size) in enumerate(steps):
                if counter is None:
                    at += size
                    continue
                (n,) = counter.unpack_from(body, at)
                at += counter.size
                if i == pick:
                    starts.append(at)
                    lengths.append(n)
                at += n * size
    # A list of fewer than 3 is no face or strip, but a sign of reading out of step (a
    # header that lies about a count), as is running past the end.
    if at > len(body) or min(lengths, default=3) < 3:
        raise ValueError("truncated or out of step")
    index = np.dtype(order + _PLY_TYPES[props[pick][2]])
    runs = np.asarray(lengths, dtype=np.int64)
    first = np.asarray(starts, dtype=np.int64)
    edges = np.zeros(len(body) + 1, dtype=np.int8)  # +1 where a list's bytes start, -1 after
    edges[first] = 1
    edges[first + runs * index.itemsize] = -1  # never a start: a count comes before each
    inside = np.cumsum(edges[:-1], dtype=np.int8).astype(bool)
    flat = np.frombuffer(body, dtype=np.uint8)[inside].view(index).astype(np.int64)
    return np.split(flat, np.cumsum(runs)[:-1]), at


def _polygon_faces(vertices: np.ndarray, polygons: list[NDArray[np.int64]]) -> NDArray[np.int64]:
    from game.assets.polygons import triangulate

    counts = np.array([len(p) for p in polygons], dtype=np.int64)
    keep = counts >= 3
    corners = np.concatenate([p for p, k in zip(polygons, keep, strict=True) if k])
    if corners.min(initial=0) < 0 or corners.max(initial=0) >= len(vertices):
        return corners[: 3 * (len(corners) // 3)].reshape(-1, 3)  # refused later, by index
    tri, _ = triangulate(vertices, corners, counts[keep])
    faces: NDArray[np.int64] = corners[tri]  # numpy types fancy indexing as Any
    return faces


def _strip_faces(strips: list[NDArray[np.int64]]) -> NDArray[np.int64]:
    """Triangles of triangle strips (-1 restarts a strip); every other one is reversed so
    all keep the first triangle's winding; triangles with a repeated vertex are dropped."""
    out = []
    for strip in strips:
        for run in np.split(strip, np.flatnonzero(strip < 0)):
            run = run[run >= 0]
            if len(run) < 3:
                continue
            i = np.arange(len(run) - 2)
            tri = np.stack([run[i], run[i + 1], run[i + 2]], axis=1)
            odd = i % 2 == 1
            tri[odd] = tri[odd][:, [1, 0, 2]]
            out.append(tri)
    return np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)


# --- OFF -----------------------------------------------------------------------------------


def _off(file: Path, data: bytes) -> RawMesh:
    from trimesh.exchange import off

    text = as_utf8(data)
    words = text.split(None, 1)
    if not words or b"OFF" not in words[0].upper():  # OFF, COFF, NOFF, STOFF, ...
        raise AssetError(file, "not an OFF file: it does not start with 'OFF'")
    return RawMesh([_part_of(off.load_off(io.BytesIO(text)))])


def _part_of(kwargs: dict[str, Any]) -> RawPart:
    """A part from trimesh's loader keyword arguments (vertices, faces, vertex_normals)."""
    vertices = np.asarray(kwargs.get("vertices", np.zeros((0, 3))), dtype=np.float64)
    faces = np.asarray(kwargs.get("faces", np.zeros((0, 3))), dtype=np.int64).reshape(-1, 3)
    normals = kwargs.get("vertex_normals")
    normals = None if normals is None else np.asarray(normals, dtype=np.float64)
    return RawPart(vertices, faces, normals, _uvs(kwargs.get("visual")))


def _uvs(visual: object) -> NDArray[np.float64] | None:
    """The UVs of trimesh's texture visuals (None for colour visuals, or none at all)."""
    uv = getattr(visual, "uv", None) if getattr(visual, "kind", None) == "texture" else None
    return None if uv is None else np.asarray(uv, dtype=np.float64)


# --- glTF, GLB, 3MF ------------------------------------------------------------------------


def _gltf(file: Path, data: bytes) -> RawMesh:
    if file.suffix.lower() == ".glb":
        _check_glb(file, data)
    elif data.lstrip()[:1] != b"{":
        raise AssetError(file, "not a glTF file: expected JSON starting with '{'")
    else:
        data = as_utf8(data)
    return _scene_file(file, data)


def _check_glb(file: Path, data: bytes) -> None:
    """GLB's 12-byte header and chunk headers against the file's real size."""
    if len(data) < 20 or data[:4] != b"glTF":
        raise AssetError(file, "not a GLB file: it does not start with 'glTF'")
    version, length = struct.unpack("<II", data[4:12])
    if version != 2:
        raise AssetError(file, f"GLB version {version}, expected 2")
    if length > len(data):
        raise AssetError(
            file, f"truncated: the GLB header says {length:,} bytes, the file has {len(data):,}"
        )
    at = 12
    while at + 8 <= length:
        size, kind = struct.unpack("<I4s", data[at : at + 8])
        if at + 8 + size > length:
            what = {b"JSON": "JSON", b"BIN\0": "binary"}.get(kind, "a")
            raise AssetError(
                file,
                f"truncated: the GLB's {what} chunk needs {size:,} bytes at offset {at + 8:,}, "
                f"the file has {length - at - 8:,} left",
            )
        at += 8 + size


def _scene_file(file: Path, data: bytes) -> RawMesh:
    """glTF, GLB or 3MF through trimesh's scene loader; transforms applied part by part."""
    import trimesh

    resolver = _resolver_type()(str(file))
    kind = file.suffix.lower().lstrip(".")
    # Unprocessed (glTF's meshes are anyway): processing drops a NaN vertex and its faces
    # without a word, where `prepare` names it; a 3MF with none is processed as before.
    try:
        scene = trimesh.load_scene(
            io.BytesIO(data), file_type=kind, resolver=resolver, process=False
        )
    except Exception:
        # Buffers are read first: a file it names that is missing is one. (trimesh asks
        # for a "model.gltf" when a .gltf is not JSON: that one is no file it names.)
        if resolver.missing and (kind != "gltf" or _is_json(data)):
            name, problem = resolver.missing[0]
            raise AssetError(file, f"{name!r}, a file it names, is {problem}") from None
        raise
    for mesh in scene.geometry.values() if kind == "3mf" else ():
        if isinstance(mesh, trimesh.Trimesh) and np.isfinite(mesh.vertices).all():
            mesh.process()
    # Every buffer was read: what is missing is a texture.
    notes = [f"texture {n!r} is {why}: its parts keep their colour" for n, why in resolver.missing]
    metres = _metres_per_unit(scene, notes)
    order = {name: i for i, name in enumerate(scene.geometry)}  # the file's mesh order
    nodes = sorted(scene.graph.nodes_geometry, key=lambda n: (order.get(scene.graph[n][1]), n))
    parts: list[RawPart] = []
    for node in nodes:
        matrix, name = scene.graph[node]
        mesh = scene.geometry.get(name)
        if not isinstance(mesh, trimesh.Trimesh) or not len(mesh.faces):
            continue
        matrix = np.diag([metres, metres, metres, 1.0]) @ np.asarray(matrix, dtype=np.float64)
        parts.append(_placed_part(file, mesh, matrix, len(parts), notes))
    if not parts:
        raise AssetError(file, "not a mesh: the file has no triangles")
    return RawMesh(parts, notes)


def _is_json(data: bytes) -> bool:
    try:
        json.loads(data)
    except ValueError:  # JSONDecodeError and UnicodeDecodeError both are
        return False
    return True


@functools.cache
def _resolver_type() -> type:
    import trimesh

    class Resolver(trimesh.resolvers.FilePathResolver):
        """trimesh's resolver of the files a glTF names, keeping those it could not read
        and why (trimesh fails on a missing buffer as if the .gltf were corrupt, and
        leaves a missing texture out without a word)."""

        def __init__(self, source: str) -> None:
            super().__init__(source)
            self.missing: list[tuple[str, str]] = []

        def get(self, name: str) -> bytes:
            try:
                data: bytes = super().get(name)
            except FileNotFoundError:
                self.missing.append((name, f"not found in {self.parent}"))
                raise
            except ValueError:  # trimesh 5 reads nothing outside the file's folder
                self.missing.append((name, f"outside {self.parent}, the only folder read"))
                raise
            except OSError as exc:
                self.missing.append((name, f"unreadable ({exc.strerror or exc})"))
                raise
            return data

    return Resolver


def _metres_per_unit(scene: object, notes: list[str]) -> float:
    """Files that state their unit (3MF: millimetres by default) are read in metres."""
    from trimesh.units import unit_conversion

    units = getattr(scene, "units", None)
    if not units or units in ("m", "meter", "meters", "metre", "metres"):
        return 1.0
    try:
        factor = float(unit_conversion(units, "meters"))
    except (ValueError, KeyError, TypeError):
        notes.append(f"unknown unit {units!r}: read as metres")
        return 1.0
    notes.append(f"units: {units}, scaled to metres")
    return factor


def _placed_part(
    file: Path, mesh: object, matrix: np.ndarray, index: int, notes: list[str]
) -> RawPart:
    vertices = np.asarray(mesh.vertices, dtype=np.float64)  # type: ignore[attr-defined]
    faces = np.asarray(mesh.faces, dtype=np.int64)  # type: ignore[attr-defined]
    linear, shift = matrix[:3, :3], matrix[:3, 3]
    positions = vertices @ linear.T + shift
    normals = None
    cache = getattr(mesh, "_cache", {})
    if "vertex_normals" in cache:  # set only when the file had normals
        n = np.asarray(cache["vertex_normals"], dtype=np.float64)
        if n.shape == vertices.shape:
            # The inverse transpose: (M^-1)^T applied to rows is n @ M^-1.
            normals = n @ (np.linalg.inv(linear) if np.linalg.det(linear) else linear.T)
    if np.linalg.det(linear) < 0:  # a mirroring transform turns the winding inside out
        faces = faces[:, [0, 2, 1]]
    visual = getattr(mesh, "visual", None)
    uvs = _uvs(visual)
    if uvs is not None and uvs.shape != (len(vertices), 2):
        uvs = None
    material = materials.from_trimesh(visual, file, index, notes)
    name = str(getattr(mesh, "metadata", {}).get("name", "") or "")
    return RawPart(positions, faces, normals, uvs, material, name)
