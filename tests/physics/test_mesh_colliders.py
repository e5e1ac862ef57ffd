"""Colliders from meshes against physics derived by hand.

A cube ball (the corpus' Blender cube, `collider = "hull"`) on a slope: with friction
above tan(theta) it stays put below the tipping angle (45 degrees for a cube: the centre of
mass passes over the downhill edge) and tips over above it; with less friction it slides
without turning at g (sin theta - mu cos theta). Thrown along a flat board it tumbles
(its centre rises and falls between a/2 and a/sqrt(2) above the board, as a rolling ball's
never does) and comes to rest on a face. A teapot-like pot rests on its spout. A board's
outline keeps a V-groove's shape (a ball sits in it at r / cos(beta) above the vertex), and
a wedge-shaped pendulum board hangs and swings as its centre of mass and moment say. The
tunnelling clamp takes the ball's half width and the thinnest board piece.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from game import ROOT
from game.assets.mesh import load_mesh
from game.config import load_scene
from game.errors import ConfigError
from game.systems.physics import PhysicsSystem
from game.world import World, build_world

CORPUS = ROOT / "tests" / "data" / "meshes"
CUBE = (CORPUS / "blender_box.obj").as_posix()
TEAPOT = (CORPUS / "teapot.obj").as_posix()
G = 9.81
#: The ball's size (its mesh's largest extent) and the board's thickness.
SIZE = 0.2
BOARD_T = 0.1


def _scene(
    tmp_path: Path,
    *,
    tilt: float,
    mu: float,
    position: tuple[float, float],
    velocity: tuple[float, float] = (0.0, 0.0),
    mesh: str = f"'{CUBE}'",
    collider: str = "hull",
    rotate: float = 0.0,
    board_mesh: str = "",
    step_hz: float = 240.0,
    length: float = 8.0,
) -> World:
    text = f"""
[simulation]
step_hz = {step_hz}
stall_seconds = 1000
speed_safety = 0.9

[ball]
radius = {SIZE / 2}
mass = 0.5
friction = {mu}
elasticity = 0.0
position = [{position[0]}, {position[1]}]
velocity = [{velocity[0]}, {velocity[1]}]
collider = "{collider}"
mesh = {{ file = {mesh}, rotate = [0, 0, {rotate}] }}

[[swing]]
kind = "fixed"
center = [0.0, 0.0]
board = [{length}, {BOARD_T}, 0.6]
corner_radius = 0.0
tilt = {tilt}
friction = {mu}
elasticity = 0.0
{board_mesh}
"""
    path = tmp_path / "scene.toml"
    path.write_text(text, encoding="utf-8")
    return build_world(load_scene(path))


def _cube_on_slope(tmp_path: Path, tilt: float, mu: float, **kw) -> tuple[World, float]:
    """A cube resting flush on a board tilted `tilt` degrees (its mesh turned alike), its
    centre 0.1 mm above the surface; returns the world and the cube's side."""
    t = math.radians(tilt)
    side = SIZE / (abs(math.cos(t)) + abs(math.sin(t)))  # the turned cube fits SIZE
    h = BOARD_T / 2 + side / 2 + 1e-4
    world = _scene(
        tmp_path, tilt=tilt, mu=mu, rotate=tilt, position=(-h * math.sin(t), h * math.cos(t)), **kw
    )
    return world, side


def _along_and_up(world: World, tilt: float) -> tuple[float, float]:
    """The ball's position along the slope (downhill negative) and above its top face."""
    pose = world.ball.transform.pose  # type: ignore[union-attr]
    t = math.radians(tilt)
    return pose.x * math.cos(t) + pose.y * math.sin(t), -pose.x * math.sin(t) + pose.y * math.cos(
        t
    ) - BOARD_T / 2


