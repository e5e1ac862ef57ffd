"""The app in a headless window, driven by synchronous event dispatch.

Events go through `pyglet.event.EventDispatcher.dispatch_event(window, ...)`, which delivers
at once (the window's own `dispatch_event` queues until the loop runs).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pyglet
import pytest
from app_expect import EXPECT, headless_app, prepare, snapshot

from game import DEFAULT_KEYS, DEFAULT_SCENE
from game.app.loop import App
from game.config.actions import KEY_ACTION_NAMES, MOUSE_ACTION_NAMES
from game.config.keys import load_key_bindings
from game.config.loader import load_scene
from game.config.schema import CameraConfig
from game.config.writer import scene_to_toml
from game.systems.input.keymap import MOD_BITS, symbol_of
from game.world import view as cam
from game.world.build import build_world, world_to_config
from game.world.components import Camera
from game.world.edits import light_angles
from game.world.gizmo_row import handle_points
from game.world.selection import BALL, FLOOR

pytestmark = pytest.mark.gl

SIZE = (320, 240)
dispatch = pyglet.event.EventDispatcher.dispatch_event


@pytest.fixture(scope="module")
def shared_app(tmp_path_factory):
    with headless_app(SIZE, tmp_path_factory.mktemp("app")) as app:
        yield app


@pytest.fixture
def app(shared_app: App) -> App:
    shared_app.set_world(build_world(load_scene(DEFAULT_SCENE)))
    shared_app.frame()
    return shared_app


def mask(mods) -> int:
    out = 0
    for m in mods:
        out |= MOD_BITS[m]
    return out


def press(app: App, chord) -> None:
    symbol, mods = symbol_of(chord.key), mask(chord.modifiers)
    dispatch(app.window, "on_key_press", symbol, mods)
    dispatch(app.window, "on_key_release", symbol, mods)


def _key_cases():
    bindings = load_key_bindings(DEFAULT_KEYS)
    return [
        pytest.param(action, chord, id=f"{action}-{chord}")
        for action in KEY_ACTION_NAMES
        for chord in bindings.keys[action]
    ]


@pytest.mark.parametrize(("action", "chord"), _key_cases())
def test_every_key_binding_does_what_its_help_line_says(app: App, action, chord) -> None:
    check = EXPECT[action][1]
    prepare(action, app.world, app.editor)
    before = snapshot(app.world)
    press(app, chord)
    check(before, app.world, app.input.editor.env)
    req = app.world.requests
    req.quit, req.save, req.screenshot = False, None, None
    app.frame()
    assert app.ctx.error == "GL_NO_ERROR"


def _drag(app: App, button: int, mods: int, start, moves) -> None:
    x, y = start
    dispatch(app.window, "on_mouse_press", x, y, button, mods)
    for dx, dy in moves:
        x, y = x + dx, y + dy
        dispatch(app.window, "on_mouse_drag", x, y, dx, dy, button, mods)
    dispatch(app.window, "on_mouse_release", x, y, button, mods)


BUTTON = {"LEFT": 1, "MIDDLE": 2, "RIGHT": 4}


def _mouse_cases():
    bindings = load_key_bindings(DEFAULT_KEYS)
    return [
        pytest.param(action, chord, id=f"{action}-{chord}")
        for action in MOUSE_ACTION_NAMES
        for chord in bindings.mouse[action]
    ]


@pytest.fixture
def seen(app: App):
    """The actions the app's editor performs during a test."""
    actions: list[str] = []

    def listen(world, outcome) -> None:
        actions.append(outcome.action)

    app.editor.listeners.append(listen)
    yield actions
    app.editor.listeners.remove(listen)


