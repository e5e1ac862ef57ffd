"""Test scenes built directly from world components, and the truths they are checked against:
the Phong formula in numpy (as written in shaders/scene.vert) on linear light, the display
transform (exposure, the published tone maps, the sRGB encode) and pixel unprojection."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path

import moderngl
import numpy as np

from game.assets import BALL_MESH, BOARD_MESH, FLOOR_MESH
from game.config.schema import (
    Antialias,
    BallConfig,
    CameraConfig,
    FloorConfig,
    RenderConfig,
    RenderView,
    ScaleMode,
    SceneConfig,
    SceneSettings,
    SimulationConfig,
    SkyMode,
    SwingConfig,
    SwingKind,
    ToneMap,
)
from game.config.schema import MaterialConfig as Material
from game.systems.render.camera import look_at, perspective
from game.systems.render.scene import FAR, NEAR
from game.world.build import FLOOR_THICKNESS
from game.world.components import (
    BallBody,
    Camera,
    DirectionalLight,
    Entity,
    EntityKind,
    FloorBody,
    MeshRef,
    Pose,
    SwingBody,
    Transform,
)
from game.world.world import World


def settings(**kw: object) -> tuple[RenderConfig, SceneSettings, RenderView]:
    """The [render] and [scene] tables and the debug views of a test scene, `kw` overriding
    any of their keys."""
    base = dict(
        shading="phong",
        shadows=True,
        shadow_map_size=512,
        pcf=4,
        render_scale=1.0,
        auto_scale=ScaleMode.OFF,
        target_fps=30.0,
        gizmos=False,
        background=(0.1, 0.2, 0.3),
        ambient=1.0,
        horizon=(0.75, 0.79, 0.84),
        ground=(0.46, 0.44, 0.41),
        exposure=0.0,
        tone_map=ToneMap.NONE,
        antialias=Antialias.OFF,
        sky=SkyMode.SOLID,
    )
    base.update(kw)
    tables = [RenderConfig, SceneSettings, RenderView]
    known = {f.name for cls in tables for f in fields(cls)}
    if unknown := base.keys() - known:
        raise TypeError(f"no such render setting: {sorted(unknown)}")
    render, scene, view = (
        cls(**{f.name: base[f.name] for f in fields(cls) if f.name in base}) for cls in tables
    )
    return render, scene, view


def material(
    color=(0.6, 0.5, 0.4), texture: Path | None = None, ka=0.2, kd=0.7, ks=0.5, shininess=8.0
) -> Material:
    return Material(color=color, texture=texture, ka=ka, kd=kd, ks=ks, shininess=shininess)


def floor_entity(eid: int, size=(4.0, 4.0), y: float = 0.0, mat: Material | None = None) -> Entity:
    pose = Pose(0.0, y - FLOOR_THICKNESS / 2, 0.0)
    return Entity(
        eid,
        EntityKind.FLOOR,
        Transform(pose.copy(), pose.copy()),
        MeshRef(FLOOR_MESH, (size[0], FLOOR_THICKNESS, size[1])),
        floor=FloorBody(FloorConfig(material=mat or material())),
    )


def board_entity(
    eid: int,
    center=(0.0, 1.0),
    board=(1.0, 0.06, 0.6),
    tilt: float = 0.0,
    mat: Material | None = None,
) -> Entity:
    cfg = SwingConfig(kind=SwingKind.FIXED, board=board, center=center, material=mat or material())
    body = SwingBody(cfg, tilt=tilt)
    pose = body.board_pose()
    return Entity(
        eid,
        EntityKind.SWING,
        Transform(pose.copy(), pose.copy()),
        MeshRef(BOARD_MESH, board),
        swing=body,
    )


def pendulum_entity(
    eid: int,
    mount=(0.0, 2.0),
    rod_length: float = 1.0,
    angle: float = 0.0,
    board=(1.2, 0.06, 0.4),
    tilt: float = 0.0,
    mat: Material | None = None,
) -> Entity:
    """A swing hanging from `mount` (its rods and mount block are drawn with it)."""
    cfg = SwingConfig(
        kind=SwingKind.PENDULUM,
        board=board,
        mount=mount,
        rod_length=rod_length,
        material=mat or material(),
    )
    body = SwingBody(cfg, tilt=tilt, angle=angle, initial_angle=angle)
    pose = body.board_pose()
    return Entity(
        eid,
        EntityKind.SWING,
        Transform(pose.copy(), pose.copy()),
        MeshRef(BOARD_MESH, board),
        swing=body,
    )


def ball_entity(
    eid: int, pos=(0.0, 1.0), radius: float = 0.2, z: float = 0.0, mat: Material | None = None
) -> Entity:
    pose = Pose(pos[0], pos[1], 0.0)
    cfg = BallConfig(
        radius=radius,
        mass=1.0,
        friction=0.9,
        elasticity=0.1,
        position=pos,
        material=mat or material(color=(0.8, 0.2, 0.1)),
    )
    return Entity(
        eid,
        EntityKind.BALL,
        Transform(pose.copy(), pose.copy(), z),
        MeshRef(BALL_MESH, (2 * radius,) * 3),
        ball=BallBody(cfg),
    )


def make_world(
    entities: list[Entity], lights: list[DirectionalLight], camera: Camera, **render: object
) -> World:
    tables, scene, view = settings(**render)
    return World(
        entities=entities,
        lights=lights,
        camera=camera,
        render=tables,
        scene=scene,
        simulation=SimulationConfig(),
        config=SceneConfig(),
        view=view,
    )


def free_target(ctx, fbo) -> None:
    """Bind the session's spare framebuffer, then free `fbo` (see conftest.py)."""
    ctx.extra["home"].use()
    fbo.release()


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


