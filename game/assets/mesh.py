"""Load a mesh file into render-ready arrays: triangles, unit normals, UVs, centred and sized.

The renderer calls `load_mesh` per entity per frame if it likes: results are cached by
(resolved path, modification time, file size, size, lod). Every problem with a file becomes
`AssetError(file, problem)`; no trimesh or numpy traceback reaches the user.
"""

from __future__ import annotations

import logging
import math
import os
import warnings
from collections import OrderedDict
from collections.abc import Callable, Iterator
from contextlib import contextmanager, suppress
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from game.assets import BALL_MESH, BOARD_MESH, MOUNT_MESH, ROD_MESH, meshgen, meshops
from game.assets.decimate import cluster_decimate
from game.assets.filecache import file_stamp, remember
from game.errors import AssetError

Lod = Literal["full", "caster"]
Size = tuple[float, float, float]

#: More triangles than this is refused: it would stall a CPU rasterizer for seconds a frame.
MAX_TRIANGLES = 2_000_000
#: Larger files are refused before parsing (a 2M-triangle OBJ with UVs is about 150 MB).
MAX_FILE_BYTES = 512 * 1024 * 1024
#: OBJ files at least this large have their face lines counted before parsing.
PRECOUNT_BYTES = 16 * 2**20
#: Shadow-caster meshes above this many triangles are decimated.
CASTER_MAX_TRIANGLES = 2_000
#: Faces meeting at a sharper angle than this keep a hard edge when normals are computed.
CREASE_DEGREES = 60.0
#: Board roundings smaller than this fraction of the longest side are left sharp.
SHARP_FRACTION = 2e-3
#: Results kept in the in-memory cache (least recently used dropped first).
CACHE_ENTRIES = 128
#: What a folder given as a mesh file is told to be instead.
MESH_FILES = "a mesh file (.obj, .stl, .ply, .glb, .off)"


@dataclass(frozen=True, eq=False)
class MeshData:
    """A triangle mesh ready for a vertex buffer; arrays are read-only and C-contiguous.

    positions (N,3) float32 metres, centred on the bounding-box centre; normals (N,3) float32
    unit length, outward for closed meshes; uvs (N,2) float32 (v up: (0,0) is the image's
    bottom-left as `load_image` lays it out); indices (M,3) uint32, counter-clockwise seen
    from outside. `closed` is True when the surface is watertight and consistently wound, so
    back faces can be culled. `bounds` is (min, max) after centring and scaling.
    """

    positions: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray
    indices: np.ndarray
    closed: bool
    bounds: tuple[np.ndarray, np.ndarray]
    source: Path
    lod: Lod = "full"
    notes: tuple[str, ...] = field(default=())

    @property
    def vertex_count(self) -> int:
        return int(self.positions.shape[0])

    @property
    def triangle_count(self) -> int:
        return int(self.indices.shape[0])

    def interleaved(self) -> np.ndarray:
        """(N, 8) float32 rows of position xyz, normal xyz, uv: one buffer, stride 32 bytes."""
        return np.ascontiguousarray(
            np.hstack([self.positions, self.normals, self.uvs]), dtype=np.float32
        )


@dataclass
class _Prepared:
    """A cleaned mesh before centring and scaling (float64, int64)."""

    positions: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray
    faces: np.ndarray
    closed: bool
    notes: tuple[str, ...]


_RESULTS: OrderedDict[tuple, MeshData] = OrderedDict()
_PREPARED: OrderedDict[tuple, _Prepared] = OrderedDict()
#: (path as given, size as given, lod) -> (mtime_ns, bytes, result): skips resolve().
_QUICK: OrderedDict[tuple, tuple[int, int, MeshData]] = OrderedDict()


def load_mesh(path: Path | str, size: Size | None = None, lod: Lod = "full") -> MeshData:
    """Load `path`, centre it on its bounding box and, if `size` is given, scale each axis so
    the extents are exactly `size` (x, y, z). `lod="caster"` gives a low-poly variant for
    shadow passes (see `caster_mesh`). A repeated call costs one `stat` (a few microseconds)
    and returns the same object until the file changes."""
    quick = _quick_hit(path, size, lod)
    if quick is not None:
        return quick
    file = Path(path).expanduser()
    scale = _check_size(file, size)
    if lod not in ("full", "caster"):
        raise AssetError(file, f"unknown level of detail {lod!r}, expected 'full' or 'caster'")
    stamp = file_stamp(file, MESH_FILES)
    key = (stamp, scale, lod)
    hit = _RESULTS.get(key)
    if hit is None:
        prepared = _prepared(file, stamp) if lod == "full" else _caster(file, stamp)
        hit = _finish(prepared, file, scale, lod)
        remember(_RESULTS, key, hit, CACHE_ENTRIES)
    else:
        _RESULTS.move_to_end(key)
    with suppress(TypeError):  # a size given as a list is unhashable: no quick path
        remember(_QUICK, (os.fspath(path), size, lod), (stamp[1], stamp[2], hit), CACHE_ENTRIES)
    return hit