@pytest.mark.parametrize(("action", "chord"), _mouse_cases())
def test_every_mouse_binding(app: App, action, chord, seen) -> None:
    w = app.world
    mods = mask(chord.modifiers)
    start = (100, 100)  # on nothing: a drag anywhere
    if action in ("aim_light", "grab", "move"):  # the whole chain in view, the camera still
        w.camera = Camera.placed(CameraConfig((-0.5, 2.2, 7.2), (-0.5, 1.6, 0.0), 45.0))
        app.frame()
    if action == "aim_light":
        w.render = replace(w.render, gizmos=True)
        start = handle_points(*SIZE, len(w.lights))[0][:2]
    elif action == "grab":
        b = w.ball.transform.at(w.clock.alpha)
        start = cam.project(w.camera, (b.x, b.y, 0.0), *SIZE)
    elif action == "move":
        b = w.swings[2].transform.at(w.clock.alpha)
        start = cam.project(w.camera, (b.x, b.y, 0.0), *SIZE)
    before = snapshot(w)
    if chord.key.endswith("_DRAG"):
        _drag(app, BUTTON[chord.key.split("_")[0]], mods, start, [(6, 3)] * 5)
    elif chord.key.endswith("_CLICK"):
        b = w.ball.transform.at(w.clock.alpha)
        x, y = cam.project(w.camera, (b.x, b.y, 0.0), *SIZE)
        w.ui.selected = FLOOR
        _drag(app, BUTTON[chord.key.split("_")[0]], mods, (x, y), [])
    else:
        for name in chord.modifiers:
            dispatch(app.window, "on_key_press", symbol_of(f"L{name}"), mods)
        dispatch(app.window, "on_mouse_scroll", 160, 120, 0, 1)
        for name in chord.modifiers:
            dispatch(app.window, "on_key_release", symbol_of(f"L{name}"), 0)
    if action == "orbit":
        assert cam.spherical(w.camera)[1] < cam.spherical(before.camera)[1]
        assert w.camera.target == before.camera.target
    elif action == "pan":
        moved = cam.sub(w.camera.target, before.camera.target)
        assert cam.length(moved) > 0.01
        assert cam.sub(w.camera.position, before.camera.position) == pytest.approx(moved)
    elif action == "zoom":
        assert cam.spherical(w.camera)[0] == pytest.approx(0.9 * cam.spherical(before.camera)[0])
    elif action == "pick":
        assert w.ui.selected == BALL
    elif action == "aim_light":  # one edit, on release, of that light only
        assert seen == ["aim_light"] and w.lights[1] == before.lights[1]
        assert w.lights[0].direction != before.lights[0].direction
        assert w.camera == before.camera
    elif action == "grab":  # held from the first move past the click slop, let go at release
        assert seen[0] == "grab" and seen[-1] == "grab" and len(seen) >= 3
        assert w.grab is None and w.camera == before.camera
    elif action == "move":
        assert seen == ["move"] and w.swings[2].swing.cfg.mount != before.swings[2].swing.cfg.mount
        assert w.camera == before.camera and w.revision > before.revision
    elif action == "turn_light":
        az0 = light_angles(before.lights[0].direction)[0]
        assert light_angles(w.lights[0].direction)[0] > az0
        assert w.camera == before.camera  # the drag turned the light, not the view
    else:
        field = action
        step = 0.05 if field != "shininess" else None
        value, was = getattr(w.ball.material, field), getattr(before.ball.material, field)
        assert value == pytest.approx(was + step if step else was * 1.25)
        assert w.camera == before.camera  # the wheel edited, it did not zoom
    app.frame()


def test_hud_shows_values(app: App) -> None:
    w = app.world
    press(app, app.bindings.keys["ka_up"][0])
    press(app, app.bindings.keys["ball_faster"][0])
    press(app, app.bindings.keys["pause"][0])
    app.frame()
    short = app.hud.texts["status"]  # the default: fps, time, ball speed, the selection
    assert "fps" in short and " t " in short and "m/s" in short
    assert "editing the ball" in short and "PAUSED" in short and "ball speed x1.25" in short
    assert "physics" not in short and "ka" not in short and app.hud.texts["lights"] == ""
    press(app, app.bindings.keys["hud"][0])
    app.frame()
    status = app.hud.texts["status"]
    m = w.ball.material
    assert f"ka {m.ka:.2f}" in status and "ka 0.20" in status
    assert "ball speed x1.25" in status and "PAUSED" in status
    assert "editing the ball" in status and "fps" in status and "physics" in status
    lights = app.hud.texts["lights"].splitlines()
    assert lights[0] == "lights 2/16"
    assert lights[1].startswith(">  0") and lights[2].startswith("   1")
    d = w.lights[1].direction
    assert f"({d[0]:+.2f}, {d[1]:+.2f}, {d[2]:+.2f})" in lights[2]
    assert f"power {w.lights[1].power:.2f}" in lights[2]
    press(app, app.bindings.keys["hud"][0])
    app.frame()
    assert app.hud.texts["status"] == "" and "status" not in app.hud.layout.rects
    assert app.hud.texts["hint"] == "F1 help · Tab panel" and "hint" in app.hud.layout.rects


