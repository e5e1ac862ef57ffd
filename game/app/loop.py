"""The app: one frame = input already applied, physics, render, HUD, panel, requests served.

Physics advances by wall time from its own fixed-step accumulator (decoupled from the frame
rate) and the renderer interpolates by `world.clock.alpha`. The same `frame` runs under
`pyglet.app.run` (interactive) and in a plain loop of N frames (headless smoke runs).
Closing is always deferred with `pyglet.clock.schedule_once`, and nothing draws once the
window is closing, so a close from any handler is safe. The scene's file, unsaved edits and
the quit guard are `game.app.document.Document`'s; a window destroyed under the app ends it
at once (exit status 0, nothing saved).
"""

from __future__ import annotations

import itertools
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING

import moderngl
import numpy as np

from game.app.document import Document, editing
from game.app.recording import Recorder
from game.app.window import GlWindow, on_window_lost, window_exists
from game.config.keys import Bindings
from game.config.writer import replacing
from game.errors import UserError
from game.systems.hud.layout import Rect, scene_rect, to_pixels
from game.systems.hud.overlay import Hud
from game.systems.hud.prompt import PromptView
from game.systems.hud.text import FrameTimes
from game.systems.input.system import InputSystem
from game.systems.physics import PhysicsSystem
from game.systems.render import RenderSystem, read_pixels, to_image
from game.systems.render.profile import CAPACITY, FrameProfile, Timing
from game.world import rig
from game.world.components import Prompt
from game.world.world import World

if TYPE_CHECKING:
    from game.systems.hud.panel import Panel

#: A frame longer than this (a stall, a debugger) is taken as this long.
MAX_FRAME_DT = 0.25
#: The colour of the window's strip under the editing panel (its own background's).
PANEL_STRIP = (0.06, 0.06, 0.07)


@dataclass
class AppOptions:
    save_path: Path = Path("saved_scene.toml")
    screenshot_dir: Path = Path(".")
    #: Fixed frame time for physics (headless runs); None = measured wall time.
    fixed_dt: float | None = None
    panel: bool = True
    messages: list[str] = field(default_factory=list)
    #: Record the session to this file (`swingball replay` plays it back).
    record: Path | None = None
    #: Reload the scene file whenever it changes on disk.
    watch: bool = False
    #: Keep the frame profile on from the start (`play --profile`); else it runs while
    #: the panel shows it.
    profile: bool = False
    #: Frames the profile keeps (its ring buffer's rows).
    profile_frames: int = CAPACITY
    #: How the profile times GPU passes (None: the context's best, see profile.Timing).
    profile_timing: Timing | None = None
    #: Write the profile here (CSV) when the app ends, if `write_profile` has not.
    profile_out: Path | None = None
    #: The clock (seconds) a frame's wall time is read from: what the automatic render scale
    #: and the HUD's fps see. Tests pass a simulated one so every machine sees the same frames.
    frame_clock: Callable[[], float] = time.perf_counter


