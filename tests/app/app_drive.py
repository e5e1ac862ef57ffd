"""Drive the app as a user would, through its own pyglet event handlers: chords, drags,
clicks on panel widgets, typed text, file drops; and an app factory with a test clock.

Events go through `pyglet.event.EventDispatcher.dispatch_event(window, ...)`, which
delivers at once (the window's own `dispatch_event` queues until the loop runs).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import pyglet

from game import DEFAULT_KEYS
from game.app.loop import App, AppOptions
from game.app.window import open_window
from game.config.keys import load_key_bindings
from game.config.loader import load_scene
from game.systems.input.keymap import MOD_BITS, symbol_of
from game.world.build import build_world

dispatch = pyglet.event.EventDispatcher.dispatch_event
BUTTON = {"LEFT": 1, "MIDDLE": 2, "RIGHT": 4}


@dataclass
class Clock:
    """The app's clock (HUD messages, key repeat, file watching), moved by the test."""

    now: float = 100.0

    def __call__(self) -> float:
        return self.now


@dataclass
class SteadyFrames:
    """A frame clock that moves `step` seconds each time it is read: every frame takes that
    long, so the automatic render scale takes the same steps on every machine. 1/30 s is a
    CPU rasterizer's frame: auto settles at its lowest scale, as it does on llvmpipe."""

    step: float = 1 / 30
    now: float = 0.0

    def __call__(self) -> float:
        self.now += self.step
        return self.now


@contextmanager
def app_on(
    scene: Path, folder: Path, size: tuple[int, int] = (800, 600), **options: object
) -> Iterator[App]:
    """The app on `scene` in a headless window, saving into `folder`, on a test clock
    (`app.clock.now`), fixed 1/60 s physics steps and steady 1/30 s frames."""
    gl = open_window(size, headless=True)
    opts = AppOptions(
        save_path=folder / "saved.toml",
        screenshot_dir=folder,
        fixed_dt=1 / 60,
        frame_clock=SteadyFrames(),
    )
    for key, value in options.items():
        setattr(opts, key, value)
    app = App(gl, build_world(load_scene(scene)), load_key_bindings(DEFAULT_KEYS), opts, Clock())
    app.start()
    try:
        yield app
    finally:
        pyglet.clock.unschedule(app._close_now)  # a close the test asked for: no loop runs it
        app.release()
        gl.close()


def mask(mods) -> int:
    out = 0
    for m in mods:
        out |= MOD_BITS[m]
    return out


def chord(text: str) -> tuple[int, int]:
    """(symbol, modifier bits) of a chord written as in keys.toml: "CTRL+SHIFT+Z"."""
    *mods, key = text.split("+")
    return symbol_of(key), mask(mods)


def press(app: App, text: str) -> None:
    """Press and release a chord (modifier keys held around it, as a keyboard sends them)."""
    symbol, mods = chord(text)
    held = [symbol_of(f"L{m}") for m in text.split("+")[:-1]]
    for m in held:
        dispatch(app.window, "on_key_press", m, mods)
    dispatch(app.window, "on_key_press", symbol, mods)
    dispatch(app.window, "on_key_release", symbol, mods)
    for m in held:
        dispatch(app.window, "on_key_release", m, 0)


def fire(app: App, action: str, times: int = 1) -> None:
    """Press the first chord bound to `action`."""
    bound = app.bindings.keys[action][0]
    for _ in range(times):
        press(app, str(bound))


def type_text(app: App, text: str) -> None:
    for ch in text:
        dispatch(app.window, "on_text", ch)


def drag(app: App, button: str, mods: int, start, moves) -> None:
    x, y = start
    b = BUTTON[button]
    dispatch(app.window, "on_mouse_press", x, y, b, mods)
    for dx, dy in moves:
        x, y = x + dx, y + dy
        dispatch(app.window, "on_mouse_drag", x, y, dx, dy, b, mods)
    dispatch(app.window, "on_mouse_release", x, y, b, mods)


def frames(app: App, n: int = 1, dt: float | None = None) -> None:
    for _ in range(n):
        app.frame(dt)


def point(app: App, name: str, fx: float = 0.5) -> tuple[float, float]:
    """Window point (pyglet, y up) a fraction fx across the named panel widget."""
    x0, y0, x1, y1 = app.panel.rects[name]
    return x0 + fx * (x1 - x0), app.window_size()[1] - (y0 + y1) / 2


def click(app: App, name: str, fx: float = 0.5) -> None:
    """Click a panel widget by its recorded rectangle, a frame between each event."""
    x, y = point(app, name, fx)
    dispatch(app.window, "on_mouse_motion", x, y, 0, 0)
    app.frame()
    dispatch(app.window, "on_mouse_press", x, y, 1, 0)
    app.frame()
    dispatch(app.window, "on_mouse_release", x, y, 1, 0)
    app.frame()
    app.frame()


def slide(app: App, name: str, fractions: list[float]) -> None:
    """Press on a slider, drag through `fractions` of its width (a frame each), let go."""
    x, y = point(app, name, fractions[0])
    dispatch(app.window, "on_mouse_motion", x, y, 0, 0)
    app.frame()
    dispatch(app.window, "on_mouse_press", x, y, 1, 0)
    app.frame()
    for f in fractions[1:]:
        nx, _ = point(app, name, f)
        dispatch(app.window, "on_mouse_drag", nx, y, nx - x, 0, 1, 0)
        x = nx
        app.frame()
    dispatch(app.window, "on_mouse_release", x, y, 1, 0)
    app.frame()
    app.frame()


def messages(app: App) -> str:
    return "\n".join(m.text for m in app.world.ui.messages)