@dataclass
class Rays:
    """Per-pixel camera rays for an image (row 0 at the top, as read_pixels returns)."""

    origin: np.ndarray
    dirs: np.ndarray  # (H, W, 3) unit


def pixel_rays(camera: Camera, size: tuple[int, int]) -> Rays:
    w, h = size
    inv = np.linalg.inv(
        perspective(camera.cfg.fov_y, w / h, NEAR, FAR)
        @ look_at(camera.position, camera.target, camera.up)
    )
    cols = (np.arange(w) + 0.5) / w * 2 - 1
    rows = 1 - (np.arange(h) + 0.5) / h * 2  # row 0 is the top
    x, y = np.meshgrid(cols, rows)
    ndc = np.stack([x, y, np.ones_like(x), np.ones_like(x)], axis=-1)
    far = ndc @ inv.T
    far = far[..., :3] / far[..., 3:]
    eye = np.asarray(camera.position, dtype=np.float64)
    return Rays(eye, unit(far - eye))


def hit_plane_y(rays: Rays, y: float) -> tuple[np.ndarray, np.ndarray]:
    """World points where each ray meets the plane at height y, and a mask of valid hits."""
    t = (y - rays.origin[1]) / np.where(np.abs(rays.dirs[..., 1]) > 1e-12, rays.dirs[..., 1], 1e-12)
    return rays.origin + rays.dirs * t[..., None], t > 0


def phong_terms(
    n: np.ndarray, v: np.ndarray, to_light: np.ndarray, shininess: float
) -> tuple[np.ndarray, np.ndarray]:
    """max(N.L, 0) and the specular term max(R.V, 0)^m (0 where N.L <= 0)."""
    ndl = np.sum(n * to_light, axis=-1)
    d = np.maximum(ndl, 0.0)
    r = 2 * ndl[..., None] * n - to_light  # reflect(-L, N)
    s = np.where(d > 0, np.maximum(np.sum(r * v, axis=-1), 0.0) ** shininess, 0.0)
    return d, s


def srgb_decode(c) -> np.ndarray:
    """IEC 61966-2-1: sRGB-encoded 0..1 -> linear."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def srgb_encode(c) -> np.ndarray:
    """Linear 0..1 -> sRGB-encoded."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


