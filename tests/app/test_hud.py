"""The HUD's blocks in a headless window: none covers another, the light list stays a short
column, the key hint is always there, and text keeps WCAG AA contrast (4.5:1) on its
backdrop over any background: measured on the pixels drawn."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pyglet
import pytest
import wcag as contrast
from app_expect import headless_app

from game import DEFAULT_SCENE
from game.app.loop import App
from game.config.loader import load_scene
from game.systems.hud import layout
from game.systems.hud.overlay import (
    BACKDROP,
    BACKDROP_ALPHA,
    HELP_KEY,
    LIGHT_ROWS,
    MESSAGE,
    TEXT,
)
from game.world.build import build_world
from game.world.components import HudMode
from game.world.edits import Editor

pytestmark = pytest.mark.gl
SIZE = (1280, 720)
dispatch = pyglet.event.EventDispatcher.dispatch_event
LONG_MESSAGE = "saved scene to /a/long/folder/" + "deeper/" * 30 + "scene.toml"


@pytest.fixture(scope="module")
def shared(tmp_path_factory):
    with headless_app(SIZE, tmp_path_factory.mktemp("hud")) as app:
        yield app


@pytest.fixture
def app(shared: App) -> App:
    shared.set_world(build_world(load_scene(DEFAULT_SCENE)))
    shared.world.clock.paused = True  # the same picture frame after frame
    shared.frame()
    return shared


def _busy(app: App, lights: int = 16, messages: int = 5) -> None:
    """Everything the HUD can show at once: all lights, gizmos, five messages (one long)."""
    w = app.world
    editor = Editor()
    while len(w.lights) < lights:
        editor.perform(w, "light_add")
    w.render = replace(w.render, gizmos=True)
    for i in range(messages):
        app.input.say(w, LONG_MESSAGE if i == 0 else f"message {i}")
    for message in w.ui.messages:  # shown for the whole test, however slow the machine
        message.until = math.inf


def _overlapping(rects: dict[str, layout.Rect]) -> list[tuple[str, str]]:
    """Every pair of named rectangles that overlap (empty: a clean layout)."""
    names = sorted(rects)
    return [
        (a, b)
        for i, a in enumerate(names)
        for b in names[i + 1 :]
        if layout.overlap(rects[a], rects[b])
    ]


def _check_layout(app: App) -> dict[str, layout.Rect]:
    rects = app.hud.layout.rects
    assert _overlapping(rects) == []
    view = app.view_rect()
    for name, rect in rects.items():
        assert layout.inside(rect, view), name
    return rects


def _label_inside(label: pyglet.text.Label, rect: layout.Rect) -> None:
    """The label's laid-out text lies inside its backdrop rectangle."""
    x0, top = label.x, label.y
    assert rect[0] <= x0 and x0 + label.content_width <= rect[0] + rect[2] + 0.5
    assert top <= rect[1] + rect[3] and top - label.content_height >= rect[1] - 0.5


@pytest.mark.parametrize("mode", list(HudMode))
@pytest.mark.parametrize("panel", [False, True])
def test_no_block_covers_another(app: App, mode: HudMode, panel: bool) -> None:
    _busy(app)
    w = app.world
    w.ui.hud, w.ui.show_panel = mode, panel
    app.frame()
    rects = _check_layout(app)
    assert "hint" in rects and "messages" in rects
    assert ("status" in rects) is (mode is not HudMode.OFF)
    assert ("lights" in rects) is (mode is HudMode.LONG)
    labels = sum(name.startswith("gizmo") for name in rects)
    assert (labels > 0) is (mode is not HudMode.OFF)  # some numbers find room under arrows
    hud = app.hud
    for block in (hud.status, hud.lights, hud.messages, hud.hint, *hud.gizmo_labels):
        if block.rect is not None:
            _label_inside(block.label, block.rect)
    w.ui.show_help = True
    app.frame()
    rects = _check_layout(app)
    assert set(rects) == {"hint", "messages", "help"}  # the help overlay hides the rest
    for keys, text in hud.help.columns:
        _label_inside(keys, rects["help"])
        _label_inside(text, rects["help"])
    shown = [line for _, t in hud.help.columns for line in t.text.splitlines()]
    assert len(shown) == len(hud._help_rows)  # every binding is listed, in order...
    for line, (_, what) in zip(shown, hud._help_rows, strict=True):
        assert line == what or (line.endswith("…") and what.startswith(line[:-1]))  # ...or cut


def test_a_small_window_keeps_the_blocks_apart(tmp_path) -> None:
    with headless_app((320, 240), tmp_path) as app:
        _busy(app)
        for mode in HudMode:
            app.world.ui.hud = mode
            app.frame()
            _check_layout(app)
        app.world.ui.show_help = True
        app.frame()
        _check_layout(app)


def test_the_light_list_is_a_short_column_that_follows_the_selection(app: App) -> None:
    _busy(app, messages=0)
    w = app.world
    w.ui.hud = HudMode.LONG
    for selected in (0, 7, 15):
        w.ui.light_index = selected
        app.frame()
        lines = app.hud.texts["lights"].splitlines()
        assert len(lines) == LIGHT_ROWS + 1 and lines[0].startswith("lights 16/16")
        assert any(line.startswith(f"> {selected:2d}") for line in lines[1:])
    assert app.hud.layout.rects["lights"][3] < 0.2 * SIZE[1]


