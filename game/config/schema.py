"""Typed scene description: what a validated scene file becomes.

Units are SI. The physics plane is x (right), y (up); z is depth toward the camera.
Angles are stored in degrees here, exactly as the file says; the world converts them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]
Color = tuple[float, float, float]

SwingKind = Literal["pendulum", "fixed"]
ShadingMode = Literal["flat", "gouraud", "phong"]

SHADING_MODES: tuple[str, ...] = ("flat", "gouraud", "phong")
SWING_KINDS: tuple[str, ...] = ("pendulum", "fixed")
PCF_TAPS: tuple[int, ...] = (1, 4, 9, 16)
#: The renderer keeps one shadow map per light; this is how many lights it accepts.
MAX_LIGHTS = 16


@dataclass(frozen=True)
class MaterialConfig:
    """Surface colour or texture plus the original's Phong coefficients."""

    color: Color = (0.8, 0.8, 0.8)
    texture: Path | None = None
    ka: float = 0.2
    kd: float = 0.7
    ks: float = 0.3
    shininess: float = 32.0


@dataclass(frozen=True)
class SimulationConfig:
    gravity: float = 9.81
    step_hz: float = 240.0
    max_substeps: int = 8
    iterations: int = 10
    time_scale: float = 1.0
    #: A ball slower than this (m/s) for `stall_seconds` counts as stalled and respawns.
    stall_speed: float = 0.02
    stall_seconds: float = 3.0
    #: Fraction of the pass-through limit (r + collider/2)/dt the ball's speed is held under.
    speed_safety: float = 0.5


@dataclass(frozen=True)
class BallConfig:
    radius: float = 0.05
    mass: float = 0.2
    friction: float = 0.9
    elasticity: float = 0.1
    position: Vec2 = (0.0, 1.0)
    velocity: Vec2 = (0.0, 0.0)
    mesh: Path | None = None
    material: MaterialConfig = field(default_factory=MaterialConfig)


@dataclass(frozen=True)
class SwingConfig:
    kind: SwingKind = "pendulum"
    mount: Vec2 = (0.0, 2.0)
    center: Vec2 = (0.0, 1.0)
    rod_length: float = 1.0
    angle: float = 0.0
    damping: float = 0.0
    drive: float = 0.0
    board: Vec3 = (1.0, 0.05, 0.3)
    corner_radius: float = 0.01
    tilt: float = 0.0
    mass: float = 1.0
    friction: float = 0.9
    elasticity: float = 0.1
    mesh: Path | None = None
    material: MaterialConfig = field(default_factory=MaterialConfig)


@dataclass(frozen=True)
class LightConfig:
    """A directional light; `direction` is the way the light travels (normalised at load)."""

    direction: Vec3 = (0.0, -1.0, 0.0)
    power: float = 1.0
    color: Color = (1.0, 1.0, 1.0)


@dataclass(frozen=True)
class CameraConfig:
    position: Vec3 = (0.0, 1.0, 5.0)
    target: Vec3 = (0.0, 1.0, 0.0)
    fov_y: float = 45.0


@dataclass(frozen=True)
class FloorConfig:
    y: float = 0.0
    size: Vec2 = (12.0, 6.0)
    material: MaterialConfig = field(default_factory=MaterialConfig)


@dataclass(frozen=True)
class SceneSettings:
    background: Color = (0.08, 0.09, 0.12)
    ambient: float = 1.0


@dataclass(frozen=True)
class RenderConfig:
    shading: ShadingMode = "phong"
    shadows: bool = True
    shadow_map_size: int = 1024
    pcf: int = 4
    render_scale: float = 1.0
    auto_scale: bool = False
    target_fps: float = 30.0
    gizmos: bool = False


@dataclass(frozen=True)
class SceneConfig:
    """A whole scene, as loaded from one TOML file."""

    source: Path | None = None
    simulation: SimulationConfig = field(default_factory=SimulationConfig)
    ball: BallConfig | None = None
    swings: tuple[SwingConfig, ...] = ()
    lights: tuple[LightConfig, ...] = ()
    camera: CameraConfig = field(default_factory=CameraConfig)
    floor: FloorConfig | None = field(default_factory=FloorConfig)
    scene: SceneSettings = field(default_factory=SceneSettings)
    render: RenderConfig = field(default_factory=RenderConfig)
