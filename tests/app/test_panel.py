"""The ImGui editing panel: its widgets change the world through simulated mouse input, and
input it captures neither moves the camera nor fires hotkeys."""

from __future__ import annotations

import math
from dataclasses import replace

import pyglet
import pytest
from app_expect import headless_app

from game import DEFAULT_SCENE
from game.app.loop import App
from game.config.loader import load_scene
from game.config.schema import PARAMS, ScaleMode
from game.world.build import build_world
from game.world.edits import following_horizon
from game.world.selection import FLOOR, SWINGS

pytestmark = pytest.mark.gl

SIZE = (800, 600)
dispatch = pyglet.event.EventDispatcher.dispatch_event


@pytest.fixture(scope="module")
def shared(tmp_path_factory):
    with headless_app(SIZE, tmp_path_factory.mktemp("panel")) as app:
        yield app


@pytest.fixture
def app(shared: App) -> App:
    shared.set_world(build_world(load_scene(DEFAULT_SCENE)))
    shared.world.ui.show_panel = True
    for _ in range(2):
        shared.frame()
    return shared


def _point(app: App, name: str, fx: float = 0.5) -> tuple[float, float]:
    """Window point (pyglet, y up) a fraction fx across the named widget, mid-height."""
    x0, y0, x1, y1 = app.panel.rects[name]
    return x0 + fx * (x1 - x0), SIZE[1] - (y0 + y1) / 2


def click(app: App, name: str, fx: float = 0.5, mods: int = 0) -> None:
    x, y = _point(app, name, fx)
    dispatch(app.window, "on_mouse_motion", x, y, 0, 0)
    app.frame()
    dispatch(app.window, "on_mouse_press", x, y, 1, mods)
    app.frame()
    dispatch(app.window, "on_mouse_release", x, y, 1, mods)
    app.frame()
    app.frame()


def _slider_fraction(app: App, name: str, value: float, lo: float, hi: float) -> None:
    """Clicking a fraction of the way along a linear slider sets about that value."""
    click(app, name, 0.8)
    assert value == pytest.approx(lo + 0.8 * (hi - lo), abs=0.05 * (hi - lo))


def test_material_sliders(app: App) -> None:
    w = app.world
    for field in ("ka", "kd", "ks"):
        click(app, field, 0.8)
        assert getattr(w.ball.material, field) == pytest.approx(0.8, abs=0.05)
    click(app, "shininess", 0.0)
    assert w.ball.material.shininess == pytest.approx(1.0, abs=0.5)
    w.ui.selected = SWINGS
    app.frame()
    click(app, "kd", 0.2)
    assert all(s.material.kd == pytest.approx(0.2, abs=0.05) for s in w.swings)


def test_simulation_widgets(app: App) -> None:
    """The sliders span the declared ranges: their ends are the values the loader accepts."""
    w = app.world
    for name, value in (
        ("ball_speed", lambda: w.simulation.ball_speed),
        ("time_scale", lambda: w.simulation.time_scale),
    ):
        lo, hi = PARAMS[f"simulation.{name}"].bounds
        click(app, name, 0.999)
        assert value() == pytest.approx(hi, rel=0.05)
        click(app, name, 0.0)
        assert value() == pytest.approx(lo, rel=0.05)
        click(app, name, 0.5)  # logarithmic: the middle is the geometric mean of the ends
        assert math.sqrt(lo * hi) / 1.5 < value() < math.sqrt(lo * hi) * 1.5
    click(app, "paused")
    assert w.clock.paused
    click(app, "reset")
    app.frame()
    assert w.clock.time == 0.0


def test_selection_and_lights_table(app: App) -> None:
    w = app.world
    click(app, "select:floor")
    assert w.ui.selected == FLOOR
    click(app, "light:1:select")
    assert w.ui.light_index == 1
    lo, hi = PARAMS["light.power"].bounds  # a logarithmic slider over the whole range
    click(app, "light:1:power", 0.999)
    assert w.lights[1].power == pytest.approx(hi, rel=0.1)
    click(app, "light:1:power", 0.0)
    assert w.lights[1].power == lo
    click(app, "light:1:power", 0.5)  # log scale: the middle is the geometric mean of 0.01..100
    assert 0.3 < w.lights[1].power < 3.0
    click(app, "light_add")
    assert len(w.lights) == 3 and w.ui.light_index == 2
    first = w.lights[0]
    click(app, "light:1:remove")
    assert len(w.lights) == 2 and w.lights[0] is first


