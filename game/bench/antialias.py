"""`swingball bench antialias`: each antialiasing method's frame time and edge error.

The default scene at t = SIM_TIME, 1280x720. Time: one frame of every method per round,
in rotation (`bench_lights.time_frames`, ctx.finish() inside), medians over the rounds.
Error: against a 16x-supersampled render of the same frame — antialiasing off at 4x the
width and the height, the same meshes (`SceneDrawer.detail_scale`), each 4x4 block of
display values averaged (as an RGBA8 multisample resolve averages). Edge pixels are the
silhouettes: pixels whose 16 samples show more than one surface (two objects, or an object
and the backdrop) in a supersampled render that gives every object one flat colour of its
own. That leaves out shading inside a surface (a board's rounded bevel turning from lit
top to shaded front within a pixel, highlights), shadow and texture detail, which no
method here changes. The error is the mean absolute difference over the edge pixels and
the three channels, in 8-bit levels.
"""

from __future__ import annotations

import argparse
import copy
import os
import statistics
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import moderngl
import numpy as np

from game.bench import report
from game.bench.lights import FRAMES, QUICK_FRAMES, SIZE, time_frames
from game.bench.report import column
from game.bench.shadows import scene_at
from game.config.schema import Antialias, SkyMode, ToneMap
from game.config.schema import MaterialConfig as Material
from game.world.world import World

QUICK_SIZE = (480, 270)
SIM_TIME = 1.8
FACTOR = 4
METHODS = (
    Antialias.OFF,
    Antialias.GPAA,
    Antialias.FXAA,
    Antialias.MSAA2,
    Antialias.MSAA4,
    Antialias.MSAA8,
)


@dataclass(frozen=True)
class Row:
    """One method's figures: medians of the frame time (ms), errors in 8-bit levels, and
    the cost and the edge error against antialiasing off (the first row)."""

    method: Antialias = column("method")
    ms: float = column("frame_ms", ".2f", md="frame ms", md_spec=".1f")
    cost_ms: float = column("cost_ms", ".2f", md="cost ms", md_spec="+.2f")
    cost_pct: float = column("", csv=False, md="cost %", md_spec="+.0f", suffix=" %")
    edge_error: float = column("edge_error", ".3f", md="edge error", md_spec=".2f")
    #: Off's edge error over this method's: how many times smaller the error is.
    edge_vs_off: float = column(
        "edge_error_vs_off", ".2f", md="off / method", md_spec=".1f", suffix="x"
    )
    frame_error: float = column("frame_error", ".3f", md="frame error")


def against_off(
    method: Antialias, ms: float, edge_error: float, frame_error: float, off: Row | None
) -> Row:
    """A row, its cost and edge-error ratio taken against `off` (None: this is off)."""
    off_ms, off_edge = (ms, edge_error) if off is None else (off.ms, off.edge_error)
    return Row(
        method=method,
        ms=ms,
        cost_ms=ms - off_ms,
        cost_pct=100 * (ms - off_ms) / off_ms,
        edge_error=edge_error,
        edge_vs_off=off_edge / max(edge_error, 1e-9),
        frame_error=frame_error,
    )


def render(
    ctx: moderngl.Context, world: World, size: tuple[int, int], **options: float
) -> np.ndarray:
    """One frame of `world` at `size` by a fresh renderer, as (H, W, 3) uint8; `options`
    set renderer attributes (`detail_scale`)."""
    from game.systems.render import RenderSystem, read_pixels
    from game.systems.render.context import offscreen_framebuffer

    fbo = offscreen_framebuffer(ctx, size)
    renderer = RenderSystem(ctx)
    for name, value in options.items():
        setattr(renderer.scene, name, value)
    try:
        renderer.update(world, fbo, (0, 0, *size))
        return read_pixels(fbo, (0, 0, *size))
    finally:
        renderer.release()
        # moderngl binds the last bound framebuffer again after creating objects: leave
        # none bound (0) before freeing this one.
        ctx.detect_framebuffer(0).use()
        fbo.release()


def blocks(image: np.ndarray, factor: int) -> np.ndarray:
    """(H*f, W*f, 3) -> (H, W, f*f, 3): each output pixel's samples."""
    h, w = image.shape[0] // factor, image.shape[1] // factor
    b = image.reshape(h, factor, w, factor, 3).transpose(0, 2, 1, 3, 4)
    return b.reshape(h, w, factor * factor, 3)


