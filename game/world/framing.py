"""What the camera frames: boxes around entities, the board under the ball, and the camera
distance that fits a box into the view at a given orientation.

Pure functions of world data (no GL): the camera rig (`game.world.rig`), the view actions
(`game.world.edits`) and the tests use them. Boxes are axis-aligned, (lo, hi) corners.
"""

from __future__ import annotations

import itertools
import math

from game.world import view
from game.world.components import Entity, EntityKind, Vec3
from game.world.selection import selected_entities
from game.world.world import World

Box = tuple[Vec3, Vec3]

#: The fitted box fills this fraction of the view's width or height, whichever binds first.
FIT_FILL = 0.85
#: Focus on a small selection frames at least this extent (m) around it, so the ball
#: fills about a sixth of the view instead of all of it.
FOCUS_MIN_SIZE = 0.7
#: A board supports the ball when the ball's centre is over it and at most this far (m)
#: above its top face plus the ball's radius (the ball bounces and flies between boards).
SUPPORT_GAP = 0.3
#: Pitch of the top view: the steepest the orbit allows, so orbiting from it does not jump.
TOP_PITCH = view.MAX_PITCH


def union(*boxes: Box) -> Box:
    """The smallest box holding all of `boxes`."""
    lo = tuple(min(b[0][i] for b in boxes) for i in range(3))
    hi = tuple(max(b[1][i] for b in boxes) for i in range(3))
    return (lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2])


