"""Build the pymunk space for a world: settings scaled to the scene, ball and board colliders."""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk

from game.systems.physics.ball import build_ball
from game.systems.physics.contact import ContactHold, Face
from game.systems.physics.swing import SwingModel, build_swing
from game.world.world import World

BALL_TYPE = 1
#: Fixed boards, and swinging ones (whose contacts with the ball contact.py corrects).
BOARD_TYPE = 2
SWING_TYPE = 3
#: Boards share a group so they never collide with each other, only with the ball.
BOARD_GROUP = 1
#: Allowed overlap, as a fraction of the smallest length that collides (ball radius, board
#: thickness): 6 um for the default scene (pymunk's default 0.1 assumes pixels). The ball
#: rests and rolls this deep in a board (see contact.py and docs/physics.md).
SLOP_FRACTION = 1e-4
#: pymunk's collision_bias: the fraction of an overlap left after one second. 0 pushes all
#: of the overlap beyond the slop out in the next step (through pseudo-velocities, which add
#: no kinetic energy); pymunk's default (0.9^60) leaves 97 % of it per step at 240 Hz.
COLLISION_BIAS = 0.0
#: The contact solver needs about one iteration per this much ball-to-board mass ratio: at
#: 10 iterations a ball 100x its 2 kg board sank through it twice in an hour simulated,
#: at 20 or more never (game/bench/soak/run_physics.py); 50x was clean at 10.
MASS_RATIO_PER_ITERATION = 5.0
MAX_ITERATIONS = 1000


@dataclass
class PhysicsScene:
    """The space and handles to the bodies the system reads and writes."""

    space: pymunk.Space
    ball: pymunk.Body | None
    #: A circle, or the ball collider's convex pieces.
    ball_shapes: list[pymunk.Shape]
    swings: list[SwingModel]
    #: The thinnest board collider (m), which sets the pass-through speed.
    collider_thickness: float
    #: The post-solve correction of the ball's contacts with swinging boards.
    hold: ContactHold


def scene_slop(world: World) -> float:
    """collision_slop in metres for this scene (from the ball's radius, or half its narrowest
    width, and the thinnest board collider)."""
    sizes = [s.thickness for s in world.swing_bodies]
    ball = world.ball
    if ball is not None and ball.ball is not None:
        sizes.append(ball.ball.half_width)
    return SLOP_FRACTION * min(sizes) if sizes else 0.001


def solver_iterations(world: World) -> int:
    """The configured iterations, raised for a ball much heavier than the lightest board."""
    iterations = world.simulation.iterations
    ball = world.ball
    masses = [s.cfg.mass for s in world.swing_bodies]
    if ball is not None and ball.ball is not None and masses:
        ratio = ball.ball.cfg.mass / min(masses)
        iterations = max(iterations, math.ceil(ratio / MASS_RATIO_PER_ITERATION))
    return min(iterations, MAX_ITERATIONS)


def configure_space(scene: PhysicsScene, world: World) -> None:
    """Apply the world's simulation settings (gravity, solver iterations) to the space."""
    space, sim = scene.space, world.simulation
    space.iterations = solver_iterations(world)
    space.gravity = (0.0, -sim.gravity)
    scene.hold.gravity = sim.gravity
    for model in scene.swings:
        if model.params is not None:
            model.params.set_gravity(sim.gravity)


def build_space(world: World) -> PhysicsScene:
    """A space holding the world's ball and swings in their current state, configured."""
    space = pymunk.Space()
    space.collision_slop = scene_slop(world)
    space.collision_bias = COLLISION_BIAS
    board_filter = pymunk.ShapeFilter(group=BOARD_GROUP)
    swings: list[SwingModel] = []
    for swing in world.swing_bodies:
        model = build_swing(swing, space.static_body)
        for board in model.shapes:
            board.collision_type = SWING_TYPE if swing.is_pendulum else BOARD_TYPE
            board.filter = board_filter
        space.add(model.body, *model.shapes)
        if model.joint is not None:
            space.add(model.joint)
        swings.append(model)
    ball_body = None
    ball_shapes: list[pymunk.Shape] = []
    radius = 1.0  # no ball, no contacts
    ball_entity = world.ball
    if ball_entity is not None and ball_entity.ball is not None:
        radius = ball_entity.ball.cfg.radius
        ball_body, ball_shapes = build_ball(ball_entity.ball, ball_entity.transform.pose)
        for shape in ball_shapes:
            shape.collision_type = BALL_TYPE
        space.add(ball_body, *ball_shapes)
    thickness = min((s.thickness for s in world.swing_bodies), default=math.inf)
    hold = ContactHold(space.collision_slop, radius, _faces(world, swings))
    scene = PhysicsScene(space, ball_body, ball_shapes, swings, thickness, hold)
    configure_space(scene, world)
    return scene


def holds_contacts(world: World) -> bool:
    """Whether the contact correction applies: it solves a round ball's contact with a
    flat face; a ball of convex pieces is left to pymunk's solver."""
    entity = world.ball
    return entity is not None and entity.ball is not None and entity.ball.collider is None


def _faces(world: World, swings: list[SwingModel]) -> dict[pymunk.Shape, Face]:
    """The contact correction's view of every swinging board's collider (rounded boxes
    only: an outline's pieces are left to pymunk's solver)."""
    faces: dict[pymunk.Shape, Face] = {}
    ball = world.ball
    ball_friction = ball.ball.cfg.friction if ball is not None and ball.ball is not None else 0.0
    for s, model in zip(world.swing_bodies, swings, strict=True):
        if not s.is_pendulum or s.collider is not None:
            continue
        length, thickness, _ = s.cfg.board
        box = model.shapes[0]  # a rounded box is one shape
        faces[box] = Face(
            tilt=s.tilt,
            centre=(0.0, -s.cfg.rod_length),
            half_thickness=thickness / 2,
            flat=length / 2 - box.radius,
            friction=box.friction * ball_friction,
        )
    return faces
