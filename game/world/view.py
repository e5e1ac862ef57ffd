"""Orbit, pan and zoom of the look-at camera, and the ray through a window pixel.

The camera orbits its target on a sphere: yaw about world up, pitch held inside +-85 degrees
so the view never flips over the pole. Distances are clamped to `MIN_DISTANCE..MAX_DISTANCE`.
"""

from __future__ import annotations

import math

from game.world.components import Camera, Vec3

ORBIT_RADIANS_PER_PIXEL = 0.006
MAX_PITCH = math.radians(85.0)
ZOOM_PER_CLICK = 0.9
MIN_DISTANCE = 0.3
MAX_DISTANCE = 100.0
#: (distance, yaw, pitch) of the camera's position about its target.
Orbit = tuple[float, float, float]


def sub(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def scale(a: Vec3, s: float) -> Vec3:
    return (a[0] * s, a[1] * s, a[2] * s)


def cross(a: Vec3, b: Vec3) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a: Vec3, b: Vec3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def length(a: Vec3) -> float:
    return math.sqrt(dot(a, a))


def normalize(a: Vec3) -> Vec3:
    n = length(a)
    return scale(a, 1.0 / n) if n > 0 else a


def frame(forward: Vec3, up: Vec3 = (0.0, 1.0, 0.0)) -> tuple[Vec3, Vec3, Vec3]:
    """(forward, right, up) of a view looking along the unit `forward`, `up` its up."""
    right = normalize(cross(forward, up))
    if length(right) < 1e-9:  # looking straight along `up`
        right = (1.0, 0.0, 0.0)
    return forward, right, cross(right, forward)


def basis(camera: Camera) -> tuple[Vec3, Vec3, Vec3]:
    """(forward, right, up) unit vectors of the camera."""
    return frame(normalize(sub(camera.target, camera.position)), camera.up)


def spherical(camera: Camera) -> Orbit:
    """(distance, yaw, pitch) of the camera's position about its target."""
    offset = sub(camera.position, camera.target)
    r = length(offset)
    yaw = math.atan2(offset[0], offset[2])
    pitch = math.asin(max(-1.0, min(1.0, offset[1] / r)))
    return r, yaw, pitch


def offset(r: float, yaw: float, pitch: float) -> Vec3:
    """The point at spherical (r, yaw, pitch) about the origin."""
    flat = r * math.cos(pitch)  # the distance in the horizontal plane
    return (flat * math.sin(yaw), r * math.sin(pitch), flat * math.cos(yaw))


def place(camera: Camera, r: float, yaw: float, pitch: float) -> None:
    """Put the camera at spherical (r, yaw, pitch) about its target."""
    camera.position = add(camera.target, offset(r, yaw, pitch))


def orbit(camera: Camera, dx: float, dy: float) -> None:
    """Drag by (dx, dy) pixels: right turns the scene right, up tilts it toward the viewer."""
    r, yaw, pitch = spherical(camera)
    yaw -= dx * ORBIT_RADIANS_PER_PIXEL
    pitch = max(-MAX_PITCH, min(MAX_PITCH, pitch - dy * ORBIT_RADIANS_PER_PIXEL))
    place(camera, r, yaw, pitch)


def pan(camera: Camera, dx: float, dy: float, viewport_height: float) -> None:
    """Slide camera and target so the point under the cursor follows a drag of (dx, dy) px."""
    _, right, up = basis(camera)
    r = length(sub(camera.position, camera.target))
    metres_per_pixel = (
        2.0 * r * math.tan(math.radians(camera.cfg.fov_y) / 2) / max(viewport_height, 1.0)
    )
    move = add(scale(right, -dx * metres_per_pixel), scale(up, -dy * metres_per_pixel))
    camera.position = add(camera.position, move)
    camera.target = add(camera.target, move)


def zoom(camera: Camera, clicks: float) -> None:
    """Each click forward brings the camera 10 % closer to its target."""
    r, yaw, pitch = spherical(camera)
    r = max(MIN_DISTANCE, min(MAX_DISTANCE, r * ZOOM_PER_CLICK**clicks))
    place(camera, r, yaw, pitch)


def ray(camera: Camera, x: float, y: float, width: float, height: float) -> tuple[Vec3, Vec3]:
    """World-space (origin, unit direction) through window point (x, y), y up from the bottom."""
    forward, right, up = basis(camera)
    aspect = width / max(height, 1.0)
    t = math.tan(math.radians(camera.cfg.fov_y) / 2)
    nx = 2.0 * x / max(width, 1.0) - 1.0
    ny = 2.0 * y / max(height, 1.0) - 1.0
    direction = add(forward, add(scale(right, nx * t * aspect), scale(up, ny * t)))
    return camera.position, normalize(direction)


def project(camera: Camera, point: Vec3, width: float, height: float) -> tuple[float, float]:
    """Window (x, y) of a world point in front of the camera (the inverse of `ray`)."""
    forward, right, up = basis(camera)
    rel = sub(point, camera.position)
    depth = dot(rel, forward)
    t = math.tan(math.radians(camera.cfg.fov_y) / 2)
    aspect = width / max(height, 1.0)
    nx = dot(rel, right) / (depth * t * aspect)
    ny = dot(rel, up) / (depth * t)
    return (nx + 1.0) * width / 2, (ny + 1.0) * height / 2