def test_the_cube_collider_is_its_square(tmp_path) -> None:
    world, side = _cube_on_slope(tmp_path, 0.0, 0.9)
    ball = world.ball.ball  # type: ignore[union-attr]
    assert ball.collider is not None and len(ball.collider.pieces) == 1
    square = np.asarray(ball.collider.pieces[0])
    assert len(square) == 4
    assert np.allclose(np.abs(square), side / 2, atol=1e-6)
    assert ball.collider.min_width == pytest.approx(side, rel=1e-6)
    # A uniform solid cube about an axis through its centre: m (a^2 + a^2) / 12.
    assert ball.moment == pytest.approx(ball.cfg.mass * side**2 / 6, rel=1e-5)
    assert np.allclose(ball.collider.center, 0.0, atol=1e-6)


@pytest.mark.parametrize("tilt", [20.0, 30.0, 44.0])
def test_a_cube_below_the_tipping_angle_stays_put(tmp_path, tilt: float) -> None:
    """mu = 1.2 per side, so mu_ball mu_board = 1.44 > tan(tilt): no slide, no tip. A ball
    (sphere) on the same slope rolls away at 5/7 g sin(tilt)."""
    world, _ = _cube_on_slope(tmp_path, tilt, 1.2)
    physics = PhysicsSystem(world)
    start = _along_and_up(world, tilt)
    physics.advance(world, 480)  # 2 s
    along, up = _along_and_up(world, tilt)
    assert abs(along - start[0]) < 1e-3, along - start[0]
    assert abs(world.ball.transform.pose.angle) < 1e-3  # type: ignore[union-attr]
    sphere, _ = _cube_on_slope(tmp_path, tilt, 1.2, collider="sphere")
    PhysicsSystem(sphere).advance(sphere, 240)
    rolled = _along_and_up(sphere, tilt)[0] - start[0]
    assert rolled == pytest.approx(-0.5 * 5 / 7 * G * math.sin(math.radians(tilt)), rel=0.02)


@pytest.mark.parametrize("tilt", [46.0, 50.0])
def test_a_cube_above_the_tipping_angle_tips_over(tmp_path, tilt: float) -> None:
    """Past 45 degrees the centre of mass is beyond the downhill edge: it turns about that
    edge (counter-clockwise, the board rising to the right) although friction (1.44 >
    tan(tilt)) holds the edge."""
    world, side = _cube_on_slope(tmp_path, tilt, 1.2)
    physics = PhysicsSystem(world)
    ball = world.ball
    assert ball is not None
    while ball.transform.pose.angle < math.radians(45.0) and world.clock.time < 2.0:
        physics.advance(world, 1)
        _, up = _along_and_up(world, tilt)
        assert up <= side / math.sqrt(2) + 2e-4  # pivoting on the edge, not jumping
    assert ball.transform.pose.angle >= math.radians(45.0), world.clock.time


def test_a_cube_with_little_friction_slides_without_turning(tmp_path) -> None:
    tilt, mu = 30.0, 0.3
    world, _ = _cube_on_slope(tmp_path, tilt, mu)
    physics = PhysicsSystem(world)
    start = _along_and_up(world, tilt)[0]
    physics.advance(world, 12)  # settle the 0.1 mm drop
    t0, s0 = world.clock.time, _along_and_up(world, tilt)[0]
    physics.advance(world, 120)
    t1, s1 = world.clock.time, _along_and_up(world, tilt)[0]
    v0 = world.ball.ball.velocity  # type: ignore[union-attr]
    assert s1 < s0 < start + 1e-3
    a = G * (math.sin(math.radians(tilt)) - mu * mu * math.cos(math.radians(tilt)))
    # s(t) - s(t0) from the measured velocity at t1 backwards: v1 t - a t^2 / 2.
    speed = math.hypot(*v0)
    dt = t1 - t0
    assert speed * dt - 0.5 * a * dt * dt == pytest.approx(s0 - s1, rel=0.01)
    assert abs(world.ball.transform.pose.angle) < 1e-3  # type: ignore[union-attr]


def _thrown_cube(tmp_path: Path, mu: float, speed: float) -> tuple[World, float]:
    world, side = _cube_on_slope(tmp_path, 0.0, mu)
    body = world.ball.ball  # type: ignore[union-attr]
    body.cfg = replace(body.cfg, velocity=(speed, 0.0))
    return world, side


