"""Procedural meshes the app builds at run time: the boards fitted to a swing's collider,
the shadow casters standing in for the shipped meshes, and the shapes they are made of.

All shapes are built with numpy as indexed triangles with per-vertex normals and UVs.
`tools/shipped_meshes.py` builds the shipped OBJ files from the same parts. Conventions: y
is up; faces wind counter-clockwise seen from outside (so normals and winding agree); v runs
upward in the texture (OpenGL's convention, matching `load_image`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from game.assets import meshops


class Geometry(NamedTuple):
    positions: np.ndarray  # (N, 3) float64
    normals: np.ndarray  # (N, 3) float64, unit
    uvs: np.ndarray  # (N, 2) float64
    faces: np.ndarray  # (M, 3) int64


# Board design values: the default scene's board, so the shipped file is exact at that size.
BOARD_DESIGN_SIZE = (1.0, 0.06, 0.4)
BOARD_CORNER_RADIUS = 0.02
BOARD_EDGE_RADIUS = 0.012
#: The mount's natural size (metres); its pivot (the axle's axis) is 0.02 below its centre.
MOUNT_SIZE = (0.24, 0.08, 0.16)
#: How many times the floor texture repeats across the top face (x, z).
FLOOR_UV_TILES = (10.0, 4.0)


def icosphere(subdivisions: int = 2, radius: float = 0.5) -> Geometry:
    """Geodesic sphere: 20 * 4**subdivisions triangles of nearly equal size."""
    g = (1 + math.sqrt(5)) / 2
    # The 12 corners are the cyclic permutations of (+-1, +-g, 0), each in this sign order.
    signs = np.array([[-1.0, 1.0], [1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    one, gee, zero = signs[:, 0], signs[:, 1] * g, np.zeros(4)
    v = np.concatenate(
        [np.stack(c, axis=1) for c in ((one, gee, zero), (zero, one, gee), (gee, zero, one))]
    )
    # fmt: off
    f = np.array([
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
        [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
        [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ], dtype=np.int64)
    # fmt: on
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    for _ in range(subdivisions):
        edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        unique, inverse = np.unique(edges, axis=0, return_inverse=True)
        mid = v[unique[:, 0]] + v[unique[:, 1]]
        mid /= np.linalg.norm(mid, axis=1, keepdims=True)
        m = inverse.reshape(3, -1).T + len(v)
        v = np.vstack([v, mid])
        f = np.concatenate(
            [
                np.stack([f[:, 0], m[:, 0], m[:, 2]], 1),
                np.stack([f[:, 1], m[:, 1], m[:, 0]], 1),
                np.stack([f[:, 2], m[:, 2], m[:, 1]], 1),
                m,
            ]
        )
    uv = np.stack(
        [
            0.5 + np.arctan2(v[:, 0], v[:, 2]) / (2 * math.pi),
            0.5 + np.arcsin(np.clip(v[:, 1], -1, 1)) / math.pi,
        ],
        axis=1,
    )
    return oriented(Geometry(v * radius, v.copy(), uv, f))


def rounded_box(
    size: tuple[float, float, float],
    corner_radius: float,
    edge_radius: float,
    corner_segments: int = 6,
    edge_segments: int = 4,
) -> Geometry:
    """A box whose vertical corners are rounded by `corner_radius` (seen from above) and
    whose edges all round by `edge_radius`: the Minkowski sum of a rounded rectangle slab
    and a ball. UVs are box-projected per axis over the full size (u along x on the top,
    bottom and long sides, so wood grain runs along the length)."""
    length, thickness, depth = size
    re = min(edge_radius, thickness / 2 * 0.999, corner_radius)
    rc = max(corner_radius - re, 0.0)
    ax, az = length / 2 - re, depth / 2 - re
    h = thickness / 2 - re
    outline, outward = _rounded_rect(ax, az, rc, corner_segments)
    profile = [(math.pi / 2 * (1 - k / edge_segments), h) for k in range(edge_segments + 1)] + [
        (-math.pi / 2 * k / edge_segments, -h) for k in range(edge_segments + 1)
    ]
    n_out = len(outline)
    pos, nor = [], []
    for phi, yc in profile:
        c, s = math.cos(phi), math.sin(phi)
        n = np.column_stack([c * outward[:, 0], np.full(n_out, s), c * outward[:, 1]])
        p = np.column_stack([outline[:, 0], np.full(n_out, yc), outline[:, 1]]) + re * n
        pos.append(p)
        nor.append(n)
    pos_a, nor_a = np.vstack(pos), np.vstack(nor)
    ring = np.arange(n_out)
    nxt = (ring + 1) % n_out
    faces = []
    for k in range(len(profile) - 1):
        a, b = k * n_out + ring, k * n_out + nxt
        c2, d2 = (k + 1) * n_out + nxt, (k + 1) * n_out + ring
        faces += [np.stack([a, b, c2], 1), np.stack([a, c2, d2], 1)]
    caps_pos, caps_nor, caps_faces = [], [], []
    base = len(pos_a)
    for y, sign in ((thickness / 2, 1.0), (-thickness / 2, -1.0)):
        centre = base
        ring_pts = np.column_stack([outline[:, 0], np.full(n_out, y), outline[:, 1]])
        caps_pos += [np.array([[0.0, y, 0.0]]), ring_pts]
        caps_nor.append(np.tile([0.0, sign, 0.0], (n_out + 1, 1)))
        caps_faces.append(
            np.stack([np.full(n_out, centre), centre + 1 + ring, centre + 1 + nxt], 1)
        )
        base += n_out + 1
    positions = np.vstack([pos_a, *caps_pos])
    normals = np.vstack([nor_a, *caps_nor])
    all_faces = np.concatenate(faces + caps_faces)
    g = oriented(Geometry(positions, normals, np.zeros((len(positions), 2)), all_faces))
    return box_projected(g, np.asarray(size, dtype=np.float64))


def board(corner_segments: int = 6, edge_segments: int = 4) -> Geometry:
    """The shipped board: designed at the default scene's size, then scaled to unit extents
    so any requested size only stretches the (small) roundings."""
    g = rounded_box(
        BOARD_DESIGN_SIZE, BOARD_CORNER_RADIUS, BOARD_EDGE_RADIUS, corner_segments, edge_segments
    )
    return scaled(g, 1.0 / np.asarray(BOARD_DESIGN_SIZE))


def board_radius(size: tuple[float, float, float], corner_radius: float) -> float:
    """The rounding of a board's front view (x-y) as the physics rounds its collider: the
    corner radius, at most 0.49 of the thickness and of the length."""
    return min(corner_radius, 0.49 * size[1], 0.49 * size[0])


def profile_board(
    size: tuple[float, float, float],
    corner_radius: float,
    corner_segments: int = 6,
    edge_segments: int = 4,
) -> Geometry:
    """A board whose cross-section in x-y (the physics plane) is the collider's rounded
    rectangle, `corner_radius` at the corners, extruded along z with the front and back
    faces' edges rounded by min(0.6 corner_radius, 0.4 depth): seen from the front its
    silhouette is the simulated shape. (`rounded_box` with thickness and depth swapped,
    turned a quarter about x; UVs box-projected, u along the length.)"""
    length, thickness, depth = size
    bevel = min(0.6 * corner_radius, 0.4 * depth)
    g = rounded_box(
        (length, depth, thickness), corner_radius, bevel, corner_segments, edge_segments
    )
    return box_projected(rotated_x(g), np.asarray(size, dtype=np.float64))


def board_caster() -> Geometry:
    """Shadow-pass board: the same outline with one segment per rounding (64 triangles)."""
    return board(corner_segments=1, edge_segments=1)


def ball_caster() -> Geometry:
    """Shadow-pass ball: an icosphere (320 triangles) of unit diameter."""
    return icosphere(2)


def box(size: tuple[float, float, float], top_tiles: tuple[float, float] = (1.0, 1.0)) -> Geometry:
    """An axis-aligned box with hard edges; the top face's UVs repeat `top_tiles` times."""
    half = np.asarray(size, dtype=np.float64) / 2
    pos: list[np.ndarray] = []
    nor: list[np.ndarray] = []
    uv: list[tuple[float, float]] = []
    faces: list[list[int]] = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = np.zeros(3)
            n[axis] = sign
            a, b = [i for i in range(3) if i != axis]
            corners = []
            for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = n * half
                p[a] += su * half[a]
                p[b] += sv * half[b]
                corners.append(p)
            base = len(pos)
            pos += corners
            nor += [n] * 4
            tiles = top_tiles if (axis == 1 and sign > 0) else (1.0, 1.0)
            uv += [
                ((su + 1) / 2 * tiles[0], (sv + 1) / 2 * tiles[1])
                for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1))
            ]
            faces += [[base, base + 1, base + 2], [base, base + 2, base + 3]]
    return oriented(Geometry(np.array(pos), np.array(nor), np.array(uv), np.array(faces)))


