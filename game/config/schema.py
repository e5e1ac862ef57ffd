"""Typed scene description, and the one declaration of every scene key.

Each field made with `param(...)` declares its key's type, range, unit, default, help, edit
step and panel widget (see `game.config.params`). The loader, the writer, the edits, the
panel and the HUD read these declarations through `PARAMS`.

Units are SI. The physics plane is x (right), y (up); z is depth toward the camera.
Angles are stored in degrees here, exactly as the file says; the world converts them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any, TypeVar

from game.assets import finders
from game.assets.placement import Fit, Up
from game.config.params import Kind, Param, Widget, param, params_of, table_path

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]
Color = tuple[float, float, float]
T = TypeVar("T")
V = TypeVar("V", bound=tuple[float, ...])


class SwingKind(StrEnum):
    """A board on a rod that swings from a mount, or a board fixed in place."""

    PENDULUM = "pendulum"
    FIXED = "fixed"


class ShadingMode(StrEnum):
    """Per-face, per-vertex or per-pixel lighting."""

    FLAT = "flat"
    GOURAUD = "gouraud"
    PHONG = "phong"


class Look(StrEnum):
    """Where a mesh's colours and textures come from: the mesh file or the scene's table."""

    #: Parts with a material of their own (MTL, glTF) keep its colour and texture.
    MESH = "mesh"
    #: The whole mesh takes the material table's colour and texture.
    SCENE = "scene"


class BallCollider(StrEnum):
    """The ball's shape in the physics: a circle of `radius`, or its mesh's silhouette."""

    SPHERE = "sphere"
    #: The convex hull of the mesh's silhouette in the physics plane.
    HULL = "hull"
    #: The silhouette itself, as convex pieces (notches and hollows kept).
    MESH = "mesh"


class BoardCollider(StrEnum):
    """A board's shape in the physics: its rounded box, or its mesh's silhouette."""

    BOX = "box"
    #: The convex hull of the board mesh's silhouette in the physics plane: its top is the
    #: mesh's top profile (the default for a swing drawn with a user's mesh).
    HULL = "hull"
    #: The board mesh's silhouette in the physics plane, as convex pieces (hollows kept).
    OUTLINE = "outline"


class ToneMap(StrEnum):
    """How exposed linear light becomes display values in 0..1 (then sRGB-encoded)."""

    #: Clamp to 0..1: light in 0..1 shows exactly (textures and colours round-trip).
    NONE = "none"
    #: Khronos PBR Neutral: linear up to 0.76, then highlights compressed toward white
    #: with hue kept; base colours show as they are.
    NEUTRAL = "neutral"
    #: ACES filmic, Stephen Hill's fit of the ACES reference and output transforms.
    ACES = "aces"


class Antialias(StrEnum):
    """How edges are antialiased."""

    #: GPAA on a software rasterizer (llvmpipe), MSAA 4x on a GPU.
    AUTO = "auto"
    OFF = "off"
    #: Geometric post-process AA: silhouette and crease edges are drawn as lines that blend
    #: each pixel they cross with its neighbour across the edge by the covered fraction.
    GPAA = "gpaa"
    #: Fast approximate AA: a full-screen pass that smooths luma edges.
    FXAA = "fxaa"
    MSAA2 = "msaa2"
    MSAA4 = "msaa4"
    MSAA8 = "msaa8"


class SkyMode(StrEnum):
    """What is drawn behind the scene."""

    #: The background colour everywhere.
    SOLID = "solid"
    #: A sky from the horizon colour up to the background colour at the zenith, with a
    #: glow toward the first light, over a ground plane (the floor's texture tinted by the
    #: ground colour) that fades into the horizon.
    GRADIENT = "gradient"


class ScaleMode(StrEnum):
    """Whether the render scale follows the frame time (`auto_scale`)."""

    #: On where the GL context is a CPU rasterizer (llvmpipe, softpipe, SwiftShader), off
    #: on a GPU.
    AUTO = "auto"
    #: The scale moves between `min_scale` and `render_scale` to hold `target_fps`.
    ON = "on"
    #: The scale is `render_scale`.
    OFF = "off"


class Upscale(StrEnum):
    """How the scene drawn at the render scale is brought up to the window's pixels."""

    #: Bilinear on a CPU rasterizer, EASU on a GPU (`bench scale`: EASU has the lower
    #: picture error, but on llvmpipe its pass costs more than the pixels it saves).
    AUTO = "auto"
    #: One bilinear tap a pixel.
    BILINEAR = "bilinear"
    #: Edge-adaptive spatial upsampling after AMD FSR 1's EASU: 12 texels weighed by a
    #: kernel shaped along the local edge.
    EASU = "easu"
    #: EASU, then contrast-adaptive sharpening after FSR 1's RCAS: crisper, but further
    #: from the native frame than EASU alone (`bench scale`).
    EASU_SHARP = "easu_sharp"