def _quick_hit(path: Path | str, size: object, lod: str) -> MeshData | None:
    """The last result for exactly these arguments, if the file's stamp is unchanged."""
    try:
        entry = _QUICK.get((os.fspath(path), size, lod))
        if entry is None:
            return None
        info = os.stat(path)
    except (OSError, TypeError):  # unhashable size, missing file: take the slow path
        return None
    mtime, length, result = entry
    return result if (info.st_mtime_ns, info.st_size) == (mtime, length) else None


def caster_mesh(path: Path | str, size: Size | None = None) -> MeshData:
    """A low-poly stand-in for shadow passes, same bounds as `load_mesh(path, size)`.

    The shipped ball becomes an icosphere (320 triangles), the shipped board a rounded box
    with coarse roundings, the rod an 8-sided prism; any other mesh is returned unchanged up
    to 2,000 triangles and vertex-cluster decimated above that.
    """
    return load_mesh(path, size, lod="caster")


def rounded_board(size: Size, corner_radius: float, lod: Lod = "full") -> MeshData:
    """A board generated for this exact size and corner radius, instead of stretching the
    shipped board.obj (whose roundings are right only at the default 1.0 x 0.06 x 0.4 m).

    Edges round by min(0.6 corner_radius, 0.4 thickness); a corner radius under 0.2 % of the
    longest side (0 included) gives a plain box.
    Same conventions as `load_mesh` (length x, thickness y, depth z, centred).
    """
    source = Path(f"<rounded board r={corner_radius:g}>")
    scale = _check_size(source, size)
    if not (math.isfinite(corner_radius) and corner_radius >= 0):
        raise AssetError(source, "corner_radius must be a finite number >= 0")
    key = ("board", scale, float(corner_radius), lod)
    hit = _RESULTS.get(key)
    if hit is not None:
        _RESULTS.move_to_end(key)
        return hit
    assert scale is not None
    r = min(corner_radius, 0.499 * min(scale[0], scale[2]))
    segments = (6, 4) if lod == "full" else (1, 1)
    if r < SHARP_FRACTION * max(scale):  # too small to see, and below the weld tolerance
        g = meshgen.box_projected(meshgen.box(scale), np.asarray(scale))
    else:
        g = meshgen.rounded_box(scale, r, min(0.6 * r, 0.4 * scale[1]), *segments)
    prepared = _Prepared(
        g.positions, g.normals, g.uvs, g.faces, meshops.is_closed(g.positions, g.faces), ()
    )
    result = _finish(prepared, source, scale, lod)
    remember(_RESULTS, key, result, CACHE_ENTRIES)
    return result


def clear_cache() -> None:
    """Forget every cached mesh (tests; a file edited within the clock's resolution)."""
    _RESULTS.clear()
    _PREPARED.clear()
    _QUICK.clear()


def _check_size(file: Path, size: Size | None) -> Size | None:
    if size is None:
        return None
    try:
        values = tuple(float(v) for v in size)
    except (TypeError, ValueError):
        raise AssetError(file, f"requested size {size!r} is not three numbers") from None
    if len(values) != 3 or not all(math.isfinite(v) and v > 0 for v in values):
        raise AssetError(file, f"requested size {size!r} must be three positive numbers")
    return values  # type: ignore[return-value]


def _prepared(file: Path, stamp: tuple[str, int, int]) -> _Prepared:
    hit = _PREPARED.get(stamp)
    if hit is None:
        hit = _prepare(file, stamp[2])
        remember(_PREPARED, stamp, hit, CACHE_ENTRIES)
    return hit


