"""Drags that take hold of something in the scene: the ball or a swing on a spring, a swing's
mount or a fixed board's centre, a light's gizmo arrow.

A `SceneDrag` starts where the press landed and follows the pointer. Holding (grab) is an
edit at every move, so the physics sees each target as it comes (and a recording of the
edits holds them). Moving a swing or aiming a light previews: the drawn value follows the
pointer while the physics and the undo history see nothing, and the release puts the old
value back and makes one edit with the new one (`move`, `aim_light`), which the physics
rebuilds from. A cancelled drag (the window lost focus) leaves everything as it was.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from enum import Enum
from typing import Any

from game.world import view as camera
from game.world.components import Entity, Pose, Vec2, Vec3
from game.world.edits import aimed_direction
from game.world.gizmo_row import handle_points
from game.world.grab import Grab, Held, max_force_for
from game.world.hands import preview_position, settled_position
from game.world.world import World

#: Attempts an action and says its message in the HUD; True if it was done (not refused).
Perform = Callable[[World, str, Any], bool]


class DragKind(Enum):
    """What a drag does; the value is the action it performs."""

    GRAB = "grab"
    MOVE = "move"
    AIM = "aim_light"


@dataclass
class Landing:
    """What a press landed on: a light's arrow, an entity (at its drawn pose), and the
    physics plane's point under the pointer."""

    handle: int | None = None
    entity: Entity | None = None
    pose: Pose | None = None
    point: Vec2 | None = None


def _rotate(v: Vec3, axis: Vec3, angle: float) -> Vec3:
    """v turned `angle` about the unit `axis` (Rodrigues)."""
    c, s = math.cos(angle), math.sin(angle)
    k = camera.cross(axis, v)
    d = camera.dot(axis, v) * (1.0 - c)
    return camera.add(camera.add(camera.scale(v, c), camera.scale(k, s)), camera.scale(axis, d))


@dataclass
class SceneDrag:
    """One drag of something in the scene, from its start to its release."""

    kind: DragKind
    index: int
    #: MOVE, AIM: the value before the drag (a place, a direction); `current` starts there.
    original: Any = None
    #: GRAB: the grab as last performed; MOVE: the swing and the pointer's start.
    grab: Grab | None = None
    entity: Entity | None = None
    start_point: Vec2 | None = None
    #: AIM: +1 when the arrow's tip pointed away from the viewer at the start, else -1;
    #: radians per pixel that keep the tip under the pointer.
    side: float = 1.0
    rate: float = 0.0

    def __post_init__(self) -> None:
        self.current = self.original

    # -- starting ------------------------------------------------------------------------
    @staticmethod
    def hold(
        world: World, landing: Landing, point: Vec2 | None, perform: Perform
    ) -> SceneDrag | None:
        """Take the ball or a swing on the spring (None: nothing there to hold)."""
        entity, pose, start = landing.entity, landing.pose, landing.point
        if entity is None or pose is None or start is None or point is None:
            return None
        if entity.ball is not None:
            held, index, origin, turn = Held.BALL, 0, (pose.x, pose.y), pose.angle
            mass = entity.ball.cfg.mass
        elif entity.swing is not None:
            s = entity.swing
            index = next(i for i, e in enumerate(world.swings) if e is entity)
            held, origin, mass = Held.SWING, s.cfg.mount, s.cfg.mass
            turn = pose.angle - s.tilt if s.is_pendulum else 0.0
        else:
            return None
        dx, dy = start[0] - origin[0], start[1] - origin[1]
        c, s_ = math.cos(-turn), math.sin(-turn)
        anchor = (c * dx - s_ * dy, s_ * dx + c * dy)
        force = max_force_for(mass, world.simulation.gravity)
        grab = Grab(held, index, anchor, point, max_force=force)
        if not perform(world, "grab", grab):
            return None
        return SceneDrag(DragKind.GRAB, index, grab=world.grab)

    @staticmethod
    def move(world: World, landing: Landing) -> SceneDrag | None:
        """Take a swing's mount (a fixed board's centre) in the plane."""
        entity = landing.entity
        if entity is None or entity.swing is None or landing.point is None:
            return None
        s = entity.swing
        index = next(i for i, e in enumerate(world.swings) if e is entity)
        original = s.cfg.mount if s.is_pendulum else s.cfg.center
        return SceneDrag(DragKind.MOVE, index, original, entity=entity, start_point=landing.point)

    @staticmethod
    def aim(world: World, index: int, size: tuple[int, int]) -> SceneDrag:
        """Take light `index`'s arrow."""
        direction = world.lights[index].direction
        forward, _, _ = camera.basis(world.camera)
        radius = max(handle_points(size[0], size[1], len(world.lights))[index][2], 1.0)
        side = 1.0 if camera.dot(direction, forward) >= 0.0 else -1.0
        rate = min(max(1.0 / radius, 0.002), 0.05)
        return SceneDrag(DragKind.AIM, index, direction, side=side, rate=rate)

    # -- following -----------------------------------------------------------------------
    def follow(
        self, world: World, point: Vec2 | None, delta: tuple[float, float], perform: Perform
    ) -> None:
        """The pointer moved to plane point `point` (None: off the plane) by `delta` pixels."""
        if self.kind is DragKind.GRAB:
            moved = self.grab.moved(point) if point is not None and self.grab else None
            if moved is not None and perform(world, "grab", moved):
                self.grab = world.grab
        elif self.kind is DragKind.MOVE:
            if point is None or self.start_point is None or self.entity is None:
                return
            x0, y0 = self.original
            wanted = (x0 + point[0] - self.start_point[0], y0 + point[1] - self.start_point[1])
            self.current = settled_position(world, self.index, wanted)
            preview_position(self.entity, self.current)
        else:  # AIM: the arrow turns about the view's axes
            _, right, up = camera.basis(world.camera)
            d = _rotate(self.current, up, -self.side * delta[0] * self.rate)
            d = _rotate(d, right, self.side * delta[1] * self.rate)
            self.current = aimed_direction(d)
            world.lights[self.index] = replace(world.lights[self.index], direction=self.current)

    # -- ending --------------------------------------------------------------------------
    def finish(self, world: World, perform: Perform) -> None:
        """The button was let go: let go of the body, or make the drag's one edit."""
        self.cancel(world, perform)
        if self.kind is not DragKind.GRAB and self.current != self.original:
            perform(world, self.kind.value, (self.index, self.current))

    def cancel(self, world: World, perform: Perform) -> None:
        """Stop without an edit (focus lost): let go, or put the previewed value back."""
        if self.kind is DragKind.GRAB:
            perform(world, "grab", None)
        elif self.kind is DragKind.MOVE and self.entity is not None:
            preview_position(self.entity, self.original)
        elif self.kind is DragKind.AIM and self.index < len(world.lights):
            world.lights[self.index] = replace(world.lights[self.index], direction=self.original)
