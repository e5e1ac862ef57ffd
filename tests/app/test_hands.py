"""Hands on the scene, through the app's own event handlers in a headless window: grab and
throw the ball, push a swing, drag a light's arrow, a swing's mount and a fixed board's
centre (preview, then one edit and a rebuilt space), build the chain, and the HUD's word
when the ball cannot get across."""

from __future__ import annotations

import math
from dataclasses import replace

import pyglet
import pytest
from app_expect import headless_app

from game import DEFAULT_SCENE
from game.app.loop import App
from game.config.loader import load_scene
from game.config.schema import CameraConfig
from game.config.writer import scene_to_toml
from game.systems.input.picking import plane_point
from game.systems.input.system import CLICK_SLOP
from game.world import state
from game.world import view as cam
from game.world.build import build_world, world_to_config
from game.world.chain import entry_end, exit_end
from game.world.components import BLOCKED_AFTER, Camera, Selection
from game.world.gizmo_row import DISTANCE, handle_points
from game.world.grab import DAMPING_RATIO, FREQUENCY_HZ
from game.world.state import Change

pytestmark = pytest.mark.gl  # every test drives the app in a headless window

SIZE = (800, 600)
LEFT, ALT = 1, 4
dispatch = pyglet.event.EventDispatcher.dispatch_event


@pytest.fixture(scope="module")
def shared(tmp_path_factory):
    with headless_app(SIZE, tmp_path_factory.mktemp("hands")) as app:
        yield app


def whole_chain(world) -> None:
    """A still camera that sees the whole chain (the default scene follows the ball close)."""
    world.camera = Camera.placed(CameraConfig((-0.5, 2.2, 7.2), (-0.5, 1.6, 0.0), 45.0))


@pytest.fixture
def app(shared: App) -> App:
    shared.set_world(build_world(load_scene(DEFAULT_SCENE)))
    whole_chain(shared.world)
    shared.frame()
    return shared


@pytest.fixture
def outcomes(app: App):
    seen: list = []

    def listen(world, outcome) -> None:
        seen.append(outcome)

    app.editor.listeners.append(listen)
    yield seen
    app.editor.listeners.remove(listen)


def screen(app: App, x: float, y: float) -> tuple[float, float]:
    return cam.project(app.world.camera, (x, y, 0.0), *SIZE)


def plane(app: App, px: float, py: float) -> tuple[float, float]:
    found = plane_point(*cam.ray(app.world.camera, px, py, *SIZE))
    assert found is not None
    return found


def press(app: App, p, mods: int = 0) -> None:
    dispatch(app.window, "on_mouse_press", p[0], p[1], LEFT, mods)


def drag(app: App, p, d, mods: int = 0, frame: bool = True):
    q = (p[0] + d[0], p[1] + d[1])
    dispatch(app.window, "on_mouse_drag", q[0], q[1], d[0], d[1], LEFT, mods)
    if frame:
        app.frame()
    return q


def release(app: App, p, mods: int = 0) -> None:
    dispatch(app.window, "on_mouse_release", p[0], p[1], LEFT, mods)


def _saved(world) -> str:
    return scene_to_toml(replace(world_to_config(world), source=None), DEFAULT_SCENE.parent)


# -- grab and throw ---------------------------------------------------------------------------
def _grab_ball(app: App):
    b = app.world.ball.transform.at(app.world.clock.alpha)
    p = screen(app, b.x, b.y)
    press(app, p)
    return p


