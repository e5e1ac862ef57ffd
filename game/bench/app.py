"""`swingball bench app`: the app's whole frame, as `play --headless` draws it.

The real loop (events, physics at 1/60 s a frame, render, HUD, panel, swap) in a headless
window at 1280x720 on the default scene, for each configuration: the panel closed and
open, 2 and 10 lights, render scale 1.0 and auto (target 60 fps). All configurations'
apps live side by side and take turns of `CHUNK` frames, the first of each turn untimed
(it absorbs the switch), so a drift of the host's speed hits them all alike. A frame is
timed from its start to the next one's (what a person sees: GPU work queued by one frame
is waited for in the next). Every other turn the frame profile runs: its per-section
medians are "where the frame goes"; the profiled turns' frames are not in the frame-time
columns (on a CPU rasterizer the profile closes each pass with glFinish, which costs a
little overlap; both medians are in the table).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

import moderngl
import numpy as np

from game.bench import report
from game.bench.lights import bench_lights
from game.bench.report import column
from game.config.loader import load_scene
from game.config.schema import ScaleMode
from game.systems.render.profile import OTHER
from game.world.build import build_world
from game.world.world import World

if TYPE_CHECKING:
    from game.app.loop import App

SIZE = (1280, 720)
#: The picture error's size in a quick run (the app still runs at SIZE).
ERROR_QUICK_SIZE = (320, 180)
FRAMES = 600
QUICK_FRAMES = 8
#: Frames a configuration draws in its turn; the first is not timed.
CHUNK = 31
QUICK_CHUNK = 5
LIGHTS = (2, 10)
QUICK_LIGHTS = (2,)
TARGET_FPS = 60.0
#: Profiled frames per configuration, at most (every other turn profiles).
PROFILED = 150


@dataclass(frozen=True)
class Config:
    """One configuration of the app's frame."""

    panel: bool
    lights: int
    auto: bool

    @property
    def name(self) -> str:
        return (
            f"panel {'open' if self.panel else 'closed'}, {self.lights} lights, "
            f"scale {'auto' if self.auto else '1.0'}"
        )


