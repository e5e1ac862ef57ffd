"""Wavefront OBJ reader: bytes to parts (one per material), numbers parsed by numpy in bulk.

Written for the files people have: any text encoding (keywords and numbers are ASCII, names
fall back to Latin-1), a UTF-8 byte-order mark, CRLF or CR line ends, tabs, `\\` line
continuations, relative (negative) indices, polygons of any shape (see `polygons`), parts
with and without UVs or normals in one file, and `mtllib`/`usemtl` materials. Bad lines are
reported by line number. Parsing 600k triangles takes a fraction of a second, where
trimesh's reader takes seconds.
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from game.assets import polygons
from game.assets.finders import file_problem
from game.assets.materials import Material, read_mtl
from game.assets.meshdata import RawMesh, RawPart
from game.assets.meshops import group_rows, unique1d, unique_rows
from game.assets.textfile import clean_bytes, decode_name, is_number
from game.errors import AssetError

#: Bytes a face line may hold on the fast path (digits, '-', '/', space, newline).
_FACE_BYTES = b"0123456789-/ \n"
#: Files at least this large have their face records counted against the limit before
#: parsing: a 2M-face file would take a second and a gigabyte to refuse afterwards.
PRECOUNT_BYTES = 16 * 2**20


@dataclass
class _Records:
    """All records of one kind, '\n'-joined with the keyword blanked out, and their lines."""

    blob: bytes
    lines: np.ndarray  # 1-based line number of each record

    @property
    def count(self) -> int:
        return len(self.lines)


@dataclass
class _Lines:
    v: _Records
    vt: _Records
    vn: _Records
    f: _Records
    #: (face records before it, material name) for each `usemtl`.
    usemtl: list[tuple[int, str]] = field(default_factory=list)
    mtllib: list[str] = field(default_factory=list)


@dataclass
class _Corners:
    """Face corners: raw 1-based (or negative) indices, 0 where a corner has none."""

    counts: np.ndarray  # corners per face record
    v: np.ndarray
    vt: np.ndarray
    vn: np.ndarray


def read_obj(file: Path, data: bytes, max_faces: int) -> RawMesh:
    """Parse OBJ bytes; raises AssetError naming `file` and, for bad records, the line."""
    data = clean_bytes(data)
    _check_tail(file, data)
    face_records = data.count(b"\nf ") if len(data) >= PRECOUNT_BYTES else 0
    if face_records > max_faces:
        raise AssetError(
            file,
            f"at least {face_records:,} faces, more than the {max_faces:,} triangles "
            "allowed: simplify it in your modelling program",
        )
    data = data.replace(b"\\\n", b" ")
    if data.startswith(b" ") or b"\n " in data:  # indented records
        data = re.sub(rb"(?m)^ +", b"", data)
    lines = _classify(data)
    notes: list[str] = []
    if not lines.f.count:
        if lines.v.count:
            raise AssetError(file, f"no faces: {lines.v.count} vertices but no triangles")
        raise AssetError(file, "not a mesh: no vertices or faces found")
    v = _numbers(file, lines.v, "v", 3, 3)
    vt = _numbers(file, lines.vt, "vt", 1, 2)
    vn = _numbers(file, lines.vn, "vn", 3, 3)
    corners = _faces_fast(lines.f) or _faces_slowly(file, lines.f)
    materials = _materials(file, lines.mtllib, notes)
    return RawMesh(_parts(file, v, vt, vn, corners, lines, materials, notes), notes)


# --- records -------------------------------------------------------------------------------


def _classify(data: bytes) -> _Lines:
    """Records by keyword, found with numpy: runs of same-kind lines are sliced out whole,
    only the few other lines (usemtl, mtllib, o, g, s, ...) are looked at one by one."""
    a = np.frombuffer(data + b"\0\0\0", np.uint8)
    ends = np.flatnonzero(a[: len(data)] == 10)
    starts = np.concatenate([[0], ends + 1])
    ends = np.concatenate([ends, [len(data)]])
    c0, c1, c2 = a[starts], a[starts + 1], a[starts + 2]
    space2 = (c2 == 32) | (starts + 2 >= ends)  # "vt" then a space or the end of the line
    kinds = {
        "v": (c0 == 118) & ((c1 == 32) | (starts + 1 >= ends)),
        "vt": (c0 == 118) & (c1 == 116) & space2,
        "vn": (c0 == 118) & (c1 == 110) & space2,
        "f": (c0 == 102) & ((c1 == 32) | (starts + 1 >= ends)),
    }
    records = {k: _records(data, starts, ends, m, k.encode()) for k, m in kinds.items()}
    out = _Lines(records["v"], records["vt"], records["vn"], records["f"])
    known = kinds["v"] | kinds["vt"] | kinds["vn"] | kinds["f"]
    other = np.flatnonzero(~known & (ends > starts) & (c0 != 35))  # 35: '#'
    faces_before = np.cumsum(kinds["f"]) - kinds["f"]
    for i in other:
        words = data[starts[i] : ends[i]].split(None, 1)
        if not words:
            continue
        rest = words[1] if len(words) > 1 else b""
        if words[0] == b"usemtl":
            out.usemtl.append((int(faces_before[i]), decode_name(rest)))
        elif words[0] == b"mtllib":
            out.mtllib.append(decode_name(rest))
    return out


def _records(
    data: bytes, starts: np.ndarray, ends: np.ndarray, mask: np.ndarray, keyword: bytes
) -> _Records:
    index = np.flatnonzero(mask)
    if not len(index):
        return _Records(b"", index + 1)
    cut = np.flatnonzero(np.diff(index) != 1)
    first = np.concatenate([[index[0]], index[cut + 1]])
    last = np.concatenate([index[cut], [index[-1]]])
    blob = b"\n".join(data[starts[i] : ends[j]] for i, j in zip(first, last, strict=True))
    # Blank the keywords: numbers hold no 'v' or 'f', so only keywords match. A record that
    # is the bare keyword keeps it, and fails to parse with its line number.
    return _Records(blob.replace(keyword + b" ", b" " * (len(keyword) + 1)), index + 1)


def _numbers(file: Path, rec: _Records, kind: str, need: int, keep: int) -> np.ndarray:
    """(records, keep) floats; records need `need` values, missing ones after that are 0."""
    if not rec.count:
        return np.zeros((0, keep))
    a = np.frombuffer(rec.blob, np.uint8)
    counts = _per_line(_word_starts(a), a, rec.count)
    values = _parse(rec.blob, np.float64)
    if values is None or len(values) != int(counts.sum()):
        return _numbers_slowly(file, rec, kind, need, keep)
    if np.all(counts == keep):
        return values.reshape(-1, keep)
    short = np.flatnonzero(counts < need)
    if len(short):
        raise AssetError(file, _short(kind, int(rec.lines[short[0]]), need))
    start = np.cumsum(counts) - counts
    take = np.minimum(np.arange(keep)[None, :], counts[:, None] - 1)
    out: NDArray[np.float64] = values[start[:, None] + take]  # numpy types fancy indexing Any
    out[np.arange(keep)[None, :] >= counts[:, None]] = 0.0
    return out


#: The number types a record's text is parsed into.
_Number = TypeVar("_Number", np.float64, np.int64)


def _parse(blob: bytes, dtype: type[_Number]) -> NDArray[_Number] | None:
    """Whitespace-separated numbers, or None if anything is not a number."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return np.fromstring(blob, dtype=dtype, sep=" ")
        except (ValueError, DeprecationWarning):
            return None