class App:
    """Wires window events to input/panel and runs the systems each frame."""

    def __init__(
        self,
        gl_window: GlWindow,
        world: World,
        bindings: Bindings,
        options: AppOptions | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.options = options or AppOptions()
        self.gl = gl_window
        self.window = gl_window.window
        self.ctx: moderngl.Context = gl_window.ctx
        self.clock = clock
        self.render = RenderSystem(self.ctx)
        #: Where each frame's time goes (passes, physics, HUD, panel): the renderer's too.
        self.profile = FrameProfile(
            self.ctx,
            timing=self.options.profile_timing,
            capacity=self.options.profile_frames,
            enabled=self.options.profile,
        )
        self.render.profile = self.profile
        self._profile_said = False
        self._profile_written = False
        self.bindings = bindings
        #: Numbers the session's screenshots 1, 2, ...
        self._shots = itertools.count(1)
        #: Every edit (keys, mouse, panel, drops) goes through this one editor.
        self.history, self.editor = editing(self.options.save_path, self._next_screenshot)
        #: Records this session (the scene's bytes read now: exactly what the world was
        #: built from); None when not recording.
        self.recorder: Recorder | None = None
        if self.options.record is not None:
            data = world.source.read_bytes() if world.source is not None else b""
            source = world.source or Path("")
            self.recorder = Recorder(self.options.record, source, data, clock=clock)
            self.editor.listeners.append(self.recorder.on_outcome)
        self.set_world(world)  # its physics, input and history
        self.panel: Panel | None = None
        if self.options.panel:
            try:
                from game.systems.hud.panel import Panel
            except ImportError as exc:  # imgui-bundle has no wheel for this platform
                self.options.messages.append(f"no editing panel: {exc}")
            else:
                self.panel = Panel(self.ctx, self.editor, self.say)
        self.hud = Hud(bindings, panel=self.panel is not None)
        self.times = FrameTimes()
        self.closing = False
        #: The window was destroyed under the app.
        self.lost = False
        self._problems: set[str] = set()
        self.frames = 0
        self.screenshots: list[Path] = []
        #: Why the last screenshot could not be written (None: none failed).
        self.screenshot_error: str | None = None
        self._last = self.options.frame_clock()
        #: The last frame was drawn (its wall time is a frame the render scale can use).
        self._drew = False
        self.document = Document(self)
        self.saved = self.document.saved
        self.prompt = PromptView()
        #: The window title (the scene file's name, `*` with unsaved edits).
        self.title = ""
        world.ui.watch = world.ui.watch or self.options.watch
        for text in self.options.messages:
            self.say(text)
        self.window.push_handlers(self)
        on_window_lost(self.window, self.window_lost, self._disconnected)

    # -- world ---------------------------------------------------------------------------
    def set_world(self, world: World) -> None:
        """Take `world` (at the start, a reload, tests): physics, input state and the undo
        history start afresh."""
        self.world = world
        self.physics = PhysicsSystem(world)
        self.input = InputSystem(self.bindings, self.editor, clock=self.clock)
        self.history.clear(world)

    def say(self, text: str) -> None:
        """Show `text` in the HUD for a few seconds (the running world's messages)."""
        self.input.say(self.world, text)

    def _next_screenshot(self) -> Path:
        stamp = time.strftime("%Y%m%d-%H%M%S")
        return self.options.screenshot_dir / f"swingball-{stamp}-{next(self._shots)}.png"

    # -- sizes ---------------------------------------------------------------------------
    def window_size(self) -> tuple[int, int]:
        w, h = self.window.get_size()
        return int(w), int(h)

    def framebuffer_size(self) -> tuple[int, int]:
        w, h = self.window.get_framebuffer_size()
        return int(w), int(h)

    def view_rect(self) -> Rect:
        """The 3D view's rectangle in window units: the window, less the panel when shown."""
        return scene_rect(self.window_size(), self.panel is not None and self.world.ui.show_panel)

    # -- pyglet events -------------------------------------------------------------------
    def on_key_press(self, symbol: int, modifiers: int) -> bool:
        """A key ImGui is typing into goes to ImGui only; else a bound key fires its action
        (and ImGui never sees it, so it cannot also act on it); other keys go to ImGui."""
        from pyglet.window import key

        panel = self._shown_panel()
        fire = partial(self.input.fire, self.world)
        if self.document.on_key(key.symbol_string(symbol), fire, typing=self.panel is None):
            return True  # an open question takes every key
        if panel is not None and panel.wants_keyboard:
            panel.feed_key(symbol, modifiers, True)
            return True
        if self.input.action_for(symbol, modifiers) == "back" and panel and panel.close_popups():
            return True  # Esc closes a popup before anything else
        if not self.input.on_key_press(self.world, symbol, modifiers) and panel is not None:
            panel.feed_key(symbol, modifiers, True)
        return True  # keep pyglet's default (Escape closes) out: quit is a binding

    def on_key_release(self, symbol: int, modifiers: int) -> None:
        if self.panel is not None:
            self.panel.release_key(symbol, modifiers)
        self.input.on_key_release(self.world, symbol, modifiers)

    def on_text(self, text: str) -> None:
        if self.document.on_text(text, typing=self.panel is None):
            return
        panel = self._shown_panel()
        if panel is not None and panel.wants_keyboard:
            panel.feed_text(text)

    def _shown_panel(self) -> Panel | None:
        """The panel while it is shown, or shows a question (it gets input first), else None."""
        ui = self.world.ui
        return self.panel if ui.show_panel or ui.prompt is Prompt.UNSAVED else None

    def on_mouse_motion(self, x: float, y: float, dx: float, dy: float) -> None:
        panel = self._shown_panel()
        if panel is not None:
            panel.feed_motion(x, y)

    def on_mouse_press(self, x: float, y: float, button: int, modifiers: int) -> None:
        panel = self._shown_panel()
        if panel is not None and panel.feed_button(x, y, button, True, modifiers):
            return
        self.input.set_modifiers(modifiers)
        self.input.on_mouse_press(self.world, x, y, button, modifiers, self.view_rect())

    def on_mouse_release(self, x: float, y: float, button: int, modifiers: int) -> None:
        panel = self._shown_panel()
        if panel is not None:
            panel.feed_button(x, y, button, False, modifiers)
        self.input.on_mouse_release(self.world, x, y, self.view_rect())

    def on_mouse_drag(
        self, x: float, y: float, dx: float, dy: float, buttons: int, modifiers: int
    ) -> None:
        self.on_mouse_motion(x, y, dx, dy)  # the panel sees a drag as a motion
        self.input.on_mouse_drag(self.world, x, y, dx, dy, self.view_rect())

    def on_mouse_scroll(self, x: float, y: float, scroll_x: float, scroll_y: float) -> None:
        panel = self._shown_panel()
        if panel is not None and panel.feed_scroll(x, y, scroll_x, scroll_y):
            return
        self.input.on_mouse_scroll(self.world, scroll_y)

    def on_deactivate(self) -> None:
        # Key releases are not delivered to an unfocused window; a drag in the scene stops.
        self.input.release_all(self.world)

    def on_file_drop(self, x: float, y: float, paths: list[str]) -> None:
        self.input.on_file_drop(self.world, paths)

    def on_draw(self) -> None:
        try:
            self.frame()  # nothing once closing
        except Exception:
            if window_exists(self.window):
                raise
            self.window_lost()  # destroyed before its DestroyNotify arrived

    def on_close(self) -> bool:
        """The window's close button: quit, asking first if there are unsaved edits."""
        self.document.ask_to_quit()
        return True

    # -- the frame -----------------------------------------------------------------------
    def frame(self, dt: float | None = None) -> None:
        """Advance physics by one frame's time and draw everything."""
        if self.closing or self.window.context is None:
            return
        self.window.switch_to()
        now = self.options.frame_clock()
        wall = now - self._last
        self._last = now
        if dt is None:
            dt = self.options.fixed_dt if self.options.fixed_dt is not None else wall
        dt = min(max(dt, 0.0), MAX_FRAME_DT)
        world = self.world
        profile = self.profile
        # The whole last frame, swap included, sets the render scale; not while a profile
        # that stalls on every pass (glFinish) is on: those frames are not the app's.
        stalled = profile.enabled and profile.timing is Timing.FINISH
        if self._drew and not stalled:
            self.render.observe_frame_time(wall * 1000.0, world.render)
        self._drew = False
        profile.begin_frame()
        t0 = time.perf_counter()
        with profile.cpu("physics"):
            report = self.physics.update(world, dt)
        with profile.cpu("world update"):
            if self.recorder is not None:
                self.recorder.ran(report.steps)
            self.input.update(world)
            fw, fh = self.framebuffer_size()
            ww, wh = self.window_size()
            view = self.view_rect()
            # A minimised window may be 0 wide as well as 0 high: the aspect stays finite.
            rig.update(world, dt, max(view[2], 1.0) / max(view[3], 1.0))
        t1 = time.perf_counter()
        ctx = self.ctx
        if fw <= 0 or fh <= 0 or ww <= 0 or wh <= 0:  # minimised
            self.times.add(wall, (t0, t1, t1, t1, t1, t1), drawn=False)
            self._serve_requests(drawn=False)
            return
        screen = ctx.detect_framebuffer(0) if ctx.screen is None else ctx.screen
        pixels = to_pixels(view, (ww, wh), (fw, fh))
        if pixels != (0, 0, fw, fh):  # the panel's strip: cleared, the 3D view beside it
            screen.clear(*PANEL_STRIP, 1.0, viewport=(0, 0, fw, fh))
        stats = self.render.update(world, screen, pixels)
        # The 3D view's last pass goes to the GL now: a CPU rasterizer draws it while this
        # thread lays out the HUD and builds the panel, instead of after them.
        self.gl.flush()
        t2 = time.perf_counter()
        self.times.scale = stats.scale
        self.times.auto_scale = self.render.auto_scaling(world.render)
        screen.use()
        ctx.viewport = (0, 0, fw, fh)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        with profile.cpu("hud update"):
            self.hud.update(world, self.times, self.clock(), view)
            # The HUD prompt shows the question when there is no panel to show it.
            self.prompt.update(self.document.prompt_lines() if self.panel is None else [], (ww, wh))
        with profile.section("hud"):
            self.hud.draw(world)
            self.prompt.draw()
        t3 = t35 = time.perf_counter()
        shows_profile = False
        if self.panel is not None:
            if world.ui.prompt is Prompt.OPEN:
                world.ui.show_panel = True  # the panel's path field takes the typing
            if self._shown_panel() is not None:
                self.panel.file.scene_path = self.document.path
                self.panel.file.question = self.document.prompt_lines()
                self.panel.plots.profile = profile
                with profile.cpu("panel build"):
                    self.panel.frame(world, max(wall, 1e-3), (ww, wh), (fw, fh))
                shows_profile = self.panel.plots.profile_shown
                t35 = time.perf_counter()
                with profile.section("panel"):
                    self.panel.draw((fw, fh))
            else:
                self.panel.hide()
        ctx.enable(moderngl.BLEND)  # pyglet leaves blending off behind moderngl's back
        self.gl.flush()
        t4 = time.perf_counter()
        self.times.add(wall, (t0, t1, t2, t3, t35, t4))
        self._drew = True
        self.frames += 1
        self._profile_wanted(shows_profile)
        self._report_new_problems()
        self._serve_requests(drawn=True)

    def start(self) -> None:
        """Draw the first frame; UserError (one line, exit 2) if a scene file is unusable.

        The renderer reports mesh and texture files it could not use instead of stopping
        the frame; at start that means the scene names a bad file, which the user must fix.
        """
        self.frame()
        problems = self.render.problems()
        if problems:
            self.release()
            self.window.close()
            raise UserError("; ".join(problems))
        self._problems = set(problems) | set(self.render.notices())

    def _profile_wanted(self, shown: bool) -> None:
        """Profile the next frames while asked (`--profile`) or while the panel shows the
        profile; say once how passes are timed when it is not by GPU timer queries."""
        on = self.options.profile or shown
        if on and not self._profile_said and self.profile.note:
            self._profile_said = True
            self.say(f"profile: {self.profile.note}")
        self.profile.enabled = on

    def _report_new_problems(self) -> None:
        problems = set(self.render.problems()) | set(self.render.notices())
        for text in sorted(problems - self._problems):
            self.say(text)
        self._problems = problems

    # -- requests ------------------------------------------------------------------------
    def _serve_requests(self, drawn: bool) -> None:
        req = self.world.requests
        if req.screenshot is not None and drawn:
            path, req.screenshot = req.screenshot, None
            try:
                self.screenshot(path)
                self.say(f"screenshot {path}")
            except (OSError, UserError) as exc:
                self.screenshot_error = str(exc)
                self.say(f"screenshot failed: {exc}")
        self.document.serve()
        self.document.update(self.clock())
        if self.document.title != self.title:
            self.title = self.document.title
            self.window.set_caption(self.title)

    def read_screen(self) -> np.ndarray:
        """The current back buffer as an (H, W, 3) uint8 array, row 0 at the top."""
        pixels = read_pixels(self.ctx.screen, (0, 0, *self.framebuffer_size()))
        _ = self.ctx.error  # reading the default framebuffer queues an error pyglet would raise
        return pixels

    def screenshot(self, path: Path) -> None:
        path = Path(path).expanduser()
        path.parent.mkdir(parents=True, exist_ok=True)
        with replacing(path, "screenshot") as tmp:  # an old file of that name stays whole
            to_image(self.read_screen()).save(tmp, compress_level=1)
        self.screenshots.append(path)

    # -- closing -------------------------------------------------------------------------
    def close(self) -> None:
        """Close after the current event; safe from any handler."""
        if self.closing:
            return
        self.closing = True
        import pyglet

        pyglet.clock.schedule_once(self._close_now, 0)

    def _close_now(self, _dt: float = 0.0) -> None:
        self.release()
        self.gl.close()
        _stop_event_loop()

    def window_lost(self) -> None:
        """The window was destroyed under the app: stop now, save nothing, exit status 0."""
        if self.lost:
            return
        self._disconnected()
        self.closing = True
        _stop_event_loop()

    def interrupted(self) -> None:
        """Ctrl-C stopped the session: finish what was asked for (the recording, the profile)
        and say whether edits went unsaved; nothing else is saved. The caller exits 130."""
        if self.lost:  # the window went first, and said so (`_disconnected`)
            return
        if self.history.dirty:
            print("swingball: unsaved edits were not saved", file=sys.stderr)
        try:
            self.release()
        except Exception as exc:  # noqa: BLE001 - GL interrupted mid-call: the exit stays clean
            self._finish_recording()
            print(f"swingball: could not release the renderer ({exc})", file=sys.stderr)

    def _disconnected(self) -> None:
        """Last words when the window or the display connection is gone (no GL, no X)."""
        self.lost = True
        self._released = True  # the GL context went with the window: nothing to release
        self._finish_recording()
        unsaved = "; unsaved edits were not saved" if self.history.dirty else ""
        print(f"swingball: the window was closed by the system{unsaved}", file=sys.stderr)

    def _finish_recording(self) -> None:
        recorder = self.recorder
        if recorder is None or recorder.finished:
            return
        try:
            path = recorder.finish(self.world)
        except UserError as exc:
            print(f"swingball: {exc}", file=sys.stderr)
        else:
            print(f"swingball: recorded the session to {path}", flush=True)

    def write_profile(self) -> str:
        """Write the profile's rows to `options.profile_out` (CSV); returns a line of its
        medians. UserError (one line) when the file cannot be written."""
        path = self.options.profile_out
        if path is None:
            raise UserError("no profile file was asked for")
        profile = self.profile
        self.window.switch_to()
        profile.finish()
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            profile.write_csv(path)
        except OSError as exc:
            raise UserError(f"--profile {path}: cannot write it: {exc.strerror or exc}") from None
        self._profile_written = True
        med = profile.ring.medians()
        parts = ", ".join(f"{n} {med[n]:.2f}" for n in profile.ring.names if med[n] == med[n])
        note = f" ({profile.note})" if profile.note else ""
        return f"swingball: profile ({profile.timing.value}{note}) median ms: {parts}; wrote {path}"

    def release(self) -> None:
        self._finish_recording()
        if getattr(self, "_released", False):
            return
        self._released = True
        self.window.switch_to()
        if self.options.profile_out is not None and not self._profile_written:
            try:
                print(self.write_profile(), flush=True)
            except UserError as exc:
                print(f"swingball: {exc}", file=sys.stderr)
        if self.panel is not None:
            self.panel.release()
        self.prompt.release()
        self.hud.release()
        self.render.release()


def _stop_event_loop() -> None:
    import pyglet

    if pyglet.app.event_loop.is_running:
        pyglet.app.exit()