def lathe(profile: list[tuple[float, float]], segments: int) -> Geometry:
    """Revolve a (radius, y) polyline about the y axis; each profile segment is its own
    band, so profile corners stay hard while the surface is smooth around the axis.

    The profile should run from the axis at the bottom, round the outside, to the axis at
    the top; u = angle / 2 pi, v = distance along the profile / its length.
    """
    pts = np.asarray(profile, dtype=np.float64)
    seg_len = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    along = np.concatenate([[0.0], np.cumsum(seg_len)]) / max(seg_len.sum(), 1e-12)
    angle = np.linspace(0.0, 2 * math.pi, segments + 1)
    ca, sa = np.sin(angle), np.cos(angle)
    pos: list[tuple[float, float, float]] = []
    nor: list[tuple[float, float, float]] = []
    uv: list[tuple[float, float]] = []
    faces: list[tuple[int, int, int]] = []
    for k in range(len(pts) - 1):
        (r0, y0), (r1, y1) = pts[k], pts[k + 1]
        dr, dy = r1 - r0, y1 - y0
        length = math.hypot(dr, dy)
        if length == 0:
            continue
        nr, ny = dy / length, -dr / length
        base = len(pos)
        for r, y, v in ((r0, y0, along[k]), (r1, y1, along[k + 1])):
            for j in range(segments + 1):
                pos.append((r * ca[j], y, r * sa[j]))
                nor.append((nr * ca[j], ny, nr * sa[j]))
                uv.append((j / segments, v))
        for j in range(segments):
            a, b = base + j, base + j + 1
            c, d = base + segments + 1 + j + 1, base + segments + 1 + j
            if r0 > 0:
                faces.append((a, b, c))
            if r1 > 0:
                faces.append((a, c, d))
    return compacted(
        oriented(
            Geometry(np.array(pos), np.array(nor), np.array(uv), np.array(faces, dtype=np.int64))
        )
    )


