"""Build a world of entities from a validated scene, and turn a world back into a scene."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from game.assets import BALL_MESH, BOARD_MESH, FLOOR_MESH
from game.config.schema import (
    BallConfig,
    CameraConfig,
    FloorConfig,
    SceneConfig,
    SwingConfig,
    SwingKind,
)
from game.world import view
from game.world.components import (
    BallBody,
    Camera,
    Entity,
    EntityKind,
    FloorBody,
    MeshRef,
    Pose,
    SwingBody,
    Transform,
)
from game.world.meshes import ball_collider, board_collider, mesh_ref
from game.world.world import World

FLOOR_THICKNESS = 0.04


def _entity(entity_id: int, kind: EntityKind, pose: Pose, mesh: MeshRef, **body: Any) -> Entity:
    """An entity of this body standing still at `pose` (nothing to interpolate)."""
    return Entity(entity_id, kind, Transform(pose.copy(), pose.copy()), mesh, **body)


def ball_entity(entity_id: int, cfg: BallConfig) -> Entity:
    d = 2 * cfg.radius
    mesh = mesh_ref(cfg.mesh, BALL_MESH, (d, d, d))
    body = BallBody(cfg, velocity=cfg.velocity, collider=ball_collider(cfg))
    return _entity(entity_id, EntityKind.BALL, Pose(*cfg.position, 0.0), mesh, ball=body)


def swing_body(cfg: SwingConfig, same_shape: SwingBody | None = None) -> SwingBody:
    """A swing's start state and what is derived from its file table; with `same_shape`
    (a body of the same mesh, size and mass), its collider rather than one made again."""
    angle = math.radians(cfg.angle)
    return SwingBody(
        cfg,
        tilt=math.radians(cfg.tilt),
        drive=math.radians(cfg.drive),
        initial_angle=angle,
        angle=angle,
        collider=board_collider(cfg) if same_shape is None else same_shape.collider,
    )


def swing_entity(entity_id: int, cfg: SwingConfig) -> Entity:
    body = swing_body(cfg)
    mesh = mesh_ref(cfg.mesh, BOARD_MESH, cfg.board)
    return _entity(entity_id, EntityKind.SWING, body.board_pose(), mesh, swing=body)


def update_swing(entity: Entity, cfg: SwingConfig) -> None:
    """Give a swing entity the table `cfg` (same kind), keeping how it moves now: its rod
    angle and rate stay, everything else (layout, start angle, material, mesh) is cfg's."""
    old = entity.swing
    assert old is not None and old.cfg.kind == cfg.kind
    mesh = mesh_ref(cfg.mesh, BOARD_MESH, cfg.board)
    # A mesh outline's collider depends on the mesh, its size and the mass alone: kept when
    # those are (a rod or tilt edit), made again (the mesh read) when they are not.
    same = mesh == entity.mesh and (cfg.board, cfg.mass) == (old.cfg.board, old.cfg.mass)
    keep = same and old.cfg.collider is cfg.collider
    body = swing_body(cfg, old if keep else None)
    body.angle, body.omega = old.angle, old.omega
    entity.swing, entity.mesh = body, mesh
    entity.transform.teleport(body.board_pose())


def floor_entity(entity_id: int, cfg: FloorConfig, center_x: float) -> Entity:
    pose = Pose(center_x, cfg.y - FLOOR_THICKNESS / 2, 0.0)
    mesh = MeshRef(FLOOR_MESH, (cfg.size[0], FLOOR_THICKNESS, cfg.size[1]))
    return _entity(entity_id, EntityKind.FLOOR, pose, mesh, floor=FloorBody(cfg))


def chain_center_x(cfg: SceneConfig) -> float:
    """The x the floor is centred on: the middle of the swings' (and ball's) extent."""
    xs = [s.mount[0] if s.kind == SwingKind.PENDULUM else s.center[0] for s in cfg.swings]
    if cfg.ball is not None:
        xs.append(cfg.ball.position[0])
    return (min(xs) + max(xs)) / 2 if xs else 0.0


def build_world(cfg: SceneConfig) -> World:
    """A fresh world in the scene's initial state."""
    entities: list[Entity] = []
    if cfg.floor is not None:
        entities.append(floor_entity(len(entities) + 1, cfg.floor, chain_center_x(cfg)))
    entities += [swing_entity(i, swing) for i, swing in enumerate(cfg.swings, len(entities) + 1)]
    if cfg.ball is not None:
        entities.append(ball_entity(len(entities) + 1, cfg.ball))
    return World(
        entities=entities,
        lights=list(cfg.lights),
        camera=Camera.placed(cfg.camera),
        render=cfg.render,
        scene=cfg.scene,
        simulation=cfg.simulation,
        config=cfg,
    )


def _camera_config(world: World) -> CameraConfig:
    """The camera to save. A following camera's target moves with the ball every frame; what
    the user set is its offset (orbit, zoom), saved from the scene's start target, so the
    saved scene starts where this one did and does not change from frame to frame."""
    from game.world.rig import follow_offset

    camera = world.camera
    saved = replace(camera.cfg, position=camera.position, target=camera.target)
    if not saved.follow:
        return saved
    target = world.config.camera.target
    return replace(saved, position=view.add(target, follow_offset(world)), target=target)


def world_to_config(world: World, camera: CameraConfig | None = None) -> SceneConfig:
    """The scene a user would save: the tables the world holds, as edited (the ball's, the
    swings', the floor's, the lights, the speeds and render settings; documents share those
    an edit did not replace), with the camera `camera`, or the camera's now."""
    ball, floor = world.ball, world.floor
    return replace(
        world.config,
        simulation=world.simulation,
        ball=None if ball is None or ball.ball is None else ball.ball.cfg,
        swings=tuple(e.swing.cfg for e in world.swings if e.swing is not None),
        lights=tuple(world.lights),
        camera=_camera_config(world) if camera is None else camera,
        floor=None if floor is None or floor.floor is None else floor.floor.cfg,
        scene=world.scene,
        render=world.render,
    )