def test_the_ball_follows_the_pointer_on_a_spring_and_is_thrown_with_its_velocity(app, outcomes):
    w = app.world
    p = _grab_ball(app)
    start = w.ball.transform.pose
    p = drag(app, p, (0, CLICK_SLOP + 1))  # past the click slop: held from here
    assert w.grab is not None and outcomes[-1].message == "holding the ball"
    # Not a teleport: one frame later the ball has moved by at most what the bounded force
    # (100 x its weight) can do in 1/60 s: a t^2 / 2 = 981 / 7200 = 14 cm.
    assert math.dist((start.x, start.y), (w.ball.transform.pose.x, w.ball.transform.pose.y)) < 0.14
    for _ in range(30):  # lift it into free air, above the boards
        p = drag(app, p, (0, 4))
    # Then sweep right at a steady 1.5 m/s in the physics plane: the pointer goes where those
    # plane points are on screen (steady on screen would speed up in the plane, seen at an
    # angle), the camera holding still while the hand holds.
    start_point = plane(app, *p)
    pointer = (1.5, 0.0)
    speed = math.hypot(*pointer)
    for k in range(1, 46):
        goal = (start_point[0] + pointer[0] * k / 60, start_point[1] + pointer[1] * k / 60)
        q = screen(app, *goal)
        p = drag(app, p, (q[0] - p[0], q[1] - p[1]))
    held = w.ball.transform.pose
    target = plane(app, *p)
    assert math.dist(target, goal) < 1e-9
    # A critically damped spring trails a steady pointer by 2 v / w, give or take one of the
    # pointer's 60 Hz jumps (v / 60), and hangs g / w^2 below it.
    w0 = 2 * math.pi * FREQUENCY_HZ
    expected = (
        target[0] - 2 * DAMPING_RATIO * pointer[0] / w0,
        target[1] - 2 * DAMPING_RATIO * pointer[1] / w0 - 9.81 / w0**2,
    )
    assert math.dist((held.x, held.y), expected) < speed / 60
    release(app, p)
    assert w.grab is None and outcomes[-1].message == "let go of the ball"
    v = w.ball.ball.velocity
    # The spring's velocity: the pointer's, less the 5 Hz spring's ripple between 60 Hz
    # pointer jumps (2.3 % at a jump, docs/app.md).
    assert math.dist(v, pointer) < 0.03 * speed
    assert math.hypot(*v) <= app.physics.speed_limit
    app.frame()  # and then it flies: no spring any more
    assert w.ball.ball.velocity[0] == pytest.approx(v[0], rel=1e-3)


def test_a_throw_faster_than_the_tunnelling_limit_is_held_at_it(app):
    w = app.world
    p = _grab_ball(app)
    for _ in range(12):
        p = drag(app, p, (45, 0))  # 45 px a frame: about 26 m/s, past the 10.8 m/s cap
    release(app, p)
    cap = app.physics.speed_limit
    assert cap == pytest.approx(10.8)
    assert math.hypot(*w.ball.ball.velocity) == pytest.approx(cap, rel=1e-9)
    a, b = plane(app, p[0] - 45, p[1]), plane(app, *p)
    along = (b[0] - a[0], b[1] - a[1])
    cosine = (w.ball.ball.velocity[0] * along[0] + w.ball.ball.velocity[1] * along[1]) / (
        cap * math.hypot(*along)
    )
    assert cosine > 0.99  # thrown the way the pointer went


def test_a_swing_is_pushed_by_its_board_and_a_fixed_board_is_not(app, outcomes):
    w = app.world
    s = w.swings[3]
    mount = app.physics.scene.swings[3].body.position
    pose = s.transform.at(w.clock.alpha)
    p = screen(app, pose.x, pose.y)
    press(app, p)
    angles = [s.swing.angle]
    for _ in range(40):
        p = drag(app, p, (5, 0))
        angles.append(s.swing.angle)
    assert w.grab is not None and w.grab.index == 3
    assert angles[-1] > math.radians(15)  # pushed to the right, well past its 5 degree drive
    release(app, p)
    assert w.grab is None and [o.message for o in outcomes][-1] == "let go of swing 3"
    assert tuple(app.physics.scene.swings[3].body.position) == pytest.approx(tuple(mount))
    # The fixed ramp cannot be held: the same drag orbits the camera from there.
    before = w.camera.position
    ramp = w.swings[0].transform.pose
    q = screen(app, ramp.x, ramp.y)
    press(app, q)
    q = drag(app, q, (20, 0))
    release(app, q)
    assert w.grab is None and w.camera.position != before


