"""The shipped meshes (assets/meshes/*.obj): their generators, header lines and OBJ writer.

The ball, floor, rod, mount and light-gizmo arrow, and the low-poly shadow casters that
stand in for the ball, board, rod and mount, are built here only; the board's rounded box
comes from `game.assets.meshgen`, which also builds what the app makes at run time (boards
fitted to a swing). `make_assets.py` writes them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from game import assets
from game.assets.meshgen import (
    FLOOR_UV_TILES,
    Geometry,
    box,
    compacted,
    oriented,
    rotated_x,
    rounded_box,
)

# Board design values: the default scene's board, so the shipped file is exact at that size.
BOARD_DESIGN_SIZE = (1.0, 0.06, 0.4)
BOARD_CORNER_RADIUS = 0.02
BOARD_EDGE_RADIUS = 0.012
#: The mount's natural size (metres); its pivot (the axle's axis) is 0.02 below its centre.
MOUNT_SIZE = (0.24, 0.08, 0.16)


def scaled(g: Geometry, factor: np.ndarray) -> Geometry:
    """Scale per axis; normals follow the inverse transpose."""
    n = g.normals / factor
    return Geometry(
        g.positions * factor, n / np.linalg.norm(n, axis=1, keepdims=True), g.uvs, g.faces
    )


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


def board(corner_segments: int = 6, edge_segments: int = 4) -> Geometry:
    """The shipped board: designed at the default scene's size, then scaled to unit extents
    so any requested size only stretches the (small) roundings."""
    g = rounded_box(
        BOARD_DESIGN_SIZE, BOARD_CORNER_RADIUS, BOARD_EDGE_RADIUS, corner_segments, edge_segments
    )
    return scaled(g, 1.0 / np.asarray(BOARD_DESIGN_SIZE))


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


def ball_caster() -> Geometry:
    """Shadow-pass ball: an icosphere (320 triangles) of unit diameter."""
    return icosphere(2)


def board_caster() -> Geometry:
    """Shadow-pass board: the same outline with one segment per rounding (64 triangles)."""
    return board(corner_segments=1, edge_segments=1)


def rod_caster() -> Geometry:
    """Shadow-pass rod: a 6-sided prism (a rod is about one shadow texel wide)."""
    return cylinder(6)


def mount_caster() -> Geometry:
    """Shadow-pass mount: a 6-sided axle (48 triangles, not 88)."""
    return mount(axle_segments=6)


#: The arrow's natural extents: head diameter 0.25, length 1, pointing along -z.
ARROW_SIZE = (0.25, 0.25, 1.0)


def uv_sphere(segments: int = 48, rings: int = 24, radius: float = 0.5) -> Geometry:
    """Latitude-longitude sphere, poles on +-y; u = longitude / 2 pi, v = 1 at the +y pole."""
    theta = np.linspace(0.0, math.pi, rings + 1)
    u = np.linspace(0.0, 1.0, segments + 1)
    phi = 2 * math.pi * u
    t, p = np.meshgrid(theta, phi, indexing="ij")
    normals = np.stack([np.sin(t) * np.sin(p), np.cos(t), np.sin(t) * np.cos(p)], axis=-1)
    uu, vv = np.meshgrid(u, 1.0 - theta / math.pi, indexing="xy")
    uv = np.stack([uu, vv], axis=-1)
    # A pole vertex per column sits under the middle of its triangle: no texture swirl.
    uv[0, 1:, 0] -= 0.5 / segments
    uv[-1, :-1, 0] += 0.5 / segments
    idx = np.arange((rings + 1) * (segments + 1)).reshape(rings + 1, segments + 1)
    faces = []
    for i in range(rings):
        a, b = idx[i, :-1], idx[i + 1, :-1]
        c, d = idx[i + 1, 1:], idx[i, 1:]
        if i > 0:
            faces.append(np.stack([a, b, d], axis=1))
        if i < rings - 1:
            faces.append(np.stack([d, b, c], axis=1))
    g = Geometry(
        normals.reshape(-1, 3) * radius,
        normals.reshape(-1, 3),
        uv.reshape(-1, 2),
        np.concatenate(faces),
    )
    return compacted(oriented(g))


def floor() -> Geometry:
    """The floor: a unit slab; its top face's UVs span FLOOR_UV_TILES (use REPEAT wrap)."""
    g = box((1.0, 1.0, 1.0))
    # Top-face v grows toward -z: the texture's top edge lies on the far side of the floor.
    top = g.normals[:, 1] > 0.5
    uvs = g.uvs.copy()
    uvs[top, 1] = (0.5 - g.positions[top, 2]) * FLOOR_UV_TILES[1]
    uvs[top, 0] = (g.positions[top, 0] + 0.5) * FLOOR_UV_TILES[0]
    return Geometry(g.positions, g.normals, uvs, g.faces)