def neutral(c: np.ndarray) -> np.ndarray:
    """Khronos PBR Neutral, as its specification writes it."""
    c = np.array(c, dtype=np.float64)
    start, desaturation = 0.8 - 0.04, 0.15
    x = c.min(axis=-1, keepdims=True)
    offset = np.where(x < 0.08, x - 6.25 * x * x, 0.04)
    c = c - offset
    peak = c.max(axis=-1, keepdims=True)
    d = 1.0 - start
    new_peak = 1.0 - d * d / (peak + d - start)
    g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0)
    compressed = c * new_peak / np.maximum(peak, 1e-12)
    compressed = compressed * (1 - g) + new_peak * g
    return np.where(peak < start, c, compressed)


ACES_IN = np.array(
    [[0.59719, 0.35458, 0.04823], [0.07600, 0.90834, 0.01566], [0.02840, 0.13383, 0.83777]]
)
ACES_OUT = np.array(
    [[1.60475, -0.53108, -0.07367], [-0.10208, 1.10813, -0.00605], [-0.00327, -0.07276, 1.07602]]
)


def aces(c: np.ndarray) -> np.ndarray:
    """ACES fitted (Stephen Hill's fit of the RRT + ODT)."""
    v = np.asarray(c, dtype=np.float64) @ ACES_IN.T
    fit = (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.4329510) + 0.238081)
    return fit @ ACES_OUT.T


def display(linear, exposure: float = 0.0, tone_map: ToneMap = ToneMap.NONE) -> np.ndarray:
    """The output in 8-bit levels (float, unrounded): sRGB encode of the tone-mapped,
    exposed linear light."""
    x = np.maximum(np.asarray(linear, dtype=np.float64), 0.0) * 2.0**exposure
    if tone_map is ToneMap.NEUTRAL:
        x = neutral(x)
    elif tone_map is ToneMap.ACES:
        x = aces(x)
    return srgb_encode(x) * 255.0


def phong(
    albedo, ka, kd, ks, ambient, lights: list[DirectionalLight], d_terms, s_terms, vis=None
) -> np.ndarray:
    """Linear light: I = ambient*ka*A + sum_l vis_l*power_l*C_l*(kd*d_l*A + ks*s_l), with
    the albedo A and light colours C_l decoded from the sRGB values the scene gives."""
    albedo = srgb_decode(albedo)
    out = (
        ambient * ka * albedo * np.ones(np.shape(d_terms[0]) + (3,))
        if lights
        else (ambient * ka * albedo)
    )
    for i, light in enumerate(lights):
        rad = srgb_decode(light.color) * light.power
        vi = 1.0 if vis is None else vis[i][..., None]
        out = out + vi * rad * (kd * d_terms[i][..., None] * albedo + ks * s_terms[i][..., None])
    return out


def pixel(*args, exposure: float = 0.0, tone_map: ToneMap = ToneMap.NONE, **kw) -> np.ndarray:
    """`display(phong(...))`: the 8-bit levels the renderer should write."""
    return display(phong(*args, **kw), exposure, tone_map)


def to_light(light: DirectionalLight) -> np.ndarray:
    return -unit(light.direction)


def top_down_camera(height: float = 4.0, fov: float = 50.0, x: float = 0.0) -> Camera:
    return Camera.placed(CameraConfig((x, height, 0.001), (x, 0.0, 0.0), fov), (0.0, 0.0, -1.0))


def oblique_camera() -> Camera:
    return Camera.placed(CameraConfig((0.3, 2.5, 3.0), (0.0, 0.0, 0.0), 45.0))


def angle_of(light_dir) -> float:
    d = unit(light_dir)
    return math.degrees(math.acos(-d[1]))


#: GL type codes of the sampler uniforms the shaders declare (sampler2D, sampler2DShadow).
SAMPLER_TYPES = {0x8B5E, 0x8B62}


def samplers(prog: moderngl.Program) -> int:
    """Texture units the program's fragment stage samples (array elements counted)."""
    count = 0
    for name in prog:
        member = prog[name]
        # gl_type is a Uniform attribute moderngl's type stubs do not list.
        if isinstance(member, moderngl.Uniform) and getattr(member, "gl_type", 0) in SAMPLER_TYPES:
            count += max(member.array_length, 1)
    return count
