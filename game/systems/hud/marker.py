"""A thin frame around each selected object on screen, so the user sees what keys will edit.

The frame is the screen-space bounding rectangle of the object's bounds (sphere or turned
box) projected with the same camera model picking uses; objects behind the camera get none.
"""

from __future__ import annotations

import pyglet

from game.systems.hud.layout import Rect
from game.world import framing
from game.world import view as cam
from game.world.components import Entity, Target
from game.world.selection import selected_entities
from game.world.world import World

COLOR = (255, 210, 90, 220)
PAD = 4.0


def screen_rect(
    entity: Entity, world: World, view: Rect
) -> tuple[float, float, float, float] | None:
    """(x0, y0, x1, y1) in window units around the drawn object, or None if not in front;
    `view` is the 3D view's rectangle (x, y, width, height)."""
    corners = framing.drawn_corners(entity, world.clock.alpha)
    if corners is None:
        return None
    forward, _, _ = cam.basis(world.camera)
    if any(cam.dot(cam.sub(p, world.camera.position), forward) <= 0.05 for p in corners):
        return None
    vx, vy, vw, vh = view
    points = [cam.project(world.camera, p, vw, vh) for p in corners]
    xs, ys = [vx + p[0] for p in points], [vy + p[1] for p in points]
    return min(xs) - PAD, min(ys) - PAD, max(xs) + PAD, max(ys) + PAD


def move(shape: pyglet.shapes.Box | pyglet.shapes.Rectangle, rect: Rect) -> None:
    """Put a frame or backdrop at `rect` (x, y, width, height), touching it only when it
    moved."""
    if (shape.x, shape.y, shape.width, shape.height) != rect:
        shape.position = rect[:2]
        shape.width, shape.height = rect[2:]


class SelectionMarker:
    """Reusable outline boxes, one per selected entity."""

    def __init__(self) -> None:
        self.boxes: list[pyglet.shapes.Box] = []
        self.rects: list[tuple[float, float, float, float]] = []

    def update(self, world: World, view: Rect) -> None:
        if world.ui.selected.target is Target.FLOOR:  # the floor fills the view: no frame
            self.rects = []
            return
        rects = [screen_rect(e, world, view) for e in selected_entities(world)]
        self.rects = [r for r in rects if r is not None]
        while len(self.boxes) < len(self.rects):
            self.boxes.append(pyglet.shapes.Box(0, 0, 1, 1, thickness=1.5, color=COLOR))
        for box, (x0, y0, x1, y1) in zip(self.boxes, self.rects, strict=False):
            move(box, (x0, y0, x1 - x0, y1 - y0))

    def draw(self) -> None:
        for box in self.boxes[: len(self.rects)]:
            box.draw()

    def release(self) -> None:
        for box in self.boxes:
            box.delete()
        self.boxes.clear()