@dataclass
class Result:
    config: Config
    frames_ms: list[float] = field(default_factory=list)
    profiled_ms: list[float] = field(default_factory=list)
    scales: list[float] = field(default_factory=list)
    sections: dict[str, float] = field(default_factory=dict)
    timing: str = ""

    @property
    def median(self) -> float:
        return statistics.median(self.frames_ms)

    @property
    def p95(self) -> float:
        return float(np.percentile(self.frames_ms, 95))

    @property
    def scale(self) -> float:
        """The scale auto settled on: the median over the last half of the run."""
        tail = self.scales[len(self.scales) // 2 :] or [math.nan]
        return float(statistics.median(tail))


@dataclass(frozen=True)
class Row:
    """One configuration's figures: the CSV's columns and the first Markdown table's."""

    panel: str = column("panel")
    lights: int = column("lights")
    scale_mode: str = column("scale_mode", md="scale")
    median_ms: float = column("median_ms", ".2f", md="median ms", md_spec=".1f")
    p95_ms: float = column("p95_ms", ".2f", md="p95 ms", md_spec=".1f")
    fps: float = column("", ".0f", csv=False, md="fps (median)")
    scale: float = column("scale", ".2f", md="scale settled")
    #: The settled scale's picture against the native frame (`bench scale`'s measure).
    frame_error: float = column("frame_error", ".2f", md="error frame")
    edge_error: float = column("edge_error", ".2f", md="error edges")
    #: None: no frame was profiled.
    profiled_ms: float | None = column("profiled_median_ms", ".2f", md=None, missing="")
    sections: dict[str, float] = column("{}_ms", ".2f", md=None, missing="", each=True)


@dataclass(frozen=True)
class SectionRow:
    """Where one configuration's frame goes: the second Markdown table's row."""

    configuration: str = column("configuration")
    profiled_ms: float | None = column("profiled frame", ".2f", missing="")
    sections: dict[str, float] = column("{}", ".2f", each=True)


def rows_of(
    r: Result, errors: dict[tuple[int, float], tuple[float, float]]
) -> tuple[Row, SectionRow]:
    """A configuration's rows; a section without a finite median is left out (shown empty
    in the CSV, "-" in the Markdown)."""
    c = r.config
    profiled = statistics.median(r.profiled_ms) if r.profiled_ms else None
    sections = {k: v for k, v in r.sections.items() if math.isfinite(v)}
    row = Row(
        "open" if c.panel else "closed",
        c.lights,
        "auto" if c.auto else "1.0",
        r.median,
        r.p95,
        1000.0 / r.median,
        r.scale,
        *errors.get((c.lights, round(r.scale, 2)), (math.nan, math.nan)),
        profiled,
        sections,
    )
    return row, SectionRow(c.name, profiled, sections)


def set_auto_scale(world: World, on: bool, target_fps: float = TARGET_FPS) -> None:
    """Turn the render scale's automatic mode on (holding `target_fps`) or off (scale 1.0)."""
    auto = ScaleMode.ON if on else ScaleMode.OFF
    world.render = replace(world.render, auto_scale=auto, target_fps=target_fps)
    if not on:
        world.render = replace(world.render, render_scale=1.0)


def configs(quick: bool) -> list[Config]:
    return [
        Config(panel, n, auto)
        for n in (QUICK_LIGHTS if quick else LIGHTS)
        for panel in (False, True)
        for auto in (False, True)
    ]


def make_app(config: Config, scene: Path, size: tuple[int, int]) -> App:
    """The app on the default scene in its own headless window, set up as `config` says."""
    from game import DEFAULT_KEYS
    from game.app.loop import App, AppOptions
    from game.app.window import open_window
    from game.config.keys import load_key_bindings

    world = build_world(load_scene(scene))
    world.lights = bench_lights(list(world.lights), config.lights)
    world.ui.show_panel = config.panel
    set_auto_scale(world, config.auto)
    gl = open_window(size, headless=True, vsync=False)
    options = AppOptions(fixed_dt=1.0 / 60.0, profile_frames=PROFILED)
    app = App(gl, world, load_key_bindings(DEFAULT_KEYS), options)
    app.start()
    return app


def turn(app: App, frames: int, profiled: bool) -> tuple[list[float], float]:
    """Draw `frames` frames of the app's loop; returns the times (ms) of all but the first,
    each from its start to the next frame's start, and the scale drawn at the end."""
    window = app.window
    app.profile.enabled = profiled
    app.options.profile = profiled
    window.switch_to()
    app.ctx.finish()
    starts = []
    for _ in range(frames + 1):
        starts.append(time.perf_counter())
        window.switch_to()
        window.dispatch_events()
        app.frame()
        window.flip()
    app.ctx.finish()
    starts.append(time.perf_counter())
    if profiled:
        app.profile.finish()  # the turn's last row ends here, not at the next turn
    times = [(b - a) * 1000.0 for a, b in zip(starts[1:-1], starts[2:], strict=True)]
    app.profile.enabled = False
    app.options.profile = False
    return times, app.render.scale_for(app.world.render)


def run(args: argparse.Namespace) -> int:
    load_before = os.getloadavg()[0]
    quick = bool(args.quick)
    frames = QUICK_FRAMES if quick else FRAMES
    chunk = QUICK_CHUNK if quick else CHUNK
    scene = Path(args.config)
    apps = {c: make_app(c, scene, SIZE) for c in configs(quick)}
    results = {c: Result(c) for c in apps}
    renderer = str(next(iter(apps.values())).ctx.info.get("GL_RENDERER", "?"))
    rounds = 0
    try:
        while any(len(r.frames_ms) < frames for r in results.values()):
            profiled = rounds % 2 == 1
            for config, app in apps.items():
                result = results[config]
                if profiled and len(result.profiled_ms) >= PROFILED:
                    continue
                if not profiled and len(result.frames_ms) >= frames:
                    continue
                times, scale = turn(app, chunk - 1, profiled)
                if profiled:
                    result.profiled_ms += times
                else:
                    result.frames_ms += times[: frames - len(result.frames_ms)]
                    result.scales += [scale] * len(times)
            rounds += 1
        for config, app in apps.items():
            if not results[config].profiled_ms:  # a run too short to reach a profiled turn
                results[config].profiled_ms += turn(app, chunk - 1, True)[0]
            results[config].sections = app.profile.ring.medians()
            results[config].timing = app.profile.timing.value + (
                f" ({app.profile.note})" if app.profile.note else ""
            )
        # Drawn in an app's own context: a second context beside the windows' would leave
        # their objects to be freed where theirs is no longer current.
        first = next(iter(apps.values()))
        first.window.switch_to()
        errors = picture_errors(
            first.ctx,
            scene,
            {(r.config.lights, round(r.scale, 2)) for r in results.values()},
            ERROR_QUICK_SIZE if quick else SIZE,
        )
    finally:
        for app in apps.values():
            app.release()
            app.gl.close()
    rows = list(results.values())
    for r in rows:
        frame_error, edge_error = errors[(r.config.lights, round(r.scale, 2))]
        print(
            f"{r.config.name}: median {r.median:6.1f} ms, p95 {r.p95:6.1f} ms, scale "
            f"{r.scale:.2f}, error {frame_error:.2f} frame, {edge_error:.2f} edges",
            flush=True,
        )
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    caption = _caption(renderer, frames, chunk, (load_before, os.getloadavg()[0]), rows)
    table = [rows_of(r, errors)[0] for r in rows]
    report.write_csv(out / "app.csv", Row, table, section_names(rows))
    (out / "app.md").write_text(markdown(rows, caption, errors), encoding="utf-8")
    print(f"wrote {out / 'app.csv'}, {out / 'app.md'}")
    return 0


def picture_errors(
    ctx: moderngl.Context, scene: Path, cases: set[tuple[int, float]], size: tuple[int, int]
) -> dict[tuple[int, float], tuple[float, float]]:
    """For each (lights, scale): the frame drawn at that scale (bilinear upscale: what
    auto uses on a CPU rasterizer) against the native frame, as `bench scale` measures it
    (mean absolute difference in 8-bit levels over the frame and over its silhouettes),
    at `bench scale`'s instant; (0, 0) at scale 1.0."""
    from game.bench.antialias import edge_mask, error
    from game.bench.scale import SIM_TIME, Case
    from game.bench.shadows import scene_at
    from game.config.schema import Upscale
    from game.systems.render import RenderSystem, read_pixels
    from game.systems.render.context import offscreen_framebuffer

    fbo = offscreen_framebuffer(ctx, size)
    viewport = (0, 0, *size)
    still = scene_at(scene, SIM_TIME)
    base = list(still.lights)
    mask = edge_mask(ctx, still, size)
    out: dict[tuple[int, float], tuple[float, float]] = {}
    try:
        for n in sorted({n for n, _ in cases}):
            still.lights = bench_lights(base, n)
            images = {}
            for scale in {1.0} | {s for m, s in cases if m == n}:
                Case(scale, None if scale >= 1.0 else Upscale.BILINEAR).apply(still)
                renderer = RenderSystem(ctx)
                renderer.update(still, fbo, viewport)
                images[scale] = read_pixels(fbo, viewport).astype(np.float64)
                renderer.release()
            for scale, image in images.items():
                native = images[1.0]
                out[(n, scale)] = (error(image, native), error(image, native, mask))
    finally:
        for attachment in (*fbo.color_attachments, fbo.depth_attachment):
            if attachment is not None:
                attachment.release()
        fbo.release()
    return out


def section_names(rows: list[Result]) -> list[str]:
    """Every section any configuration's profile saw, in first-seen order."""
    names: list[str] = []
    for r in rows:
        names += [n for n in r.sections if n not in ("frame", OTHER) and n not in names]
    return names + [OTHER] if any(OTHER in r.sections for r in rows) else names


def _caption(
    renderer: str, frames: int, chunk: int, load: tuple[float, float], rows: list[Result]
) -> str:
    timing = rows[0].timing if rows else ""
    return (
        f"The app's whole frame: {renderer}, {SIZE[0]}x{SIZE[1]} headless window, default "
        f"scene, the real loop (events, physics at 1/60 s a frame, render, HUD, panel, swap), "
        f"vsync off. {frames} timed frames a configuration, from a frame's start to the next "
        f"one's; all configurations' apps take turns of {chunk} frames, the first untimed. "
        f"Scale auto holds {TARGET_FPS:g} fps; its scale is the median over the second half "
        f"of the run. Where the frame goes: the frame profile's medians over the profiled "
        f"turns (every other turn; timing {timing}). Error: the settled scale's picture "
        f"against the native frame, as `bench scale` measures it (mean absolute difference, "
        f"8-bit levels, over the frame and its silhouettes). {os.cpu_count() or 1} CPUs; 1-minute "
        f"load average {load[0]:.1f} at the start, {load[1]:.1f} at the end."
    )


def markdown(
    rows: list[Result], caption: str, errors: dict[tuple[int, float], tuple[float, float]]
) -> str:
    names = section_names(rows)
    both = [rows_of(r, errors) for r in rows]
    lines = [caption, "", *report.markdown_table(Row, [row for row, _ in both])]
    lines += [
        "",
        "Where the frame goes (median ms of each section over the profiled frames; "
        "`other` is the frame less every timed section: events, swap, untimed Python):",
        "",
        *report.markdown_table(SectionRow, [sec for _, sec in both], keys=names),
    ]
    return "\n".join(lines) + "\n"
