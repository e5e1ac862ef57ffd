"""The panel's Chain and Plots sections, driven by simulated mouse input like the rest of the
panel: add and remove swings, edit the selected swing's layout, read the live plots."""

from __future__ import annotations

import math

import numpy as np
import pyglet
import pytest
from app_expect import headless_app

from game import DEFAULT_SCENE
from game.app.loop import App
from game.config.loader import load_scene
from game.config.schema import PARAMS
from game.systems.hud.panel_plots import MAX_POINTS, PROFILE_STACKED, period_text
from game.world.build import build_world
from game.world.components import Selection

pytestmark = pytest.mark.gl  # every test drives the app in a headless window

SIZE = (900, 1400)  # tall enough that the panel's sections all fit, opened
dispatch = pyglet.event.EventDispatcher.dispatch_event


@pytest.fixture(scope="module")
def shared(tmp_path_factory):
    with headless_app(SIZE, tmp_path_factory.mktemp("panel_hands")) as app:
        yield app


@pytest.fixture
def app(shared: App) -> App:
    shared.set_world(build_world(load_scene(DEFAULT_SCENE)))
    shared.world.ui.show_panel = True
    for _ in range(2):
        shared.frame()
    return shared


def click(app: App, name: str, fx: float = 0.5) -> None:
    x0, y0, x1, y1 = app.panel.rects[name]
    x, y = x0 + fx * (x1 - x0), SIZE[1] - (y0 + y1) / 2
    dispatch(app.window, "on_mouse_motion", x, y, 0, 0)
    app.frame()
    dispatch(app.window, "on_mouse_press", x, y, 1, 0)
    app.frame()
    dispatch(app.window, "on_mouse_release", x, y, 1, 0)
    app.frame()
    app.frame()


#: A widget each section shows only while it is open.
INSIDE = {"chain": "chain:add", "plots": "plots:window"}
#: Frames drawn with the Plots section open before the profile is read.
LAG_FRAMES = 4


def _open(app: App, section: str) -> None:
    """Open a section by clicking its header, unless it is open (ImGui keeps it so)."""
    for _ in range(2):  # the layout as the world is now (the window's size follows a frame late)
        app.frame()
    if INSIDE[section] not in app.panel.rects:
        click(app, f"{section}:header")
    assert INSIDE[section] in app.panel.rects


def test_the_chain_section_adds_removes_and_edits_the_selected_swing(app: App) -> None:
    w = app.world
    w.ui.selected = Selection.swing(2)
    app.frame()
    _open(app, "chain")
    ids = [e.id for e in w.swings]
    click(app, "chain:add")
    assert len(w.swings) == 6 and w.ui.selected == Selection.swing(3)
    assert [e.id for e in w.swings[:3]] == ids[:3] and w.swings[3].id not in ids
    click(app, "chain:remove")
    assert [e.id for e in w.swings] == ids
    # The rod-length slider spans the declared range (logarithmic): its left end is the
    # smallest rod the loader accepts, and the space is rebuilt with it.
    w.ui.selected = Selection.swing(1)
    app.frame()
    click(app, "chain:rod_length", 0.0)
    lo = PARAMS["swing.rod_length"].bounds[0]
    assert w.swings[1].swing.cfg.rod_length == pytest.approx(lo, rel=0.05)
    app.frame()
    assert app.physics.scene.swings[1].params.rod_length == w.swings[1].swing.cfg.rod_length
    # Linear sliders: a click a fraction along sets about that fraction of the range (within
    # 5 % of it: the slider's grab has a width), in the file's degrees.
    click(app, "chain:tilt", 0.75)  # -89..89
    assert w.swings[1].swing.cfg.tilt == pytest.approx(44.5, abs=0.05 * 178)
    click(app, "chain:drive", 0.5)  # 0..90
    assert math.degrees(w.swings[1].swing.drive) == pytest.approx(45.0, abs=0.05 * 90)
    # The board's three sliders: the first third is its length.
    click(app, "chain:board", 0.02)
    length, thickness, depth = w.swings[1].swing.cfg.board
    assert length < 0.01 and (thickness, depth) == (0.06, 0.4)
    assert w.swings[1].mesh.size == w.swings[1].swing.cfg.board


