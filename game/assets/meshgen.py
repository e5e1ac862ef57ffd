"""Procedural meshes the app builds at run time: the boards fitted to a swing's collider,
and the shapes they are made of.

All shapes are built with numpy as indexed triangles with per-vertex normals and UVs.
`tools/shipped_meshes.py` builds the shipped OBJ files (and their shadow casters) from the
same parts. Conventions: y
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


#: How many times the floor texture repeats across the top face (x, z) of the shipped floor.
FLOOR_UV_TILES = (10.0, 4.0)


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
    # One ring of the outline per profile point, pushed out by the edge rounding.
    c, s, yc = np.array([(math.cos(phi), math.sin(phi), y) for phi, y in profile]).T[:, :, None]
    nor_a = np.stack(np.broadcast_arrays(c * outward[:, 0], s, c * outward[:, 1]), -1)
    pos_a = np.stack(np.broadcast_arrays(outline[:, 0], yc, outline[:, 1]), -1) + re * nor_a
    pos_a, nor_a = pos_a.reshape(-1, 3), nor_a.reshape(-1, 3)
    ring = np.arange(n_out)
    nxt = (ring + 1) % n_out
    k = n_out * np.arange(len(profile) - 1)[:, None]  # each band between two rings
    a, b, c2, d2 = k + ring, k + nxt, k + n_out + nxt, k + n_out + ring
    bands = np.stack([np.stack([a, b, c2], -1), np.stack([a, c2, d2], -1)], 1)
    # The top and bottom caps: a centre and the outline each, fanned from the centre.
    sign = np.array([1.0, -1.0])[:, None]
    caps = np.zeros((2, n_out + 1, 3))
    caps[:, :, 1] = sign * thickness / 2
    caps[:, 1:, 0], caps[:, 1:, 2] = outline[:, 0], outline[:, 1]
    caps_nor = np.zeros((2, n_out + 1, 3))
    caps_nor[:, :, 1] = sign
    centre = len(pos_a) + (n_out + 1) * np.arange(2)[:, None]
    caps_faces = np.stack(np.broadcast_arrays(centre, centre + 1 + ring, centre + 1 + nxt), -1)
    positions = np.vstack([pos_a, caps.reshape(-1, 3)])
    normals = np.vstack([nor_a, caps_nor.reshape(-1, 3)])
    all_faces = np.concatenate([bands.reshape(-1, 3), caps_faces.reshape(-1, 3)])
    g = oriented(Geometry(positions, normals, np.zeros((len(positions), 2)), all_faces))
    return box_projected(g, np.asarray(size, dtype=np.float64))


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


def box(size: tuple[float, float, float]) -> Geometry:
    """An axis-aligned box with hard edges; each face's UVs span [0, 1]."""
    half = np.asarray(size, dtype=np.float64) / 2
    square = np.array([(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)])
    pos, nor = [], []
    for axis in range(3):
        a, b = [i for i in range(3) if i != axis]
        for sign in (1.0, -1.0):  # +x, -x, +y, -y, +z, -z: four corners each
            n = np.zeros(3)
            n[axis] = sign
            p = np.tile(n * half, (4, 1))
            p[:, a] += square[:, 0] * half[a]
            p[:, b] += square[:, 1] * half[b]
            pos.append(p)
            nor.append(np.tile(n, (4, 1)))
    faces = (4 * np.arange(6)[:, None, None] + np.array([[0, 1, 2], [0, 2, 3]])).reshape(-1, 3)
    uv = np.tile((square + 1) / 2, (6, 1))
    return oriented(Geometry(np.vstack(pos), np.vstack(nor), uv, faces))


def rotated_x(g: Geometry, sign: float = 1.0) -> Geometry:
    """Turn +y onto +z (sign 1) or onto -z (sign -1): a proper rotation, winding kept."""

    def rot(a: np.ndarray) -> np.ndarray:
        return np.column_stack([a[:, 0], -sign * a[:, 2], sign * a[:, 1]])

    return Geometry(rot(g.positions), rot(g.normals), g.uvs, g.faces)


def _rounded_rect(ax: float, az: float, r: float, segments: int) -> tuple[np.ndarray, np.ndarray]:
    """Outline (x, z) points and outward unit normals of a rounded rectangle, CCW from +x."""
    cx, cz = ax - r, az - r
    centres = np.repeat([(cx, cz), (-cx, cz), (-cx, -cz), (cx, -cz)], segments + 1, axis=0)
    angles = [
        math.pi * (start + 0.5 * k / segments)
        for start in (0.0, 0.5, 1.0, 1.5)
        for k in range(segments + 1)
    ]
    normals = np.array([(math.cos(a), math.sin(a)) for a in angles])
    return centres + r * normals, normals


def oriented(g: Geometry) -> Geometry:
    """Flip any triangle whose winding disagrees with its vertices' normals."""
    fn, _ = meshops.face_normals(g.positions, g.faces)
    vn = g.normals[g.faces].sum(axis=1)
    flip = np.einsum("ij,ij->i", fn, vn) < 0
    faces = np.where(flip[:, None], g.faces[:, [0, 2, 1]], g.faces)
    return Geometry(g.positions, g.normals, g.uvs, faces)


def compacted(g: Geometry) -> Geometry:
    """Drop zero-area triangles and vertices no triangle uses."""
    _, area = meshops.face_normals(g.positions, g.faces)
    used, remap = np.unique(g.faces[area > 1e-14].reshape(-1), return_inverse=True)
    return Geometry(g.positions[used], g.normals[used], g.uvs[used], remap.reshape(-1, 3))


def box_projected(g: Geometry, extents: np.ndarray) -> Geometry:
    """Replace UVs by a per-axis box projection over `extents` (see meshops.box_uvs)."""
    pos, nor, uv, faces = meshops.box_uvs(g.positions, g.normals, g.faces, extents)
    return compacted(Geometry(pos, nor, uv, faces))