def test_help_overlay_lists_every_binding(app: App) -> None:
    text = "\n".join(f"{k}  {t}" for k, t in app.hud._help_rows)
    for action, chords in app.bindings.keys.items():
        for chord in chords:
            assert chord.pretty() in text, action
    for label in app.hud.help.columns if app.hud.help is not None else []:
        for lb in label:
            assert lb.text
    press(app, app.bindings.keys["help"][0])
    app.frame()
    shown = app.read_screen()
    press(app, app.bindings.keys["help"][0])
    app.frame()
    hidden = app.read_screen()
    assert abs(shown.astype(int) - hidden.astype(int)).mean() > 5  # the overlay is drawn


def test_failing_action_changes_nothing_and_says_why(app: App) -> None:
    w = app.world
    w.lights.clear()
    before = replace(world_to_config(w), source=None)
    press(app, app.bindings.keys["light_remove"][0])
    app.frame()
    assert replace(world_to_config(w), source=None) == before
    assert "no light to remove" in app.hud.texts["messages"]


def test_save_then_load_gives_the_same_scene(app: App) -> None:
    for action in (
        "light_add",
        "light_left",
        "ka_up",
        "texture_next",
        "select_swings",
        "color_next",
        "time_slower",
    ):
        press(app, app.bindings.keys[action][0])
    press(app, app.bindings.keys["save"][0])
    app.frame()  # serves the request after drawing; the next frame shows its message
    app.frame()
    path = app.saved[-1]
    assert f"saved scene to {path}" in app.hud.texts["messages"]
    # The same scene at the precision each key declares: both written from their values
    # alone (no source file's text) say the same.
    back = replace(load_scene(path), source=None)
    here = replace(world_to_config(app.world), source=None)
    assert scene_to_toml(back, path.parent) == scene_to_toml(here, path.parent)


def test_screenshot_key_writes_a_png(app: App) -> None:
    from PIL import Image

    press(app, app.bindings.keys["screenshot"][0])
    app.frame()
    with Image.open(app.screenshots[-1]) as im:
        assert im.size == SIZE


def test_dropped_files(app: App, tmp_path: Path, textures) -> None:
    w = app.world
    w.ui.selected = FLOOR
    dispatch(app.window, "on_file_drop", 10, 10, [str(textures[0])])
    assert w.floor.material.texture == textures[0]
    bad = tmp_path / "bad.jpg"
    bad.write_bytes(b"\xff\xd8 broken")
    before = replace(world_to_config(w), source=None)
    dispatch(app.window, "on_file_drop", 10, 10, [str(bad)])
    app.frame()
    assert replace(world_to_config(w), source=None) == before
    assert "cannot use bad.jpg" in app.hud.texts["messages"]


def test_zero_height_frame_survives(app: App, monkeypatch) -> None:
    dispatch(app.window, "on_resize", SIZE[0], 0)
    monkeypatch.setattr(app, "framebuffer_size", lambda: (SIZE[0], 0))
    monkeypatch.setattr(app, "window_size", lambda: (SIZE[0], 0))
    steps = app.world.clock.steps
    for _ in range(3):
        app.frame()
    assert app.world.clock.steps > steps  # physics kept going while nothing was drawn
    monkeypatch.undo()
    dispatch(app.window, "on_resize", *SIZE)
    app.frame()
    assert app.ctx.error == "GL_NO_ERROR"


@pytest.mark.parametrize("size", [(0, 0), (0, SIZE[1])])
def test_zero_width_frame_survives_with_the_follow_camera(app: App, monkeypatch, size) -> None:
    """A window minimised to 0 x 0 (or 0 wide): the follow camera's rig is given a finite
    aspect, so the frame goes on instead of a ZeroDivisionError ending the app."""
    assert app.world.camera.cfg.follow
    dispatch(app.window, "on_resize", *size)
    monkeypatch.setattr(app, "framebuffer_size", lambda: size)
    monkeypatch.setattr(app, "window_size", lambda: size)
    steps = app.world.clock.steps
    for _ in range(3):
        app.frame()
    assert app.world.clock.steps > steps
    c = app.world.camera
    assert all(math.isfinite(v) for v in (*c.position, *c.target))
    monkeypatch.undo()
    dispatch(app.window, "on_resize", *SIZE)
    app.frame()
    assert app.ctx.error == "GL_NO_ERROR"