#: The lowest render scale any setting allows.
MIN_RENDER_SCALE = 0.25
PCF_TAPS: tuple[int, ...] = (1, 4, 9, 16)
SHADOW_MAP_SIZES: tuple[int, ...] = (256, 512, 1024, 2048, 4096)
#: The renderer keeps one shadow map per light; this is how many lights it accepts.
MAX_LIGHTS = 16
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

_PENDULUM = SwingKind.PENDULUM.value
_FIXED = SwingKind.FIXED.value

#: Metres are held to 0.1 mm, degrees to a thousandth (what a scene file writes; every other
#: number to 6 significant digits, `Param.significant`).
METRE_DECIMALS = 4
DEGREE_DECIMALS = 3


# -- the families of parameters, each declared in one place --------------------------------
def _slider(default: T, fmt: str, *, log: bool = False, **spec: Any) -> T:
    """A number the panel edits with a slider (`log`: a logarithmic one), shown as `fmt`."""
    return param(default, fmt=fmt, widget=Widget.LOG_SLIDER if log else Widget.SLIDER, **spec)


def _scaled(
    default: float, fmt: str, lo: float, hi: float, factor: float, help: str, **spec: Any
) -> float:
    """A number in lo..hi on a logarithmic slider; an edit step multiplies it by `factor`."""
    return _slider(default, fmt, log=True, lo=lo, hi=hi, factor=factor, help=help, **spec)


def _combo(default: T, help: str, **spec: Any) -> T:
    """A mode the panel picks from a list."""
    return param(default, help=help, widget=Widget.COMBO, **spec)


def _checkbox(default: bool, help: str, **spec: Any) -> bool:
    return param(default, help=help, widget=Widget.CHECKBOX, **spec)


def _vector(default: T, help: str, **spec: Any) -> T:
    return param(default, Kind.VECTOR, help=help, **spec)


def _unit_interval(default: float, label: str, help: str) -> float:
    """A Phong coefficient: 0..1 in steps of 0.05, a linear slider."""
    return _slider(default, "%.2f", lo=0.0, hi=1.0, step=0.05, decimals=6, label=label, help=help)


def _color(default: Color, help: str, widget: Widget = Widget.COLOR, label: str = "") -> Color:
    """r, g, b, each 0..1, with a colour picker unless `widget` says otherwise."""
    return param(
        default, Kind.COLOR, lo=0.0, hi=1.0, unit="r, g, b", label=label, help=help, widget=widget
    )


def _length(default: T, help: str, unit: str = "m", **spec: Any) -> T:
    """A size in metres, MIN_LENGTH..MAX_LENGTH unless `spec` says: a number, or a vector of
    them."""
    kind = Kind.VECTOR if isinstance(default, tuple) else Kind.NUMBER
    bounds = {"lo": MIN_LENGTH, "hi": MAX_LENGTH, "positive": True, "decimals": METRE_DECIMALS}
    return param(default, kind, unit=unit, help=help, **bounds | spec)


def _degrees(default: float, lo: float, hi: float, help: str, **spec: Any) -> float:
    """An angle in lo..hi degrees, held to DEGREE_DECIMALS places."""
    return param(default, lo=lo, hi=hi, unit="degrees", help=help, decimals=DEGREE_DECIMALS, **spec)