def test_a_cube_thrown_with_friction_below_one_slides_to_rest(tmp_path) -> None:
    """A sliding cube tips forward only if mu > (a/2) / (a/2) = 1 (friction's moment about
    the centre beats the most the normal force can give back, at the leading edge). At
    mu = 0.81 it slides without turning, slowing at mu g, and stops."""
    mu, speed = 0.9, 4.0
    world, side = _thrown_cube(tmp_path, mu, speed)
    physics = PhysicsSystem(world)
    physics.reset(world)
    ball = world.ball
    assert ball is not None and ball.ball is not None
    physics.advance(world, 12)  # the 0.1 mm drop
    samples = []
    for _ in range(3):
        physics.advance(world, 24)  # 0.1 s: it stops after v / (mu g) = 0.5 s
        samples.append((world.clock.time, ball.ball.velocity[0]))
    (t0, v0), _, (t2, v2) = samples
    assert (v0 - v2) / (t2 - t0) == pytest.approx(mu * mu * G, rel=1e-3)
    physics.advance(world, 240 * 2)
    assert ball.ball.speed < 1e-6 and abs(ball.transform.pose.angle) < 1e-4


def _tumble(tmp_path: Path, speed: float) -> tuple[World, float, np.ndarray]:
    """A cube thrown along a flat board at `speed` with mu = 1.44; its centre's heights
    above the board over 3 s."""
    world, side = _thrown_cube(tmp_path, 1.2, speed)
    physics = PhysicsSystem(world)
    physics.reset(world)
    heights = []
    for _ in range(240 * 3):
        physics.advance(world, 1)
        heights.append(_along_and_up(world, 0.0)[1])
    return world, side, np.asarray(heights)


def _quarter_turns(world: World) -> float:
    """The ball's angle in quarter turns, clockwise (tumbling forward along +x)."""
    return math.degrees(world.ball.transform.pose.angle) / -90.0  # type: ignore[union-attr]


def test_a_thrown_cube_tumbles_over_an_edge_only_when_fast_enough(tmp_path) -> None:
    """With mu > 1 the leading edge sticks and the cube turns about it. Angular momentum
    about that edge is kept through the sticking (its forces act there), so it turns at
    most at w = m v (a/2) / (2/3 m a^2) = 3 v / (4 a), and it goes over the edge (its centre
    up from a/2 to a/sqrt(2)) only if v^2 >= 8/3 g a (sqrt(2) - 1): 1.47 m/s for a 0.2 m
    cube. Slower, it rocks back onto its face; faster, it turns a quarter and rests on the
    next face, its centre never higher than over the edge. A sphere thrown alike rolls on
    at constant height."""
    side = SIZE
    threshold = math.sqrt(8 / 3 * G * side * (math.sqrt(2) - 1))
    assert threshold == pytest.approx(1.47, abs=0.01)
    slow, side, h = _tumble(tmp_path, 0.9 * threshold)
    assert h.max() < side / math.sqrt(2) - 1e-3  # it rocked, and fell back
    assert round(_quarter_turns(slow)) == 0
    fast, side, h = _tumble(tmp_path, 2.0)
    # A face landing after a quarter turn meets the board at ~1 m/s: one 240 Hz step puts
    # its corner up to 4 mm in before the contact pushes it out (no continuous collision).
    assert h.min() > side / 2 - 4e-3
    assert h.max() == pytest.approx(side / math.sqrt(2), abs=5e-4)  # over the edge, no hop
    ball = fast.ball
    assert ball is not None and ball.ball is not None
    assert ball.ball.speed < 1e-4 and abs(ball.ball.omega) < 1e-3
    quarters = _quarter_turns(fast)
    assert abs(quarters - round(quarters)) < 0.01 and round(quarters) == 1  # on a face
    assert h[-1] == pytest.approx(side / 2, abs=1e-4)
    sphere, _ = _thrown_cube(tmp_path, 1.2, 2.0)
    sphere.ball.ball.collider = None  # type: ignore[union-attr]
    physics = PhysicsSystem(sphere)
    physics.reset(sphere)
    physics.advance(sphere, 240 * 3)
    assert sphere.ball.ball.speed > 1.0  # type: ignore[union-attr]  # it rolls on