def test_hidpi_uses_framebuffer_pixels_for_gl_and_window_units_for_input(
    app: App, monkeypatch
) -> None:
    from imgui_bundle import imgui

    monkeypatch.setattr(app, "framebuffer_size", lambda: (2 * SIZE[0], 2 * SIZE[1]))
    app.world.ui.show_panel = True
    app.frame()
    assert app.ctx.viewport == (0, 0, 2 * SIZE[0], 2 * SIZE[1])
    imgui.set_current_context(app.panel.context)
    scale = imgui.get_io().display_framebuffer_scale
    assert (scale.x, scale.y) == (2.0, 2.0)
    assert app.panel.rects["window"][2] <= SIZE[0]  # widgets laid out in window units
    w = app.world
    w.ui.show_panel = False
    app.frame()
    b = w.ball.transform.at(w.clock.alpha)
    x, y = cam.project(w.camera, (b.x, b.y, 0.0), *SIZE)  # window units, as pyglet sends
    w.ui.selected = FLOOR
    _drag(app, 1, 0, (x, y), [])
    assert w.ui.selected == BALL
    assert app.ctx.error == "GL_NO_ERROR"


def test_selection_is_framed_on_screen(app: App) -> None:
    w = app.world
    b = w.ball.transform.at(w.clock.alpha)
    app.frame()
    ((x0, y0, x1, y1),) = app.hud.marker.rects
    x, y = cam.project(w.camera, (b.x, b.y, 0.0), *SIZE)
    assert x0 < x < x1 and y0 < y < y1  # the frame is around the ball
    press(app, app.bindings.keys["select_swings"][0])
    app.frame()
    assert len(app.hud.marker.rects) == len(w.swings)
    press(app, app.bindings.keys["select_background"][0])
    app.frame()
    assert app.hud.marker.rects == []


def test_physics_is_decoupled_from_the_frame_rate(app: App) -> None:
    """One simulated second in 30 frames or in 120 frames: same steps, same ball state."""
    ends = []
    for frames in (30, 120):
        app.set_world(build_world(load_scene(DEFAULT_SCENE)))
        for _ in range(frames):
            app.frame(1.0 / frames)
        w = app.world
        ends.append((w.clock.steps, w.ball.transform.pose, w.clock.time))
    (steps_a, pose_a, t_a), (steps_b, pose_b, t_b) = ends
    assert steps_a == steps_b == round(app.world.simulation.step_hz)  # 1 s of fixed steps
    assert pose_a == pose_b and t_a == pytest.approx(1.0, abs=1e-9)
    # slow motion: the same wall second advances half a simulated second
    app.set_world(build_world(load_scene(DEFAULT_SCENE)))
    app.world.simulation = replace(app.world.simulation, time_scale=0.5)
    for _ in range(60):
        app.frame(1.0 / 60)
    assert app.world.clock.time == pytest.approx(0.5, abs=app.world.simulation.dt)


def test_every_gesture_goes_through_the_one_editor(app: App, textures) -> None:
    """Keys, wheel, drags, clicks and file drops all reach `Editor.perform` (listeners see
    each), so undo/redo wrapping the editor sees every edit."""
    seen: list[str] = []
    app.editor.listeners.append(lambda world, outcome: seen.append(outcome.action))
    try:
        press(app, app.bindings.keys["ka_up"][0])
        dispatch(app.window, "on_mouse_scroll", 160, 120, 0, 1)
        _drag(app, 1, 0, (100, 100), [(6, 3)] * 2)
        w = app.world
        b = w.ball.transform.at(w.clock.alpha)
        _drag(app, 1, 0, cam.project(w.camera, (b.x, b.y, 0.0), *SIZE), [])
        dispatch(app.window, "on_file_drop", 10, 10, [str(textures[0])])
    finally:
        app.editor.listeners.clear()
    assert seen == ["ka_up", "zoom", "orbit", "orbit", "pick", "texture"]
