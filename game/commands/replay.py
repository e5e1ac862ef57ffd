"""`swingball replay RUN.swb`: play a recorded session back and check it ends the same.

By default headless and as fast as the physics goes (no GL at all); `--video OUT.mp4`
renders it offscreen at the recorded pace, `--window` shows it in a window at the recorded
pace. Each ends with one line: the final state's hash matches the recording's (exit 0) or
not (exit 1). A recording made by another program version, or whose scene file changed,
is refused with one line (exit 2).
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from game import DEFAULT_SCENE
from game.commands import FPS, MAX_FPS, add_options, number, parse_size, size_option, value
from game.errors import UserError

if TYPE_CHECKING:
    import numpy as np

    from game.app.recording import Replay

#: How long the window stays on the last frame before it closes (seconds).
LINGER = 1.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("recording", metavar="RUN.swb", help="a recording from play --record")
    add_options(
        parser,
        scene=value("PATH", "the scene file, if not at its recorded path (same content)"),
        video=value("OUT.mp4", "render the replay to a video"),
        window="show the replay in a window",
        fps=FPS,
        size=size_option("video or window"),
    )


def run(args: argparse.Namespace) -> int:
    from game.app.recording import Replay, read_recording, scene_for

    rec = read_recording(args.recording)
    scene = args.scene
    if scene is None and args.config != str(DEFAULT_SCENE):
        scene = args.config  # `--config` names the scene too, as on every command
    path, data = scene_for(rec, scene)
    if args.video is not None and args.window:
        raise UserError("--video and --window: choose one")
    number("--fps", args.fps, high=MAX_FPS)
    size = parse_size(args.size)
    replay = Replay(rec, path, data)
    start = time.perf_counter()
    note = ""
    if args.video is not None:
        note = "; video " + str(_video(replay, Path(args.video), size, args.fps))
    elif args.window:
        _window(replay, size)
    replay.advance_to(None)
    matches, recorded, replayed = replay.verdict()
    head = (
        f"replayed {rec.path.name}: {replay.steps} steps, {replay.edits} "
        f"edit{'' if replay.edits == 1 else 's'} in {time.perf_counter() - start:.2f} s "
        f"(scene {path.name}, {replay.world.clock.time:.2f} s simulated)"
    )
    if matches:
        verdict = f"the final state matches the recording (sha256 {replayed[:16]})"
    elif replay.diverged_at is not None:
        verdict = f"the state DIFFERS from the recording at line {replay.diverged_at}"
    else:
        verdict = f"the final state DIFFERS from the recording (recorded {recorded[:16]}, "
        verdict += f"replayed {replayed[:16]})"
    print(f"{head}; {verdict}{note}")
    return 0 if matches else 1


def _video(replay: Replay, out: Path, size: tuple[int, int], fps: float) -> Path:
    """Render a frame every 1/fps s of recorded wall time into `out`."""
    from game.commands.render import Offscreen, write_video
    from game.world import rig

    count = max(1, math.ceil(replay.rec.wall * fps) + 1)

    def frames(screen: Offscreen) -> Iterator[np.ndarray]:
        for k in range(count):
            replay.advance_to(k / fps)
            replay.world.clock.alpha = 1.0
            rig.update(replay.world, 0.0 if k == 0 else 1.0 / fps, size[0] / size[1])
            yield screen.draw(replay.world)

    with Offscreen(size) as screen:
        return write_video(frames(screen), out, size, fps, count)


def _window(replay: Replay, size: tuple[int, int]) -> None:
    """Show the replay at the recorded pace until it ends (and LINGER s) or is closed."""
    import pyglet

    from game.app.window import open_window
    from game.systems.render import RenderSystem
    from game.world import rig

    gl = open_window(size, headless=False, caption=f"{replay.rec.path.name} - SwingBall replay")
    window, ctx = gl.window, gl.ctx
    renderer = RenderSystem(ctx)
    label = pyglet.text.Label("", x=8, y=8, font_size=10, color=(235, 235, 235, 255))
    start = time.perf_counter()
    # When the replay reached its end and when the last frame was drawn (seconds after the
    # window opened: the camera moves by the time between frames); whether it was closed.
    ended: float | None = None
    drawn, closed = 0.0, False

    def on_draw() -> None:
        nonlocal ended, drawn
        if closed:
            return
        now = time.perf_counter() - start
        more = replay.advance_to(now)
        if not more and ended is None:
            ended = now
        replay.world.clock.alpha = 1.0
        w, h = window.get_framebuffer_size()
        rig.update(replay.world, now - drawn, w / max(h, 1))
        drawn = now
        screen = ctx.detect_framebuffer(0) if ctx.screen is None else ctx.screen
        renderer.update(replay.world, screen, (0, 0, w, h))
        screen.use()
        label.text = f"replay {replay.wall:6.2f} / {replay.rec.wall:.2f} s   Esc: stop"
        label.draw()
        if ended is not None and now - ended > LINGER:
            stop()

    def stop() -> bool:
        """Leave the loop (once); True: the event is handled (the window closes after it)."""
        nonlocal closed
        if not closed:
            closed = True
            pyglet.clock.schedule_once(lambda _dt: pyglet.app.exit(), 0)
        return True

    def on_key_press(symbol: int, modifiers: int) -> bool:
        if symbol == pyglet.window.key.ESCAPE:
            stop()
        return True

    window.push_handlers(on_draw=on_draw, on_key_press=on_key_press, on_close=stop)
    try:
        pyglet.app.run(1 / 60)
    finally:
        window.switch_to()
        label.delete()
        renderer.release()
        gl.close()