def _caster(file: Path, stamp: tuple[str, int, int]) -> _Prepared:
    full = _prepared(file, stamp)
    shipped = _SHIPPED_CASTERS.get(Path(stamp[0]))
    if shipped is not None:
        g = shipped()
        pos, normals, uvs, faces = g.positions, g.normals, g.uvs, g.faces
        note = f"caster: shipped low-poly stand-in, {len(faces)} triangles"
    elif len(full.faces) <= CASTER_MAX_TRIANGLES:
        return full
    else:
        pos, faces = cluster_decimate(full.positions, full.faces, CASTER_MAX_TRIANGLES)
        pos, normals, faces, _ = meshops.smooth_normals(pos, faces, CREASE_DEGREES)
        pos, normals, uvs, faces = meshops.box_uvs(pos, normals, faces)
        pos, normals, uvs, faces = meshops.dedupe_vertices(pos, normals, uvs, faces)
        note = f"caster: {len(full.faces)} -> {len(faces)} triangles by vertex clustering"
    pos, normals = _fit_box(pos, normals, full.positions)
    return _Prepared(pos, normals, uvs, faces, meshops.is_closed(pos, faces), (*full.notes, note))


def _fit_box(
    pos: np.ndarray, normals: np.ndarray, target: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Map a stand-in's bounding box onto the full mesh's, so both share bounds exactly."""
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    t_lo, t_hi = target.min(axis=0), target.max(axis=0)
    span = hi - lo
    factor = np.where(span > 0, (t_hi - t_lo) / np.where(span > 0, span, 1.0), 1.0)
    n = normals / np.where(factor > 0, factor, 1.0)
    return (
        (pos - (lo + hi) / 2) * factor + (t_lo + t_hi) / 2,
        n / np.linalg.norm(n, axis=1, keepdims=True),
    )


_SHIPPED_CASTERS: dict[Path, Callable[[], meshgen.Geometry]] = {
    BALL_MESH.resolve(): meshgen.ball_caster,
    BOARD_MESH.resolve(): meshgen.board_caster,
    ROD_MESH.resolve(): meshgen.rod_caster,
    MOUNT_MESH.resolve(): meshgen.mount_caster,
}


def _finish(p: _Prepared, file: Path, size: Size | None, lod: Lod) -> MeshData:
    lo = p.positions.min(axis=0)
    hi = p.positions.max(axis=0)
    centre = (lo + hi) / 2
    extent = hi - lo
    scale = np.ones(3)
    if size is not None:
        # A flat axis (a plane) cannot be stretched: it stays flat.
        scale = np.where(extent > 0, np.asarray(size) / np.where(extent > 0, extent, 1), 1.0)
    positions = (p.positions - centre) * scale
    normals = p.normals / scale  # inverse-transpose of a diagonal scale
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    bounds = (
        _frozen((lo - centre) * scale, np.float32),
        _frozen((hi - centre) * scale, np.float32),
    )
    return MeshData(
        positions=_frozen(positions, np.float32),
        normals=_frozen(normals, np.float32),
        uvs=_frozen(p.uvs, np.float32),
        indices=_frozen(p.faces, np.uint32),
        closed=p.closed,
        bounds=bounds,
        source=file,
        lod=lod,
        notes=p.notes,
    )


def _frozen(a: np.ndarray, dtype: type) -> np.ndarray:
    out = np.ascontiguousarray(a, dtype=dtype)
    out.setflags(write=False)
    return out


# --- reading ------------------------------------------------------------------------------


@dataclass
class _Raw:
    positions: np.ndarray
    faces: np.ndarray
    normals: np.ndarray | None
    uvs: np.ndarray | None


def _prepare(file: Path, file_bytes: int) -> _Prepared:
    if file_bytes == 0:
        raise AssetError(file, "file is empty (0 bytes)")
    if file_bytes > MAX_FILE_BYTES:
        raise AssetError(
            file,
            f"file is {file_bytes / 2**20:.0f} MB, more than the "
            f"{MAX_FILE_BYTES // 2**20} MB a mesh may have",
        )
    raw = _read(file)
    return _clean(file, raw)


@contextmanager
def _quiet() -> Iterator[None]:
    """Silence trimesh's log chatter (missing .mtl, scipy fallbacks) and numpy warnings."""
    logger = logging.getLogger("trimesh")
    level = logger.level
    logger.setLevel(logging.CRITICAL)
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            yield
    finally:
        logger.setLevel(level)


def _read(file: Path) -> _Raw:
    import trimesh  # deferred: importing trimesh costs ~0.3 s and only loading needs it

    suffix = file.suffix.lower().lstrip(".")
    formats = set(trimesh.available_formats())
    if suffix not in formats:
        known = ", ".join(
            "." + f for f in sorted({"obj", "stl", "ply", "off", "glb", "gltf"} & formats)
        )
        raise AssetError(
            file,
            f"unsupported mesh format {file.suffix or '(no extension)'!r}, expected one of {known}",
        )
    if suffix == "obj":
        _check_obj_tail(file)
        _check_obj_face_count(file)
    try:
        with _quiet():
            loaded = trimesh.load(str(file), force=None, process=False)
            parts = _parts(loaded, trimesh)
            if not parts:
                raise AssetError(file, _why_empty(loaded, trimesh))
            return _concatenate(parts)
    except AssetError:
        raise
    except MemoryError:
        raise AssetError(file, "too large to load into memory") from None
    except Exception as exc:  # trimesh raises many types for bad files; report one message
        raise AssetError(
            file, f"cannot be read as a mesh (corrupt or truncated?): {type(exc).__name__}: {exc}"
        ) from None


def _parts(loaded: object, trimesh: object) -> list[_Raw]:
    if isinstance(loaded, trimesh.Scene):  # type: ignore[attr-defined]
        meshes = [g for g in loaded.dump(concatenate=False) if isinstance(g, trimesh.Trimesh)]  # type: ignore[attr-defined]
    elif isinstance(loaded, trimesh.Trimesh):  # type: ignore[attr-defined]
        meshes = [loaded]
    else:
        meshes = []
    return [_raw(m) for m in meshes if len(m.faces) > 0]


def _raw(m: object) -> _Raw:
    positions = np.asarray(m.vertices, dtype=np.float64)  # type: ignore[attr-defined]
    faces = np.asarray(m.faces, dtype=np.int64)  # type: ignore[attr-defined]
    if positions.ndim != 2 or positions.shape[1] != 3 or faces.ndim != 2 or faces.shape[1] != 3:
        raise ValueError(f"vertex array of shape {positions.shape}, faces {faces.shape}")
    if faces.min() < 0 or faces.max() >= len(positions):
        raise ValueError("a face refers to a vertex that does not exist")
    normals = None
    if "vertex_normals" in m._cache:  # type: ignore[attr-defined]  # only set when the file had them
        candidate = np.asarray(m.vertex_normals, dtype=np.float64)  # type: ignore[attr-defined]
        if candidate.shape == positions.shape:
            normals = candidate
    uvs = None
    visual = getattr(m, "visual", None)
    uv = getattr(visual, "uv", None) if getattr(visual, "kind", None) == "texture" else None
    if uv is not None:
        uv = np.asarray(uv, dtype=np.float64)
        if uv.shape == (len(positions), 2):
            uvs = uv
    return _Raw(positions, faces, normals, uvs)


def _concatenate(parts: list[_Raw]) -> _Raw:
    if len(parts) == 1:
        return parts[0]
    offsets = np.cumsum([0] + [len(p.positions) for p in parts[:-1]])
    positions = np.concatenate([p.positions for p in parts])
    faces = np.concatenate([p.faces + o for p, o in zip(parts, offsets, strict=True)])
    normals = (
        np.concatenate([p.normals for p in parts])  # type: ignore[misc]
        if all(p.normals is not None for p in parts)
        else None
    )
    uvs = (
        np.concatenate([p.uvs for p in parts])  # type: ignore[misc]
        if all(p.uvs is not None for p in parts)
        else None
    )
    return _Raw(positions, faces, normals, uvs)


def _why_empty(loaded: object, trimesh: object) -> str:
    if isinstance(loaded, trimesh.PointCloud):  # type: ignore[attr-defined]
        count = len(loaded.vertices)  # type: ignore[attr-defined]
        return f"no faces: {count} vertices but no triangles (truncated file?)"
    if isinstance(loaded, trimesh.Trimesh) and len(loaded.vertices):  # type: ignore[attr-defined]
        return f"no faces: {len(loaded.vertices)} vertices but no triangles"  # type: ignore[attr-defined]
    return "not a mesh: no vertices or faces found"


def _check_obj_tail(file: Path) -> None:
    """A file cut off mid-line leaves a partial last record that trimesh silently misreads."""
    try:
        with file.open("rb") as fh:
            fh.seek(0, 2)
            fh.seek(max(0, fh.tell() - 4096))
            tail = fh.read().decode("utf-8", errors="replace")
    except OSError as exc:
        raise AssetError(file, f"cannot be read ({exc.strerror or exc})") from None
    lines = [ln.strip() for ln in tail.splitlines() if ln.strip()]
    if not lines:
        return
    tokens = lines[-1].split()
    need = {"v": 4, "vn": 4, "vt": 2, "f": 4}.get(tokens[0])
    if need is None:
        return
    bad = len(tokens) < need
    if tokens[0] == "f":
        bad = bad or not all(_face_ref(t) for t in tokens[1:])
    else:
        try:
            [float(t) for t in tokens[1:]]
        except ValueError:
            bad = True
    if bad:
        raise AssetError(file, f"truncated: the last line {lines[-1][:40]!r} is incomplete")


def _check_obj_face_count(file: Path) -> None:
    """Refuse an OBJ with more face lines than MAX_TRIANGLES before trimesh parses it: a
    scan for "f " lines costs milliseconds, parsing millions of faces costs seconds. Files
    under PRECOUNT_BYTES parse in well under a second: they are left to the exact count."""
    count, tail = 0, b"\n"
    try:
        if file.stat().st_size < PRECOUNT_BYTES:
            return
        with file.open("rb") as fh:
            while chunk := fh.read(1 << 24):
                count += (tail + chunk).count(b"\nf ")
                tail = chunk[-2:]
    except OSError as exc:
        raise AssetError(file, f"cannot be read ({exc.strerror or exc})") from None
    if count > MAX_TRIANGLES:
        raise AssetError(
            file,
            f"at least {count:,} triangles, more than the "
            f"{MAX_TRIANGLES:,} allowed: simplify it in your modelling program",
        )


def _face_ref(token: str) -> bool:
    """One OBJ face corner: v, v/vt, v//vn or v/vt/vn, each index a (possibly negative) int."""
    parts = token.split("/")
    if len(parts) > 3 or not parts[0] or (len(parts) > 1 and not parts[-1]):
        return False
    return all(p == "" or p.lstrip("-").isdigit() for p in parts)


# --- cleaning -----------------------------------------------------------------------------


def _clean(file: Path, raw: _Raw) -> _Prepared:
    positions, faces = raw.positions, raw.faces
    if not np.all(np.isfinite(positions)):
        first = int(np.argwhere(~np.all(np.isfinite(positions), axis=1))[0, 0])
        raise AssetError(file, f"vertex {first + 1} has a NaN or infinite coordinate")
    if len(faces) > MAX_TRIANGLES:
        raise AssetError(
            file,
            f"{len(faces):,} triangles, more than the {MAX_TRIANGLES:,} "
            "allowed: simplify it in your modelling program",
        )
    notes: list[str] = []
    diag = float(np.linalg.norm(positions.max(axis=0) - positions.min(axis=0)))
    _, area = meshops.face_normals(positions, faces)
    repeated = (
        (faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2]) | (faces[:, 0] == faces[:, 2])
    )
    good = ~repeated & (area > 1e-12 * diag * diag)
    if not np.any(good):
        raise AssetError(file, f"all {len(faces)} triangles are degenerate (zero area)")
    if not np.all(good):
        notes.append(f"dropped {int((~good).sum())} degenerate triangles")
        faces = faces[good]
    positions, normals, faces, source = _normals(raw, positions, faces, notes)
    uvs = raw.uvs[source] if raw.uvs is not None else None
    if uvs is None or not np.all(np.isfinite(uvs)):
        positions, normals, uvs, faces = meshops.box_uvs(positions, normals, faces)
        notes.append("UVs generated by box projection")
    positions, normals, uvs, faces = meshops.dedupe_vertices(positions, normals, uvs, faces)
    closed = meshops.is_closed(positions, faces)
    if closed and meshops.signed_volume(positions, faces) < 0:
        faces = faces[:, [0, 2, 1]]
        notes.append("faces wound inside-out: flipped")
        if raw.normals is None:
            normals = -normals
    return _Prepared(positions, normals, uvs, faces, closed, tuple(notes))


def _normals(
    raw: _Raw, positions: np.ndarray, faces: np.ndarray, notes: list[str]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The file's normals made unit, or computed (creased smooth) where absent or unusable.

    Returns (positions, normals, faces, source) where source[i] is the input vertex that
    output vertex i came from (computing creased normals splits corners).
    """
    identity = np.arange(len(positions))
    if raw.normals is not None:
        n = raw.normals
        length = np.linalg.norm(n, axis=1)
        usable = np.isfinite(length) & (length > 1e-6)
        if np.all(usable[meshops.unique1d(faces)]):
            return positions, n / np.where(usable, length, 1.0)[:, None], faces, identity
        notes.append("some file normals were zero or NaN: recomputed all")
    else:
        notes.append(f"normals computed (smooth, crease {CREASE_DEGREES:g} degrees)")
    return meshops.smooth_normals(positions, faces, CREASE_DEGREES)