def _teapot(tmp_path: Path, rotate: float, position: tuple[float, float]) -> World:
    return _scene(tmp_path, tilt=0.0, mu=0.9, mesh=f"'{TEAPOT}'", rotate=rotate, position=position)


def test_the_teapot_rests_on_its_spout(tmp_path) -> None:
    """Turned so that the hull edge from the spout's tip down to the body is flat and
    under the pot (the pot's centre of mass over it), the pot dropped from 1 mm sits on
    that edge: it does not turn, and the spout's tip is on the board's top face (within
    0.1 mm), not through it."""
    from game.assets import silhouette
    from game.assets.placement import Fit, Placement

    upright = load_mesh(TEAPOT, (SIZE,) * 3, placement=Placement(Fit.UNIFORM))
    tip = int(np.argmax(upright.positions[:, 0]))  # the spout reaches out to the right
    hull = silhouette.convex_hull(upright.positions)
    at = int(np.argmin(np.linalg.norm(hull - upright.positions[tip, :2], axis=1)))
    collider = _teapot(tmp_path, 0.0, (0.0, 1.0)).ball.ball.collider  # type: ignore[union-attr]
    assert collider is not None
    centre = np.asarray(collider.center)
    angle = None
    for a, b in ((hull[at - 1], hull[at]), (hull[at], hull[(at + 1) % len(hull)])):
        edge = b - a
        along = float((centre - a) @ edge) / float(edge @ edge)
        if 0.05 < along < 0.95:  # the centre of mass is over this edge: it can rest on it
            angle = -math.degrees(math.atan2(edge[1], edge[0]))  # turns the edge onto +x
    assert angle is not None
    placed = load_mesh(TEAPOT, (SIZE,) * 3, placement=Placement(Fit.UNIFORM, rotate=(0, 0, angle)))
    low = float(placed.positions[:, 1].min())
    assert placed.positions[tip, 1] == pytest.approx(low, abs=1e-6)  # the tip is the lowest
    world = _teapot(tmp_path, angle, (0.0, BOARD_T / 2 - low + 1e-3))
    physics = PhysicsSystem(world)
    physics.advance(world, 480)
    ball = world.ball
    assert ball is not None and ball.ball is not None
    pose = ball.transform.pose
    assert abs(pose.angle) < 2e-3, math.degrees(pose.angle)
    assert ball.ball.speed < 1e-3
    c, s = math.cos(pose.angle), math.sin(pose.angle)
    x, y = placed.positions[tip, 0], placed.positions[tip, 1]
    assert pose.y + s * x + c * y == pytest.approx(BOARD_T / 2, abs=1e-4)
    ys = pose.y + s * placed.positions[:, 0] + c * placed.positions[:, 1]
    assert float(ys.min()) > BOARD_T / 2 - 1e-4  # nothing of the pot is in the board


def test_the_tunnelling_clamp_takes_the_ball_half_width(tmp_path) -> None:
    world, side = _cube_on_slope(tmp_path, 0.0, 0.9)
    physics = PhysicsSystem(world)
    step_hz = world.simulation.step_hz
    assert physics.speed_limit == pytest.approx(0.9 * (side / 2 + BOARD_T / 2) * step_hz)
    sphere, _ = _cube_on_slope(tmp_path, 0.0, 0.9, collider="sphere")
    assert PhysicsSystem(sphere).speed_limit == pytest.approx(
        0.9 * (SIZE / 2 + BOARD_T / 2) * step_hz
    )


# -- boards from their outline -------------------------------------------------------------------


def _prism_obj(path: Path, profile: list[tuple[float, float]], depth: float = 0.3) -> Path:
    """An OBJ prism: the counter-clockwise (x, y) profile extruded over `depth` in z, its
    caps one polygon each (the loader triangulates a non-convex one)."""
    n = len(profile)
    z = depth / 2
    lines = [f"v {x} {y} {-z}" for x, y in profile] + [f"v {x} {y} {z}" for x, y in profile]
    lines.append("f " + " ".join(str(n + 1 + k) for k in range(n)))  # front, +z
    lines.append("f " + " ".join(str(n - k) for k in range(n)))  # back, -z
    for k in range(n):
        a, b = k + 1, (k + 1) % n + 1
        lines.append(f"f {a} {b} {b + n} {a + n}")
    path.write_text("\n".join(lines) + "\n", encoding="ascii")
    return path