def cylinder(segments: int = 24, radius: float = 0.5, height: float = 1.0) -> Geometry:
    """A closed cylinder along y, centred on the origin, with flat caps."""
    h = height / 2
    return lathe([(0.0, -h), (radius, -h), (radius, h), (0.0, h)], segments)


def rod_caster() -> Geometry:
    """Shadow-pass rod: a 6-sided prism (a rod is about one shadow texel wide)."""
    return cylinder(6)


def mount(axle_segments: int = 16) -> Geometry:
    """A ceiling bracket: a plate, a web under it and an axle along z through the pivot.

    Natural size MOUNT_SIZE; the axle's axis lies 0.02 below the bounding-box centre.
    """
    sx, sy, sz = MOUNT_SIZE
    plate = translated(box((sx, 0.04, 0.12)), (0.0, 0.04, 0.0))
    web = translated(box((0.03, 0.03, 0.08)), (0.0, 0.01, 0.0))
    axle = rotated_x(cylinder(axle_segments, radius=0.02, height=sz))
    g = merge([plate, web, axle])
    lo, hi = g.positions.min(axis=0), g.positions.max(axis=0)
    return translated(g, tuple(-(lo + hi) / 2))


def mount_caster() -> Geometry:
    """Shadow-pass mount: a 6-sided axle (48 triangles, not 88)."""
    return mount(axle_segments=6)