def _numbers_slowly(file: Path, rec: _Records, kind: str, need: int, keep: int) -> np.ndarray:
    """One record at a time, to name the line that is wrong (trailing comments allowed)."""
    out = np.zeros((rec.count, keep))
    for i, row in enumerate(rec.blob.split(b"\n")):
        words = row.split(b"#", 1)[0].split()
        try:
            values = [float(w) for w in words[:keep]]
        except ValueError:
            bad = next(w for w in words if not is_number(w))
            raise AssetError(
                file, f"line {rec.lines[i]}: {decode_name(bad)[:20]!r} is not a number"
            ) from None
        if len(words) < need:
            raise AssetError(file, _short(kind, int(rec.lines[i]), need))
        out[i, : len(values)] = values
    return out


#: What each kind of record is called: one, and many.
_NAMES = {
    "v": ("vertex", "vertices"),
    "vt": ("texture coordinate", "texture coordinates"),
    "vn": ("normal", "normals"),
}


def _short(kind: str, line: int, need: int) -> str:
    what = "a " + _NAMES[kind][0]
    wants = "u (and v)" if kind == "vt" else "x y z"
    return f"line {line}: {what} needs {wants}, at least {need} number{'s' * (need > 1)}"


def _word_starts(a: NDArray[np.uint8]) -> NDArray[np.bool_]:
    """True at the first byte of each space-separated word ('\n' also separates)."""
    sep: NDArray[np.bool_] = (a == 32) | (a == 10)  # numpy types array == int as Any
    first = ~sep
    first[1:] &= sep[:-1]
    return first