def _board_angle(default: float, lo: float, hi: float, help: str, **spec: Any) -> float:
    """A swing's angle that the panel edits with a slider, shown in tenths of a degree."""
    return _degrees(default, lo, hi, help, fmt="%.1f deg", widget=Widget.SLIDER, **spec)


def _render_scale(default: float, help: str) -> float:
    """A fraction of the window's size, MIN_RENDER_SCALE..1 in steps of 0.05."""
    return _slider(default, "%.2f", lo=MIN_RENDER_SCALE, hi=1.0, step=0.05, decimals=2, help=help)


def _mass(default: float) -> float:
    return param(default, lo=MIN_MASS, hi=MAX_MASS, positive=True, unit="kg", help="mass")


def _friction(default: float) -> float:
    return param(default, lo=0.0, hi=10.0, help="Coulomb friction coefficient")


def _elasticity(default: float) -> float:
    return param(default, lo=0.0, hi=1.0, help="restitution: 0 = no bounce, 1 = no loss")


def _point(default: V, help: str, **spec: Any) -> V:
    """A position: its coordinates within +-MAX_COORD."""
    unit = "x, y in m" if len(default) == 2 else "m"
    bounds = {"lo": -MAX_COORD, "hi": MAX_COORD, "decimals": METRE_DECIMALS}
    return _vector(default, help, unit=unit, **bounds | spec)


def _asset(default: T, asset: str, help: str) -> T:
    """A shipped asset's name or a file (`asset`: "mesh" or "texture")."""
    return param(default, Kind.ASSET, asset=asset, help=help)


def _view(help: str, label: str = "") -> bool:
    """A checkbox for view state: edited in the app, saved nowhere."""
    return _checkbox(False, help, label=label, saved=False)


@dataclass(frozen=True)
class MaterialConfig:
    """Surface colour or texture plus the original's Phong coefficients."""

    color: Color = _color((0.8, 0.8, 0.8), "colour", label="colour")
    texture: Path | None = _asset(None, "texture", "a shipped texture's name or an image file")
    ka: float = _unit_interval(0.2, "ambient ka", "ambient coefficient")
    kd: float = _unit_interval(0.7, "diffuse kd", "diffuse coefficient")
    ks: float = _unit_interval(0.3, "specular ks", "specular coefficient")
    shininess: float = _scaled(32.0, "%.1f", 1.0, 1000.0, 1.25, "Phong exponent", decimals=3)
    #: The loader's default is SCENE when the table sets `color` or `texture`, else MESH.
    look: Look = param(
        Look.MESH,
        help="mesh: parts keep the mesh file's own colours and textures; scene: this "
        "table's color and texture everywhere (default: scene if the table sets either)",
    )


BALL_MATERIAL = MaterialConfig(color=(0.85, 0.2, 0.15), ka=0.15, kd=0.75, ks=0.6, shininess=64.0)
SWING_MATERIAL = MaterialConfig(color=(0.72, 0.52, 0.32), ka=0.2, kd=0.75, ks=0.15, shininess=16.0)
FLOOR_MATERIAL = MaterialConfig(color=(0.55, 0.57, 0.6), ka=0.25, kd=0.7, ks=0.05, shininess=8.0)


def default_fit(file: Path, on_swing: bool = False) -> Fit:
    """How a mesh file fits its object's size unless the scene says: a shipped mesh
    stretches per axis (as it always has); a user's file keeps its proportions, inside the
    ball's size, or as long as the board on a swing."""
    if finders.asset_name(file) is not None:
        return Fit.STRETCH
    return Fit.LENGTH if on_swing else Fit.UNIFORM


def default_board_collider(mesh: MeshConfig | None) -> BoardCollider:
    """A swing's collider unless the scene says: the rounded box for the shipped board, the
    hull of the mesh's silhouette for a user's mesh (the ball rides what is drawn)."""
    if mesh is None or finders.asset_name(mesh.file) is not None:
        return BoardCollider.BOX
    return BoardCollider.HULL