def merge(parts: list[Geometry]) -> Geometry:
    """Concatenate several geometries into one (parts may overlap)."""
    offsets = np.cumsum([0] + [len(p.positions) for p in parts[:-1]])
    return Geometry(
        np.vstack([p.positions for p in parts]),
        np.vstack([p.normals for p in parts]),
        np.vstack([p.uvs for p in parts]),
        np.concatenate([p.faces + o for p, o in zip(parts, offsets, strict=True)]),
    )


def translated(g: Geometry, offset: tuple[float, float, float]) -> Geometry:
    return Geometry(g.positions + np.asarray(offset), g.normals, g.uvs, g.faces)


def scaled(g: Geometry, factor: np.ndarray) -> Geometry:
    """Scale per axis; normals follow the inverse transpose."""
    n = g.normals / factor
    return Geometry(
        g.positions * factor, n / np.linalg.norm(n, axis=1, keepdims=True), g.uvs, g.faces
    )


def rotated_x(g: Geometry, sign: float = 1.0) -> Geometry:
    """Turn +y onto +z (sign 1) or onto -z (sign -1): a proper rotation, winding kept."""

    def rot(a: np.ndarray) -> np.ndarray:
        return np.column_stack([a[:, 0], -sign * a[:, 2], sign * a[:, 1]])

    return Geometry(rot(g.positions), rot(g.normals), g.uvs, g.faces)


def _rounded_rect(ax: float, az: float, r: float, segments: int) -> tuple[np.ndarray, np.ndarray]:
    """Outline (x, z) points and outward unit normals of a rounded rectangle, CCW from +x."""
    points, normals = [], []
    for cx, cz, start in (
        (ax - r, az - r, 0.0),
        (-(ax - r), az - r, 0.5),
        (-(ax - r), -(az - r), 1.0),
        (ax - r, -(az - r), 1.5),
    ):
        for k in range(segments + 1):
            a = math.pi * (start + 0.5 * k / segments)
            d = (math.cos(a), math.sin(a))
            points.append((cx + r * d[0], cz + r * d[1]))
            normals.append(d)
    return np.array(points), np.array(normals)


def oriented(g: Geometry) -> Geometry:
    """Flip any triangle whose winding disagrees with its vertices' normals."""
    fn, _ = meshops.face_normals(g.positions, g.faces)
    vn = g.normals[g.faces].sum(axis=1)
    flip = np.einsum("ij,ij->i", fn, vn) < 0
    faces = g.faces.copy()
    faces[flip] = faces[flip][:, [0, 2, 1]]
    return Geometry(g.positions, g.normals, g.uvs, faces)


def compacted(g: Geometry) -> Geometry:
    """Drop zero-area triangles and vertices no triangle uses."""
    _, area = meshops.face_normals(g.positions, g.faces)
    faces = g.faces[area > 1e-14]
    used, remap = np.unique(faces.reshape(-1), return_inverse=True)
    return Geometry(g.positions[used], g.normals[used], g.uvs[used], remap.reshape(-1, 3))


def box_projected(g: Geometry, extents: np.ndarray) -> Geometry:
    """Replace UVs by a per-axis box projection over `extents` (see meshops.box_uvs)."""
    pos, nor, uv, faces = meshops.box_uvs(g.positions, g.normals, g.faces, extents)
    return compacted(Geometry(pos, nor, uv, faces))