# -- drags with a preview ---------------------------------------------------------------------
def test_a_light_is_aimed_by_its_arrow_with_one_edit_on_release(app, outcomes):
    w = app.world
    w.render = replace(w.render, gizmos=True)
    app.frame()
    saved = _saved(w)
    old = w.lights[0].direction
    x, y, _ = handle_points(*SIZE, len(w.lights))[0]
    p = (x, y)
    press(app, p)
    p = drag(app, p, (CLICK_SLOP + 1, 0))
    for _ in range(8):
        p = drag(app, p, (4, 0))
    preview = w.lights[0].direction
    assert preview != old and not outcomes  # the light turns, nothing is edited yet
    # The arrow's tip went the way the pointer did: seen from the arrow's place in the view
    # (the row sits DISTANCE in front of the eye), the tip moved right.
    forward, _, _ = cam.basis(w.camera)
    _, ray = cam.ray(w.camera, x, y, *SIZE)
    centre = cam.add(w.camera.position, cam.scale(ray, DISTANCE / cam.dot(ray, forward)))
    tip = [
        cam.project(w.camera, cam.add(centre, cam.scale(d, 0.1)), *SIZE)[0] for d in (old, preview)
    ]
    assert tip[1] > tip[0]
    release(app, p)
    (outcome,) = outcomes
    assert outcome.action == "aim_light"
    assert outcome.changes == (Change("light[0].direction", old, preview),)
    assert w.lights[0].direction == preview and w.lights[1].direction != preview
    # Undo puts the file back as it was, byte for byte.
    assert _saved(w) != saved
    state.put(w, "light[0].direction", old)
    assert _saved(w) == saved


@pytest.mark.parametrize("index", [2, 0])  # a pendulum's mount, the fixed ramp's centre
def test_a_swing_is_moved_in_the_plane_previewed_then_rebuilt(app, outcomes, index):
    w = app.world
    s = w.swings[index]
    key = "mount" if s.swing.is_pendulum else "center"
    old = getattr(s.swing.cfg, key)
    body = app.physics.scene.swings[index].body
    origin = tuple(body.position)
    revision = w.revision
    saved_before = _saved(w)
    pose = s.transform.at(w.clock.alpha)
    p0 = screen(app, pose.x, pose.y)
    press(app, p0, ALT)
    p = p0
    for _ in range(6):
        p = drag(app, p, (10, 5), ALT)
    moved = (
        old[0] + plane(app, *p)[0] - plane(app, *p0)[0],
        old[1] + plane(app, *p)[1] - plane(app, *p0)[1],
    )
    # Drawn where the pointer took it; physics and history have seen nothing.
    assert getattr(s.swing.cfg, key) == pytest.approx(moved, abs=1e-4)
    assert s.transform.pose.x == pytest.approx(s.swing.board_pose().x)
    assert not outcomes and w.revision == revision
    assert tuple(app.physics.scene.swings[index].body.position) == origin
    release(app, p, ALT)
    (outcome,) = outcomes
    path = f"swing[{index}].{key}"
    new = getattr(w.swings[index].swing.cfg, key)
    assert outcome.action == "move" and outcome.changes == (Change(path, old, new),)
    assert new == tuple(round(c, 4) for c in new) and new == pytest.approx(moved, abs=1e-4)
    app.frame()  # the space is built again around the new place
    assert tuple(app.physics.scene.swings[index].body.position) == pytest.approx(new)
    state.put(w, path, old)  # undo: the file as it was, and the space too
    assert _saved(w) == saved_before
    app.frame()
    assert tuple(app.physics.scene.swings[index].body.position) == pytest.approx(origin)


def test_a_drag_cut_short_by_losing_focus_leaves_the_scene_as_it_was(app, outcomes):
    w = app.world
    old = w.swings[2].swing.cfg.mount
    pose = w.swings[2].transform.at(w.clock.alpha)
    p = screen(app, pose.x, pose.y)
    press(app, p, ALT)
    for _ in range(3):
        p = drag(app, p, (10, 0), ALT)
    assert w.swings[2].swing.cfg.mount != old
    dispatch(app.window, "on_deactivate")
    release(app, p, ALT)
    assert w.swings[2].swing.cfg.mount == old and not outcomes


def test_a_move_is_held_in_the_loaders_range(app):
    w = app.world
    app.editor.perform(w, "move", (2, (5000.0, -3.123456789)))
    assert w.swings[2].swing.cfg.mount == (1000.0, -3.1235)
    from game.world.selection import Refused

    with pytest.raises(Refused):
        app.editor.perform(w, "move", (2, (math.nan, 1.0)))
    with pytest.raises(Refused):
        app.editor.perform(w, "move", (9, (0.0, 1.0)))


# -- the chain ----------------------------------------------------------------------------
def _gap(a, b) -> tuple[float, float]:
    """From a's exit end to b's entry end, at rest: (ahead along the travel, below)."""
    ex, ey = exit_end(a.swing, 1)
    nx, ny = entry_end(b.swing, 1)
    return (nx - ex, ey - ny)


