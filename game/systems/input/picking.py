"""Click-to-select and what a press lands on: a CPU ray cast against each entity's bounds at
its drawn pose, the light gizmos' arrows on screen, and the point of the physics plane under
the pointer.

The ball is a sphere; boards and the floor are boxes of their mesh extents, turned by the
pose angle about z (the physics plane's normal).
"""

from __future__ import annotations

import math

from game.world.components import Entity, EntityKind, Selection, Target, Vec3
from game.world.gizmo_row import handle_points
from game.world.world import World


def ray_sphere(origin: Vec3, direction: Vec3, center: Vec3, radius: float) -> float | None:
    """Distance along a unit-direction ray to the first hit on the sphere, or None."""
    oc = (origin[0] - center[0], origin[1] - center[1], origin[2] - center[2])
    b = sum(oc[i] * direction[i] for i in range(3))
    c = sum(v * v for v in oc) - radius * radius
    disc = b * b - c
    if disc < 0:
        return None
    root = math.sqrt(disc)
    return next((t for t in (-b - root, -b + root) if t >= 0), None)


def ray_box(origin: Vec3, direction: Vec3, center: Vec3, half: Vec3, angle: float) -> float | None:
    """Distance to the first hit on a box turned `angle` about z around its centre, or None."""
    c, s = math.cos(-angle), math.sin(-angle)
    ox, oy, oz = (origin[0] - center[0], origin[1] - center[1], origin[2] - center[2])
    o = (c * ox - s * oy, s * ox + c * oy, oz)
    d = (c * direction[0] - s * direction[1], s * direction[0] + c * direction[1], direction[2])
    near, far = -math.inf, math.inf
    for i in range(3):
        if abs(d[i]) < 1e-12:
            if abs(o[i]) > half[i]:
                return None
            continue
        t1, t2 = (-half[i] - o[i]) / d[i], (half[i] - o[i]) / d[i]
        near, far = max(near, min(t1, t2)), min(far, max(t1, t2))
        if near > far:
            return None
    if far < 0:
        return None
    return near if near >= 0 else far


def hit_distance(entity: Entity, origin: Vec3, direction: Vec3, alpha: float) -> float | None:
    pose = entity.transform.at(alpha)
    center = (pose.x, pose.y, entity.transform.z)
    if entity.kind is EntityKind.BALL and entity.ball is not None:
        return ray_sphere(origin, direction, center, entity.ball.cfg.radius)
    if entity.mesh is None:
        return None
    sx, sy, sz = entity.mesh.size
    return ray_box(origin, direction, center, (sx / 2, sy / 2, sz / 2), pose.angle)


def first_hit(world: World, origin: Vec3, direction: Vec3) -> Entity | None:
    """The entity this ray meets first at its drawn pose, if any."""
    best, found = math.inf, None
    for entity in world.entities:
        t = hit_distance(entity, origin, direction, world.clock.alpha)
        if t is not None and t < best:
            best, found = t, entity
    return found


def pick(world: World, origin: Vec3, direction: Vec3) -> Selection:
    """The selection a click along this ray makes: the ball, a swing, the floor or else the
    background."""
    entity = first_hit(world, origin, direction)
    if entity is None:
        return Selection(Target.BACKGROUND)
    if entity.kind is EntityKind.BALL:
        return Selection(Target.BALL)
    if entity.kind is EntityKind.SWING:
        return Selection.swing(next(i for i, e in enumerate(world.swings) if e is entity))
    return Selection(Target.FLOOR)


def plane_point(origin: Vec3, direction: Vec3) -> tuple[float, float] | None:
    """Where the ray meets the physics plane z = 0, or None (parallel, or behind the eye)."""
    if abs(direction[2]) < 1e-12:
        return None
    t = -origin[2] / direction[2]
    if t < 0.0:
        return None
    return (origin[0] + t * direction[0], origin[1] + t * direction[1])


def light_handle(world: World, x: float, y: float, size: tuple[float, float]) -> int | None:
    """The light whose gizmo arrow is under window point (x, y), while gizmos are shown."""
    if not world.render.gizmos or not world.lights:
        return None
    points = enumerate(handle_points(size[0], size[1], len(world.lights)))
    # Within its reach of its centre; the nearest centre wins (the first of equals).
    reached = [(d, i) for i, (cx, cy, r) in points if (d := math.hypot(x - cx, y - cy)) <= r]
    return min(reached, default=(0.0, None))[1]
