"""`swingball bench scale`: the render scale's frame time against its picture error, for each
upscale filter.

The default scene at 1280x720 with 2 and 10 lights (the scene's, then `bench lights`'
spiral), each scale of SCALES with each filter, and the native frame (scale 1.0, nothing
upscaled). Time: the swings moving (the next precomputed pose each frame, as `bench
lights`), every case's frames in rotation (`bench_lights.time_frames`, ctx.finish() inside),
medians over the rounds; the upscale pass alone is timed the same way. Error: the frame at
t = SIM_TIME against the native frame of the same instant, as the mean absolute difference in
8-bit levels over every pixel and over the silhouette pixels `bench antialias` defines
(`bench_antialias.edge_mask`: where a 16x-supersampled flat-colour render shows more than
one surface in a pixel). The native frame is the reference because the scale is what is
measured: what the picture loses by drawing fewer pixels.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import moderngl
import numpy as np

from game.bench import report
from game.bench.antialias import edge_mask, error
from game.bench.lights import BURST, START_S, Poses, bench_lights, time_frames
from game.bench.report import column
from game.bench.shadows import scene_at
from game.config.schema import ScaleMode, Upscale
from game.world.world import World

SIZE = (1280, 720)
QUICK_SIZE = (480, 270)
SIM_TIME = 1.8
SCALES = (1.0, 0.85, 0.7, 0.6, 0.5)
QUICK_SCALES = (1.0, 0.7, 0.5)
LIGHTS = (2, 10)
QUICK_LIGHTS = (2,)
FRAMES = 15
QUICK_FRAMES = 3
#: The filters compared.
FILTERS = (Upscale.BILINEAR, Upscale.EASU, Upscale.EASU_SHARP)
NATIVE = "native"


@dataclass(frozen=True)
class Row:
    """One case: `lights` lights at `scale` upscaled by `filter` (NATIVE at 1.0)."""

    lights: int = column("lights")
    scale: float = column("scale", ".2f")
    filter: str = column("filter")
    frame_ms: float = column("frame_ms", ".2f", md="frame ms", md_spec=".1f")
    #: The frame time against the native frame's at the same light count, less one.
    vs_native: float = column("", csv=False, md="vs native", md_spec="+.0f", scale=100, suffix=" %")
    #: The upscale pass alone (0 for the native frame).
    upscale_ms: float = column("upscale_ms", ".2f", md="upscale pass ms", md_spec=".1f")
    frame_error: float = column("frame_error", ".3f", md="frame error", md_spec=".2f")
    edge_error: float = column("edge_error", ".3f", md="edge error", md_spec=".2f")


@dataclass(frozen=True)
class Case:
    """A scale and the filter that upscales it (none at 1.0: the native frame)."""

    scale: float
    upscale: Upscale | None

    @property
    def name(self) -> str:
        return NATIVE if self.upscale is None else self.upscale.value

    def apply(self, world: World) -> None:
        upscale = self.upscale or Upscale.BILINEAR
        world.render = replace(
            world.render, render_scale=self.scale, auto_scale=ScaleMode.OFF, upscale=upscale
        )


def cases(scales: tuple[float, ...]) -> list[Case]:
    """The native frame, then each reduced scale with each filter."""
    return [Case(1.0, None)] + [Case(s, f) for s in scales if s < 1.0 for f in FILTERS]


def run(args: argparse.Namespace) -> int:
    from game.systems.render import RenderSystem, create_headless, read_pixels
    from game.systems.render.frame import resolve

    load = os.getloadavg()[0]
    size = QUICK_SIZE if args.quick else SIZE
    frames = QUICK_FRAMES if args.quick else FRAMES
    counts = QUICK_LIGHTS if args.quick else LIGHTS
    todo = cases(QUICK_SCALES if args.quick else SCALES)
    still = scene_at(Path(args.config), SIM_TIME)
    moving = scene_at(Path(args.config), SIM_TIME)
    base = list(still.lights)
    light_sets = {n: bench_lights(base, n) for n in counts}
    ctx, fbo = create_headless(size)
    vp = (0, 0, *size)
    poses = Poses(scene_at(Path(args.config), 0.0), frames + 2, start=START_S)
    renderers = {(n, c): RenderSystem(ctx) for n in counts for c in todo}

    def job(n: int, c: Case) -> Callable[[], object]:
        next_frame = poses.player(moving, light_sets[n])

        def go() -> object:
            next_frame()
            c.apply(moving)
            return renderers[(n, c)].update(moving, fbo, vp)

        return go

    times = time_frames(ctx, {key: job(*key) for key in renderers}, frames, BURST)
    passes = _pass_times(ctx, renderers[(counts[0], todo[0])], todo, size, frames)
    mask = edge_mask(ctx, still, size)
    rows = []
    for n in counts:
        still.lights = light_sets[n]
        images = {}
        for c in todo:
            c.apply(still)
            renderers[(n, c)].update(still, fbo, vp)
            images[c] = read_pixels(fbo, vp).astype(np.float64)
        native = images[todo[0]]
        native_ms = statistics.median(times[(n, todo[0])])
        for c in todo:
            ms = statistics.median(times[(n, c)])
            row = Row(
                n,
                c.scale,
                c.name,
                ms,
                ms / native_ms - 1,
                passes.get(c, 0.0),
                error(images[c], native),
                error(images[c], native, mask),
            )
            rows.append(row)
            print(
                f"{n:2d} lights  {c.scale:.2f} {c.name:10s} {ms:6.1f} ms (upscale "
                f"{row.upscale_ms:4.1f})  error {row.frame_error:5.2f} frame, "
                f"{row.edge_error:5.2f} edges",
                flush=True,
            )
    auto = resolve(Upscale.AUTO, renderers[(counts[0], todo[0])].upscaler.software).value
    for r in renderers.values():
        r.release()
    caption = (
        f"Render scale against picture error: {ctx.info.get('GL_RENDERER', '?')}, "
        f"{size[0]}x{size[1]}, the default scene (its picture: GPAA, tone map, sky), swings "
        f"moving. Time: median frame over {frames} rounds, every case once a round, "
        "ctx.finish() inside the timing; the upscale pass alone beside it (the same way). "
        "Error: mean absolute difference (8-bit levels) from the native frame (scale 1.0) at "
        f"t = {SIM_TIME} s, over the whole frame and over its {int(mask.sum())} silhouette "
        f"pixels (`bench antialias`'s edge mask). `auto` picks {auto} on this context. "
        f"{report.host(load)}."
    )
    notes = verdicts(rows)
    for line in notes:
        print(line)
    report.publish(Path(args.out_dir), "scale", Row, rows, caption, notes)
    return 0


def _pass_times(
    ctx: moderngl.Context,
    renderer: object,
    todo: list[Case],
    size: tuple[int, int],
    frames: int,
) -> dict[Case, float]:
    """The upscale pass alone, per case: median ms of `frames` rounds, every case once a
    round, ctx.finish() inside the timing."""
    from game.systems.render import RenderSystem
    from game.systems.render.context import offscreen_framebuffer
    from game.systems.render.frame import OffscreenTarget
    from game.systems.render.scale import scaled_size

    assert isinstance(renderer, RenderSystem)
    dest = offscreen_framebuffer(ctx, size)
    sources = {}
    for scale in sorted({c.scale for c in todo if c.upscale is not None}):
        target = OffscreenTarget(renderer.res)
        target.ensure(scaled_size(size, scale)).clear(0.3, 0.4, 0.5, 1.0)
        sources[scale] = target
    up = renderer.upscaler
    times: dict[Case, list[float]] = {}
    try:
        for _ in range(frames + 1):  # the first round compiles: left out
            for c in todo:
                if c.upscale is None:
                    continue
                color = sources[c.scale].color
                assert color is not None
                ctx.finish()
                t0 = time.perf_counter()
                up.draw(color, dest, (0, 0, *size), c.upscale)
                ctx.finish()
                times.setdefault(c, []).append((time.perf_counter() - t0) * 1000.0)
    finally:
        for target in sources.values():
            target.release()
        ctx.detect_framebuffer(0).use()
        dest.release()
    return {key: statistics.median(ts[1:]) for key, ts in times.items()}


def _interpolated_error(rows: list[Row], ms: float, edges: bool) -> float | None:
    """The error a filter's rows would reach at frame time `ms` (linear between its two
    nearest cases; None outside their span)."""
    pts = sorted((r.frame_ms, r.edge_error if edges else r.frame_error) for r in rows)
    for (m0, e0), (m1, e1) in zip(pts, pts[1:], strict=False):
        if m0 <= ms <= m1:
            return e0 if m1 == m0 else e0 + (e1 - e0) * (ms - m0) / (m1 - m0)
    return None


def verdicts(rows: list[Row]) -> list[str]:
    """Per light count: each filter at 0.7 against bilinear at 0.7, and against bilinear at
    the same frame time (what the extra milliseconds would buy as more pixels instead)."""
    out = []
    for n in sorted({r.lights for r in rows}):
        mine = [r for r in rows if r.lights == n]
        bilinear = [r for r in mine if r.filter in ("bilinear", NATIVE)]
        at = {r.filter: r for r in mine if abs(r.scale - 0.7) < 1e-6}
        ref = at.get("bilinear")
        if ref is None:
            continue
        for name, r in at.items():
            if name == "bilinear":
                continue
            same = _interpolated_error(bilinear, r.frame_ms, edges=False)
            same_text = (
                f"bilinear at the same frame time: {same:.2f}"
                if same is not None
                else "bilinear reaches no case of that frame time"
            )
            out.append(
                f"{n} lights, scale 0.7: {name} {r.frame_error:.2f} levels over the frame "
                f"({r.edge_error:.2f} on edges) against bilinear's {ref.frame_error:.2f} "
                f"({ref.edge_error:.2f}), {r.frame_ms - ref.frame_ms:+.1f} ms; {same_text}"
            )
    return out