def _per_line(flags: np.ndarray, a: np.ndarray, rows: int) -> np.ndarray:
    """How many set `flags` each '\n'-separated line of `a` holds."""
    cuts = np.concatenate([[0], np.flatnonzero(a == 10) + 1, [len(a)]])
    return np.diff(np.searchsorted(np.flatnonzero(flags), cuts))[:rows]


# --- faces ---------------------------------------------------------------------------------


def _faces_fast(rec: _Records) -> _Corners | None:
    """All corners at once; None when any corner is malformed (the slow path names it) or
    a record holds anything but digits, '-', '/' and spaces."""
    blob = rec.blob
    if blob.translate(None, _FACE_BYTES):
        return None
    a = np.frombuffer(blob, np.uint8)
    if b"-" in blob and not _minus_ok(a):
        return None
    first = _word_starts(a)
    counts = _per_line(first, a, rec.count)
    if b"/" not in blob:  # v only: the common case for files without UVs or normals
        ints = _parse(blob, np.int64)
        if ints is None or len(ints) != int(counts.sum()):
            return None
        zero = np.zeros(len(ints), dtype=np.int64)
        return _Corners(counts, ints, zero, zero)
    starts = np.flatnonzero(first)
    slash = np.flatnonzero(a == 47)
    token = np.searchsorted(starts, slash, side="right") - 1  # the word each '/' is in
    slashes = np.bincount(token, minlength=len(starts))
    double = np.zeros(len(starts), dtype=bool)
    double[token[:-1][np.diff(slash) == 1]] = True
    if np.any(slashes > 2) or np.any(double & (slashes != 2)):
        return None
    has_vt = (slashes >= 1) & ~double
    has_vn = slashes == 2
    per = 1 + has_vt + has_vn
    ints = _parse(blob.replace(b"/", b" "), np.int64)
    if ints is None or len(ints) != int(per.sum()):
        return None
    at = np.cumsum(per) - per
    vt = np.where(has_vt, ints[np.minimum(at + 1, len(ints) - 1)], 0)
    vn = np.where(has_vn, ints[at + per - 1], 0)
    return _Corners(counts, ints[at], vt, vn)


def _minus_ok(a: np.ndarray) -> bool:
    """Every '-' starts a number: after a separator or '/', before a digit."""
    minus = np.flatnonzero(a == 45)
    before = np.where(minus > 0, a[np.maximum(minus - 1, 0)], 32)
    after = a[np.minimum(minus + 1, len(a) - 1)]
    return bool(np.all(np.isin(before, (32, 10, 47))) and np.all((after >= 48) & (after <= 57)))