def test_panel_widgets_edit_through_the_editor(app: App) -> None:
    seen = []
    app.editor.listeners.append(lambda world, outcome: seen.append(outcome))
    try:
        click(app, "kd", 0.8)
        click(app, "light_add")
    finally:
        app.editor.listeners.clear()
    assert [o.action for o in seen] == ["set", "light_add"]
    assert seen[0].value.paths == ("ball.material.kd",)
    assert seen[0].changes[0].path == "ball.material.kd"


def test_colour_swatch_opens_a_picker_that_edits_the_colour(app: App) -> None:
    w = app.world
    before, horizon = w.scene.background, w.scene.horizon
    click(app, "colour:background")  # opens the colour popup
    # the picker's saturation/value square fills its left part: 30 % across is inside it
    click(app, "colour:background:picker", 0.3)
    after = w.scene.background
    assert after != before and all(0.0 <= c <= 1.0 for c in after)
    # the whole sky moves with it: the horizon follows the zenith, as the keys move it
    assert w.scene.horizon == following_horizon(before, after, horizon) != horizon
    click(app, "colour:#light 1")  # the first click outside closes the open popup
    if "colour:#light 1:picker" not in app.panel.rects:
        click(app, "colour:#light 1")
    click(app, "colour:#light 1:picker", 0.2)
    assert w.lights[1].color != (0.6, 0.7, 1.0)
    assert w.scene.background == after


def test_captured_mouse_does_not_move_the_camera(app: App) -> None:
    w = app.world
    w.camera.cfg = replace(w.camera.cfg, follow=False)  # only the mouse could move it now
    camera = (w.camera.position, w.camera.target)
    x, y = _point(app, "window", 0.5)
    dispatch(app.window, "on_mouse_motion", x, y, 0, 0)
    app.frame()
    dispatch(app.window, "on_mouse_press", x, y, 1, 0)
    for _ in range(5):
        dispatch(app.window, "on_mouse_drag", x - 10, y, -10, 0, 1, 0)
        app.frame()
    dispatch(app.window, "on_mouse_release", x - 50, y, 1, 0)
    dispatch(app.window, "on_mouse_scroll", x, y, 0, 3)
    app.frame()
    assert (w.camera.position, w.camera.target) == camera
    # outside the panel the same drag orbits (ImGui takes queued events a frame at a time)
    dispatch(app.window, "on_mouse_motion", 50, 300, 0, 0)
    app.frame()
    app.frame()
    dispatch(app.window, "on_mouse_press", 50, 300, 1, 0)
    dispatch(app.window, "on_mouse_drag", 60, 300, 10, 0, 1, 0)
    dispatch(app.window, "on_mouse_release", 60, 300, 1, 0)
    assert (w.camera.position, w.camera.target) != camera


def test_captured_keyboard_does_not_fire_hotkeys(app: App) -> None:
    from pyglet.window import key

    w = app.world
    click(app, "ka", 0.5, mods=2)  # ctrl+click turns the slider into a text field
    assert app.panel.wants_keyboard
    # ImGui takes queued input a frame at a time: a frame after each event, as in real use
    for event, *args in (
        ("on_key_press", key.P, 0),
        ("on_text", "p"),
        ("on_key_release", key.P, 0),
        ("on_key_press", key.ESCAPE, 0),
        ("on_key_release", key.ESCAPE, 0),
    ):
        dispatch(app.window, event, *args)
        app.frame()
    app.frame()
    assert not w.clock.paused and not w.requests.quit and not app.closing
    assert not app.panel.wants_keyboard  # Escape left the field and did not quit
    dispatch(app.window, "on_key_press", key.P, 0)
    assert w.clock.paused


def test_panel_draws_and_costs_little(app: App) -> None:
    frame = app.read_screen()
    x0, y0, x1, y1 = (int(v) for v in app.panel.rects["window"])
    region = frame[y0 + 2 : y1 - 2, x0 + 2 : x1 - 2]
    assert region.std() > 10  # widgets, not a flat fill
    assert app.times.panel > 0.0


