"""A pyglet window that owns a moderngl context (headless or on a display).

pyglet must be told it is headless before any of its window modules load, so `import pyglet`
of the window layer happens inside `open_window`. It asks for an 8/8/8/8
double-buffered config with 24-bit depth (headless defaults to RGB565 single-buffered), and
attach moderngl with `init_context()` + `get_context()`, which survives a second window.
"""

from __future__ import annotations

import ctypes
import gc
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import moderngl

from game import native
from game.errors import UserError


def display_problem() -> str | None:
    """None when pyglet can open its default display, else why not, in a few words.

    pyglet is asked, not the environment: on macOS and Windows there is always a display
    (and no DISPLAY variable); on Linux pyglet opens the X11 display (XWayland too). Call it
    only in a process that has not put pyglet in headless mode.
    """
    import pyglet

    if pyglet.options["headless"]:
        return "pyglet was set to headless mode"
    try:
        import pyglet.display

        pyglet.display.get_display()
    except Exception as exc:  # no X server, no libX11, ...: pyglet raises many kinds
        return native.missing([native.X11]) or _no_display_reason(exc)
    return None


def _no_display_reason(exc: Exception) -> str:
    """pyglet's error, or for the X11 one (which names no display) the display it tried."""
    if sys.platform.startswith("linux") and type(exc).__name__ == "NoSuchDisplayException":
        shown = os.environ.get("DISPLAY")  # only to say which one; pyglet decided
        return f"no X server answers at DISPLAY={shown}" if shown else "DISPLAY is not set"
    return f"pyglet: {exc or type(exc).__name__}"


@dataclass
class GlWindow:
    window: Any  # pyglet.window.Window
    ctx: moderngl.Context

    def flush(self) -> None:
        """Hand the frame's commands to the GL now (glFlush): a CPU rasterizer then draws the
        frame's last passes while the loop goes on to the next frame's CPU work. A headless
        window's flip does not flush them (EGL swaps nothing on a pbuffer); a window's swap
        waits for them anyway."""
        import pyglet.gl

        pyglet.gl.glFlush()

    def close(self) -> None:
        """Close the window and collect pyglet's GL objects at once.

        Collected later, their __del__ would call glDeleteProgram in whatever context is
        current by then (pyglet cannot see EGL contexts made current by moderngl).
        """
        self.window.close()
        gc.collect()


def open_window(
    size: tuple[int, int],
    *,
    headless: bool,
    vsync: bool = True,
    caption: str = "SwingBall",
) -> GlWindow:
    """Open the window and its GL context; UserError (one line) when that cannot be done."""
    import pyglet

    libraries = native.HEADLESS if headless else native.WINDOW
    if headless:
        pyglet.options["headless"] = True
    try:
        import pyglet.window  # noqa: F401 - creates pyglet's shadow window on import

        template: Any = pyglet.gl.Config  # abstract to type checkers; a template at run time
        config = template(
            red_size=8, green_size=8, blue_size=8, alpha_size=8, depth_size=24, double_buffer=True
        )
        extra: dict[str, Any] = {} if headless else {"resizable": True, "file_drops": True}
        window = pyglet.window.Window(*size, caption=caption, vsync=vsync, config=config, **extra)
    except Exception as exc:  # pyglet raises many kinds (no display, no config, ...)
        where = "headless (EGL)" if headless else "on the display"
        raise UserError(
            native.missing(libraries)
            or f"cannot open an OpenGL window {where}: {exc}"
            + ("" if headless else " (try --headless)")
        ) from None
    window.switch_to()
    try:
        moderngl.init_context()
        ctx = moderngl.get_context()
    except Exception as exc:
        window.close()
        raise UserError(
            native.missing(libraries)
            or f"cannot attach moderngl to the window's OpenGL context: {exc}"
        ) from None
    return GlWindow(window, ctx)


def on_window_lost(
    window: Any, destroyed: Callable[[], None], disconnected: Callable[[], None]
) -> None:
    """Call `destroyed` when the system destroys the window under the app, `disconnected`
    when the display connection is closed (a force-close such as xkill); X11 only.

    pyglet ignores X11's DestroyNotify, so a handler is registered for it on the window; a
    closed connection is Xlib's fatal I/O error, whose handler must not return (Xlib would
    exit with status 1): `disconnected` is called, then the process exits with status 0.
    """
    handlers = getattr(window, "_event_handlers", None)
    x_window = getattr(window, "_window", None)
    if handlers is None or not x_window or getattr(window, "_x_display", None) is None:
        return  # not an X11 window (headless, another platform)
    from pyglet.libs.x11 import xlib

    def on_destroy(event: Any) -> None:
        if event.xdestroywindow.window == x_window:
            destroyed()

    handlers[xlib.DestroyNotify] = on_destroy

    def on_io_error(_display: Any) -> int:
        try:
            disconnected()
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(0)

    global _IO_HANDLER
    _IO_HANDLER = xlib.XIOErrorHandler(on_io_error)  # kept alive: Xlib holds a raw pointer
    xlib.XSetIOErrorHandler(_IO_HANDLER)


_IO_HANDLER: Any = None


def window_exists(window: Any) -> bool:
    """Whether the window still exists on its display (X11; elsewhere always True)."""
    x_window = getattr(window, "_window", None)
    display = getattr(window, "_x_display", None)
    if display is None:
        return True
    if not x_window:
        return False
    from pyglet.libs.x11 import xlib

    attributes = xlib.XWindowAttributes()
    return bool(xlib.XGetWindowAttributes(display, x_window, ctypes.byref(attributes)))