def test_a_ball_sits_in_the_groove_of_a_v_shaped_board(tmp_path) -> None:
    """A fixed board whose mesh has a V notch (faces at beta = atan(0.15 / 0.5) from
    level, its vertex 0.05 below the centre): with `collider = "outline"` the ball settles
    at the groove's middle, its centre r / cos(beta) above the vertex. The box collider
    would hold it on the board's top, 0.1 + r above the centre."""
    obj = _prism_obj(
        tmp_path / "groove.obj",
        [(-0.5, -0.1), (0.5, -0.1), (0.5, 0.1), (0.0, -0.05), (-0.5, 0.1)],
    )
    r = 0.05
    text = f"""
[simulation]
stall_seconds = 1000
[ball]
radius = {r}
friction = 0.9
elasticity = 0.0
position = [0.0, 0.3]
[[swing]]
kind = "fixed"
center = [0.0, 0.0]
board = [1.0, 0.2, 0.3]
corner_radius = 0.0
elasticity = 0.0
collider = "outline"
mesh = {{ file = '{obj.as_posix()}', fit = "stretch" }}
"""
    path = tmp_path / "groove.toml"
    path.write_text(text, encoding="utf-8")
    world = build_world(load_scene(path))
    swing = world.swings[0].swing
    assert swing is not None and swing.collider is not None
    assert len(swing.collider.pieces) >= 2  # a notch cannot be one convex piece
    physics = PhysicsSystem(world)
    physics.advance(world, 240 * 3)  # dropped at the middle, it settles in the groove
    ball = world.ball
    assert ball is not None and ball.ball is not None
    beta = math.atan2(0.15, 0.5)
    assert ball.transform.pose.x == pytest.approx(0.0, abs=1e-4)
    assert ball.transform.pose.y == pytest.approx(-0.05 + r / math.cos(beta), abs=1e-4)
    assert ball.ball.speed < 1e-4


def test_a_wedge_board_hangs_and_swings_as_its_shape_says(tmp_path) -> None:
    """A pendulum board shaped as a right-angled wedge (legs 1.0 along x, 0.2 along y):
    its centre of mass is a third of the way from the right angle, (-1/6, -1/30) from the
    box's centre, and its moment about it m (b^2 + h^2) / 18. With damping it comes to
    rest with that centre under the mount, and it swings small with the physical
    pendulum's period 2 pi sqrt(I / (m g d))."""
    obj = _prism_obj(tmp_path / "wedge.obj", [(-0.5, -0.1), (0.5, -0.1), (-0.5, 0.1)])
    mass, rod = 2.0, 0.8

    def world_with(angle: float, damping: float) -> World:
        text = f"""
[[swing]]
kind = "pendulum"
mount = [0.0, 2.0]
rod_length = {rod}
angle = {angle}
damping = {damping}
board = [1.0, 0.2, 0.3]
corner_radius = 0.0
mass = {mass}
collider = "outline"
mesh = {{ file = '{obj.as_posix()}', fit = "stretch" }}
"""
        path = tmp_path / "wedge.toml"
        path.write_text(text, encoding="utf-8")
        return build_world(load_scene(path))

    cx, cy = -1.0 / 6.0, -1.0 / 30.0
    arm = (cx, -rod + cy)
    d = math.hypot(*arm)
    rest = -math.atan2(arm[0], -arm[1])  # the rod angle with the centre under the mount
    world = world_with(0.0, 3.0)
    swing = world.swings[0].swing
    assert swing is not None and swing.collider is not None
    assert swing.collider.center == pytest.approx((cx, cy), abs=1e-5)
    moment = mass * (1.0**2 + 0.2**2) / 18.0
    assert swing.collider.moment == pytest.approx(moment, rel=1e-4)
    physics = PhysicsSystem(world)
    physics.advance(world, 240 * 20)
    assert swing.angle == pytest.approx(rest, abs=1e-5)
    # Small swings about the rest angle: time the zero crossings of the rate.
    world = world_with(math.degrees(rest) + 2.0, 0.0)
    swing = world.swings[0].swing
    assert swing is not None
    physics = PhysicsSystem(world)
    crossings, last = [], swing.omega
    for _ in range(240 * 12):
        physics.advance(world, 1)
        if last > 0.0 >= swing.omega or last < 0.0 <= swing.omega:
            crossings.append(world.clock.time)
        last = swing.omega
    period = 2 * (crossings[-1] - crossings[0]) / (len(crossings) - 1)
    k = math.sin(math.radians(1.0))  # the exact period's amplitude correction at 2 degrees
    exact = 2 * math.pi * math.sqrt((moment + mass * d * d) / (mass * G * d))
    assert period == pytest.approx(exact * (1 + k * k / 4), rel=2e-3)


