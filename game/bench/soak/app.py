"""A scripted headless run of the app, measured: live GL objects, resident memory, frame time
and GL errors. Run briefly by tests/reliability/test_app_soak.py and for 20,000 frames by
game/bench/soak/run_app.py.

Every CYCLE frames the script returns the scene to where it began, so the counts taken at the
end of each cycle must be equal. Within a cycle, through the app's own input path (key and
mouse events dispatched synchronously): a light is added every 50 frames for half the cycle
and removed every 50 frames for the other half (2 -> 5 -> 2 lights); the selected object's
texture steps to the next shipped one (or none) every 10 frames; the camera orbits a degree a
frame, out and back, and zooms; and every 25 frames the window "resizes" through four sizes
(headless windows cannot be resized, so the app's resize handler is called and its size
queries answer the new size) - one of them zero-height (minimised) - while
the render scale alternates, so offscreen targets are remade at each size.
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import pyglet

from game import DEFAULT_KEYS, DEFAULT_SCENE
from game.app.loop import App, AppOptions
from game.app.window import open_window
from game.config.keys import Bindings, load_key_bindings
from game.config.loader import load_scene
from game.systems.input.keymap import MOD_BITS, symbol_of
from game.world.build import build_world

CYCLE = 300
WINDOW = (320, 240)
#: (framebuffer size, render scale) the window steps through every 25 frames.
SIZES = (((320, 240), 1.0), ((200, 150), 0.5), ((320, 0), 1.0), ((240, 180), 0.75))
dispatch = pyglet.event.EventDispatcher.dispatch_event


def gl_objects(app: App) -> int:
    """The app's live GL objects: the renderer's, and the panel's program, vertex array,
    two buffers and textures."""
    count = app.render.gl_object_count()
    if app.panel is not None:
        count += 4 + len(app.panel.renderer.textures)
    return count


def chord_for(action: str, bindings: Bindings) -> tuple[int, int]:
    """(symbol, modifier mask) of an action's first chord: what a test presses to fire it."""
    chord = bindings.keys[action][0]
    mask = 0
    for name in chord.modifiers:
        mask |= MOD_BITS[name]
    return symbol_of(chord.key), mask


