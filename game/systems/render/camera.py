"""View, projection and model matrices in numpy (column vectors, OpenGL conventions).

Matrices are float64 (4, 4) with `M @ p` for a column vector p; they are sent to GL
transposed (`gl_bytes`) because GLSL reads column-major memory.
"""

from __future__ import annotations

import math

import numpy as np

Vec3 = tuple[float, float, float]


def normalize(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 0 else v


def look_at(eye: Vec3, target: Vec3, up: Vec3 = (0.0, 1.0, 0.0)) -> np.ndarray:
    """World -> view: the camera at `eye` looking at `target`, view space -z forward."""
    e = np.asarray(eye, dtype=np.float64)
    f = normalize(np.asarray(target, dtype=np.float64) - e)
    u0 = np.asarray(up, dtype=np.float64)
    if abs(float(np.dot(f, normalize(u0)))) > 0.999:
        # Looking straight along `up`: any perpendicular up works.
        u0 = np.array([0.0, 0.0, -1.0]) if abs(f[1]) > 0.5 else np.array([0.0, 1.0, 0.0])
    s = normalize(np.cross(f, u0))
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ e
    return m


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


def ortho(left: float, right: float, bottom: float, top: float,
          near: float, far: float) -> np.ndarray:
    """OpenGL orthographic projection: view-space box -> NDC cube."""
    m = np.eye(4)
    m[0, 0] = 2 / (right - left)
    m[1, 1] = 2 / (top - bottom)
    m[2, 2] = -2 / (far - near)
    m[0, 3] = -(right + left) / (right - left)
    m[1, 3] = -(top + bottom) / (top - bottom)
    m[2, 3] = -(far + near) / (far - near)
    return m


def model_matrix(x: float, y: float, z: float, angle: float,
                 scale: Vec3 = (1.0, 1.0, 1.0)) -> np.ndarray:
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
NDC_TO_UNIT = np.array([[0.5, 0, 0, 0.5], [0, 0.5, 0, 0.5], [0, 0, 0.5, 0.5], [0, 0, 0, 1.0]])


def gl_bytes(m: np.ndarray) -> bytes:
    """Column-major float32 bytes, as a GLSL mat uniform expects."""
    return np.ascontiguousarray(m.T, dtype=np.float32).tobytes()


def transform_points(m: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Apply an affine 4x4 to (N, 3) points."""
    return points @ m[:3, :3].T + m[:3, 3]
