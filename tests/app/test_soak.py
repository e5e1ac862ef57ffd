"""600 scripted frames: lights come and go, materials, textures, camera moves, pause, step,
reset, panel on and off. No GL error on any frame, and the live GL object count is the same
at the end of every 100-frame cycle (each cycle returns the scene to the same shape)."""

from __future__ import annotations

from dataclasses import replace

import pyglet
import pytest

from game import DEFAULT_KEYS, DEFAULT_SCENE
from game.app.loop import App, AppOptions
from game.app.window import open_window
from game.bench.soak.app import chord_for, gl_objects
from game.config.keys import load_key_bindings
from game.config.loader import load_scene
from game.config.schema import ScaleMode
from game.world.build import build_world
from game.world.edits.settings import SHADOW_QUALITY

pytestmark = pytest.mark.gl

dispatch = pyglet.event.EventDispatcher.dispatch_event
SIZE = (320, 240)

#: frame within a 100-frame cycle -> key actions fired on it. Every cycle adds and removes
#: the same lights and walks the texture list back to "none", so it ends where it began.
SCRIPT: dict[int, tuple[str, ...]] = {
    2: ("light_add", "light_add"),
    8: ("light_left", "light_up", "light_brighter", "light_color"),
    14: ("ka_up", "kd_down", "ks_up", "shininess_up", "hue_up"),
    20: ("texture_next",),
    26: ("select_swings", "texture_next", "color_next"),
    32: ("select_floor", "texture_next"),
    38: ("pause",),
    40: ("step", "step"),
    44: ("pause",),
    50: ("shading", "shadow_quality", "gizmos", "physics_debug", "shadow_debug"),
    53: (
        "shading",
        "shading",
        *("shadow_quality",) * (len(SHADOW_QUALITY) - 1),
        "gizmos",
        "physics_debug",
        "shadow_debug",
    ),
    56: ("panel",),
    59: ("panel", "help"),
    62: ("help", "light_remove", "light_remove"),
    70: (
        "select_swings",
        "texture_prev",
        "select_floor",
        "texture_prev",
        "select_ball",
        "texture_prev",
    ),
    76: ("ball_faster", "time_slower"),
    82: ("reset", "ball_slower", "time_normal", "view_reset"),
}


@pytest.mark.slow
def test_600_scripted_frames(tmp_path) -> None:
    bindings = load_key_bindings(DEFAULT_KEYS)
    gl = open_window(SIZE, headless=True)
    world = build_world(load_scene(DEFAULT_SCENE))
    # A fixed reduced scale: the scaled target and the upscale pass are in every frame from
    # the first, where the automatic scale would make them the first time the machine's
    # frame time happens to ask for them (a count that moves with the load, not a leak).
    world.render = replace(world.render, auto_scale=ScaleMode.OFF)
    world.render = replace(world.render, render_scale=0.75)
    app = App(
        gl,
        world,
        bindings,
        AppOptions(save_path=tmp_path / "s.toml", screenshot_dir=tmp_path, fixed_dt=1 / 60),
    )
    win = app.window
    counts = []
    textures = [e.material.texture for e in app.world.entities]
    try:
        for frame in range(600):
            phase = frame % 100
            for action in SCRIPT.get(phase, ()):
                dispatch(win, "on_key_press", *chord_for(action, bindings))
                dispatch(win, "on_key_release", *chord_for(action, bindings))
            if 84 <= phase < 90:  # orbit then pan by mouse
                button = 1 if phase < 87 else 4
                dispatch(win, "on_mouse_press", 100, 100, button, 0)
                dispatch(win, "on_mouse_drag", 110, 104, 10, 4, button, 0)
                dispatch(win, "on_mouse_release", 110, 104, button, 0)
            if phase == 92:
                dispatch(win, "on_mouse_scroll", 100, 100, 0, 2)
            if phase == 95:
                dispatch(win, "on_key_press", *chord_for("view_reset", bindings))
                dispatch(win, "on_key_release", *chord_for("view_reset", bindings))
            app.frame()
            assert app.ctx.error == "GL_NO_ERROR", f"frame {frame}"
            if phase == 99:
                counts.append(gl_objects(app))
        w = app.world
        assert len(w.lights) == 2
        assert [e.material.texture for e in w.entities] == textures  # cycled back
        assert w.clock.steps > 0 and not w.clock.paused
    finally:
        app.release()
        gl.close()
    assert counts[1:] == [counts[1]] * (len(counts) - 1), counts
    assert counts[0] <= counts[1] + 2, counts  # the first cycle may only warm caches