@dataclass(frozen=True)
class MeshConfig:
    """A mesh file and how it is placed: `mesh = "file"` or `mesh = { file = "...", ... }`.

    `fit` defaults by file and owner (`default_fit`): the field's default is a user file's
    on the ball.
    """

    file: Path = _asset(Path(), "mesh", "a shipped mesh's name or a mesh file")
    fit: Fit = param(
        Fit.UNIFORM,
        help="uniform: the largest extent that fits the size, proportions kept; length: the "
        "longest side as long as the size's x, proportions kept; stretch: each axis fills "
        "it (default: "
        "stretch for shipped meshes; for files, uniform on the ball, length on a swing)",
    )
    up: Up = param(Up.AUTO, help="the file's up axis: y, z, or auto (z for STL and 3MF, else y)")
    rotate: Vec3 = _vector(
        (0.0, 0.0, 0.0),
        "turn after `up`, before fitting",
        lo=-360.0,
        hi=360.0,
        unit="degrees about x, then y, then z",
        decimals=DEGREE_DECIMALS,
    )


@dataclass(frozen=True)
class SimulationConfig:
    gravity: float = param(9.81, lo=0.0, hi=100.0, unit="m/s²", help="downward acceleration")
    step_hz: float = param(240.0, lo=30.0, hi=4000.0, unit="Hz", help="physics steps a second")
    max_substeps: int = param(8, lo=1, hi=1000, help="physics steps per frame at most")
    iterations: int = param(10, lo=1, hi=1000, help="pymunk solver iterations")
    #: Multiplier on the ball's launch velocity and live motion, set by the user.
    ball_speed: float = _scaled(
        1.0, "x%.2f", 0.05, 20.0, 1.25, "multiplier on the ball's launch velocity", decimals=6
    )
    time_scale: float = _scaled(1.0, "x%.4g", 0.01, 10.0, 2.0, "simulated seconds per wall second")
    #: A ball slower than this (m/s) for `stall_seconds` counts as stalled and respawns.
    stall_speed: float = param(0.02, lo=0.0, hi=10.0, unit="m/s", help="stall speed")
    stall_seconds: float = param(
        3.0, hi=3600.0, positive=True, unit="s", help="time below stall speed before a respawn"
    )
    #: Fraction of the pass-through limit (r + collider/2)/dt the ball's speed is held under.
    speed_safety: float = param(
        0.5, hi=0.9, positive=True, help="fraction of the tunnelling limit the ball is held under"
    )

    @property
    def dt(self) -> float:
        """One physics step (s)."""
        return 1.0 / self.step_hz


@dataclass(frozen=True)
class BallConfig:
    radius: float = _length(0.05, "radius")
    mass: float = _mass(0.2)
    friction: float = _friction(0.9)
    elasticity: float = _elasticity(0.1)
    position: Vec2 = _point((0.0, 1.0), "spawn point")
    velocity: Vec2 = _vector(
        (0.0, 0.0), "launch velocity", lo=-MAX_SPEED, hi=MAX_SPEED, unit="vx, vy in m/s"
    )
    collider: BallCollider = param(
        BallCollider.SPHERE,
        help="sphere (a circle of radius), hull or mesh (the mesh's silhouette, its convex "
        "hull or its convex pieces)",
    )
    #: None: the shipped ball. Not a `param`: a string or a table, read by the loader.
    mesh: MeshConfig | None = None
    material: MaterialConfig = BALL_MATERIAL


