"""View, projection and model matrices in numpy (column vectors, OpenGL conventions).

Matrices are float64 (4, 4) with `M @ p` for a column vector p; they are sent to GL
transposed (`gl_bytes`) because GLSL reads column-major memory.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

Vec3 = tuple[float, float, float]


def normalize(v: np.ndarray) -> np.ndarray:
    n = math.sqrt(float(np.dot(v, v)))
    return v / n if n > 0 else v


def _unit_rows(a: np.ndarray) -> np.ndarray:
    n = np.sqrt(a[:, 0] * a[:, 0] + a[:, 1] * a[:, 1] + a[:, 2] * a[:, 2])
    safe = np.where(n > 0, n, 1.0)
    return np.where((n > 0)[:, None], a / safe[:, None], a)


def _dot_rows(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def look_at(eye: Vec3, target: Vec3, up: Vec3 = (0.0, 1.0, 0.0)) -> np.ndarray:
    """World -> view: the camera at `eye` looking at `target`, view space -z forward."""
    rows = np.asarray([eye, target], dtype=np.float64)
    view: np.ndarray = _look_at_rows(rows[:1], rows[1:], up)[0]
    return view


def look_from(directions: np.ndarray) -> np.ndarray:
    """(L, 4, 4): `look_at(-d, origin)` for each row d of `directions` (a light's view)."""
    e = -np.asarray(directions, dtype=np.float64).reshape(-1, 3)
    return _look_at_rows(e, np.zeros_like(e), (0.0, 1.0, 0.0))


def _look_at_rows(eyes: np.ndarray, targets: np.ndarray, up: Vec3) -> np.ndarray:
    """(L, 4, 4): `look_at` for each row of `eyes` and `targets`, all with one `up`."""
    f = _unit_rows(targets - eyes)
    u0 = _unit_rows(np.asarray(up, dtype=np.float64).reshape(1, 3))
    # Looking straight along `up`: any perpendicular up works.
    along = (np.abs(_dot_rows(f, u0)) > 0.999)[:, None]
    down = (np.abs(f[:, 1]) > 0.5)[:, None]
    u0 = np.where(along, np.where(down, [[0.0, 0.0, -1.0]], [[0.0, 1.0, 0.0]]), u0)
    s = _unit_rows(np.cross(f, u0))
    u = np.cross(s, f)
    out = np.zeros((len(eyes), 4, 4))
    out[:, 0, :3], out[:, 0, 3] = s, -_dot_rows(s, eyes)
    out[:, 1, :3], out[:, 1, 3] = u, -_dot_rows(u, eyes)
    out[:, 2, :3], out[:, 2, 3] = -f, _dot_rows(f, eyes)
    out[:, 3, 3] = 1.0
    return out


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """The standard OpenGL perspective projection (depth -1..1 in NDC)."""
    f = 1.0 / math.tan(math.radians(fov_y_deg) / 2)
    aspect = max(aspect, 1e-6)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def orthos(
    left: np.ndarray,
    right: np.ndarray,
    bottom: np.ndarray,
    top: np.ndarray,
    near: np.ndarray,
    far: np.ndarray,
) -> np.ndarray:
    """(L, 4, 4): OpenGL's orthographic projection (view-space box -> NDC cube) for each
    element of the arrays."""
    m = np.zeros((len(left), 4, 4))
    m[:, 0, 0] = 2 / (right - left)
    m[:, 1, 1] = 2 / (top - bottom)
    m[:, 2, 2] = -2 / (far - near)
    m[:, 0, 3] = -(right + left) / (right - left)
    m[:, 1, 3] = -(top + bottom) / (top - bottom)
    m[:, 2, 3] = -(far + near) / (far - near)
    m[:, 3, 3] = 1.0
    return m


def model_matrix(
    x: float, y: float, z: float, angle: float, scale: Vec3 = (1.0, 1.0, 1.0)
) -> np.ndarray:
    """Translate(x, y, z) * RotateZ(angle) * Scale: a planar pose placed at depth z."""
    c, s = math.cos(angle), math.sin(angle)
    m = np.eye(4)
    m[0, 0], m[0, 1], m[1, 0], m[1, 1] = c, -s, s, c
    m[:3, :3] = m[:3, :3] * np.asarray(scale, dtype=np.float64)[None, :]
    m[:3, 3] = (x, y, z)
    return m


def normal_matrix(model: np.ndarray) -> np.ndarray:
    """The inverse transpose of the model's upper 3x3 (normals stay perpendicular)."""
    return np.linalg.inv(model[:3, :3]).T


#: Maps NDC (-1..1) to texture/depth space (0..1).
NDC_TO_UNIT: NDArray[np.float64] = np.array(
    [[0.5, 0, 0, 0.5], [0, 0.5, 0, 0.5], [0, 0, 0.5, 0.5], [0, 0, 0, 1.0]], dtype=np.float64
)


def gl_bytes(m: np.ndarray) -> bytes:
    """Column-major float32 bytes, as a GLSL mat uniform expects."""
    return np.ascontiguousarray(m.T, dtype=np.float32).tobytes()


def transform_points(m: NDArray[np.float64], points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Apply an affine 4x4 to (N, 3) points."""
    return points @ m[:3, :3].T + m[:3, 3]


def box_corners(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The 8 corners (8, 3) of the axis-aligned box lo..hi."""
    return np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )
