"""What to draw this frame: the world's entities turned into meshes with model matrices.

Reads only plain world data. Swings become a board at the entity's interpolated pose (the
shipped board generated for its size and corner radius, so the drawn board is the
simulated one) and,
for pendulums, two rods from the mount to the board's top face (at its front and back
edges in z) and a mount block; fixed boards have no rod.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from game.assets import BOARD_MESH, MOUNT_MESH, ROD_MESH
from game.assets.mesh import DEFAULT_PLACEMENT, Size
from game.assets.placement import Placement
from game.config.schema import MaterialConfig as Material
from game.systems.render.camera import floats3, model_matrix
from game.world.components import Entity, EntityKind
from game.world.world import World

ROD_DIAMETER = 0.016
#: Rods sit this far inside the board's front and back edges.
ROD_INSET = 0.035
MOUNT_SIZE = (0.12, 0.07, 0.0)  # z is the board depth plus MOUNT_OVERHANG
MOUNT_OVERHANG = 0.08
HARDWARE = Material(color=(0.62, 0.63, 0.66), texture=None, ka=0.2, kd=0.6, ks=0.6, shininess=48.0)


@dataclass
class DrawItem:
    """One mesh instance: `size` is what the mesh file is fitted to (as `placement` says),
    `model` places it."""

    mesh: Path
    size: Size
    model: np.ndarray
    material: Material
    caster: bool
    floor: bool = False
    entity_id: int = 0
    placement: Placement = DEFAULT_PLACEMENT
    #: A board drawn as generated for its size and this corner radius (the physics
    #: collider's shape) rather than from the mesh file; None for every other mesh.
    rounding: float | None = None


@dataclass(frozen=True)
class FloorPlane:
    """The floor's top face: y and its rectangle in x and z."""

    y: float
    x0: float
    x1: float
    z0: float
    z1: float


def build_items(world: World) -> tuple[list[DrawItem], FloorPlane | None]:
    """Draw items for every entity at the clock's interpolation alpha, plus the floor plane."""
    alpha = float(world.clock.alpha)
    items: list[DrawItem] = []
    floor: FloorPlane | None = None
    for entity in world.entities:
        if entity.mesh is None:
            continue
        pose = entity.transform.at(alpha)
        z = entity.transform.z
        size = floats3(entity.mesh.size)
        is_floor = entity.kind is EntityKind.FLOOR
        swing = entity.swing
        # The shipped board with the rounded-box collider: drawn as that box, generated.
        board = swing is not None and swing.collider is None and entity.mesh.path == BOARD_MESH
        items.append(
            DrawItem(
                entity.mesh.path,
                size,
                model_matrix(pose.x, pose.y, z, 0.0 if is_floor else pose.angle),
                entity.material,
                caster=not is_floor,
                floor=is_floor,
                entity_id=entity.id,
                placement=entity.mesh.placement,
                rounding=float(swing.cfg.corner_radius) if swing and board else None,
            )
        )
        if is_floor:
            hx, hz = size[0] / 2, size[2] / 2
            floor = FloorPlane(pose.y + size[1] / 2, pose.x - hx, pose.x + hx, z - hz, z + hz)
        elif swing is not None and swing.is_pendulum:
            items.extend(_hardware(entity, pose.x, pose.y, pose.angle, z))
    return items, floor


def _hardware(entity: Entity, x: float, y: float, angle: float, z: float) -> list[DrawItem]:
    """Two rods and the mount block of a pendulum swing."""
    swing = entity.swing
    assert swing is not None
    _, thickness, depth = swing.cfg.board
    mx, my = swing.cfg.mount
    # Where the rods meet the board: its top face above the centre.
    ax = x - math.sin(angle) * thickness / 2
    ay = y + math.cos(angle) * thickness / 2
    dx, dy = mx - ax, my - ay
    length = math.hypot(dx, dy)
    out: list[DrawItem] = []
    if length > 1e-6:
        theta = math.atan2(-dx, dy)  # turns the rod mesh's +y onto the board->mount vector
        cx, cy = (mx + ax) / 2, (my + ay) / 2
        for side in (-1.0, 1.0):
            rz = z + side * (depth / 2 - ROD_INSET)
            rod = model_matrix(cx, cy, rz, theta, (ROD_DIAMETER, length, ROD_DIAMETER))
            out.append(
                DrawItem(ROD_MESH, (1.0, 1.0, 1.0), rod, HARDWARE, True, entity_id=entity.id)
            )
    mount = (MOUNT_SIZE[0], MOUNT_SIZE[1], depth + MOUNT_OVERHANG)
    model = model_matrix(mx, my + MOUNT_SIZE[1] / 2 - 0.01, z, 0.0)
    out.append(DrawItem(MOUNT_MESH, mount, model, HARDWARE, True, entity_id=entity.id))
    return out