def centre(box: Box) -> Vec3:
    lo, hi = box
    return ((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2)


def corners(box: Box) -> list[Vec3]:
    lo, hi = box
    return [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]


def padded(box: Box, min_size: float) -> Box:
    """`box` grown about its centre so each side is at least `min_size`."""
    c = centre(box)
    sides = [max((hi - lo) / 2, min_size / 2) for lo, hi in zip(*box, strict=True)]
    half = (sides[0], sides[1], sides[2])
    return view.sub(c, half), view.add(c, half)


def _turned_corners(x: float, y: float, z: float, angle: float, size: Vec3) -> list[Vec3]:
    """The corners of a box of `size` centred at (x, y, z), turned by `angle` about z."""
    hx, hy, hz = size[0] / 2, size[1] / 2, size[2] / 2
    c, s = math.cos(angle), math.sin(angle)
    return [
        (x + c * ax - s * ay, y + s * ax + c * ay, z + az)
        for ax, ay, az in itertools.product((-hx, hx), (-hy, hy), (-hz, hz))
    ]


def _bounds(points: list[Vec3]) -> Box:
    return union(*((p, p) for p in points))


def drawn_corners(entity: Entity, alpha: float) -> list[Vec3] | None:
    """The corners of what an entity draws at its drawn pose: the cube about the ball's
    sphere, or its mesh's turned box (a swing's board, the floor); None without either."""
    pose = entity.transform.at(alpha)
    if entity.kind is EntityKind.BALL and entity.ball is not None:
        d = 2 * entity.ball.cfg.radius
        return _turned_corners(pose.x, pose.y, entity.transform.z, 0.0, (d, d, d))
    if entity.mesh is None:
        return None
    return _turned_corners(pose.x, pose.y, entity.transform.z, pose.angle, entity.mesh.size)


def drawn_box(entity: Entity, alpha: float) -> Box | None:
    """The bounds of what an entity draws at its drawn pose (`drawn_corners`)."""
    corners = drawn_corners(entity, alpha)
    return None if corners is None else _bounds(corners)


def entity_box(entity: Entity, alpha: float) -> Box | None:
    """An entity's bounds at its drawn pose (`drawn_box`); a pendulum's include its mount."""
    box = drawn_box(entity, alpha)
    swing = entity.swing
    if box is not None and swing is not None and swing.is_pendulum:
        mx, my = swing.cfg.mount
        half = swing.cfg.board[2] / 2
        box = union(box, ((mx, my, entity.transform.z - half), (mx, my, entity.transform.z + half)))
    return box


def board_rest_box(entity: Entity) -> Box:
    """A swing's board hanging at rest (rod straight down): a box that does not sway."""
    swing = entity.swing
    assert swing is not None
    pose = swing.board_pose(0.0)
    return _bounds(_turned_corners(pose.x, pose.y, entity.transform.z, pose.angle, swing.cfg.board))


def chain_box(world: World) -> Box | None:
    """Everything of the chain: swings, mounts, the ball and its spawn point, and where the
    lights cast their shadows on the floor."""
    alpha = world.clock.alpha
    parts = (entity_box(e, alpha) for e in world.entities if e.kind is not EntityKind.FLOOR)
    boxes = [b for b in parts if b is not None]
    ball = world.ball
    if ball is not None and ball.ball is not None:
        (sx, sy), r = ball.ball.cfg.position, ball.ball.cfg.radius
        boxes.append(((sx - r, sy - r, -r), (sx + r, sy + r, r)))
    if not boxes:
        return None
    box = union(*boxes)
    floor = world.floor
    if floor is None or floor.mesh is None:
        return box
    top = floor.transform.pose.y + floor.mesh.size[1] / 2
    shadows = [box]
    for light in world.lights:
        dx, dy, dz = light.direction
        if dy >= 0:
            continue  # a light from below casts nothing on the floor
        for x, y, z in corners(box):
            t = max(y - top, 0.0) / -dy
            q = (x + dx * t, top, z + dz * t)
            shadows.append((q, q))
    return union(*shadows)


def selection_box(world: World) -> Box | None:
    """What focus frames: the selected entities (all swings, one, the ball, the floor);
    None for the background or a light, which have no place in the scene."""
    boxes = [b for e in selected_entities(world) for b in [entity_box(e, world.clock.alpha)] if b]
    return padded(union(*boxes), FOCUS_MIN_SIZE) if boxes else None


def support_index(world: World) -> int | None:
    """The swing (index in travel order) whose board the ball is on or just above, or None.

    The ball is over a board when its centre, in the board's own frame, lies within the
    board's length and between its top face and SUPPORT_GAP plus a radius above it; of
    several, the nearest.
    """
    ball = world.ball
    if ball is None or ball.ball is None:
        return None
    alpha = world.clock.alpha
    b = ball.transform.at(alpha)
    reach = ball.ball.cfg.radius + SUPPORT_GAP
    best, choice = math.inf, None
    for index, entity in enumerate(world.swings):
        swing = entity.swing
        if swing is None:
            continue
        pose = entity.transform.at(alpha)
        c, s = math.cos(pose.angle), math.sin(pose.angle)
        dx, dy = b.x - pose.x, b.y - pose.y
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        length, thickness, _ = swing.cfg.board
        above = ly - thickness / 2
        if abs(lx) <= length / 2 and 0.0 <= above <= reach and above < best:
            best, choice = above, index
    return choice


def orbit_basis(yaw: float, pitch: float) -> tuple[Vec3, Vec3, Vec3]:
    """(forward, right, up) of a camera at (yaw, pitch) about its target (`view.place`)."""
    return view.frame(view.scale(view.offset(1.0, yaw, pitch), -1.0))


def fit_view(
    box: Box, yaw: float, pitch: float, fov_y: float, aspect: float, fill: float = FIT_FILL
) -> tuple[Vec3, float]:
    """(target, distance) of a camera at (yaw, pitch) that shows the whole box, centred on
    the screen (not only about the box's centre: near corners look bigger) and filling
    `fill` of the view's width or height. A few rounds of fitting the distance about a
    target, then moving the target to the middle of the box's picture."""
    forward, right, up = orbit_basis(yaw, pitch)
    ty = math.tan(math.radians(fov_y) / 2)
    tx = ty * max(aspect, 1e-6)
    target = centre(box)
    distance = _fit_about(box, target, forward, right, up, ty * fill * max(aspect, 1e-6), ty * fill)
    for _ in range(6):
        eye = view.sub(target, view.scale(forward, distance))
        xs, ys = [], []
        for p in corners(box):
            rel = view.sub(p, eye)
            depth = max(view.dot(rel, forward), 1e-6)
            xs.append(view.dot(rel, right) / (depth * tx))
            ys.append(view.dot(rel, up) / (depth * ty))
        mx, my = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
        shift = view.add(view.scale(right, mx * tx * distance), view.scale(up, my * ty * distance))
        target = view.add(target, shift)
        distance = _fit_about(box, target, forward, right, up, tx * fill, ty * fill)
    return target, distance


def _fit_about(
    box: Box, target: Vec3, forward: Vec3, right: Vec3, up: Vec3, tx: float, ty: float
) -> float:
    """The distance from `target` at which every corner of the box is inside the view whose
    half-width and half-height at unit depth are tx and ty."""
    need = view.MIN_DISTANCE
    for p in corners(box):
        rel = view.sub(p, target)
        depth = view.dot(rel, forward)
        need = max(
            need,
            abs(view.dot(rel, right)) / tx - depth,
            abs(view.dot(rel, up)) / ty - depth,
            view.MIN_DISTANCE - depth,
        )
    return min(need, view.MAX_DISTANCE)
