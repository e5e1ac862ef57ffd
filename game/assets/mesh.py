"""Load a mesh file into render-ready arrays: triangles, unit normals, UVs, centred and sized.

Reading is `meshfiles` (per format), cleaning `cleanup` (orientation, normals, UVs), turning
and fitting `placement`; shadow casters of large meshes are decimated here (`decimate`). The
renderer calls `load_mesh` per entity per frame if it likes: results are cached by (resolved
path, modification time, file size, size, lod, placement). Every problem with a file becomes
`AssetError(file, problem)`; no trimesh or numpy traceback reaches the user.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from pathlib import Path

import numpy as np

from game.assets import SHIPPED_CASTERS, SUFFIXES, meshgen, meshops
from game.assets.cleanup import CREASE_DEGREES, Arrays, Prepared, prepare
from game.assets.image import cached, file_stamp, frozen
from game.assets.meshdata import Lod, MeshData, MeshPart
from game.assets.meshfiles import read_mesh
from game.assets.objfile import read_obj
from game.assets.placement import Fit, Placement, fit_scale
from game.errors import AssetError

__all__ = ["Lod", "MeshData", "MeshPart"]  # the results, re-exported for the renderer

Size = tuple[float, float, float]

#: More triangles than this is refused: it would stall a CPU rasterizer for seconds a frame.
MAX_TRIANGLES = 2_000_000
#: Larger files are refused before parsing (a 2M-triangle OBJ with UVs is about 150 MB).
MAX_FILE_BYTES = 512 * 1024 * 1024
#: Shadow-caster meshes above this many triangles are decimated.
CASTER_MAX_TRIANGLES = 2_000
#: Board roundings smaller than this fraction of the longest side are left sharp.
SHARP_FRACTION = 2e-3
#: Results kept in the in-memory cache (least recently used dropped first).
CACHE_ENTRIES = 128
#: What a folder given as a mesh file is told to be instead.
MESH_FILES = f"a mesh file ({', '.join(SUFFIXES)})"
#: What the loader did before placement existed: the file's axes, each axis stretched.
DEFAULT_PLACEMENT = Placement()


#: (stamp, scale, lod, placement), or ("board", scale, corner radius, lod) -> result.
_RESULTS: OrderedDict[tuple[object, ...], MeshData] = OrderedDict()
_PREPARED: OrderedDict[tuple[str, int, int], Prepared] = OrderedDict()


def load_mesh(
    path: Path | str,
    size: Size | None = None,
    lod: Lod = "full",
    placement: Placement = DEFAULT_PLACEMENT,
) -> MeshData:
    """Load `path`, turn it by `placement` (up axis, rotation), centre it on its bounding box
    and, if `size` is given, fit it to `size` (x, y, z) as `placement.fit` says: by default
    each axis is stretched to exactly `size`. `lod="caster"` gives a low-poly variant for
    shadow passes (see `caster_mesh`). A repeated call returns the same object until the
    file changes."""
    file = Path(path).expanduser()
    scale = _check_size(file, size)
    stamp = file_stamp(file, MESH_FILES)

    def make() -> MeshData:
        prepared = _prepared(file, stamp) if lod == "full" else _caster(file, stamp)
        return _finish(prepared, file, scale, lod, placement)

    return cached(_RESULTS, (stamp, scale, lod, placement), make, CACHE_ENTRIES)


def check_mesh(path: Path | str) -> tuple[str, ...]:
    """Parse and clean `path` as `load_mesh` does, raising `AssetError` if it cannot be
    used; returns the loader's notes. The parsed file is cached, so a later `load_mesh`
    of it (any size, placement or level of detail) does not parse it again: this is how a
    scene's meshes are validated at load without costing the renderer a second parse."""
    file = Path(path).expanduser()
    return _prepared(file, file_stamp(file, MESH_FILES)).notes


def caster_mesh(
    path: Path | str, size: Size | None = None, placement: Placement = DEFAULT_PLACEMENT
) -> MeshData:
    """A low-poly stand-in for shadow passes, same bounds as `load_mesh(path, size)` (for a
    rotation that is not a quarter turn, within them).

    The shipped ball becomes an icosphere (320 triangles), the shipped board a rounded box
    with coarse roundings, the rod a 6-sided prism; any other mesh is returned unchanged up
    to 2,000 triangles and decimated by quadric edge collapse above that (a closed mesh
    stays closed).
    """
    return load_mesh(path, size, lod="caster", placement=placement)


