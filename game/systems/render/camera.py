"""View, projection and model matrices in numpy (column vectors, OpenGL conventions).

Matrices are float64 (4, 4) with `M @ p` for a column vector p; they are sent to GL
transposed (`gl_bytes`) because GLSL reads column-major memory.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from game.world.components import Vec3
from game.world.view import cross, sub


def normalize(v: np.ndarray) -> np.ndarray:
    n = math.sqrt(float(np.dot(v, v)))
    return v / n if n > 0 else v


def floats3(a: Vec3 | np.ndarray) -> Vec3:
    """`a` as a tuple of three Python floats."""
    return (float(a[0]), float(a[1]), float(a[2]))


def _unit(a: Vec3) -> Vec3:
    n = math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    return (a[0] / n, a[1] / n, a[2] / n) if n > 0 else a


def look_at(eye: Vec3, target: Vec3, up: Vec3 = (0.0, 1.0, 0.0)) -> np.ndarray:
    """World -> view: the camera at `eye` looking at `target`, view space -z forward.

    Plain float arithmetic: numpy's call overhead would dominate it (a look-at a light
    in `look_from` costs less than the same arithmetic on arrays of up to MAX_LIGHTS rows).
    """
    e = floats3(eye)
    f = _unit(sub(floats3(target), e))
    u0 = _unit(floats3(up))
    if abs(f[0] * u0[0] + f[1] * u0[1] + f[2] * u0[2]) > 0.999:
        # Looking straight along `up`: any perpendicular up works.
        u0 = (0.0, 0.0, -1.0) if abs(f[1]) > 0.5 else (0.0, 1.0, 0.0)
    s = _unit(cross(f, u0))
    u = cross(s, f)
    return np.array(
        [
            [s[0], s[1], s[2], -(s[0] * e[0] + s[1] * e[1] + s[2] * e[2])],
            [u[0], u[1], u[2], -(u[0] * e[0] + u[1] * e[1] + u[2] * e[2])],
            [-f[0], -f[1], -f[2], f[0] * e[0] + f[1] * e[1] + f[2] * e[2]],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def look_from(directions: np.ndarray) -> np.ndarray:
    """(L, 4, 4): `look_at(-d, origin)` for each row d of `directions` (a light's view)."""
    rows = np.asarray(directions, dtype=np.float64).reshape(-1, 3).tolist()
    return np.array([look_at((-x, -y, -z), (0.0, 0.0, 0.0)) for x, y, z in rows]).reshape(-1, 4, 4)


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


def orthos(box: np.ndarray) -> np.ndarray:
    """(L, 4, 4): OpenGL's orthographic projection (view-space box -> NDC cube) for each
    column of `box` (6, L), whose rows are left, right, bottom, top, near and far."""
    left, right, bottom, top, near, far = box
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
    sx, sy, sz = (float(v) for v in scale)
    # Written out (the rotation's zeros scaled too, as a product with the scale would):
    # one array from a list is a third of the time of filling an identity.
    return np.array(
        [
            [c * sx, -s * sy, 0.0 * sz, float(x)],
            [s * sx, c * sy, 0.0 * sz, float(y)],
            [0.0 * sx, 0.0 * sy, 1.0 * sz, float(z)],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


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
