"""Load and validate a scene TOML file into a `SceneConfig`, once, at the edge.

Every error is a `ConfigError` naming the file, the key path, what was found and what was
expected. Bounds are the range in which the physics and renderer are known to behave.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any

from game.config.reader import Table
from game.config.schema import (
    MAX_LIGHTS,
    PCF_TAPS,
    SHADING_MODES,
    SWING_KINDS,
    BallConfig,
    CameraConfig,
    FloorConfig,
    LightConfig,
    MaterialConfig,
    RenderConfig,
    SceneConfig,
    SceneSettings,
    SimulationConfig,
    SwingConfig,
)
from game.errors import ConfigError

MESH_SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf")
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tga", ".webp")
MAX_SWINGS = 64
#: Largest length (m) and mass (kg) accepted anywhere: a generous bound on the scene's scale.
MAX_LENGTH = 100.0
MAX_MASS = 1.0e4
#: Smallest body size (m) and mass (kg): below them moments underflow to zero in pymunk.
MIN_LENGTH = 1.0e-3
MIN_MASS = 1.0e-3
#: Largest coordinate (m) and speed (m/s) accepted for positions and velocities.
MAX_COORD = 1000.0
MAX_SPEED = 100.0


def read_toml(path: Path) -> dict[str, Any]:
    """Parse a TOML file, turning I/O, encoding and syntax problems into ConfigErrors."""
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise ConfigError(path, "", "no such file", "a readable TOML file") from None
    except OSError as exc:
        raise ConfigError(
            path, "", f"an unreadable file ({exc.strerror})", "a readable TOML file"
        ) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            path, "", f"bytes that are not UTF-8 at offset {exc.start}", "a UTF-8 TOML file"
        ) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(path, "", f"invalid TOML ({exc})", "valid TOML syntax") from None
    except RecursionError:
        raise ConfigError(path, "", "nesting too deep to parse", "valid TOML syntax") from None


def load_scene(path: Path | str) -> SceneConfig:
    """Read, validate and type one scene file."""
    path = Path(path).expanduser().resolve()
    root = Table(read_toml(path), path)
    simulation = _simulation(root.table("simulation"))
    ball_table = root.table("ball")
    ball = _ball(ball_table) if ball_table is not None else None
    swings = tuple(_swing(t) for t in root.tables("swing", max_count=MAX_SWINGS))
    lights = tuple(_light(t) for t in root.tables("light", max_count=MAX_LIGHTS))
    camera = _camera(root.table("camera"))
    floor_table = root.table("floor")
    floor = _floor(floor_table) if floor_table is not None else None
    scene = _scene_settings(root.table("scene"))
    render = _render(root.table("render"))
    root.finish()
    return SceneConfig(
        source=path,
        simulation=simulation,
        ball=ball,
        swings=swings,
        lights=lights,
        camera=camera,
        floor=floor,
        scene=scene,
        render=render,
    )


def _simulation(t: Table | None) -> SimulationConfig:
    if t is None:
        return SimulationConfig()
    d = SimulationConfig()
    cfg = SimulationConfig(
        gravity=t.number("gravity", d.gravity, minimum=0.0, maximum=100.0, unit="m/s²"),
        step_hz=t.number("step_hz", d.step_hz, minimum=30.0, maximum=4000.0, unit="Hz"),
        max_substeps=t.integer("max_substeps", d.max_substeps, minimum=1, maximum=1000),
        iterations=t.integer("iterations", d.iterations, minimum=1, maximum=1000),
        time_scale=t.number("time_scale", d.time_scale, minimum=0.01, maximum=10.0),
        stall_speed=t.number("stall_speed", d.stall_speed, minimum=0.0, maximum=10.0, unit="m/s"),
        stall_seconds=t.number(
            "stall_seconds", d.stall_seconds, positive=True, maximum=3600.0, unit="s"
        ),
        speed_safety=t.number("speed_safety", d.speed_safety, positive=True, maximum=0.9),
    )
    t.finish()
    return cfg


def _material(t: Table | None, default: MaterialConfig) -> MaterialConfig:
    if t is None:
        return default
    cfg = MaterialConfig(
        color=t.color("color", default.color),
        texture=t.file_path("texture", None, suffixes=IMAGE_SUFFIXES),
        ka=t.number("ka", default.ka, minimum=0.0, maximum=1.0),
        kd=t.number("kd", default.kd, minimum=0.0, maximum=1.0),
        ks=t.number("ks", default.ks, minimum=0.0, maximum=1.0),
        shininess=t.number("shininess", default.shininess, minimum=1.0, maximum=1000.0),
    )
    t.finish()
    return cfg


BALL_MATERIAL = MaterialConfig(color=(0.85, 0.2, 0.15), ka=0.15, kd=0.75, ks=0.6, shininess=64.0)
SWING_MATERIAL = MaterialConfig(color=(0.72, 0.52, 0.32), ka=0.2, kd=0.75, ks=0.15, shininess=16.0)
FLOOR_MATERIAL = MaterialConfig(color=(0.55, 0.57, 0.6), ka=0.25, kd=0.7, ks=0.05, shininess=8.0)


def _ball(t: Table) -> BallConfig:
    d = BallConfig()
    cfg = BallConfig(
        radius=t.number(
            "radius", d.radius, positive=True, minimum=MIN_LENGTH, maximum=MAX_LENGTH, unit="m"
        ),
        mass=t.number("mass", d.mass, positive=True, minimum=MIN_MASS, maximum=MAX_MASS, unit="kg"),
        friction=t.number("friction", d.friction, minimum=0.0, maximum=10.0),
        elasticity=t.number("elasticity", d.elasticity, minimum=0.0, maximum=1.0),
        position=_vec2(
            t.vector(
                "position", 2, d.position, unit="x, y in m", minimum=-MAX_COORD, maximum=MAX_COORD
            )
        ),
        velocity=_vec2(
            t.vector(
                "velocity",
                2,
                d.velocity,
                unit="vx, vy in m/s",
                minimum=-MAX_SPEED,
                maximum=MAX_SPEED,
            )
        ),
        mesh=t.file_path("mesh", None, suffixes=MESH_SUFFIXES),
        material=_material(t.table("material"), BALL_MATERIAL),
    )
    t.finish()
    return cfg


def _swing(t: Table) -> SwingConfig:
    d = SwingConfig()
    kind = t.choice("kind", SWING_KINDS, d.kind)
    pendulum = kind == "pendulum"
    cfg = SwingConfig(
        kind=kind,  # type: ignore[arg-type]
        mount=_vec2(
            t.vector("mount", 2, d.mount, unit="x, y in m", minimum=-MAX_COORD, maximum=MAX_COORD)
        )
        if pendulum
        else d.mount,
        center=_vec2(
            t.vector("center", 2, d.center, unit="x, y in m", minimum=-MAX_COORD, maximum=MAX_COORD)
        )
        if not pendulum
        else d.center,
        rod_length=t.number(
            "rod_length",
            d.rod_length,
            positive=True,
            minimum=MIN_LENGTH,
            maximum=MAX_LENGTH,
            unit="m",
        )
        if pendulum
        else d.rod_length,
        angle=t.number("angle", d.angle, minimum=-179.0, maximum=179.0, unit="degrees")
        if pendulum
        else d.angle,
        damping=t.number("damping", d.damping, minimum=0.0, maximum=100.0, unit="1/s")
        if pendulum
        else d.damping,
        drive=t.number("drive", d.drive, minimum=0.0, maximum=90.0, unit="degrees")
        if pendulum
        else d.drive,
        board=_vec3(
            t.vector(
                "board",
                3,
                d.board,
                positive=True,
                minimum=MIN_LENGTH,
                maximum=MAX_LENGTH,
                unit="length, thickness, depth in m",
            )
        ),
        corner_radius=t.number(
            "corner_radius", d.corner_radius, minimum=0.0, maximum=MAX_LENGTH, unit="m"
        ),
        tilt=t.number("tilt", d.tilt, minimum=-89.0, maximum=89.0, unit="degrees"),
        mass=t.number("mass", d.mass, positive=True, minimum=MIN_MASS, maximum=MAX_MASS, unit="kg"),
        friction=t.number("friction", d.friction, minimum=0.0, maximum=10.0),
        elasticity=t.number("elasticity", d.elasticity, minimum=0.0, maximum=1.0),
        mesh=t.file_path("mesh", None, suffixes=MESH_SUFFIXES),
        material=_material(t.table("material"), SWING_MATERIAL),
    )
    if not pendulum:
        for key in ("mount", "rod_length", "angle", "damping", "drive"):
            if t.has(key):
                raise t.error(
                    key,
                    t.data[key],
                    'no such key on a fixed board (kind = "fixed" takes center, board, tilt, ...)',
                )
    elif t.has("center"):
        raise t.error(
            "center",
            t.data["center"],
            'no "center" on a pendulum: it hangs from mount by rod_length',
        )
    half_thickness = cfg.board[1] / 2
    if cfg.corner_radius > half_thickness:
        raise t.error(
            "corner_radius",
            cfg.corner_radius,
            f"at most half the board thickness ({half_thickness:g} m)",
        )
    t.finish()
    return cfg


def _light(t: Table) -> LightConfig:
    d = LightConfig()
    direction = t.vector("direction", 3, d.direction, nonzero=True, unit="x, y, z")
    norm = math.sqrt(sum(c * c for c in direction))
    if abs(norm - 1.0) < 1e-12:  # already unit: keep it, so save-then-load does not drift
        norm = 1.0
    cfg = LightConfig(
        direction=_vec3(tuple(c / norm for c in direction)),
        power=t.number("power", d.power, minimum=0.0, maximum=100.0),
        color=t.color("color", d.color),
    )
    t.finish()
    return cfg


def _camera(t: Table | None) -> CameraConfig:
    if t is None:
        return CameraConfig()
    d = CameraConfig()
    position = _vec3(
        t.vector("position", 3, d.position, unit="m", minimum=-MAX_COORD, maximum=MAX_COORD)
    )
    target = _vec3(t.vector("target", 3, d.target, unit="m", minimum=-MAX_COORD, maximum=MAX_COORD))
    if math.dist(position, target) < 1e-6:
        raise t.error("target", list(target), "a point different from camera.position")
    cfg = CameraConfig(
        position=position,
        target=target,
        fov_y=t.number("fov_y", d.fov_y, minimum=5.0, maximum=150.0, unit="degrees"),
    )
    t.finish()
    return cfg


def _floor(t: Table) -> FloorConfig:
    d = FloorConfig()
    cfg = FloorConfig(
        y=t.number("y", d.y, minimum=-MAX_LENGTH, maximum=MAX_LENGTH, unit="m"),
        size=_vec2(t.vector("size", 2, d.size, positive=True, unit="width, depth in m")),
        material=_material(t.table("material"), FLOOR_MATERIAL),
    )
    if max(cfg.size) > 10 * MAX_LENGTH:
        raise t.error("size", list(cfg.size), f"sizes at most {10 * MAX_LENGTH:g} m")
    t.finish()
    return cfg


def _scene_settings(t: Table | None) -> SceneSettings:
    if t is None:
        return SceneSettings()
    d = SceneSettings()
    cfg = SceneSettings(
        background=t.color("background", d.background),
        ambient=t.number("ambient", d.ambient, minimum=0.0, maximum=10.0),
    )
    t.finish()
    return cfg


def _render(t: Table | None) -> RenderConfig:
    if t is None:
        return RenderConfig()
    d = RenderConfig()
    cfg = RenderConfig(
        shading=t.choice("shading", SHADING_MODES, d.shading),  # type: ignore[arg-type]
        shadows=t.boolean("shadows", d.shadows),
        shadow_map_size=t.integer(
            "shadow_map_size", d.shadow_map_size, choices=(256, 512, 1024, 2048, 4096)
        ),
        pcf=t.integer("pcf", d.pcf, choices=PCF_TAPS),
        render_scale=t.number("render_scale", d.render_scale, minimum=0.5, maximum=1.0),
        auto_scale=t.boolean("auto_scale", d.auto_scale),
        target_fps=t.number(
            "target_fps", d.target_fps, minimum=5.0, maximum=240.0, unit="frames/s"
        ),
        gizmos=t.boolean("gizmos", d.gizmos),
    )
    t.finish()
    return cfg


def _vec2(v: tuple[float, ...]) -> tuple[float, float]:
    return (v[0], v[1])


def _vec3(v: tuple[float, ...]) -> tuple[float, float, float]:
    return (v[0], v[1], v[2])