def rounded_board(size: Size, corner_radius: float, lod: Lod = "full") -> MeshData:
    """A board generated for this exact size and corner radius, instead of stretching the
    shipped board.obj (whose roundings are right only at the default 1.0 x 0.06 x 0.4 m).

    Its cross-section in x-y is the physics collider's rounded rectangle (`meshgen.
    profile_board`: the radius held to 0.49 of the thickness and length as the collider's
    is); a radius under 0.2 % of the longest side (0 included) gives a plain box.
    Same conventions as `load_mesh` (length x, thickness y, depth z, centred).
    """
    source = Path(f"<rounded board r={corner_radius:g}>")
    scale = _check_size(source, size)
    key = ("board", scale, float(corner_radius), lod)
    return cached(_RESULTS, key, lambda: _board(source, scale, corner_radius, lod), CACHE_ENTRIES)


def _board(source: Path, scale: Size | None, corner_radius: float, lod: Lod) -> MeshData:
    assert scale is not None
    r = meshgen.board_radius(scale, corner_radius)
    segments = (6, 4) if lod == "full" else (1, 1)
    if r < SHARP_FRACTION * max(scale):  # too small to see, and below the weld tolerance
        g = meshgen.box_projected(meshgen.box(scale), np.asarray(scale))
    else:
        g = meshgen.profile_board(scale, r, *segments)
    return _finish(_one_part(g, (), "board", True), source, scale, lod, DEFAULT_PLACEMENT)


def clear_cache() -> None:
    """Forget every cached mesh (tests; a file edited within the clock's resolution)."""
    _RESULTS.clear()
    _PREPARED.clear()


def _check_size(file: Path, size: Size | None) -> Size | None:
    if size is None:
        return None
    try:
        values = tuple(float(v) for v in size)
    except (TypeError, ValueError):
        raise AssetError(file, f"requested size {size!r} is not three numbers") from None
    if len(values) != 3 or not all(math.isfinite(v) and v > 0 for v in values):
        raise AssetError(file, f"requested size {size!r} must be three positive numbers")
    return values


def _prepared(file: Path, stamp: tuple[str, int, int]) -> Prepared:
    return cached(_PREPARED, stamp, lambda: _prepare(file, stamp[2]), CACHE_ENTRIES)


def _prepare(file: Path, file_bytes: int) -> Prepared:
    if file_bytes > MAX_FILE_BYTES:
        raise AssetError(
            file,
            f"file is {file_bytes / 2**20:.0f} MB, more than the "
            f"{MAX_FILE_BYTES // 2**20} MB a mesh may have",
        )
    return prepare(file, read_mesh(file, MAX_TRIANGLES), MAX_TRIANGLES)


def _caster(file: Path, stamp: tuple[str, int, int]) -> Prepared:
    full = _prepared(file, stamp)
    shipped = _SHIPPED_CASTERS.get(Path(stamp[0]))
    if shipped is not None:  # written exactly by tools/make_assets.py: used as read
        (g,) = read_obj(shipped, shipped.read_bytes(), MAX_TRIANGLES).parts
        assert g.normals is not None and g.uvs is not None
        pos, normals, uvs, faces = g.positions, g.normals, g.uvs, g.faces
        note = f"caster: shipped low-poly stand-in, {len(faces)} triangles"
    elif len(full.faces) <= CASTER_MAX_TRIANGLES:
        return full
    else:
        pos, faces = decimate(full.positions, full.faces, CASTER_MAX_TRIANGLES)
        pos, normals, faces, _ = meshops.smooth_normals(pos, faces, CREASE_DEGREES)
        pos, normals, uvs, faces = meshops.dedupe_vertices(*meshops.box_uvs(pos, normals, faces))
        note = f"caster: {len(full.faces)} -> {len(faces)} triangles by quadric decimation"
    pos, normals = _fit_box(pos, normals, full.positions)
    return _one_part((pos, normals, uvs, faces), (*full.notes, note), "caster", False)


def _one_part(mesh: Arrays, notes: tuple[str, ...], name: str, file_uvs: bool) -> Prepared:
    """A made mesh (a board, a stand-in: positions, normals, uvs, faces) as one part, closed
    as its edges say."""
    pos, normals, uvs, faces = mesh
    part = MeshPart(0, len(faces), None, name, file_uvs)
    return Prepared(pos, normals, uvs, faces, meshops.is_closed(pos, faces), notes, (part,))