def _faces_slowly(file: Path, rec: _Records) -> _Corners:
    counts, vs, vts, vns = [], [], [], []
    for i, row in enumerate(rec.blob.split(b"\n")):
        words = row.split(b"#", 1)[0].split()
        counts.append(len(words))
        for word in words:
            fields = word.split(b"/")
            try:
                if len(fields) > 3 or not fields[0] or (len(fields) > 1 and not fields[-1]):
                    raise ValueError
                vs.append(int(fields[0]))
                vts.append(int(fields[1]) if len(fields) > 1 and fields[1] else 0)
                vns.append(int(fields[2]) if len(fields) > 2 else 0)
            except ValueError:
                raise AssetError(
                    file,
                    f"line {rec.lines[i]}: face corner {decode_name(word)[:20]!r} is "
                    "not v, v/vt, v//vn or v/vt/vn (whole numbers)",
                ) from None
    return _Corners(*(np.asarray(a, dtype=np.int64) for a in (counts, vs, vts, vns)))


def _resolve(
    file: Path, raw: np.ndarray, present: np.ndarray, of: _Records, kind: str, line: np.ndarray
) -> np.ndarray:
    """0-based indices from OBJ's 1-based or negative (relative) ones; checked in range.
    `line` is each corner's line number (a negative index counts back from it)."""
    if not present.any():
        return np.full(len(raw), -1, dtype=np.int64)
    total = of.count
    idx = raw - 1
    negative = present & (raw < 0)
    idx[negative] = np.searchsorted(of.lines, line[negative]) + raw[negative]
    bad = present & ((raw == 0) | (idx < 0) | (idx >= total))
    if np.any(bad):
        k = int(np.flatnonzero(bad)[0])
        name, plural = _NAMES[kind]
        raise AssetError(
            file,
            f"line {line[k]}: a face refers to {name} {int(raw[k])}, "
            f"but the file has {total} {plural if total != 1 else name}",
        )
    return np.where(present, idx, -1)


# --- parts ---------------------------------------------------------------------------------


def _materials(file: Path, libraries: list[str], notes: list[str]) -> dict[str, Material]:
    found: dict[str, Material] = {}
    for name in libraries:
        several = " " in name and file_problem(file.parent / name) is not None  # "a.mtl b.mtl"
        for each in name.split() if several else [name]:
            found |= read_mtl(file.parent / each, notes)
    return found


def _parts(
    file: Path,
    v: np.ndarray,
    vt: np.ndarray,
    vn: np.ndarray,
    c: _Corners,
    lines: _Lines,
    materials: dict[str, Material],
    notes: list[str],
) -> list[RawPart]:
    single = not lines.usemtl or (len(lines.usemtl) == 1 and lines.usemtl[0][0] == 0)
    if (
        single
        and np.all(c.counts == 3)
        and not (c.vt.any() or c.vn.any())
        and len(c.v)
        and c.v.min() > 0
        and c.v.max() <= len(v)
    ):  # triangles of plain vertices, in range: nothing to resolve, group or triangulate
        name = lines.usemtl[0][1] if lines.usemtl else ""
        material = _material(name, materials, notes)
        return [RawPart(v, c.v.reshape(-1, 3) - 1, material=material, name=name)]
    line = np.repeat(lines.f.lines, c.counts)  # each corner's
    vi = _resolve(file, c.v, np.ones(len(c.v), dtype=bool), lines.v, "v", line)
    ti = _resolve(file, c.vt, c.vt != 0, lines.vt, "vt", line)
    ni = _resolve(file, c.vn, c.vn != 0, lines.vn, "vn", line)
    ok = c.counts >= 3
    if not np.all(ok):
        notes.append(f"skipped {int((~ok).sum())} faces with fewer than 3 corners")
        keep = np.repeat(ok, c.counts)
        vi, ti, ni = vi[keep], ti[keep], ni[keep]
    counts = c.counts[ok]
    if not len(counts):
        raise AssetError(file, f"no faces: {len(v)} vertices but no triangles")
    faces = np.flatnonzero(ok)
    starts = np.cumsum(counts) - counts
    has_uv = np.minimum.reduceat(ti >= 0, starts)
    has_n = np.minimum.reduceat(ni >= 0, starts)
    mtl_at = np.asarray([at for at, _ in lines.usemtl], dtype=np.int64)
    mtl_of = np.searchsorted(mtl_at, faces, side="right") - 1  # -1: before any usemtl
    names = [name for _, name in lines.usemtl]
    tri, owner = polygons.triangulate(v, vi, counts)
    flags = np.column_stack([mtl_of + 1, has_uv, has_n])
    if np.all(flags == flags[0]):  # one part: no grouping needed
        first, which = np.zeros(1, dtype=np.int64), np.zeros(len(tri), dtype=np.int64)
    else:  # parts in the order of their first triangle
        first, which = group_rows(flags[owner])
    parts = []
    for g, poly in enumerate(owner[first]):
        name = names[mtl_of[poly]] if mtl_of[poly] >= 0 else ""
        material = _material(name, materials, notes)
        uv, normal = bool(has_uv[poly]), bool(has_n[poly])
        parts.append(_part(v, vt, vn, vi, ti, ni, tri[which == g], uv, normal, material, name))
    return parts