def test_the_key_hint_is_always_there(app: App) -> None:
    w = app.world
    for mode in HudMode:
        for helping in (False, True):
            w.ui.hud, w.ui.show_help = mode, helping
            app.frame()
            assert app.hud.hint.text == "F1 help · Tab panel" and "hint" in app.hud.layout.rects


# -- contrast, on the pixels ------------------------------------------------------------------
def _frames(app: App, labels: list | None = None) -> tuple[np.ndarray, np.ndarray]:
    """This frame as drawn, and the same frame with the HUD's text (or `labels`) left out."""
    hud = app.hud
    app.frame()  # lays out (and makes) every block this picture has
    if labels is None:
        blocks = [hud.status, hud.lights, hud.messages, hud.hint, *hud.gizmo_labels]
        labels = [b.label for b in blocks]
    app.frame()
    shown = app.read_screen().astype(float)
    try:
        for label in labels:
            label.draw = lambda: None
        app.frame()
        bare = app.read_screen().astype(float)
    finally:
        for label in labels:
            del label.draw  # the class's draw again
    return shown, bare


def _block_contrast(shown: np.ndarray, bare: np.ndarray, rect: layout.Rect) -> float:
    """Contrast of a block's text on its backdrop, from pixels: the text's colour where its
    glyphs cover whole pixels (the pixels changed most by drawing it) against the lightest
    backdrop pixel under the block (the worst case for light text)."""
    h = shown.shape[0]
    x, y, w, hh = (round(v) for v in rect)
    rows = slice(h - (y + hh) + 1, h - y - 1)  # window y up -> image rows, inside the edges
    cols = slice(x + 1, x + w - 1)
    a, b = shown[rows, cols], bare[rows, cols]
    change = np.abs(a - b).sum(axis=2)
    assert change.max() > 100, "no text drawn in the block"
    core = a[change >= 0.9 * change.max()]
    text = np.median(core, axis=0)
    lum = np.array([contrast.luminance(p) for p in b.reshape(-1, 3)[::7]])
    backdrop = b.reshape(-1, 3)[::7][int(np.argmax(lum))]
    return contrast.ratio(text, backdrop)


@pytest.mark.parametrize(
    "background", [(1.0, 1.0, 1.0), (0.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 1.0), (0.5,) * 3]
)
def test_text_contrast_on_any_background(app: App, background) -> None:
    """The scene behind the HUD painted the background colour (the floor and boards too,
    lit to white where they face a light): every block's text stays at 4.5:1 or more."""
    _busy(app, lights=16, messages=3)
    w = app.world
    w.scene = replace(w.scene, background=background)
    for e in w.entities:
        e.material = replace(e.material, color=background)
    w.ui.hud = HudMode.LONG
    shown, bare = _frames(app)
    ratios = {
        name: _block_contrast(shown, bare, rect)
        for name, rect in app.hud.layout.rects.items()
        if name in ("status", "lights", "messages", "hint", "gizmo 15")
    }
    w.ui.show_help = True
    app.frame()
    labels = [label for pair in app.hud.help.columns for label in pair]
    shown, bare = _frames(app, labels)
    for i, label in enumerate(labels[:2]):  # the first column's keys and what they do
        rect = (label.x, label.y - label.content_height, label.content_width, label.content_height)
        ratios[f"help {'keys' if i == 0 else 'text'}"] = _block_contrast(shown, bare, rect)
    print(
        f"background {background}: contrast " + ", ".join(f"{k} {v:.1f}" for k, v in ratios.items())
    )
    assert len(ratios) == 7 and min(ratios.values()) >= contrast.AA


def test_the_backdrop_is_dark_enough_for_white_and_black() -> None:
    """The design bound behind the pixel test: each text colour over the backdrop blended
    onto the worst background."""
    for color in (TEXT, MESSAGE, HELP_KEY):
        assert contrast.worst_ratio(color[:3], BACKDROP, BACKDROP_ALPHA) >= contrast.AA


def test_gizmo_arrows_pass_under_the_text(app: App, monkeypatch) -> None:
    """With F7's arrows across the top, recolouring the arrows changes the status block's
    backdrop (they run under it) but none of its glyph pixels: they go under the backdrop,
    never over the text."""
    from game.systems.hud import overlay

    _busy(app, messages=0)
    w = app.world
    w.ui.hud = HudMode.LONG
    app.frame()
    monkeypatch.setattr(overlay, "TIMING_PERIOD", 1e9)  # the fps figures stop changing
    pictures = []
    for color in ((1.0, 0.1, 0.1), (0.1, 1.0, 0.1)):
        w.lights[:] = [replace(light, color=color) for light in w.lights]
        app.frame()
        pictures.append(app.read_screen().astype(int))
    x, y, rw, rh = (round(v) for v in app.hud.layout.rects["status"])
    rows, cols = slice(SIZE[1] - (y + rh) + 1, SIZE[1] - y - 1), slice(x + 1, x + rw - 1)
    a, b = pictures[0][rows, cols], pictures[1][rows, cols]
    assert (np.abs(a - b).sum(axis=2) > 30).mean() > 0.01  # the arrows do reach under it
    glyphs = (a == TEXT[:3]).all(axis=2)  # pixels the text covers whole
    assert glyphs.sum() > 500
    assert (b[glyphs] == TEXT[:3]).all()
