"""Run by test_xvfb.py under a real X server: resize, minimise, drop, close from a handler.

Writes what it saw to OUT/result.json; every check runs inside `pyglet.app.run`, as events
do in real use.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pyglet

from game import DEFAULT_SCENE
from game.app.loop import App, AppOptions
from game.app.window import open_window
from game.config.keys import load_key_bindings
from game.config.loader import load_scene
from game.world.build import build_world
from game.world.selection import BALL

dispatch = pyglet.event.EventDispatcher.dispatch_event


def main(out: Path, texture: str) -> None:
    gl = open_window((320, 240), headless=False, vsync=False)
    app = App(
        gl,
        build_world(load_scene(DEFAULT_SCENE)),
        load_key_bindings(),
        AppOptions(save_path=out / "saved.toml", screenshot_dir=out),
    )
    app.world.ui.show_panel = True
    win = app.window
    result: dict[str, object] = {"errors": []}
    steps = []

    def check_gl(tag: str) -> None:
        err = app.ctx.error
        if err != "GL_NO_ERROR":
            result["errors"].append(f"{tag}: {err}")

    def resize(_dt):
        win.set_size(400, 300)

    def after_resize(_dt):
        check_gl("after resize")
        result["resized_fb"] = list(win.get_framebuffer_size())
        result["resized_shot"] = list(app.read_screen().shape)

    def minimise(_dt):
        result["frames_before_min"] = app.frames
        win.minimize()
        dispatch(win, "on_resize", 400, 0)  # what a minimise delivers on some systems
        app.frame()
        check_gl("zero height")

    def restore(_dt):
        win.set_visible(True)
        win.set_size(360, 200)

    def after_restore(_dt):
        check_gl("after restore")
        result["restored_fb"] = list(win.get_framebuffer_size())
        result["frames_after_restore"] = app.frames

    def drop(_dt):
        app.world.ui.selected = BALL
        dispatch(win, "on_file_drop", 5, 5, [texture])
        result["dropped"] = str(app.world.ball.material.texture)

    def close_from_key_handler(_dt):
        # Escape first closes the panel, then asks to quit; the drop left an unsaved edit,
        # so quitting asks (save / discard / cancel) and D discards. Each handler only asks:
        # the close happens after it.
        dispatch(win, "on_key_press", pyglet.window.key.ESCAPE, 0)
        result["panel_closed_first"] = not app.world.ui.show_panel
        dispatch(win, "on_key_press", pyglet.window.key.ESCAPE, 0)
        result["quit_requested"] = app.world.requests.quit
        app.frame()  # serves the request: unsaved edits, so it asks
        result["asked"] = app.world.ui.prompt is not None and not app.closing
        dispatch(win, "on_key_press", pyglet.window.key.D, 0)
        app.frame()  # serves the answer: the close is scheduled, not done inside the frame
        result["closing_after_key"] = app.closing and win.context is not None
        app.frame()  # drawing while closing must be a no-op, not an error

    steps = [
        (0.3, resize),
        (0.6, after_resize),
        (0.8, minimise),
        (1.1, restore),
        (1.4, after_restore),
        (1.5, drop),
        (1.7, close_from_key_handler),
    ]
    for delay, fn in steps:
        pyglet.clock.schedule_once(fn, delay)
    pyglet.clock.schedule_once(lambda dt: pyglet.app.exit(), 10.0)  # safety net
    pyglet.app.run(1 / 120)
    result["closed"] = app.closing and win.context is None
    result["frames"] = app.frames
    (out / "result.json").write_text(json.dumps(result), encoding="utf-8")


if __name__ == "__main__":
    main(Path(sys.argv[1]), sys.argv[2])
