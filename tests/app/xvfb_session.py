"""Run by test_xvfb.py under a real X server: resize, minimise, drop, close from a handler.

Writes what it saw to OUT/result.json; every check runs inside `pyglet.app.run`, as events
do in real use.
"""

from __future__ import annotations

import json
import sys
import time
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

    def check_gl(tag: str) -> None:
        err = app.ctx.error
        if err != "GL_NO_ERROR":
            result["errors"].append(f"{tag}: {err}")

    def resize(last_try: bool) -> bool | None:
        win.set_size(400, 300)

    def after_resize(last_try: bool) -> bool | None:
        if tuple(win.get_framebuffer_size()) != (400, 300) and not last_try:
            return False
        check_gl("after resize")
        result["resized_fb"] = list(win.get_framebuffer_size())
        result["resized_shot"] = list(app.read_screen().shape)

    def minimise(last_try: bool) -> bool | None:
        result["frames_before_min"] = app.frames
        win.minimize()
        dispatch(win, "on_resize", 400, 0)  # what a minimise delivers on some systems
        app.frame()
        check_gl("zero height")

    def restore(last_try: bool) -> bool | None:
        win.set_visible(True)
        win.set_size(360, 200)

    def after_restore(last_try: bool) -> bool | None:
        if tuple(win.get_framebuffer_size()) != (360, 200) and not last_try:
            return False
        check_gl("after restore")
        result["restored_fb"] = list(win.get_framebuffer_size())
        result["frames_after_restore"] = app.frames

    def drop(last_try: bool) -> bool | None:
        app.world.ui.selected = BALL
        dispatch(win, "on_file_drop", 5, 5, [texture])
        result["dropped"] = str(app.world.ball.material.texture)

    def close_from_key_handler(last_try: bool) -> bool | None:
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

    # Each step runs a gap after the one before has finished, so a loaded machine's slow
    # frames cannot run two in one tick; a step that returns False (the X server has not yet
    # confirmed a new size) is tried again every 50 ms, the last time 10 s after its first.
    steps = [
        (0.3, resize),
        (0.3, after_resize),
        (0.2, minimise),
        (0.3, restore),
        (0.3, after_restore),
        (0.1, drop),
        (0.2, close_from_key_handler),
    ]

    def run_step(_dt: float, index: int, since: float) -> None:
        if steps[index][1](time.monotonic() - since >= 10.0) is False:
            pyglet.clock.schedule_once(run_step, 0.05, index, since)
        elif index + 1 < len(steps):
            pyglet.clock.schedule_once(run_step, steps[index + 1][0], index + 1, time.monotonic())

    pyglet.clock.schedule_once(run_step, steps[0][0], 0, time.monotonic())
    pyglet.clock.schedule_once(lambda dt: pyglet.app.exit(), 60.0)  # safety net
    pyglet.app.run(1 / 120)
    result["closed"] = app.closing and win.context is None
    result["frames"] = app.frames
    (out / "result.json").write_text(json.dumps(result), encoding="utf-8")


if __name__ == "__main__":
    main(Path(sys.argv[1]), sys.argv[2])