def test_the_tunnelling_clamp_takes_the_thinnest_board_piece(tmp_path) -> None:
    """A plate 5 cm thick as the mesh of a board 20 cm thick, fitted uniformly: the outline
    collider is the plate, and the clamp uses its 5 cm, not the box's 20 cm."""
    obj = _prism_obj(
        tmp_path / "plate.obj", [(-0.5, -0.025), (0.5, -0.025), (0.5, 0.025), (-0.5, 0.025)]
    )
    r = 0.05

    def limit(collider: str) -> float:
        text = f"""
[simulation]
speed_safety = 0.5
[ball]
radius = {r}
position = [0.0, 1.0]
[[swing]]
kind = "fixed"
center = [0.0, 0.0]
board = [1.0, 0.2, 0.3]
corner_radius = 0.0
collider = "{collider}"
mesh = '{obj.as_posix()}'
"""
        path = tmp_path / "plate.toml"
        path.write_text(text, encoding="utf-8")
        return PhysicsSystem(build_world(load_scene(path))).speed_limit

    assert limit("outline") == pytest.approx(0.5 * (r + 0.05 / 2) * 240, rel=1e-6)
    assert limit("box") == pytest.approx(0.5 * (r + 0.2 / 2) * 240, rel=1e-12)


def test_a_collider_from_a_mesh_seen_edge_on_is_refused(tmp_path) -> None:
    sheet = tmp_path / "sheet.obj"
    sheet.write_text("v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 2 3 4\n", encoding="ascii")
    path = tmp_path / "sheet.toml"
    path.write_text(
        f"[ball]\ncollider = 'hull'\nmesh = {{ file = '{sheet.as_posix()}', up = 'y' }}\n",
        encoding="utf-8",
    )
    with pytest.raises(ConfigError) as refused:
        load_scene(path)
    assert refused.value.key == "ball.collider" and "edge-on" in str(refused.value)


def _on_a_swing(tmp_path: Path, ball: str, board: str) -> PhysicsSystem:
    """A ball dropped onto a gently swinging pendulum board, run for 2 s."""
    text = f"""
[ball]
radius = 0.06
position = [0.0, 1.35]
{ball}
[[swing]]
kind = "pendulum"
mount = [0.0, 2.0]
rod_length = 0.8
angle = 3
board = [1.2, 0.06, 0.4]
{board}
"""
    path = tmp_path / "swing.toml"
    path.write_text(text, encoding="utf-8")
    world = build_world(load_scene(path))
    physics = PhysicsSystem(world)
    physics.advance(world, 480)
    return physics


def test_the_contact_correction_holds_only_a_round_ball_on_a_box(tmp_path) -> None:
    """The post-solve correction solves a circle on a flat face: it acts for the sphere on
    a box board and is not called for a ball of pieces or a board outline (pymunk's
    solver alone handles those)."""
    cube = f"collider = 'hull'\nmesh = '{CUBE}'"
    held = _on_a_swing(tmp_path, "", "").scene.hold
    assert held.applied > 0
    assert _on_a_swing(tmp_path, cube, "").scene.hold.applied == 0
    outline = _on_a_swing(tmp_path, "", "collider = 'outline'").scene.hold
    assert outline.applied == 0 and outline.skipped == 0