def _material(name: str, materials: dict[str, Material], notes: list[str]) -> Material | None:
    material = materials.get(name) if name else None
    if name and material is None and materials:
        note = f"material {name!r} is not in the material library"
        if note not in notes:
            notes.append(note)
    return material


def _part(
    v: np.ndarray,
    vt: np.ndarray,
    vn: np.ndarray,
    vi: np.ndarray,
    ti: np.ndarray,
    ni: np.ndarray,
    corners: np.ndarray,
    has_uv: bool,
    has_normals: bool,
    material: Material | None,
    name: str,
) -> RawPart:
    """Vertices for one part: one per distinct (position, uv, normal) index triple, in
    the file's vertex order. UVs and normals only when every corner of the part has them."""
    flat = corners.reshape(-1)
    corner_v = vi[flat]
    if not (has_uv or has_normals):  # one vertex per position used: no sort needed
        used = np.zeros(len(v), dtype=bool)
        used[corner_v] = True
        rank = np.cumsum(used) - 1
        return RawPart(v[used], rank[corner_v].reshape(-1, 3), material=material, name=name)
    others = [a[flat] for a, wanted in ((ti, has_uv), (ni, has_normals)) if wanted]
    # Files that give each position one UV and one normal (i/i/i, most exporters but
    # Blender): the position index alone is the key, and dense ids need no sort.
    _, first, inverse = unique1d(corner_v, return_index=True, return_inverse=True)
    if not all(np.array_equal(o, o[first][inverse]) for o in others):
        _, first, inverse = unique_rows(np.column_stack([corner_v, *others]))
    source = flat[first]
    return RawPart(
        positions=v[vi[source]],
        faces=inverse.reshape(-1, 3),
        normals=vn[ni[source]] if has_normals else None,
        uvs=vt[ti[source]] if has_uv else None,
        material=material,
        name=name,
    )


def _check_tail(file: Path, data: bytes) -> None:
    """A file cut off mid-record leaves a partial last record: say so, not 'bad face'."""
    last = data[-4096:].rstrip(b" \n").rsplit(b"\n", 1)[-1].split()
    need = {b"v": 4, b"vn": 4, b"vt": 2, b"f": 4}.get(last[0] if last else b"")
    if need is None:
        return
    valid = _corner if last[0] == b"f" else is_number
    if len(last) < need or not all(valid(t) for t in last[1:]):
        text = decode_name(b" ".join(last))[:40]
        raise AssetError(file, f"truncated: the last line {text!r} is incomplete")


def _corner(token: bytes) -> bool:
    """One OBJ face corner: v, v/vt, v//vn or v/vt/vn, each a (possibly negative) integer."""
    fields = token.split(b"/")
    if len(fields) > 3 or not fields[0] or (len(fields) > 1 and not fields[-1]):
        return False
    return all(f == b"" or f.lstrip(b"-").isdigit() for f in fields)
