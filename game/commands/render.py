"""`swingball render`: a still PNG or a video of the scene at simulated time T, headless (EGL).

This command is the one place that wires physics to the renderer offline: it steps the
physics to each frame's time, then draws the world (the renderer itself never imports
physics). Videos go to MP4 through imageio-ffmpeg's bundled encoder, or to an animated
GIF / WebP through Pillow (also the fallback when ffmpeg cannot run).
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path

import numpy as np

from game.commands import (
    FPS,
    MAX_FPS,
    MAX_SECONDS,
    add_options,
    float_option,
    number,
    parse_size,
    size_option,
    value,
)
from game.commands.progress import Progress
from game.config.loader import load_scene
from game.config.schema import MIN_RENDER_SCALE, ScaleMode
from game.config.writer import replace_file, replacing, temporary_beside
from game.errors import UserError
from game.world import rig
from game.world.build import build_world
from game.world.world import World

ANIMATED_SUFFIXES = (".gif", ".webp")
#: The frame rates a GIF can play: it holds each frame for a whole number of hundredths of
#: a second, at most 65535, and browsers hold one of fewer than 2 for 10.
GIF_FPS = (100.0 / 65535, 50.0)
#: The camera moves in steps of the app's headless frame (1/60 s), so a still at T and a
#: video's frame at T show what `swingball play --headless` shows T seconds in.
CAMERA_STEP = 1.0 / 60.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_options(
        parser,
        time=float_option(0.0, "T", "simulated time in seconds of the (first) frame (default 0)"),
        size=size_option("image"),
        out=value("FILE", "still image to write (PNG); default frame.png unless --video"),
        video=value("FILE", "record an animation instead: .mp4 (ffmpeg), .gif or .webp"),
        seconds=float_option(5.0, "S", "video length in simulated seconds (default 5)"),
        fps=FPS,
        scale=float_option(
            1.0,
            "S",
            f"render scale {MIN_RENDER_SCALE:g}..1, upscaled with the scene's `upscale` filter "
            "(default 1: every pixel drawn; the scene's automatic scale is not used offline)",
        ),
    )


class Director:
    """Physics and the camera together: `advance(t)` brings both to time t (never back),
    moving the camera (follow, glides) in CAMERA_STEP frames as the app does; `seek(t)`
    the physics alone."""

    def __init__(self, world: World, aspect: float) -> None:
        from game.systems.physics import PhysicsSystem

        self.world = world
        self.physics = PhysicsSystem(world)
        self.aspect = aspect
        self.frames = -1
        self.time = 0.0

    def seek(self, t: float) -> None:
        """Run whole steps until the step after t, and set alpha to land exactly on t."""
        dt = self.world.simulation.dt
        target = math.ceil(t / dt - 1e-9)
        done = self.world.clock.steps
        if target > done:
            self.physics.advance(self.world, target - done)
        alpha = 1.0 - (target * dt - t) / dt if target > 0 else 1.0
        self.world.clock.alpha = min(1.0, max(0.0, alpha))

    def advance(self, t: float) -> None:
        """Bring physics and camera to `t` (>= 0); the first call starts with frame 0, where
        the camera settles on its start (a step of 0 s)."""
        while (self.frames + 1) * CAMERA_STEP <= t + 1e-9:
            self.frames += 1
            now = self.frames * CAMERA_STEP
            self.seek(now)
            rig.update(self.world, now - self.time, self.aspect)
            self.time = now
        self.seek(t)
        if t > self.time:
            rig.update(self.world, t - self.time, self.aspect)
            self.time = t


def run(args: argparse.Namespace) -> int:
    # A still may take a time of 0 and ignores --seconds and --fps; a video needs both.
    number("--time", args.time, high=MAX_SECONDS, above=False)
    number("--seconds", args.seconds, high=MAX_SECONDS, above=args.video is not None)
    number("--fps", args.fps, high=MAX_FPS, above=args.video is not None)
    number("--scale", args.scale, MIN_RENDER_SCALE, 1.0, above=False)
    size = parse_size(args.size)
    if args.video is not None:
        check_video_name(Path(args.video))
        if args.out is not None:
            raise UserError("--out and --video: choose one (--out names a still, --video a video)")
        size = video_size(Path(args.video), size)
    elif args.out is not None and Path(args.out).suffix.lower() != ".png":
        raise UserError(f"--out {args.out}: expected a .png file name (a still is a PNG)")
    world = build_world(load_scene(Path(args.config)))
    world.render = replace(world.render, render_scale=args.scale, auto_scale=ScaleMode.OFF)
    director = Director(world, size[0] / size[1])
    said: set[str] = set()
    with Offscreen(size) as screen:

        def frame(t: float) -> np.ndarray:
            director.advance(t)
            image = screen.draw(world)
            problems = screen.renderer.problems()
            if problems:
                raise UserError("; ".join(problems))
            for note in screen.renderer.notices():  # what the GL context's limits left out
                if note not in said:
                    said.add(note)
                    print(f"swingball: {note}", file=sys.stderr)
            return image

        if args.video is None:
            out = Path(args.out or "frame.png")
            save_png(frame(args.time), out)
            print(f"wrote {out} ({size[0]}x{size[1]}, t = {args.time:g} s)")
            return 0
        count = max(1, round(args.seconds * args.fps))
        frames = (frame(args.time + k / args.fps) for k in range(count))
        written = write_video(frames, Path(args.video), size, args.fps, count)
        print(f"wrote {written} ({count} frames, {size[0]}x{size[1]}, {args.fps:g} fps)")
        return 0


class Offscreen:
    """A headless GL context, a framebuffer of `size` and a renderer drawing into it, all
    released on leaving the `with` block."""

    def __init__(self, size: tuple[int, int]) -> None:
        from game.systems.render import RenderSystem, create_headless

        self.ctx, self.fbo = create_headless(size)
        self.renderer = RenderSystem(self.ctx)
        self.viewport = (0, 0, *size)

    def draw(self, world: World) -> np.ndarray:
        """The world drawn, as read back from the framebuffer."""
        from game.systems.render import read_pixels

        self.renderer.update(world, self.fbo, self.viewport)
        return read_pixels(self.fbo, self.viewport)

    def __enter__(self) -> Offscreen:
        return self

    def __exit__(self, *_: object) -> None:
        self.renderer.release()
        self.fbo.release()
        self.ctx.release()


def save_png(image: np.ndarray, path: Path) -> None:
    from game.systems.render import to_image

    _parent(path)
    with replacing(path, "image") as tmp:
        to_image(image).save(tmp, format="PNG", compress_level=1)


def _parent(path: Path) -> None:
    if not path.parent.exists():
        raise UserError(f"{path}: folder {path.parent} does not exist")


def check_video_name(out: Path) -> None:
    """UserError unless `out` names a video this command writes (MP4, GIF or WebP)."""
    if out.suffix.lower() not in (".mp4", *ANIMATED_SUFFIXES):
        raise UserError(f"--video {out}: expected a .mp4, .gif or .webp file name")


def video_size(out: Path, size: tuple[int, int]) -> tuple[int, int]:
    """The size a video at `out` is drawn at: an MP4 (H.264, 4:2:0 colour) has even sides, so
    an odd side is drawn one pixel wider rather than the frames stretched by the encoder."""
    if out.suffix.lower() != ".mp4":
        return size
    return size[0] + size[0] % 2, size[1] + size[1] % 2


def write_video(
    frames: Iterable[np.ndarray], out: Path, size: tuple[int, int], fps: float, count: int
) -> Path:
    """Encode frames to `out`; an MP4 falls back to a GIF beside it if ffmpeg fails."""
    _parent(out)
    progress = Progress(count, "frames", min_total=30)
    suffix = out.suffix.lower()
    if suffix == ".gif" and not GIF_FPS[0] <= fps <= GIF_FPS[1]:
        raise UserError(
            f"--fps: found {fps:g}, expected {GIF_FPS[0]:.4g} to {GIF_FPS[1]:g} for a GIF "
            "(it holds a frame for whole hundredths of a second, browsers for at least 2); "
            "an .mp4 or .webp takes any rate"
        )
    check_video_name(out)
    if suffix in ANIMATED_SUFFIXES:
        return _write_animated(frames, out, fps, progress)
    from game.systems.render import to_rgba

    tmp = temporary_beside(out, "video")  # replaces `out` once every frame is in
    try:
        import imageio_ffmpeg

        writer = imageio_ffmpeg.write_frames(
            str(tmp),
            size,
            fps=fps,
            codec="libx264",
            # RGBA as read back (alpha ignored): the same MP4 bytes as rgb24, one copy less.
            pix_fmt_in="rgba",
            pix_fmt_out="yuv420p",
            macro_block_size=2,
            quality=7,
            ffmpeg_log_level="error",
        )
        writer.send(None)
    except Exception as exc:  # no bundled binary for this platform, or it cannot start
        tmp.unlink(missing_ok=True)
        fallback = out.with_suffix(".gif")
        print(f"swingball: ffmpeg unavailable ({exc}); writing {fallback} instead", file=sys.stderr)
        return _write_animated(frames, fallback, fps, progress)
    try:
        try:
            for image in frames:
                writer.send(to_rgba(image))
                progress.add()
        finally:
            writer.close()
        replace_file(tmp, out, "video")
    finally:
        tmp.unlink(missing_ok=True)
    return out


def _write_animated(
    frames: Iterable[np.ndarray], out: Path, fps: float, progress: Progress
) -> Path:
    from game.systems.render import to_image

    images = []
    for image in frames:
        images.append(to_image(image))
        progress.add()
    durations = frame_durations(len(images), fps, 10 if out.suffix.lower() == ".gif" else 1)
    with replacing(out, "animation") as tmp:
        images[0].save(tmp, save_all=True, append_images=images[1:], duration=durations, loop=0)
    return out


def frame_durations(count: int, fps: float, tick_ms: int) -> list[int]:
    """How long (ms, whole `tick_ms`) each of `count` frames is held so that frame k starts
    at k / fps to the nearest tick: a GIF counts hundredths of a second, so 30 fps holds
    frames 30, 30 and 40 ms in turn rather than each 30 (a 33.3 fps clip, 10 % fast)."""
    ticks = 1000.0 / (fps * tick_ms)
    starts = [round(k * ticks) for k in range(count + 1)]
    return [max(1, b - a) * tick_ms for a, b in itertools.pairwise(starts)]
