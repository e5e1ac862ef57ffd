"""Checking rendered shadows against a ray-cast truth (`bench shadows` and the shadow tests),
and a sphere's size on screen (the framing tests).

Both unproject the depth buffer to world points, classify those points with rays toward the
light, and leave out the penumbra band: points whose truth changes within one shadow texel.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import moderngl
import numpy as np

from game.assets.mesh import Lod, MeshData, load_mesh, rounded_board
from game.systems.render.frame import Viewport
from game.systems.render.items import DrawItem
from game.world import view
from game.world.components import Vec3

#: (points (N, 3), normals (N, 3)) -> whether each point's ray toward the light is blocked.
Caster = Callable[[np.ndarray, np.ndarray], np.ndarray]


def mesh_data(item: DrawItem, lod: Lod = "full") -> MeshData:
    """The CPU mesh an item is drawn with (for checks against ray casts and the like)."""
    if item.rounding is not None:
        return rounded_board(item.size, item.rounding, lod)
    return load_mesh(item.mesh, item.size, lod=lod, placement=item.placement)


def read_depth(fbo: moderngl.Framebuffer, viewport: Viewport | None = None) -> np.ndarray:
    """The depth buffer as an (H, W) float64 array of window depths in 0..1, row 0 at the
    top (to unproject pixels into world points, as the shadow checks do)."""
    vp = viewport or (0, 0, *fbo.size)
    raw = fbo.read(viewport=vp, components=1, attachment=-1, dtype="f4")
    return np.frombuffer(raw, dtype="f4").reshape(vp[3], vp[2])[::-1].astype(np.float64)


def unproject(depth: np.ndarray, view_proj: np.ndarray) -> np.ndarray:
    """World points (h, w, 3) of a (h, w) depth buffer in 0..1, row 0 at the top."""
    h, w = depth.shape
    inv = np.linalg.inv(view_proj)
    x, y = np.meshgrid((np.arange(w) + 0.5) / w * 2 - 1, 1 - (np.arange(h) + 0.5) / h * 2)
    p: np.ndarray = np.stack([x, y, depth * 2 - 1, np.ones_like(x)], axis=-1) @ inv.T
    points: np.ndarray = p[..., :3] / p[..., 3:]
    return points


def penumbra_band(
    pts: np.ndarray,
    normals: np.ndarray,
    truth: np.ndarray,
    valid: np.ndarray,
    texel: float,
    cast: Caster,
) -> np.ndarray:
    """Valid pixels whose truth changes within one texel (along x or z) of their point.

    Only pixels with a differently-classified valid neighbour are tested, which finds the
    whole band where a texel is no wider than a pixel's footprint.
    """
    edge = np.zeros_like(truth)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            t = np.roll(np.roll(truth, dy, 0), dx, 1)
            v = np.roll(np.roll(valid, dy, 0), dx, 1)
            edge |= v & (t != truth)
    edge &= valid
    p, n, t0 = pts[edge], normals[edge], truth[edge]
    changed = np.zeros(len(p), dtype=bool)
    for off in ([1, 0, 0], [-1, 0, 0], [0, 0, 1], [0, 0, -1]):
        changed |= cast(p + np.asarray(off) * texel, n) != t0
    band = np.zeros_like(truth)
    band[edge] = changed
    return band


def projected_diameter(
    camera_position: Vec3, point: Vec3, radius: float, fov_y: float, height: float
) -> float:
    """The smallest on-screen width (pixels, for a view `height` pixels tall) of a sphere:
    its silhouette cone's width where it meets the image plane straight ahead. Off the
    view's axis the silhouette is an ellipse at least this wide."""
    distance = view.length(view.sub(point, camera_position))
    if distance <= radius:
        return math.inf
    focal = height / 2 / math.tan(math.radians(fov_y) / 2)
    return 2.0 * focal * math.tan(math.asin(radius / distance))