def supersampled(
    ctx: moderngl.Context, world: World, size: tuple[int, int], factor: int = FACTOR
) -> np.ndarray:
    """The reference: antialiasing off at `factor` times the size, blocks averaged (float)."""
    off = _with(world, antialias=Antialias.OFF)
    big = render(ctx, off, (size[0] * factor, size[1] * factor), detail_scale=float(factor))
    mean: np.ndarray = blocks(big.astype(np.float64), factor).mean(axis=2)
    return mean


def edge_mask(
    ctx: moderngl.Context, world: World, size: tuple[int, int], factor: int = FACTOR
) -> np.ndarray:
    """Silhouette pixels (module docstring), as an (H, W) bool array: those whose samples
    in a supersampled render with every object one flat colour of its own show more than
    one colour."""
    flat = _with(
        world,
        antialias=Antialias.OFF,
        shadows=False,
        sky=SkyMode.SOLID,
        tone_map=ToneMap.NONE,
        exposure=0.0,
    )
    flat.scene = replace(flat.scene, background=(0.0, 0.0, 0.0), ambient=1.0)
    flat.lights = []
    for i, entity in enumerate(flat.entities, start=1):
        entity.material = Material(
            color=((i * 37 % 251) / 255, (i * 91 % 251) / 255, (40 + i * 53 % 211) / 255),
            texture=None,
            ka=1.0,
            kd=0.0,
            ks=0.0,
            shininess=1.0,
        )
    big = render(ctx, flat, (size[0] * factor, size[1] * factor), detail_scale=float(factor))
    b = blocks(big.astype(np.int32), factor)
    return np.asarray((b != b[:, :, :1]).any(axis=(2, 3)), dtype=bool)


def error(image: np.ndarray, reference: np.ndarray, mask: np.ndarray | None = None) -> float:
    """Mean absolute difference in 8-bit levels over `mask` (all pixels when None)."""
    diff = np.abs(image.astype(np.float64) - reference).mean(axis=-1)
    return float(diff[mask].mean() if mask is not None else diff.mean())


def _with(world: World, **render: Any) -> World:
    """A copy of `world` with some render settings changed (the original is untouched)."""
    out = copy.deepcopy(world)
    out.render = replace(out.render, **render)
    return out


def run(args: argparse.Namespace) -> int:
    from game.systems.render import RenderSystem, create_headless
    from game.systems.render.antialias import SAMPLES

    load = os.getloadavg()[0]
    size = QUICK_SIZE if args.quick else SIZE
    world = scene_at(Path(args.config), SIM_TIME)
    ctx, fbo = create_headless(size)
    vp = (0, 0, *size)
    methods = [m for m in METHODS if SAMPLES.get(m, 0) <= ctx.max_samples]
    renderers = {m: RenderSystem(ctx) for m in methods}
    worlds = {m: _with(world, antialias=m) for m in methods}
    auto = renderers[methods[0]].antialias.method(Antialias.AUTO)

    def draw(m: Antialias) -> Callable[[], object]:
        return lambda: renderers[m].update(worlds[m], fbo, vp)

    times = time_frames(ctx, {m: draw(m) for m in methods}, QUICK_FRAMES if args.quick else FRAMES)
    reference = supersampled(ctx, world, size)
    mask = edge_mask(ctx, world, size)
    rows: list[Row] = []
    for m in methods:
        image = render(ctx, worlds[m], size)
        median = statistics.median(times[m])
        edge, frame = error(image, reference, mask), error(image, reference)
        rows.append(against_off(m, median, edge, frame, rows[0] if rows else None))
        renderers[m].release()
    for r in rows:
        print(
            f"{r.method.value:6s} {r.ms:6.1f} ms (+{r.cost_ms:5.2f})  edge error "
            f"{r.edge_error:5.2f} levels (/{r.edge_vs_off:.1f})",
            flush=True,
        )
    renderer = str(ctx.info.get("GL_RENDERER", "?"))
    caption = (
        f"Antialiasing against speed: {renderer}, {size[0]}x{size[1]}, default scene at "
        f"t = {SIM_TIME} s ({len(world.lights)} lights). Time: median frame over {FRAMES} "
        "rounds, every method once a round, ctx.finish() inside the timing. Error: mean "
        f"absolute difference (8-bit levels) from a {FACTOR * FACTOR}x-supersampled render of "
        f"the same frame over its {int(mask.sum())} edge pixels (silhouettes: module docstring "
        f"of game/bench/antialias.py), and over the whole frame. {report.host(load)}. `auto` "
        f"here is {auto.value}."
    )
    report.publish(Path(args.out_dir), "antialias", Row, rows, caption)
    return 0