def _arrives(app: App, seconds: float = 40.0) -> bool:
    w = app.world
    app.physics.reset(w)
    app.physics.advance(w, int(seconds * w.simulation.step_hz))
    return w.stats.runs_finished >= 1


@pytest.mark.parametrize("after", [2, 4, 0])
def test_an_added_swing_keeps_the_chain_passable(app, after):
    w = app.world
    w.ui.selected = Selection.swing(after)
    chain = [e.swing for e in w.swings]
    gaps = [_gap(a, b) for a, b in zip(w.swings, w.swings[1:], strict=False)]
    app.editor.perform(w, "swing_add")
    swings = w.swings
    assert len(swings) == 6 and w.ui.selected == Selection.swing(after + 1)
    new = swings[after + 1].swing
    pendulums = [
        s
        for s in (chain[after], chain[after + 1] if after + 1 < 5 else None)
        if s and s.is_pendulum
    ]
    assert new.cfg.rod_length == pytest.approx(
        sum(s.cfg.rod_length for s in pendulums) / len(pendulums), abs=1e-4
    )
    assert new.cfg.board == chain[after].cfg.board
    # The new swing sits at the gap it split (or the last gap, at the end), and so does the
    # one after it; the rest of the chain keeps its own gaps.
    copied = gaps[after] if after < len(gaps) else gaps[-1]
    now = [_gap(a, b) for a, b in zip(swings, swings[1:], strict=False)]
    assert now[after] == pytest.approx(copied, abs=2e-4)
    if after < len(gaps):
        assert now[after + 1] == pytest.approx(copied, abs=2e-4)
    assert now[:after] == gaps[:after]
    for kept, was in zip(now[after + 2 :], gaps[after + 1 :], strict=True):
        assert kept == pytest.approx(was, abs=2e-4)
    if after < 3:  # the default scene's gaps, but before its longer last board
        assert 0.09 < -copied[0] < 0.11 and 0.29 < copied[1] < 0.31
    assert _arrives(app)


def test_removing_a_swing_closes_the_gap_and_undo_restores_the_file(app, outcomes):
    w = app.world
    saved = _saved(w)
    w.ui.selected = Selection.swing(2)
    removed_gap = _gap(w.swings[2], w.swings[3])
    app.editor.perform(w, "swing_remove")
    assert len(w.swings) == 4
    assert _gap(w.swings[1], w.swings[2]) == pytest.approx(removed_gap, abs=2e-4)
    assert _arrives(app)
    (outcome,) = [o for o in outcomes if o.action == "swing_remove"]
    (chain,) = [c for c in outcome.changes if c.path == "swings"]
    state.put(w, "swings", chain.old)
    assert _saved(w) == saved


def test_the_hud_says_when_the_ball_cannot_get_past_a_board(app):
    w = app.world
    # Lift swing 2 out of reach: every run falls after swing 1.
    app.editor.perform(w, "move", (2, (-0.047, 4.5)))
    app.frame()
    for _ in range(60):
        app.physics.advance(w, 240)
        if w.stats.failed_runs >= BLOCKED_AFTER:
            break
    assert w.stats.failed_runs >= BLOCKED_AFTER and w.stats.failed_at == 1
    app.frame()
    text = app.hud.texts["messages"]
    assert f"the ball cannot get past swing 1 ({w.stats.failed_runs} runs in a row)" in text
    state.put(w, "swing[2].mount", (-0.047, 2.913))  # put back: a new chain, counted afresh
    app.frame()
    assert "cannot get past" not in app.hud.texts["messages"]


def test_an_orbit_from_empty_space_keeps_every_pixel_of_the_drag(app):
    """The drag waits out the click slop (it might have been a grab), then turns the view by
    the whole way the pointer went, the first pixels too."""
    w = app.world
    yaw = cam.spherical(w.camera)[1]
    p = (60.0, 60.0)  # empty space, top left
    press(app, p)
    for _ in range(4):
        p = drag(app, p, (3, 0), frame=False)
    release(app, p)
    assert w.grab is None
    assert cam.spherical(w.camera)[1] == pytest.approx(yaw - 12 * cam.ORBIT_RADIANS_PER_PIXEL)
