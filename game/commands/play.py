"""`swingball play`: the interactive window; `--headless --frames N` for smoke runs.

When pyglet can open no display and `--headless` is not given, it says so (and why) in one
line and renders a short video headless instead.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from game.commands import add_options, parse_size, size_option, value
from game.errors import UserError

if TYPE_CHECKING:  # imported when needed, so that --list-keys loads no GL
    from game.app.loop import App
    from game.config.keys import Bindings

#: The smallest window side accepted (pixels).
MIN_SIDE = 16
HEADLESS_FRAMES = 120
#: Frames `--profile` keeps in a window run without --frames (the last ones are written).
PROFILE_FRAMES = 3600
#: The no-display video: this long unless --frames says how many frames (at `FALLBACK_FPS`).
FALLBACK_SECONDS = 5.0
FALLBACK_FPS = 30
FALLBACK_VIDEO = "swingball.mp4"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_options(
        parser,
        keys=value("PATH", "key bindings laid over config/keys.toml"),
        save=value(
            "PATH",
            "where the save key writes the scene (default: %(default)s in the current folder)",
            default="saved_scene.toml",
        ),
        screenshots=value(
            "DIR", "folder for screenshots taken with the screenshot key", default="."
        ),
        size=size_option("window"),
        no_vsync="do not wait for vsync",
        headless="no display: run the same loop offscreen for --frames frames",
        frames=value("N", f"stop after N frames (headless default {HEADLESS_FRAMES})", type=int),
        screenshot=value("PATH", "save a PNG of the last frame (with HUD and panel)"),
        panel="open the editing panel",
        show_help="open the help overlay",
        no_panel_support="run without Dear ImGui (no editing panel)",
        list_keys="print the key table (Markdown) and exit",
        record=value("RUN.swb", "record the session (edits between steps) for `swingball replay`"),
        watch="reload the scene file whenever it changes on disk",
        profile=value(
            "OUT.csv",
            "profile every frame (ms per pass, physics, HUD, panel) and write one row a "
            "frame to OUT.csv at the end",
        ),
        profile_timing={
            "choices": ["auto", "queries", "finish", "cpu"],
            "default": "auto",
            "help": "how the profile times GPU passes: GL timer queries, glFinish around each "
            "pass, CPU only (default auto: finish on a CPU rasterizer, else queries)",
        },
    )


def run(args: argparse.Namespace) -> int:
    from game.config.keys import load_key_bindings, markdown_table

    bindings = load_key_bindings(args.keys)
    if args.list_keys:
        print(markdown_table(bindings), end="")
        return 0
    if args.frames is not None and args.frames < 1:
        raise UserError(f"--frames {args.frames}: expected a whole number >= 1")
    _check_outputs(args)
    if args.screenshot is not None:
        if not args.headless and args.frames is None:
            raise UserError(
                "--screenshot: in a window it saves the last of --frames N frames; "
                "give --frames N (or --headless)"
            )
        _check_screenshot(Path(args.screenshot).expanduser())
    size = parse_size(args.size, MIN_SIDE)
    if not args.headless:
        from game.app.window import display_problem

        problem = display_problem()
        if problem is not None:
            return _fallback(args, problem, size)
    return _play(args, bindings, size)


def _check_screenshot(path: Path) -> None:
    """UserError now, not a traceback after the frames, if `--screenshot` names no image
    file Pillow can write (its format is the suffix's)."""
    from PIL import Image

    expected = "expected an image file name such as shot.png"
    if path.is_dir():
        raise UserError(f"--screenshot {path}: is a folder, {expected}")
    Image.init()
    if Image.registered_extensions().get(path.suffix.lower()) not in Image.SAVE:
        found = repr(path.suffix) if path.suffix else "no suffix"
        raise UserError(f"--screenshot {path}: {expected}, found {found}")


def _check_outputs(args: argparse.Namespace) -> None:
    """UserError if two of the files a session writes are one file: the one written last
    would replace the other (a profile under the recording's name, then the recording); or
    if the save or the profile names a folder (found only when it is written, at the end)."""
    named: dict[Path, str] = {}
    for option in ("save", "record", "profile", "screenshot"):
        value = getattr(args, option)
        if value is None:
            continue
        path = Path(value).expanduser().resolve()
        try:
            folder = path.is_dir()
        except OSError as exc:  # a name too long for the file system
            raise UserError(f"--{option} {value}: cannot write there ({exc.strerror})") from None
        if option in ("save", "profile") and folder:  # --record and --screenshot: their own
            raise UserError(f"--{option} {value}: is a folder, expected a file name")
        if path in named:
            raise UserError(
                f"--{option} {value}: the same file as --{named[path]}, expected another file"
            )
        named[path] = option


def _play(args: argparse.Namespace, bindings: Bindings, size: tuple[int, int]) -> int:
    from game.app.loop import App, AppOptions
    from game.app.window import open_window
    from game.config.loader import load_scene
    from game.systems.render.profile import Timing
    from game.world.build import build_world

    world = build_world(load_scene(args.config))
    world.ui.show_panel = bool(args.panel)
    world.ui.show_help = bool(args.show_help)
    save_path = Path(args.save).expanduser().resolve()
    options = AppOptions(
        save_path=save_path,
        screenshot_dir=Path(args.screenshots),
        fixed_dt=1.0 / 60.0 if args.headless else None,
        panel=not args.no_panel_support,
        messages=[f"save goes to {save_path}"],  # the HUD's hint names the help key always
        record=Path(args.record) if args.record else None,
        watch=bool(args.watch),
        profile=args.profile is not None,
        profile_out=Path(args.profile).expanduser() if args.profile else None,
        profile_frames=args.frames or (HEADLESS_FRAMES if args.headless else PROFILE_FRAMES),
        profile_timing=None if args.profile_timing == "auto" else Timing(args.profile_timing),
    )
    gl = open_window(size, headless=args.headless, vsync=not args.no_vsync)
    app = App(gl, world, bindings, options)
    try:
        app.start()
        return _headless_loop(app, args) if args.headless else _window_loop(app, args)
    except KeyboardInterrupt:  # Ctrl-C in the terminal: keep the recording and the profile
        app.interrupted()
        raise


def _window_loop(app: App, args: argparse.Namespace) -> int:
    """The window's event loop until the window closes (or `--frames` frames have run)."""
    import pyglet

    if args.frames is not None:
        app.times.history = []
        asked = [False]

        def stop_after(_dt: float) -> None:
            if args.screenshot and not asked[0] and app.frames >= args.frames - 1:
                asked[0] = True  # taken inside the next frame, before its flip
                app.world.requests.screenshot = Path(args.screenshot)
            elif app.frames >= args.frames:
                _report(app, args, "frames in a window")
                app.close()

        pyglet.clock.schedule_interval(stop_after, 1 / 240)
    # With vsync the flip paces frames at the display's rate; the interval only caps a driver
    # that ignores vsync (Xvfb, some VMs) at 240 fps.
    pyglet.app.run(interval=0 if args.no_vsync else 1 / 240)
    return _screenshot_status(app, args)


def _screenshot_status(app: App, args: argparse.Namespace) -> int:
    """0; or 1, after a line saying why, when `--screenshot` was asked for and not written."""
    if not args.screenshot or Path(args.screenshot).expanduser() in app.screenshots:
        return 0
    why = app.screenshot_error or "the window closed before the frame it is taken from"
    print(f"swingball: --screenshot {args.screenshot}: not written ({why})", file=sys.stderr)
    return 1


def _report(app: App, args: argparse.Namespace, what: str) -> None:
    """One line: frames run, size, and the median ms of each part of a frame; then with
    --profile the profile to its CSV and a line of its medians."""
    import numpy as np

    recorded = app.times.history or []
    samples = recorded[1:] or recorded  # the first frame compiles shaders
    med = np.median(samples, axis=0) * 1000.0 if samples else [0.0] * 6
    fw, fh = app.window.get_framebuffer_size()
    rs = app.world.render
    how = "auto" if app.render.auto_scaling(rs) else "fixed"
    print(
        f"swingball: {len(recorded)} {what} at {fw}x{fh}, median ms: frame "
        f"{med[0]:.1f} = physics {med[1]:.2f} + render {med[2]:.1f} + hud {med[3]:.2f} + "
        f"panel {med[4]:.2f} build / {med[5]:.2f} draw; scale {app.render.scale_for(rs):.2f} "
        f"({how})" + (f"; screenshot {app.screenshots[-1]}" if app.screenshots else "")
    )
    if args.profile is not None:
        print(app.write_profile())


def _headless_loop(app: App, args: argparse.Namespace) -> int:
    """N frames of the same loop, then one line of medians (ms) of each part of a frame."""
    frames = args.frames or HEADLESS_FRAMES
    window = app.window
    app.times.history = []
    for i in range(frames):
        window.switch_to()
        window.dispatch_events()
        if app.closing:
            break
        if i == frames - 1 and args.screenshot:
            app.world.requests.screenshot = Path(args.screenshot)
        app.frame()
        window.flip()
    _report(app, args, "headless frames")
    app.release()
    app.gl.close()
    return _screenshot_status(app, args)


def _fallback(args: argparse.Namespace, problem: str, size: tuple[int, int]) -> int:
    """No display: one line saying so, then a short video rendered headless by `render`, at
    the window's --size, --frames frames long if given."""
    import contextlib
    import io

    from game.cli import build_parser
    from game.commands.render import video_size

    out = Path(FALLBACK_VIDEO).resolve()
    frames = args.frames or round(FALLBACK_SECONDS * FALLBACK_FPS)
    length = f"{frames}-frame" if args.frames else f"{FALLBACK_SECONDS:g} s"
    width, height = video_size(out, size)
    wxh = f"{width}x{height}"
    print(
        f"swingball: no display: {problem}; instead of a window, a {length} {wxh} video "
        f"rendered headless to {out}",
        flush=True,
    )
    argv = ["render", "--config", str(args.config), "--video", str(out), "--size", wxh]
    seconds = ["--seconds", repr(frames / FALLBACK_FPS), "--fps", str(FALLBACK_FPS)]
    render = build_parser().parse_args([*argv, *seconds])
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        return int(render._module.run(render) or 0)