@dataclass(frozen=True)
class SwingConfig:
    kind: SwingKind = param(SwingKind.PENDULUM, help="pendulum or fixed")
    mount: Vec2 = _point((0.0, 2.0), "where the rod hangs from", only=_PENDULUM)
    center: Vec2 = _point((0.0, 1.0), "the fixed board's centre", only=_FIXED)
    rod_length: float = _length(
        1.0, "mount to board centre", fmt="%.3f m", widget=Widget.LOG_SLIDER, only=_PENDULUM
    )
    angle: float = _degrees(0.0, -179.0, 179.0, "start angle from vertical", only=_PENDULUM)
    damping: float = _slider(
        0.0,
        "%.3f /s",
        log=True,
        lo=0.0,
        hi=100.0,
        unit="1/s",
        help="angular damping",
        decimals=4,
        only=_PENDULUM,
    )
    drive: float = _board_angle(
        0.0, 0.0, 90.0, "amplitude kept up by a drive (0 = free)", only=_PENDULUM
    )
    board: Vec3 = _length(
        (1.0, 0.05, 0.3),
        "board size",
        "length, thickness, depth in m",
        fmt="%.3f",
        widget=Widget.LOG_SLIDER,
    )
    #: At most half the board's thickness (checked at load), so at most MAX_LENGTH / 2;
    #: one place finer than metres, so half a thickness is written exactly.
    corner_radius: float = _length(
        0.01,
        "rounding of the board's edges",
        lo=0.0,
        hi=MAX_LENGTH / 2,
        positive=False,
        decimals=METRE_DECIMALS + 1,
    )
    tilt: float = _board_angle(0.0, -89.0, 89.0, "board turned from the rod")
    mass: float = _mass(1.0)
    friction: float = _friction(0.9)
    elasticity: float = _elasticity(0.1)
    #: The loader's default is HULL for a swing drawn with a user's mesh file, else BOX.
    collider: BoardCollider = param(
        BoardCollider.BOX,
        help="box (board size and corner_radius), hull or outline (the mesh's silhouette, "
        "its convex hull or its convex pieces; default: hull for a mesh file, else box)",
    )
    #: None: the shipped board. Not a `param`: a string or a table, read by the loader.
    mesh: MeshConfig | None = None
    material: MaterialConfig = SWING_MATERIAL


@dataclass(frozen=True)
class LightConfig:
    """A directional light; `direction` is the way the light travels (normalised at load)."""

    direction: Vec3 = param(
        (0.0, -1.0, 0.0),
        Kind.DIRECTION,
        step=5.0,
        unit="degrees",
        help="the way the light travels; edits turn it within 89 degrees of the horizon",
    )
    power: float = _slider(
        1.0,
        "%.2f",
        log=True,
        lo=0.0,
        hi=100.0,
        step=0.1,
        decimals=6,
        help="scale of the light's colour",
    )
    color: Color = _color((1.0, 1.0, 1.0), "colour", label="colour")


@dataclass(frozen=True)
class CameraConfig:
    position: Vec3 = _point((0.0, 1.0, 5.0), "eye position")
    target: Vec3 = _point((0.0, 1.0, 0.0), "point looked at")
    fov_y: float = _degrees(45.0, 5.0, 150.0, "vertical field of view")
    follow: bool = _checkbox(
        False, "keep the ball and the board it is on in view", label="follow camera"
    )


@dataclass(frozen=True)
class FloorConfig:
    y: float = _length(0.0, "height of the top", lo=-MAX_LENGTH, positive=False)
    size: Vec2 = _length((12.0, 6.0), "extent", "width, depth in m", lo=None, hi=10 * MAX_LENGTH)
    material: MaterialConfig = FLOOR_MATERIAL


@dataclass(frozen=True)
class SceneSettings:
    background: Color = _color(
        (0.3, 0.48, 0.72),
        "the sky's colour (at the zenith for a gradient sky; an edit moves the horizon with it)",
    )
    ambient: float = param(1.0, lo=0.0, hi=10.0, help="scale of the ambient term")
    #: Not in the panel: the background's edit moves it (`edits.following_horizon`).
    horizon: Color = _color(
        (0.8, 0.85, 0.9), "the gradient sky's colour at the horizon", Widget.NONE
    )
    ground: Color = _color(
        (0.72, 0.7, 0.66), "the ground plane's colour (times the floor's texture)", Widget.NONE
    )