def rss_mb() -> float:
    """Resident set size of this process, MiB (from /proc/self/statm)."""
    with open("/proc/self/statm") as fh:
        pages = int(fh.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


@dataclass
class Checkpoint:
    frame: int
    gl_objects: int
    rss_mb: float
    lights: int
    #: The renderer's live GL objects by kind (VertexArray counted apart, see vao_bound).
    by_kind: dict[str, int] = field(default_factory=dict)
    #: Most vertex arrays the renderer's cache can hold now: one per (mesh, program) pair.
    vao_bound: int = 0


def census(app: App) -> tuple[dict[str, int], int]:
    """The renderer's live GL objects by kind, and its vertex-array cache bound.

    Reads the renderer's resource registry (render/resources.py), which every GL object it
    makes goes through. Vertex arrays are made lazily, one per mesh and program the mesh is
    first drawn with, so their number may rise until every pair has met, never beyond."""
    kinds = app.render.res.kinds()
    bound = len(app.render.meshes) * kinds.get("Program", 0)
    return kinds, bound


@dataclass
class SoakResult:
    frames: int = 0
    checkpoints: list[Checkpoint] = field(default_factory=list)
    frame_ms: list[float] = field(default_factory=list)
    #: CPU time of this process (all threads, llvmpipe's included) per frame: unlike wall
    #: time it hardly moves when other processes load the machine.
    cpu_ms: list[float] = field(default_factory=list)
    gl_errors: list[str] = field(default_factory=list)
    max_lights: int = 0
    #: Framebuffer sizes frames were drawn at.
    sizes: set[tuple[int, int]] = field(default_factory=set)
    wall: float = 0.0

    def median_ms(self, start: int, stop: int, cpu: bool = False) -> float:
        """Median wall (or CPU) ms of the drawn frames in [start, stop)."""
        times = self.cpu_ms if cpu else self.frame_ms
        drawn = [
            t for t, w in zip(times[start:stop], self.frame_ms[start:stop], strict=True) if w > 0.0
        ]
        return statistics.median(drawn) if drawn else 0.0


class _Sizer:
    """Resizes the window: really, under an X server (`real`); headless, by calling the
    app's resize handler and answering its size queries with the new size."""

    def __init__(self, app: App, real: bool = False) -> None:
        self.app, self.size, self.real = app, WINDOW, real
        if not real:
            app.framebuffer_size = lambda: self.size  # type: ignore[method-assign]
            app.window_size = lambda: self.size  # type: ignore[method-assign]

    def resize(self, size: tuple[int, int]) -> None:
        self.size = size
        if self.real and size[1] > 0:
            self.app.window.set_size(*size)
            self.app.window.dispatch_events()
        elif self.real:  # a minimise: what pyglet delivers, then the real size again later
            dispatch(self.app.window, "on_resize", size[0], 0)
        else:
            dispatch(self.app.window, "on_resize", *size)


def _press(app: App, action: str) -> None:
    symbol, mods = chord_for(action, app.bindings)
    dispatch(app.window, "on_key_press", symbol, mods)
    dispatch(app.window, "on_key_release", symbol, mods)


def _script(app: App, sizer: _Sizer, frame: int) -> None:
    phase = frame % CYCLE
    half = CYCLE // 2
    if phase % 50 == 0:
        _press(app, "light_add" if phase < half else "light_remove")
    if phase % 10 == 5:
        _press(app, "texture_next")
    if phase % 25 == 0:
        size, scale = SIZES[(phase // 25) % len(SIZES)]
        sizer.resize(size)
        app.world.render = replace(app.world.render, render_scale=scale)
    # Orbit out and back in one long drag per half cycle (never a click: no picking, so the
    # selection stays on the ball), zoom in and out by wheel.
    dx = 4 if phase < half else -4
    x = 10 + 4 * (phase if phase < half else CYCLE - phase)
    if phase % half == 0:
        dispatch(app.window, "on_mouse_press", x, 100, 1, 0)
    dispatch(app.window, "on_mouse_drag", x + dx, 100, dx, 0, 1, 0)
    if phase % half == half - 1:
        dispatch(app.window, "on_mouse_release", x + dx, 100, 1, 0)
    if phase % 100 == 40:
        dispatch(app.window, "on_mouse_scroll", 100, 100, 0, 1 if phase < half else -1)


def run_soak(
    frames: int,
    folder: Path,
    progress: Callable[[Checkpoint], None] | None = None,
    real_window: bool = False,
) -> SoakResult:
    """Run `frames` scripted frames (see the module docstring) in a headless window, or in
    a real one (`real_window`: needs DISPLAY, e.g. an Xvfb) that is really resized."""
    gl = open_window(WINDOW, headless=not real_window, vsync=False)
    app = App(
        gl,
        build_world(load_scene(DEFAULT_SCENE)),
        load_key_bindings(DEFAULT_KEYS),
        AppOptions(
            save_path=folder / "saved.toml", screenshot_dir=folder, fixed_dt=1 / 60, panel=False
        ),
    )
    sizer = _Sizer(app, real=real_window)
    result = SoakResult()
    start = time.perf_counter()
    try:
        for frame in range(frames):
            _script(app, sizer, frame)
            t0, c0 = time.perf_counter(), time.process_time()
            drawn = app.frames
            app.frame()
            app.ctx.finish()
            elapsed = (time.perf_counter() - t0) * 1000.0
            result.frame_ms.append(elapsed if app.frames > drawn else 0.0)
            if app.frames > drawn:
                result.sizes.add(app.framebuffer_size())
            result.cpu_ms.append((time.process_time() - c0) * 1000.0)
            error = app.ctx.error
            if error != "GL_NO_ERROR":
                result.gl_errors.append(f"frame {frame}: {error}")
            result.max_lights = max(result.max_lights, len(app.world.lights))
            if frame % CYCLE == CYCLE - 1:
                kinds, bound = census(app)
                result.checkpoints.append(
                    Checkpoint(
                        frame + 1,
                        gl_objects(app),
                        rss_mb(),
                        len(app.world.lights),
                        kinds,
                        bound,
                    )
                )
                if progress is not None:
                    progress(result.checkpoints[-1])
            result.frames = frame + 1
    finally:
        result.wall = time.perf_counter() - start
        app.release()
        gl.close()
    return result
