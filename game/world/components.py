"""Components: plain data that systems read and write. No behaviour beyond small helpers.

Angles here are radians (the config's degrees are converted when the world is built).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import Enum
from pathlib import Path

from game.assets.placement import Placement
from game.config.schema import (
    BallConfig,
    CameraConfig,
    FloorConfig,
    LightConfig,
    MaterialConfig,
    SwingConfig,
    SwingKind,
)

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]
Color = tuple[float, float, float]


class EntityKind(Enum):
    BALL = "ball"
    SWING = "swing"
    FLOOR = "floor"


@dataclass
class Pose:
    """A planar pose in the physics plane (x right, y up, angle counter-clockwise)."""

    x: float = 0.0
    y: float = 0.0
    angle: float = 0.0

    def copy(self) -> Pose:
        return Pose(self.x, self.y, self.angle)


@dataclass
class Transform:
    """Where an entity is now and where it was one physics step ago (for interpolation)."""

    pose: Pose = field(default_factory=Pose)
    previous: Pose = field(default_factory=Pose)
    #: Depth of the entity's centre plane; the physics plane is z = 0.
    z: float = 0.0

    def at(self, alpha: float) -> Pose:
        """The pose interpolated between the previous step (0) and the current one (1)."""
        a, b = self.previous, self.pose
        return Pose(
            a.x + (b.x - a.x) * alpha,
            a.y + (b.y - a.y) * alpha,
            a.angle + (b.angle - a.angle) * alpha,
        )

    def teleport(self, pose: Pose) -> None:
        """Move without interpolating across the jump (respawn, reset)."""
        self.pose = pose.copy()
        self.previous = pose.copy()


@dataclass
class MeshRef:
    """A mesh file, the extents (metres, x/y/z) it is fitted to, and how it is turned and
    fitted (`Placement()`: the file's axes, stretched to `size`)."""

    path: Path
    size: Vec3
    placement: Placement = field(default_factory=Placement)


@dataclass(frozen=True)
class Collider:
    """A body's shape in the physics plane from its mesh: convex pieces, counter-clockwise,
    in the entity's own coordinates (the mesh's centre, before its pose turns it), and the
    mass properties they stand for. Computed when the world is built (game/world/meshes.py)."""

    pieces: tuple[tuple[Vec2, ...], ...]
    #: Centre of mass in the entity's coordinates (m).
    center: Vec2
    #: Moment of inertia about the centre of mass, about z (kg m^2).
    moment: float
    #: The narrowest piece's width (m): what the tunnelling clamp takes as its thickness.
    min_width: float


@dataclass
class BallBody:
    """The ball: its scene-file table `cfg` and its motion (written by physics). `collider`
    None is a sphere of the table's radius; else the shape and mass properties of its mesh."""

    cfg: BallConfig
    velocity: Vec2 = (0.0, 0.0)
    omega: float = 0.0
    collider: Collider | None = None

    @property
    def speed(self) -> float:
        return math.hypot(*self.velocity)

    @property
    def moment(self) -> float:
        """Moment of inertia about the centre of mass: a solid sphere's 2/5 m r^2, or the
        mesh collider's."""
        if self.collider is not None:
            return self.collider.moment
        return 0.4 * self.cfg.mass * self.cfg.radius**2

    @property
    def half_width(self) -> float:
        """Half the ball's narrowest width (m): its radius, or half the collider's
        narrowest piece (what the tunnelling clamp and the collision slop use)."""
        return self.collider.min_width / 2 if self.collider is not None else self.cfg.radius


@dataclass
class SwingBody:
    """A board: a pendulum hanging from `cfg.mount` on a rigid massless rod, or a fixed board.

    `cfg` is its scene-file table (degrees, as written); the rest is derived from it or is
    motion. For a pendulum the board's centre sits `cfg.rod_length` from the mount along the
    rod; `angle` is the rod's angle from hanging straight down (counter-clockwise positive)
    and the board is turned a further `tilt` relative to the rod's normal.
    """

    cfg: SwingConfig
    #: cfg's tilt, drive and start angle in radians.
    tilt: float = 0.0
    drive: float = 0.0
    initial_angle: float = 0.0
    angle: float = 0.0
    omega: float = 0.0
    #: None: the rounded box of the board and its corner radius; else the mesh's hull or
    #: outline (which one `cfg.collider` says).
    collider: Collider | None = None

    @property
    def is_pendulum(self) -> bool:
        return self.cfg.kind == SwingKind.PENDULUM

    def board_pose(self, angle: float | None = None) -> Pose:
        """The board's centre and rotation for a given rod angle (default: current)."""
        if not self.is_pendulum:
            return Pose(self.cfg.center[0], self.cfg.center[1], self.tilt)
        phi = self.angle if angle is None else angle
        (mx, my), rod = self.cfg.mount, self.cfg.rod_length
        return Pose(mx + rod * math.sin(phi), my - rod * math.cos(phi), phi + self.tilt)

    @property
    def thickness(self) -> float:
        """The board collider's thinnest part (m): the box's thickness, or the outline's
        narrowest piece (what the tunnelling clamp and the collision slop use)."""
        return self.collider.min_width if self.collider is not None else self.cfg.board[1]

    @property
    def mass_arm(self) -> Vec2:
        """The board's centre of mass from the mount with the rod hanging straight down
        (angle 0), m: (0, -rod_length) for the box, offset by the outline's centre of mass
        turned by the tilt."""
        if self.collider is None:
            return (0.0, -self.cfg.rod_length)
        cx, cy = self.collider.center
        c, s = math.cos(self.tilt), math.sin(self.tilt)
        return (cx * c - cy * s, -self.cfg.rod_length + cx * s + cy * c)

    @property
    def arm_length(self) -> float:
        """Distance (m) from the mount to the board's centre of mass."""
        return self.cfg.rod_length if self.collider is None else math.hypot(*self.mass_arm)

    @property
    def arm_phase(self) -> float:
        """The angle (rad) by which the centre of mass leads the rod: the board hangs at
        rest with the rod at -arm_phase (0 for a box, whose centre is on the rod)."""
        ax, ay = self.mass_arm
        return math.atan2(ax, -ay)

    @property
    def pivot_moment(self) -> float:
        """Moment of inertia of the board about the mount (parallel-axis theorem)."""
        if self.collider is not None:
            return self.collider.moment + self.cfg.mass * self.arm_length**2
        length, thickness, _ = self.cfg.board
        centre = self.cfg.mass * (length**2 + thickness**2) / 12.0
        return centre + self.cfg.mass * self.cfg.rod_length**2


@dataclass
class FloorBody:
    """The floor: its scene-file table (the floor stands still; only its material is edited)."""

    cfg: FloorConfig


@dataclass
class Entity:
    """Something in the scene. Which components it has says what it is; its body (ball,
    swing or floor) holds its scene-file table."""

    id: int
    kind: EntityKind
    transform: Transform
    mesh: MeshRef | None = None
    ball: BallBody | None = None
    swing: SwingBody | None = None
    floor: FloorBody | None = None

    @property
    def _body(self) -> BallBody | SwingBody | FloorBody:
        body = self.ball or self.swing or self.floor
        assert body is not None, f"entity {self.id} has no body"
        return body

    @property
    def material(self) -> MaterialConfig:
        """The scene file's material table for it: its body's table's, held as is (edits
        replace it), so the two never disagree."""
        return self._body.cfg.material

    @material.setter
    def material(self, value: MaterialConfig) -> None:
        body = self._body
        if value is not body.cfg.material:
            body.cfg = replace(body.cfg, material=value)


#: A light of the world is its scene-file table, held as is (edits replace it).
DirectionalLight = LightConfig


@dataclass
class Camera:
    """The camera's pose this frame, which the rig and the user's drags move, and its scene
    table as edited (`cfg`, the one truth of its parameters; the table's position and target
    are where the scene file placed it, the pose is where it is now)."""

    cfg: CameraConfig
    position: Vec3
    target: Vec3
    up: Vec3 = (0.0, 1.0, 0.0)

    @classmethod
    def placed(cls, cfg: CameraConfig, up: Vec3 = (0.0, 1.0, 0.0)) -> Camera:
        """A camera where its table places it."""
        return cls(cfg, cfg.position, cfg.target, up)


@dataclass
class Clock:
    """Simulation time bookkeeping, written by the physics system."""

    time: float = 0.0
    paused: bool = False
    #: Fraction of a step the renderer should interpolate by (0..1).
    alpha: float = 1.0
    #: Wall time dropped by the substep cap, in simulated seconds.
    dropped_time: float = 0.0
    steps: int = 0


#: Unfinished runs in a row ending after the same board before the HUD says the chain cannot
#: be crossed there.
BLOCKED_AFTER = 3


@dataclass
class RunStats:
    """Counts of the ball's runs along the chain, written by the physics system."""

    runs_started: int = 0
    runs_finished: int = 0
    respawns: int = 0
    max_ball_speed: float = 0.0
    last_event: str = ""
    #: Runs in a row that ended without passing the same board, and that board's index
    #: (-1: the ball reached no board); runs the user's hand touched are not counted.
    failed_runs: int = 0
    failed_at: int = -1


@dataclass
class Message:
    text: str
    #: Wall-clock time (s, monotonic) until which the HUD shows it.
    until: float


class Target(Enum):
    """What kind of thing the user's selection is."""

    BALL = "ball"
    #: Every swing at once.
    SWINGS = "swings"
    #: One swing: `Selection.index` says which (in travel order).
    SWING = "swing"
    BACKGROUND = "background"
    FLOOR = "floor"
    #: The selected light (`UiState.light_index`).
    LIGHT = "light"


@dataclass(frozen=True)
class Selection:
    """What colour, material and texture edits act on."""

    target: Target
    #: Which swing, for `Target.SWING`; 0 otherwise.
    index: int = 0

    @staticmethod
    def swing(index: int) -> Selection:
        return Selection(Target.SWING, index)


class Prompt(Enum):
    """A question the app is asking: it takes the keyboard until answered or closed (Esc)."""

    #: The path of a scene to open is being typed (the panel's field, or the HUD's line).
    OPEN = "open"
    #: Unsaved edits would be lost (quit, open, reload): save, discard or cancel.
    UNSAVED = "unsaved"


class Answer(Enum):
    """What the user answered to `Prompt.UNSAVED`."""

    SAVE = "save"
    DISCARD = "discard"
    CANCEL = "cancel"


@dataclass
class CameraRig:
    """The follow camera's and the view glides' state between frames (`game.world.rig`).

    View actions set `turn` or `frame`; the rig glides the camera there and clears them.
    """

    #: The smoothed point the follow camera looks at, and its rate; None: cut to the goal.
    look: Vec3 | None = None
    look_rate: Vec3 = (0.0, 0.0, 0.0)
    #: How far from the view's middle the ball may be (fractions of the half-width and
    #: half-height): HARD_LIMIT, or more while a glide onto the ball brings it in.
    limit: tuple[float, float] | None = None
    #: The ball's velocity, low-passed (the follow camera leads the ball by it).
    lead: Vec3 = (0.0, 0.0, 0.0)
    #: The camera's offset from its target while following, kept exactly from frame to frame
    #: (re-adding a difference of floats would drift), and the pose the rig last set: a
    #: camera found elsewhere was moved by an edit (orbit, zoom, reset), its offset taken anew.
    offset: Vec3 | None = None
    placed: tuple[Vec3, Vec3] | None = None
    #: The ball's position last frame, the respawn count and the clock then (to see cuts).
    ball: Vec3 | None = None
    respawns: int = 0
    time: float = 0.0
    #: (yaw, pitch) radians to turn the camera to.
    turn: tuple[float, float] | None = None
    #: A box (lo, hi) to frame: the camera glides to its centre and the distance fitting it.
    frame: tuple[Vec3, Vec3] | None = None
    #: Rates of the glide: distance (log), yaw, pitch; and of the target.
    orbit_rate: Vec3 = (0.0, 0.0, 0.0)
    target_rate: Vec3 = (0.0, 0.0, 0.0)


class HudMode(Enum):
    """How much the HUD says: fps, time, ball speed and the selection; everything; nothing."""

    SHORT = "short"
    LONG = "long"
    OFF = "off"


@dataclass
class UiState:
    """What the user is editing and looking at; written by input, read by HUD and render."""

    selected: Selection = Selection(Target.BALL)
    light_index: int = 0
    show_help: bool = False
    show_panel: bool = False
    hud: HudMode = HudMode.SHORT
    #: The open question, if any (Esc closes it first).
    prompt: Prompt | None = None
    #: What has been typed into the HUD's open line (without the panel).
    prompt_text: str = ""
    #: Reload the scene file when it changes on disk.
    watch: bool = False
    messages: list[Message] = field(default_factory=list)


@dataclass
class Requests:
    """One-shot requests from input to the systems; whoever serves one clears it.

    Physics serves `reset` and `steps`; the app serves the rest (files, quitting, answers).
    """

    reset: bool = False
    #: Single physics steps to run (used while paused).
    steps: int = 0
    screenshot: Path | None = None
    save: Path | None = None
    quit: bool = False
    #: A scene file to open in place of the running scene.
    open: Path | None = None
    #: Load the current scene file again.
    reload: bool = False
    answer: Answer | None = None