@dataclass(frozen=True)
class RenderConfig:
    shading: ShadingMode = _combo(ShadingMode.PHONG, "flat, gouraud or phong")
    shadows: bool = _checkbox(True, "shadow maps on")
    shadow_map_size: int = param(512, choices=SHADOW_MAP_SIZES, unit="px", help="per light")
    pcf: int = param(4, choices=PCF_TAPS, help="shadow filter taps")
    render_scale: float = _render_scale(
        1.0, "fraction of the window's width and height the 3D scene is drawn at (auto: the most)"
    )
    auto_scale: ScaleMode = _combo(
        ScaleMode.AUTO,
        "auto (on for a CPU rasterizer), on or off: lower the scale to hold target_fps",
        booleans=(ScaleMode.OFF.value, ScaleMode.ON.value),
    )
    min_scale: float = _render_scale(0.5, "the lowest scale auto scale goes to")
    target_fps: float = _slider(
        60.0,
        "%.0f",
        lo=5.0,
        hi=240.0,
        step=5.0,
        decimals=1,
        unit="frames/s",
        help="the frame rate auto scale holds",
    )
    upscale: Upscale = _combo(
        Upscale.AUTO,
        "how the scaled scene is brought up to the window: bilinear, easu "
        "(edge-adaptive), easu_sharp (easu, then sharpened) or auto (bilinear on a CPU "
        "rasterizer, easu on a GPU; docs/rendering.md)",
    )
    gizmos: bool = _checkbox(False, "draw light arrows", label="light gizmos")
    exposure: float = _slider(
        -1.0,
        "%+.2f",
        lo=-8.0,
        hi=8.0,
        step=0.25,
        decimals=4,
        unit="EV",
        help="stops of exposure: each +1 doubles the light before tone mapping",
    )
    tone_map: ToneMap = _combo(
        ToneMap.NEUTRAL, "none (clamp), neutral (Khronos PBR Neutral) or aces (ACES fitted)"
    )
    antialias: Antialias = _combo(
        Antialias.AUTO,
        "off, gpaa (geometric, on edges), fxaa, msaa2, msaa4, msaa8 or auto (GPAA on "
        "a CPU rasterizer, MSAA 4x on a GPU)",
    )
    sky: SkyMode = _combo(SkyMode.GRADIENT, "solid (the background colour) or gradient")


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


#: The scene file's tables and the dataclass each is read into.
SECTIONS: dict[str, type] = {
    "simulation": SimulationConfig,
    "ball": BallConfig,
    "swing": SwingConfig,
    "light": LightConfig,
    "camera": CameraConfig,
    "floor": FloorConfig,
    "scene": SceneSettings,
    "render": RenderConfig,
    "material": MaterialConfig,
    "mesh": MeshConfig,
}

#: The fields of `SceneConfig` that a file holds as arrays of tables: each table's name and
#: how many the file may hold.
ARRAYS: dict[str, tuple[str, int]] = {
    "swings": ("swing", MAX_SWINGS),
    "lights": ("light", MAX_LIGHTS),
}


@dataclass(frozen=True)
class RenderView:
    """The renderer's debug views: edited in the app, saved nowhere."""

    shadow_debug: bool = _view("shadow-map debug view", "shadow-map view")
    physics_debug: bool = _view("2D physics debug overlay", "physics overlay")


@dataclass(frozen=True)
class _ClockView:
    paused: bool = _view("simulation paused")


#: Values the app edits that scene files do not hold: view state, saved nowhere.
VIEW_PARAMS = params_of(RenderView, "render") + params_of(_ClockView, "clock")

_SECTION_PARAMS = {section: params_of(cls, section) for section, cls in SECTIONS.items()}
#: Every parameter by its declaring path ("simulation.time_scale", "material.ka").
PARAMS: dict[str, Param] = {
    p.path: p for ps in (*_SECTION_PARAMS.values(), VIEW_PARAMS) for p in ps
}


#: The material's Phong terms (ka, kd, ks, shininess): what its keys, wheel, sliders and the
#: HUD step and show.
MATERIAL_TERMS = tuple(p for p in _SECTION_PARAMS["material"] if p.step or p.factor)


def param_at(path: str) -> Param:
    """The declaration of a concrete path: "swing[2].material.ka" -> PARAMS["material.ka"]."""
    return PARAMS[table_path(path)]


def section_params(section: str) -> tuple[Param, ...]:
    """The keys of one scene-file table, in file order (view state left out)."""
    return _SECTION_PARAMS[section]