def rod() -> Geometry:
    """The swing rod: a unit cylinder (diameter 1, height 1) along y."""
    return cylinder(16)


def arrow(segments: int = 16) -> Geometry:
    """A light-gizmo arrow along -z: shaft from z=+0.5, cone head to the tip at z=-0.5."""
    head_r = ARROW_SIZE[0] / 2
    shaft_r = 0.04
    shaft = [(0.0, -0.5), (shaft_r, -0.5), (shaft_r, 0.2), (head_r, 0.2), (0.0, 0.5)]
    g = lathe(shaft, segments)  # along +y: tail at y=-0.5, tip at y=+0.5
    return rotated_x(g, sign=-1.0)


def obj_text(g: Geometry, comment: str, exact: bool = False) -> str:
    """Positions, UVs and normals (one index per vertex for all three) as Wavefront OBJ;
    `exact`: every number as the shortest text that reads back as the same float64."""

    def numbers(rows: np.ndarray) -> list[str]:
        if exact:
            return [" ".join(repr(float(x)) for x in row) for row in rows]
        return [" ".join(f"{x:.6f}" for x in row) for row in rows]

    lines = [f"# {line}" for line in comment.splitlines()]
    lines.append(f"# {len(g.positions)} vertices, {len(g.faces)} triangles")
    lines += [f"v {row}" for row in numbers(g.positions)]
    lines += [f"vt {row}" for row in numbers(g.uvs)]
    lines += [f"vn {row}" for row in numbers(g.normals)]
    lines += ["f " + " ".join(f"{i}/{i}/{i}" for i in tri) for tri in (g.faces + 1)]
    return "\n".join(lines) + "\n"


MESHES: dict[Path, tuple[Callable[[], Geometry], str]] = {
    assets.BALL_MESH: (uv_sphere, "SwingBall ball: UV sphere 48x24, unit diameter, poles on y"),
    assets.BOARD_MESH: (
        board,
        "SwingBall board: rounded box, unit extents "
        "(designed at 1.0 x 0.06 x 0.4 m); length x, "
        "thickness y, depth z",
    ),
    assets.FLOOR_MESH: (
        floor,
        "SwingBall floor: unit slab; top-face UVs span [0,10] x [0,4] (repeat)",
    ),
    assets.ROD_MESH: (rod, "SwingBall rod: cylinder along y, unit diameter and height"),
    assets.MOUNT_MESH: (
        mount,
        "SwingBall mount: plate, web and axle along z; "
        "0.24 x 0.08 x 0.16 m, pivot 0.02 m below centre",
    ),
    assets.ARROW_MESH: (arrow, "SwingBall light gizmo: arrow pointing along -z, 0.25 x 0.25 x 1"),
}


#: The shadow casters (`game.assets.SHIPPED_CASTERS`), written exactly: the app draws them
#: as these functions build them.
CASTERS: dict[Path, tuple[Callable[[], Geometry], str]] = {
    assets.SHIPPED_CASTERS[assets.BALL_MESH]: (ball_caster, "SwingBall ball caster: icosphere"),
    assets.SHIPPED_CASTERS[assets.BOARD_MESH]: (
        board_caster,
        "SwingBall board caster: the board with one segment per rounding",
    ),
    assets.SHIPPED_CASTERS[assets.ROD_MESH]: (rod_caster, "SwingBall rod caster: 6-sided prism"),
    assets.SHIPPED_CASTERS[assets.MOUNT_MESH]: (
        mount_caster,
        "SwingBall mount caster: the mount with a 6-sided axle",
    ),
}


def shipped(path: Path) -> tuple[Geometry, str]:
    """The shipped mesh or caster `path` (a key of MESHES or CASTERS): its geometry and its
    file's text."""
    make, comment = MESHES[path] if path in MESHES else CASTERS[path]
    g = make()
    return g, obj_text(g, comment + "\nGenerated by tools/make_assets.py", path in CASTERS)
