"""Click-to-select: a CPU ray cast against each entity's bounds at its drawn pose.

The ball is a sphere; boards and the floor are boxes of their mesh extents, turned by the
pose angle about z (the physics plane's normal).
"""

from __future__ import annotations

import math

from game.world.components import Entity, EntityKind, Selection, Target, Vec3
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
    for t in (-b - root, -b + root):
        if t >= 0:
            return t
    return None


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
        return ray_sphere(origin, direction, center, entity.ball.radius)
    if entity.mesh is None:
        return None
    sx, sy, sz = entity.mesh.size
    return ray_box(origin, direction, center, (sx / 2, sy / 2, sz / 2), pose.angle)


def pick(world: World, origin: Vec3, direction: Vec3) -> Selection:
    """The selection a click along this ray makes: the ball, a swing, the floor or else the
    background."""
    best, choice = math.inf, Selection(Target.BACKGROUND)
    swings = {id(e): i for i, e in enumerate(world.swings)}
    for entity in world.entities:
        t = hit_distance(entity, origin, direction, world.clock.alpha)
        if t is None or t >= best:
            continue
        best = t
        if entity.kind is EntityKind.BALL:
            choice = Selection(Target.BALL)
        elif entity.kind is EntityKind.SWING:
            choice = Selection.swing(swings[id(entity)])
        else:
            choice = Selection(Target.FLOOR)
    return choice