def _fit_box(
    pos: np.ndarray, normals: np.ndarray, target: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Map a stand-in's bounding box onto the full mesh's, so both share bounds exactly."""
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    t_lo, t_hi = target.min(axis=0), target.max(axis=0)
    factor = fit_scale(hi - lo, t_hi - t_lo, Fit.STRETCH)
    n = normals / np.where(factor > 0, factor, 1.0)
    return (
        (pos - (lo + hi) / 2) * factor + (t_lo + t_hi) / 2,
        n / np.linalg.norm(n, axis=1, keepdims=True),
    )


_SHIPPED_CASTERS = {full.resolve(): caster for full, caster in SHIPPED_CASTERS.items()}


def _finish(p: Prepared, file: Path, size: Size | None, lod: Lod, placement: Placement) -> MeshData:
    pos, normals = p.positions, p.normals
    if placement.z_up(file.suffix) or any(placement.rotate):
        turn = placement.matrix(file.suffix)
        pos, normals = pos @ turn.T, normals @ turn.T
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    centre = (lo + hi) / 2
    scale = fit_scale(hi - lo, size, placement.fit)
    normals = normals / scale  # inverse-transpose of a diagonal scale
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return MeshData(
        positions=frozen((pos - centre) * scale, np.float32),
        normals=frozen(normals, np.float32),
        uvs=frozen(p.uvs, np.float32),
        indices=frozen(p.faces, np.uint32),
        closed=p.closed,
        bounds=(
            frozen((lo - centre) * scale, np.float32),
            frozen((hi - centre) * scale, np.float32),
        ),
        source=file,
        lod=lod,
        notes=p.notes,
        parts=p.parts,
    )


# --- shadow casters by quadric decimation --------------------------------------------------

#: fast-simplification's aggressiveness, tried in turn until the result adds no
#: non-manifold or boundary edges (a sheet thinner than the collapsed edges can fold at 7).
AGGRESSION = (7.0, 5.0, 3.0)


def decimate(
    positions: np.ndarray, faces: np.ndarray, max_triangles: int
) -> tuple[np.ndarray, np.ndarray]:
    """(positions, faces) of at most about `max_triangles` triangles; the input, welded,
    when it is already that small. Output faces keep the input's winding.

    Quadric edge collapse (fast-simplification, Garland & Heckbert 1997) keeps topology:
    vertex clustering on a grid snaps thin features (a bunny's ear) into non-manifold fans
    that show as holes, where collapsing one edge at a time keeps a closed surface closed;
    where a very thin part still folds, a gentler pass is tried. Boundaries of open meshes
    are kept in place, so their outline does not shrink, unless the border alone has more
    edges than the budget (a big open grid): then it is simplified too. Seams (vertices
    split for UVs or hard edges) are welded first, or the decimator would tear the surface
    apart along them.
    """
    import fast_simplification  # type: ignore[import-untyped]

    keep, compact = meshops.unique1d(meshops.weld_ids(positions), return_inverse=True)
    pos = positions[keep]
    tri = compact.reshape(-1)[faces]
    tri = tri[(tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])]
    if len(tri) <= max_triangles:
        return pos, tri
    before = _defects(tri)
    best: tuple[tuple[bool, bool, tuple[int, int]], np.ndarray, np.ndarray] | None = None
    # A border with more edges than the budget cannot be kept: do not try.
    for keep_border in (True, False) if before[1] < max_triangles // 2 else (False,):
        for aggression in AGGRESSION:
            out_pos, out_tri = fast_simplification.simplify(
                np.ascontiguousarray(pos, dtype=np.float64),
                np.ascontiguousarray(tri, dtype=np.int32),
                target_count=max_triangles,
                agg=aggression,
                preserve_border=keep_border,
            )
            out_tri = np.asarray(out_tri, dtype=np.int64)
            over = len(out_tri) > max_triangles
            defects = _defects(out_tri)
            worse = defects[0] > before[0] or defects[1] > before[1]
            score = (over, worse, defects)
            if best is None or score < best[0]:
                best = (score, out_pos, out_tri)
            # Over: a gentler pass removes less, only freeing the border can help. Neither
            # over nor worse: this is the best score so far, and good enough.
            if over or not worse:
                break
        if not (over or worse):
            break
    assert best is not None
    _, out_pos, out_tri = best
    used, remap = meshops.unique1d(out_tri.reshape(-1), return_inverse=True)
    return np.asarray(out_pos, dtype=np.float64)[used], remap.reshape(-1, 3)


def _defects(faces: np.ndarray) -> tuple[int, int]:
    """(non-manifold edges, boundary edges): what a stand-in must not add."""
    topo = meshops.topology(faces)
    return topo.nonmanifold_edges, topo.boundary_edges