def test_a_fixed_board_shows_only_its_own_keys(app: App) -> None:
    w = app.world
    w.ui.selected = Selection.swing(0)
    app.frame()
    _open(app, "chain")
    assert "chain:tilt" in app.panel.rects and "chain:board" in app.panel.rects
    assert "chain:rod_length" not in app.panel.rects and "chain:drive" not in app.panel.rects


def test_the_plots_section_draws_the_buffers_and_measures_the_period(app: App) -> None:
    w = app.world
    w.ui.selected = Selection.swing(3)
    _open(app, "plots")
    for _ in range(60):  # a second more of simulation, drawn frame by frame
        app.frame()
    lines = app.panel.plots.lines
    pendulums = [i for i, e in enumerate(w.swings) if e.swing.is_pendulum]
    expected = {"ball speed (m/s) / t (s):ball", "energy (J):ball", "energy (J):total"}
    expected |= {f"energy (J):s{i}" for i in pendulums}
    expected |= {f"swing angle (deg):s{i}" for i in pendulums}
    assert set(lines) == expected
    buffer = w.plots
    shown = len(buffer.window_slice(buffer.view.window)[1])
    assert set(lines.values()) == {len(range(0, shown, math.ceil(shown / MAX_POINTS)))}
    assert 0 < min(lines.values()) <= MAX_POINTS
    # Held: the physics leaves the buffers alone while the scene goes on.
    click(app, "plots:hold")
    assert buffer.view.paused
    count, steps = buffer.count, w.clock.steps
    for _ in range(10):
        app.frame()
    assert buffer.count == count and w.clock.steps > steps
    click(app, "plots:hold")
    assert not buffer.view.paused
    # Too short a run to see two upward crossings of a 2 s swing: the text says so; after
    # a few periods it gives the measured and the exact period.
    app.physics.advance(w, 240 * 12)
    text = period_text(w)
    assert text.startswith("swing 3 period ") and ", exact " in text
    measured = float(text.split("period ")[1].split(" s")[0])
    exact = float(text.split("exact ")[1].split(" s")[0])
    assert measured == pytest.approx(exact, rel=0.05)  # driven, and the ball comes by


def test_the_plots_section_shows_the_frame_profile_while_open(app: App) -> None:
    _open(app, "plots")
    profile = app.profile
    assert not profile.enabled  # off until asked for
    click(app, "plots:profile_toggle")
    for _ in range(LAG_FRAMES):
        app.frame()
    assert profile.enabled  # ticked, the profile runs
    plots = app.panel.plots
    assert plots.profile_shown and "plots:profile" in app.panel.rects
    names = profile.ring.names
    assert {"physics", "main pass", "shadow maps", "hud", "panel build", "panel"} <= set(names)
    # The largest sections stacked, the others summed as "rest", and the frame's line.
    assert "main pass" in plots.profile_lines and "frame" in plots.profile_lines
    stacked = set(plots.profile_lines) - {"frame", "rest"}
    assert stacked <= set(names) and len(stacked) == min(PROFILE_STACKED, len(names))
    assert ("rest" in plots.profile_lines) == (len(names) > PROFILE_STACKED)
    assert 0 < min(plots.profile_lines.values()) <= MAX_POINTS
    _, frame_ms, values = profile.ring.rows()
    assert (np.nan_to_num(values) >= 0).all() and (frame_ms > 0).all()
    # Not timed by GPU timer queries (a CPU rasterizer): the HUD said how, once.
    assert app._profile_said == bool(profile.note)
    # Unticked, the profile stops (nothing is timed while no one looks).
    click(app, "plots:profile_toggle")
    app.frame()
    assert not plots.profile_shown and not profile.enabled
