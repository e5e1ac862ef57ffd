"""The follow camera and the views, without GL: the spring against a numerical solution,
a minute of the default scene framed as the issue asks, and the view actions' end poses."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pytest

from game import DEFAULT_SCENE
from game.bench import shadow_truth as truth
from game.config.loader import load_scene
from game.systems.physics import PhysicsSystem
from game.world import framing, rig, view
from game.world.build import build_world
from game.world.edits import Editor, Refused
from game.world.selection import BACKGROUND, FLOOR, SWINGS
from game.world.world import World

SIZE = (1280, 720)
ASPECT = SIZE[0] / SIZE[1]
#: The app's frame step in headless runs (`swingball play --headless`).
FRAME = 1.0 / 60.0
MIN_BALL_PIXELS = 40.0


# -- the spring ---------------------------------------------------------------------------
def _rk4(x: float, v: float, goal: float, omega: float, t: float, steps: int) -> float:
    """x'' = w^2 (goal - x) - 2 w x', integrated numerically (an independent reference)."""

    def f(state: np.ndarray) -> np.ndarray:
        return np.array([state[1], omega * omega * (goal - state[0]) - 2 * omega * state[1]])

    y, h = np.array([x, v]), t / steps
    for _ in range(steps):
        k1 = f(y)
        k2 = f(y + h / 2 * k1)
        k3 = f(y + h / 2 * k2)
        k4 = f(y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return float(y[0])


@pytest.mark.parametrize(
    ("x", "v", "goal", "omega", "t"), [(0, 0, 1, 5, 0.3), (2, -3, -1, 12, 0.7)]
)
def test_spring_step_is_the_exact_solution(x, v, goal, omega, t) -> None:
    assert rig.follow(x, v, goal, omega, t)[0] == pytest.approx(
        _rk4(x, v, goal, omega, t, 4000), abs=1e-9
    )


def test_spring_lands_the_same_in_one_step_or_many_and_never_overshoots() -> None:
    one = rig.follow(0.0, 0.0, 1.0, 5.0, 0.6)
    x, v, path = 0.0, 0.0, []
    for _ in range(60):
        x, v = rig.follow(x, v, 1.0, 5.0, 0.01)
        path.append(x)
    assert (x, v) == pytest.approx(one, abs=1e-12)
    assert all(b >= a for a, b in zip(path, path[1:], strict=False)) and max(path) < 1.0


# -- a minute of the default scene ----------------------------------------------------------
@dataclass
class Minute:
    """Per frame: the camera target, the ball, its projected diameter and screen point."""

    targets: np.ndarray
    balls: np.ndarray
    diameters: np.ndarray
    screen: np.ndarray
    cuts: list[int]
    board_outside: int
    on_board: int
    shadow_outside: int
    floor_missing: int


def _floor_hit(world: World, x: float, y: float) -> bool:
    """Whether the ray through window point (x, y) meets the floor's top."""
    floor = world.floor
    assert floor is not None and floor.mesh is not None
    top = floor.transform.pose.y + floor.mesh.size[1] / 2
    origin, d = view.ray(world.camera, x, y, *SIZE)
    if d[1] >= 0:
        return False
    t = (top - origin[1]) / d[1]
    hx, hz = origin[0] + d[0] * t, origin[2] + d[2] * t
    half_x, half_z = floor.mesh.size[0] / 2, floor.mesh.size[2] / 2
    return abs(hx - floor.transform.pose.x) <= half_x and abs(hz - floor.transform.z) <= half_z


def _inside(world: World, point) -> bool:
    x, y = view.project(world.camera, point, *SIZE)
    return 0 <= x <= SIZE[0] and 0 <= y <= SIZE[1]


@pytest.fixture(scope="module")
def minute() -> Minute:
    """60 s of the default scene at the app's frame step, camera moved each frame."""
    world = build_world(load_scene(DEFAULT_SCENE))
    physics = PhysicsSystem(world)
    light = world.lights[0].direction
    floor_top = world.floor.transform.pose.y + world.floor.mesh.size[1] / 2
    targets, balls, diameters, screen, cuts = [], [], [], [], []
    board_outside = on_board = shadow_outside = floor_missing = 0
    respawns = world.stats.respawns
    for frame in range(round(60.0 / FRAME)):
        physics.update(world, FRAME)
        rig.update(world, FRAME, ASPECT)
        cam = world.camera
        b = world.ball.transform.at(world.clock.alpha)
        ball = (b.x, b.y, world.ball.transform.z)
        if world.stats.respawns != respawns:
            respawns = world.stats.respawns
            cuts.append(frame)
        targets.append(cam.target)
        balls.append(ball)
        radius = world.ball.ball.cfg.radius
        diameters.append(
            truth.projected_diameter(cam.position, ball, radius, cam.cfg.fov_y, SIZE[1])
        )
        screen.append(view.project(cam, ball, *SIZE))
        support = framing.support_index(world)
        if support is not None:
            on_board += 1
            box = framing.drawn_box(world.swings[support], world.clock.alpha)
            if not all(_inside(world, p) for p in framing.corners(box)):
                board_outside += 1
            c = framing.centre(box)  # its shadow: along the key light onto the floor
            t = (c[1] - floor_top) / -light[1]
            if not _inside(world, (c[0] + light[0] * t, floor_top, c[2] + light[2] * t)):
                shadow_outside += 1
        if not all(_floor_hit(world, x, 0.5) for x in (0.5, SIZE[0] / 2, SIZE[0] - 0.5)):
            floor_missing += 1
    return Minute(
        np.array(targets),
        np.array(balls),
        np.array(diameters),
        np.array(screen),
        cuts,
        board_outside,
        on_board,
        shadow_outside,
        floor_missing,
    )


@pytest.mark.slow  # a simulated minute
def test_the_ball_reads_at_every_moment_of_a_minute(minute: Minute) -> None:
    print(
        f"ball diameter over 60 s: min {minute.diameters.min():.1f} px, median "
        f"{np.median(minute.diameters):.1f}, max {minute.diameters.max():.1f}; "
        f"{len(minute.cuts)} respawns"
    )
    assert minute.diameters.min() >= MIN_BALL_PIXELS
    r = minute.diameters / 2
    x, y = minute.screen[:, 0], minute.screen[:, 1]
    assert np.all((x - r >= 0) & (x + r <= SIZE[0]) & (y - r >= 0) & (y + r <= SIZE[1]))
    assert len(minute.cuts) >= 15  # the minute covers many runs, each ending in a respawn


@pytest.mark.slow  # a simulated minute
def test_the_board_under_the_ball_its_shadow_and_the_floor_stay_in_view(minute: Minute) -> None:
    assert minute.on_board > 0.7 * len(minute.balls)  # the ball spends most time on boards
    assert minute.board_outside == 0
    assert minute.shadow_outside == 0
    assert minute.floor_missing == 0  # the floor reaches the bottom edge: no empty band


def _between_cuts(minute: Minute, values: np.ndarray, lag: int) -> np.ndarray:
    """Rows of `values` (finite differences over `lag` frames) that span no cut."""
    keep = np.ones(len(values), bool)
    for k in minute.cuts:
        keep[max(k - lag, 0) : k + 1] = False
    return values[keep]


@pytest.mark.slow  # a simulated minute
def test_no_jitter_when_the_ball_bounces(minute: Minute) -> None:
    """The camera's acceleration stays a small fraction of the ball's, whose contacts with
    the boards reach over 100 m/s^2 from one frame to the next."""
    cam = np.linalg.norm(np.diff(minute.targets, 2, axis=0), axis=1) / FRAME**2
    ball = np.linalg.norm(np.diff(minute.balls, 2, axis=0), axis=1) / FRAME**2
    cam, ball = _between_cuts(minute, cam, 2), _between_cuts(minute, ball, 2)
    print(f"acceleration: camera max {cam.max():.1f} m/s^2, ball max {ball.max():.1f}")
    assert ball.max() > 50.0
    assert cam.max() < 0.15 * ball.max()


@pytest.mark.slow  # a simulated minute
def test_a_respawn_is_one_clean_cut(minute: Minute) -> None:
    """At a respawn the target jumps once, to the new run's framing; the frames around it
    move no faster than the ball does."""
    speed = np.linalg.norm(np.diff(minute.targets, axis=0), axis=1) / FRAME
    ball_speed = np.linalg.norm(np.diff(minute.balls, axis=0), axis=1) / FRAME
    for k in minute.cuts:
        assert speed[k - 1] > 20.0  # the cut itself: metres in one frame
        after = minute.targets[k]
        assert np.linalg.norm(after[:2] - minute.balls[k][:2]) < 1.0  # framing the spawn
    smooth = _between_cuts(minute, speed, 1)
    assert smooth.max() < _between_cuts(minute, ball_speed, 1).max()


# -- the views ----------------------------------------------------------------------------
def _settle(world: World, seconds: float = 3.0) -> None:
    for _ in range(round(seconds / FRAME)):
        rig.update(world, FRAME, ASPECT)


@pytest.fixture
def world() -> World:
    w = build_world(load_scene(DEFAULT_SCENE))
    _settle(w, FRAME)  # the first frame: the follow camera takes its place
    return w


@pytest.mark.parametrize(
    ("action", "yaw", "pitch"),
    [("view_front", 0.0, 0.0), ("view_side", 90.0, 0.0), ("view_top", None, 85.0)],
)
def test_views_turn_the_camera_and_keep_its_distance(world: World, action, yaw, pitch) -> None:
    world.camera.cfg = replace(world.camera.cfg, follow=False)
    r0 = view.spherical(world.camera)[0]
    Editor().perform(world, action)
    _settle(world)
    r, y, p = view.spherical(world.camera)
    assert math.degrees(p) == pytest.approx(pitch, abs=1e-6)  # top: as steep as orbit allows
    if yaw is not None:
        assert math.degrees(y) == pytest.approx(yaw, abs=1e-6)
    assert r == pytest.approx(r0, rel=1e-6)
    assert world.rig.turn is None  # the glide ended


def test_a_glide_approaches_its_view_without_overshoot(world: World) -> None:
    world.camera.cfg = replace(world.camera.cfg, follow=False)
    Editor().perform(world, "view_front")
    yaws = []
    for _ in range(60):
        rig.update(world, FRAME, ASPECT)
        yaws.append(view.spherical(world.camera)[1])
    assert all(b >= a - 1e-12 for a, b in zip(yaws, yaws[1:], strict=False))  # from -25 to 0
    assert max(yaws) <= 1e-9


def _all_in_frame(world: World, box, fill_axis_min: float) -> None:
    points = np.array([view.project(world.camera, p, *SIZE) for p in framing.corners(box)])
    assert points[:, 0].min() >= 0 and points[:, 0].max() <= SIZE[0]
    assert points[:, 1].min() >= 0 and points[:, 1].max() <= SIZE[1]
    spans = (
        (points[:, 0].max() - points[:, 0].min()) / SIZE[0],
        (points[:, 1].max() - points[:, 1].min()) / SIZE[1],
    )
    assert max(spans) >= fill_axis_min  # the box fills the view along one axis


def test_whole_chain_view_shows_every_board_and_mount(world: World) -> None:
    outcome = Editor().perform(world, "view_chain")
    assert "follow camera off" in outcome.message and not world.camera.cfg.follow
    _settle(world)
    _all_in_frame(world, framing.chain_box(world), 0.75)


def test_focus_frames_the_selection(world: World) -> None:
    editor = Editor()
    editor.perform(world, "select", SWINGS)
    editor.perform(world, "focus")
    _settle(world)
    _all_in_frame(world, framing.union(*(framing.drawn_box(e, 1.0) for e in world.swings)), 0.7)
    world.ui.selected = FLOOR
    editor.perform(world, "focus")
    _settle(world)
    _all_in_frame(world, framing.drawn_box(world.floor, 1.0), 0.5)  # flat: perspective
    world.ui.selected = BACKGROUND
    before = (world.camera.position, world.camera.target)
    with pytest.raises(Refused, match="no place in the scene"):
        editor.perform(world, "focus")
    _settle(world)
    assert (world.camera.position, world.camera.target) == before


def test_focus_on_the_followed_ball_keeps_following_closer(world: World) -> None:
    r0 = view.spherical(world.camera)[0]
    Editor().perform(world, "focus")  # the ball is selected at start
    assert world.camera.cfg.follow
    _settle(world)
    r = view.spherical(world.camera)[0]
    assert r < r0
    b = world.ball.transform.pose
    x, y = view.project(world.camera, (b.x, b.y, 0.0), *SIZE)
    assert abs(x - SIZE[0] / 2) < 0.3 * SIZE[0] and abs(y - SIZE[1] / 2) < 0.3 * SIZE[1]


def test_orbit_and_zoom_still_work_while_following(world: World) -> None:
    editor = Editor()
    editor.perform(world, "orbit", (100.0, 0.0))
    editor.perform(world, "zoom", 2.0)
    r0, yaw0, pitch0 = view.spherical(world.camera)
    _settle(world, 0.5)
    r, yaw, pitch = view.spherical(world.camera)
    assert (r, yaw, pitch) == pytest.approx((r0, yaw0, pitch0), abs=1e-9)
    assert world.camera.cfg.follow


def test_pan_turns_following_off_and_says_so(world: World) -> None:
    outcome = Editor().perform(world, "pan", (30.0, 0.0, 720.0))
    assert outcome.message == "follow camera off" and not world.camera.cfg.follow
    target = world.camera.target
    _settle(world, 0.5)
    assert world.camera.target == target  # no longer pulled back to the ball


def test_follow_toggles_and_turning_it_on_glides_from_where_the_view_is(world: World) -> None:
    editor = Editor()
    editor.perform(world, "view_chain")
    _settle(world)
    start = np.array(world.camera.target)
    assert editor.perform(world, "follow").message == "follow camera on"
    rig.update(world, FRAME, ASPECT)
    first = np.array(world.camera.target)
    assert 0 < np.linalg.norm(first - start) < 0.2  # a glide begins, no cut
    world.entities = [e for e in world.entities if e is not world.ball]
    editor.perform(world, "follow")
    with pytest.raises(Refused, match="no ball"):
        editor.perform(world, "follow")


def test_a_still_camera_is_left_exactly_as_it_is(world: World) -> None:
    world.camera.cfg = replace(world.camera.cfg, follow=False)
    before = (world.camera.position, world.camera.target)
    physics = PhysicsSystem(world)
    for _ in range(30):
        physics.update(world, FRAME)
        rig.update(world, FRAME, ASPECT)
    assert (world.camera.position, world.camera.target) == before