def test_hotkeys_never_reach_imgui(app: App) -> None:
    """Tab toggles the panel; ImGui must not also take it (it would focus a text field)."""
    from pyglet.window import key

    for _ in range(3):
        for shown in (False, True):
            dispatch(app.window, "on_key_press", key.TAB, 0)
            app.frame()
            dispatch(app.window, "on_key_release", key.TAB, 0)
            app.frame()
            assert app.world.ui.show_panel is shown
            assert not app.panel.wants_keyboard


def test_texture_chooser_and_file_buttons(app: App) -> None:
    w = app.world
    names = [p.name for p in app.input.editor.env.textures]
    assert names  # the shipped textures
    click(app, "texture")
    click(app, f"texture:{names[1]}")
    assert w.ball.material.texture == app.input.editor.env.textures[1]
    assert f"texture {names[1]}" in " ".join(m.text for m in w.ui.messages)
    click(app, "texture")
    click(app, "texture:none")
    assert w.ball.material.texture is None
    click(app, "save")
    assert app.saved and app.saved[-1] == app.input.editor.env.save_path.resolve()
    click(app, "screenshot")
    assert app.screenshots


def test_view_section_follows_and_turns_the_camera(app: App) -> None:
    w = app.world
    assert w.camera.cfg.follow
    click(app, "follow")
    assert not w.camera.cfg.follow
    click(app, "follow")
    assert w.camera.cfg.follow
    click(app, "view:view_front")
    assert w.rig.turn == (0.0, 0.0) or w.rig.turn is None  # set, and maybe already reached
    for _ in range(60):
        app.frame()
    assert abs(cam_yaw(app)) < 1e-6
    click(app, "view:view_chain")
    assert not w.camera.cfg.follow and "whole chain" in app.hud.texts["messages"]


def cam_yaw(app: App) -> float:
    from game.world import view

    return view.spherical(app.world.camera)[1]


def test_the_3d_view_gives_the_panel_its_strip(app: App) -> None:
    """With the panel shown the scene is drawn beside it, not under it: the camera's aspect
    is the free area's, a click on the ball there picks it, a click beside the panel does not."""
    import numpy as np

    from game.systems.render.camera import look_at
    from game.world import view
    from game.world.selection import BACKGROUND, BALL

    w = app.world
    w.camera.cfg = replace(
        w.camera.cfg, follow=False
    )  # a still camera: the ball's projection holds between frames
    # A scale at which whole pixels round the strip's sides apart (488 x 600 -> 268 x 330):
    # the projection must keep the strip's aspect, not the rounded one's.
    w.render = replace(w.render, auto_scale=ScaleMode.OFF, render_scale=0.55)
    vx, vy, vw, vh = app.view_rect()
    panel_left = app.panel.rects["window"][0]
    assert vx + vw <= panel_left and vw < SIZE[0] and vh == SIZE[1]
    seen = []
    real_view = app.render.scene.view

    def capture(camera, viewport, aspect=None):  # the camera's matrices, as the renderer makes them
        seen.append(real_view(camera, viewport, aspect))
        return seen[-1]

    app.render.scene.view = capture
    try:
        app.frame()
    finally:
        del app.render.scene.view
    cam = w.camera
    proj = seen[-1].view_proj @ np.linalg.inv(look_at(cam.position, cam.target, cam.up))
    assert proj[1, 1] / proj[0, 0] == pytest.approx(vw / vh, rel=1e-6)  # the view's aspect

    def click_at(x: float, y: float) -> None:
        dispatch(app.window, "on_mouse_motion", x, y, 0, 0)
        app.frame()
        dispatch(app.window, "on_mouse_press", x, y, 1, 0)
        dispatch(app.window, "on_mouse_release", x, y, 1, 0)

    w.clock.paused = True
    app.frame()
    w.ui.selected = BACKGROUND
    b = w.ball.transform.at(w.clock.alpha)
    x, y = view.project(cam, (b.x, b.y, 0.0), vw, vh)
    click_at(vx + x, vy + y)
    assert w.ui.selected == BALL
    w.ui.selected = BACKGROUND
    assert SIZE[1] - 3 > app.panel.rects["window"][3]  # below the panel's window: ImGui ignores it
    click_at(panel_left + 20, 3)  # under the panel, outside the 3D view
    assert w.ui.selected == BACKGROUND
