"""`swingball bench lights`: frame time against light count, ours vs the original's method.

The default scene, offscreen at 1280x720, 1..MAX_LIGHTS lights (the scene's own, then more spread
over the sky), the swings moving (each frame the next of precomputed poses, so every frame
redraws its shadows). Ours is timed with the scene's antialiasing and with it off (its cost),
beside the original's method; all frames in rotation in one run, each with ctx.finish()
inside the timing so the rasterizer's work is counted; medians are reported.
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import statistics
import time
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, replace
from enum import Enum
from pathlib import Path
from typing import Any, TypeVar

import moderngl
import numpy as np

from game.bench import report
from game.bench.report import column
from game.config.loader import load_scene
from game.config.schema import MAX_LIGHTS, Antialias, RenderConfig, SkyMode, ToneMap
from game.world.build import build_world
from game.world.components import DirectionalLight, Pose
from game.world.world import World

SIZE = (1280, 720)
LIGHTS = list(range(1, MAX_LIGHTS + 1))
QUICK_LIGHTS = [1, 2, 4]
FRAMES = 21
#: Frames each renderer draws back to back in its turn of a round, the last one timed
#: (`time_frames`): as the app draws, one renderer's frames in a row. Interleaving 54
#: renderers frame by frame cost every one of them its caches (~40 % on llvmpipe).
BURST = 2
QUICK_FRAMES = 3
SLOPE_RANGE = (1, 10)
#: Timed frames show the swings moving: poses from this far into the simulation on (swings
#: well under way), a 60 fps frame apart, so no frame can reuse the last one's shadows.
START_S = 1.0
FRAME_S = 1.0 / 60.0

Name = TypeVar("Name", bound=Hashable)
#: Each picture feature turned off in turn (render settings changed from the scene's), timed
#: at these light counts beside the default: what the feature costs is the difference.
AA_OFF = "antialiasing (off)"
FEATURES: dict[str, dict[str, Any]] = {
    AA_OFF: {"antialias": Antialias.OFF},
    "tone map (none)": {"tone_map": ToneMap.NONE},
    "sky and ground (solid)": {"sky": SkyMode.SOLID},
}
FEATURE_LIGHTS = (2, 10)


class Method(Enum):
    """The renderers compared: ours with the scene's settings, ours with antialiasing off
    (what the antialiasing costs), and the original design's method."""

    OURS = "ours"
    OURS_AA_OFF = "ours_aa_off"
    ORIGINAL = "original"


@dataclass(frozen=True)
class Row:
    """One light count's medians (and minima) for both methods, in ms: the CSV's columns
    and the Markdown table's, each in its own order."""

    lights: int = column("lights")
    ours_ms: float = column("ours_ms", ".2f", md="ours ms", md_spec=".1f")
    #: The Markdown shows antialiasing's figures beside ours; the CSV has them last.
    aa_off_shown: float = column("", csv=False, md="ours, antialias off ms", md_spec=".1f")
    #: The fraction of our frame that antialiasing costs.
    antialias_share: float = column(
        "", csv=False, md="antialias share", md_spec=".0f", scale=100, suffix=" %"
    )
    original_ms: float = column("original_ms", ".2f", md="original ms", md_spec=".1f")
    speedup: float = column("speedup", ".2f", md="original / ours", md_spec=".1f", suffix="x")
    ours_min_ms: float = column("ours_min_ms", ".2f", md=None)
    original_min_ms: float = column("original_min_ms", ".2f", md=None)
    ours_aa_off_ms: float = column("ours_aa_off_ms", ".2f", md=None)

    @classmethod
    def of(
        cls,
        lights: int,
        ours_ms: float,
        original_ms: float,
        ours_min_ms: float,
        original_min_ms: float,
        ours_aa_off_ms: float = math.nan,
    ) -> Row:
        """A row, its ratios taken from its times."""
        return cls(
            lights=lights,
            ours_ms=ours_ms,
            aa_off_shown=ours_aa_off_ms,
            antialias_share=(ours_ms - ours_aa_off_ms) / ours_ms,
            original_ms=original_ms,
            speedup=original_ms / ours_ms,
            ours_min_ms=ours_min_ms,
            original_min_ms=original_min_ms,
            ours_aa_off_ms=ours_aa_off_ms,
        )

    def ms(self, method: Method) -> float:
        return {
            Method.OURS: self.ours_ms,
            Method.OURS_AA_OFF: self.ours_aa_off_ms,
            Method.ORIGINAL: self.original_ms,
        }[method]


@dataclass(frozen=True)
class FeatureRow:
    """What one feature of the picture costs at a light count: ours with it turned off."""

    feature: str = column("feature")
    lights: int = column("lights")
    ours_ms: float = column("ours ms", ".1f")
    without_ms: float = column("without it ms", ".1f")
    cost_ms: float = column("cost ms", "+.1f")
    share: float = column("share", ".0f", scale=100, suffix=" %")


@dataclass(frozen=True)
class RunInfo:
    """What the tables' captions say about the run."""

    renderer: str
    size: tuple[int, int]
    frames: int
    #: The scene's render settings (shading, PCF taps, map size).
    render: RenderConfig
    antialias: str
    #: `report.host`: the CPUs and the load average over the run.
    host: str


def bench_lights(base: list[DirectionalLight], n: int) -> list[DirectionalLight]:
    """The scene's lights first, then lights on a golden-angle spiral 40-75 deg up."""
    out = [DirectionalLight(_vec3(lt.direction), lt.power, _vec3(lt.color)) for lt in base[:n]]
    for k in range(len(out), n):
        az = k * 2.399963
        el = math.radians(40 + 35 * ((k * 0.618034) % 1))
        d = (-math.cos(el) * math.cos(az), -math.sin(el), -math.cos(el) * math.sin(az))
        tint = (1.0, 0.85 + 0.15 * math.cos(k), 0.8 + 0.2 * math.sin(k))
        out.append(DirectionalLight(d, 0.25, tint))
    return out


class Poses:
    """Every entity's (previous, current) pose at successive frame times (`start` on,
    `step` apart), precomputed so the timed loop never runs physics: `apply(world, k)` puts
    frame k's poses into `world` (which must have `source`'s entities). Stepping `source`'s
    physics is how they are made."""

    def __init__(
        self, source: World, frames: int, start: float = START_S, step: float = FRAME_S
    ) -> None:
        from game.commands.render import Director

        clock = Director(source, 1.0)
        self.frames: list[list[tuple[Pose, Pose]]] = []
        self.alphas: list[float] = []
        for k in range(frames):
            clock.seek(start + k * step)
            self.frames.append(
                [(e.transform.previous.copy(), e.transform.pose.copy()) for e in source.entities]
            )
            self.alphas.append(source.clock.alpha)

    def apply(self, world: World, k: int) -> None:
        k %= len(self.frames)
        for e, (prev, pose) in zip(world.entities, self.frames[k], strict=True):
            e.transform.previous, e.transform.pose = prev.copy(), pose.copy()
        world.clock.alpha = self.alphas[k]

    def player(self, world: World, lights: list[DirectionalLight]) -> Callable[[], None]:
        """Each call puts `world` at the next frame's poses (0, 1, ...), lit by `lights`."""
        frames = itertools.count()

        def next_frame() -> None:
            self.apply(world, next(frames))
            world.lights = lights

        return next_frame


def _vec3(v: tuple[float, float, float]) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def time_frames(
    ctx: moderngl.Context,
    renderers: dict[Name, Callable[[], object]],
    frames: int,
    burst: int = 1,
) -> dict[Name, list[float]]:
    """Each renderer's frame times (ms): `frames` rounds, each drawing with every renderer
    in turn, after one warm-up frame each. With `burst` > 1 a renderer draws that many
    frames back to back in its turn and only the last is timed: as the app draws, one
    renderer's frames in a row, not dozens of renderers' interleaved (which costs a CPU
    rasterizer its caches: 2.7 against 5.6 ms a frame at 64x36)."""
    for draw in renderers.values():
        draw()
        ctx.finish()
    times: dict[Name, list[float]] = {name: [] for name in renderers}
    for _ in range(frames):
        for name, draw in renderers.items():
            for _ in range(burst - 1):
                draw()
            ctx.finish()
            t0 = time.perf_counter()
            draw()
            ctx.finish()
            times[name].append((time.perf_counter() - t0) * 1000.0)
    return times


def slope(xs: list[float], ys: list[float]) -> float:
    """Least-squares slope of ys against xs."""
    return float(np.polyfit(np.asarray(xs, float), np.asarray(ys, float), 1)[0])


def default_world(config: str | Path) -> World:
    return build_world(load_scene(Path(config)))


def run(args: argparse.Namespace) -> int:
    from game.bench.baseline import OriginalRenderer
    from game.bench.baseline.original import max_lights
    from game.systems.render import RenderSystem, create_headless, read_limits

    load_before = os.getloadavg()[0]
    frames = QUICK_FRAMES if args.quick else FRAMES
    world = default_world(args.config)
    base = list(world.lights)
    ctx, fbo = create_headless(SIZE)
    vp = (0, 0, *SIZE)
    most = max_lights(read_limits(ctx))
    counts = [n for n in (QUICK_LIGHTS if args.quick else LIGHTS) if n <= most]
    if most < max(LIGHTS):
        print(f"the original's method needs a texture unit per light: up to {most} lights here")
    light_sets = {n: bench_lights(base, n) for n in counts}
    # One renderer of each kind per light count, so every round can visit every count
    # without reallocating shadow maps: slow drifts of the host's speed then hit all
    # counts and both methods alike instead of biasing the slope.
    renderers: dict[tuple[int, Method], RenderSystem | OriginalRenderer] = {
        (n, method): (OriginalRenderer(ctx) if method is Method.ORIGINAL else RenderSystem(ctx))
        for n in counts
        for method in Method
    }
    poses = Poses(default_world(args.config), frames + 2)

    def job(
        renderer: RenderSystem | OriginalRenderer, n: int, settings: dict[str, Any]
    ) -> Callable[[], object]:
        """One renderer's frames: the next pose each time, `n` lights, the render
        `settings` changed from the scene's for its frame only."""
        next_frame = poses.player(world, light_sets[n])

        def go() -> object:
            next_frame()
            saved = world.render
            world.render = replace(saved, **settings)
            try:
                return renderer.update(world, fbo, vp)
            finally:
                world.render = saved

        return go

    aa_off = FEATURES[AA_OFF]
    draws: dict[tuple[int, Method | str], Callable[[], object]] = {
        (n, method): job(r, n, aa_off if method is Method.OURS_AA_OFF else {})
        for (n, method), r in renderers.items()
    }
    # Antialiasing's cost is the OURS_AA_OFF column's; the other features get renderers.
    feature_renderers = {
        (n, name): RenderSystem(ctx)
        for n in FEATURE_LIGHTS
        if n in counts
        for name in FEATURES
        if name != AA_OFF
    }
    draws.update(
        {(n, name): job(r, n, FEATURES[name]) for (n, name), r in feature_renderers.items()}
    )
    times = time_frames(ctx, draws, frames, BURST)
    features = {key: statistics.median(times[key]) for key in feature_renderers}
    for n in FEATURE_LIGHTS:
        if n in counts:
            features[(n, AA_OFF)] = statistics.median(times[(n, Method.OURS_AA_OFF)])
    antialias = world.render.antialias
    ours = renderers[(counts[0], Method.OURS)]
    assert isinstance(ours, RenderSystem)
    shown_aa = f"{antialias.value} ({ours.antialias.method(antialias).value})"
    rows = []
    for n in counts:
        ours_t, orig_t = times[(n, Method.OURS)], times[(n, Method.ORIGINAL)]
        off_t = times[(n, Method.OURS_AA_OFF)]
        row = Row.of(
            n,
            statistics.median(ours_t),
            statistics.median(orig_t),
            min(ours_t),
            min(orig_t),
            statistics.median(off_t),
        )
        rows.append(row)
        print(
            f"{n:2d} lights: ours {row.ours_ms:7.1f} ms (antialias off {row.ours_aa_off_ms:6.1f})"
            f"   original {row.original_ms:7.1f} ms   x{row.speedup:.1f}",
            flush=True,
        )
    for r in [*renderers.values(), *feature_renderers.values()]:
        r.release()
    info = RunInfo(
        renderer=str(ctx.info.get("GL_RENDERER", "?")),
        size=SIZE,
        frames=frames,
        render=world.render,
        antialias=shown_aa,
        host=report.host(load_before),
    )
    summary = summarise(rows)
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    report.write_csv(out / "lights.csv", Row, rows)
    costs = feature_costs(rows, features)
    (out / "lights.md").write_text(markdown(rows, summary, info, costs), encoding="utf-8")
    plot(rows, out / "lights.png", info)
    for line in summary_lines(summary):
        print(line)
    print(f"wrote {out / 'lights.csv'}, {out / 'lights.md'}, {out / 'lights.png'}")
    return 0


def summarise(rows: list[Row]) -> dict[str, float]:
    by_n = {r.lights: r for r in rows}
    lo, hi = SLOPE_RANGE
    sel = [r for r in rows if lo <= r.lights <= hi]
    out: dict[str, float] = {}
    if len(sel) >= 2:
        xs = [float(r.lights) for r in sel]
        for m in Method:
            ys = [r.ms(m) for r in sel]
            out[f"{m.value}_slope"] = slope(xs, ys)
            out[f"{m.value}_fit_top"] = float(np.polyval(np.polyfit(xs, ys, 1), max(xs)))
    top = max(n for n in by_n if n <= hi)
    if 1 in by_n:
        for m in Method:
            out[f"{m.value}_ratio"] = by_n[top].ms(m) / by_n[1].ms(m)
    out["top"] = top
    out["speedup_top"] = by_n[top].speedup
    for n in (2, top):
        if n in by_n and math.isfinite(by_n[n].ours_aa_off_ms):
            out[f"aa_share_{n}"] = by_n[n].antialias_share
    return out


def summary_lines(s: dict[str, float]) -> list[str]:
    top = int(s["top"])
    lines = []
    if "ours_slope" in s:
        lines.append(
            f"per-light slope (least squares, 1..{top}): ours {s['ours_slope']:.2f} ms, "
            f"original {s['original_slope']:.2f} ms"
        )
    if "ours_ratio" in s:
        lines.append(
            f"{top}-light / 1-light time: ours {s['ours_ratio']:.1f}x, original "
            f"{s['original_ratio']:.1f}x"
        )
    lines.append(f"original / ours at {top} lights: {s['speedup_top']:.1f}x")
    for n in (2, top):
        if f"aa_share_{n}" in s:
            lines.append(
                f"antialiasing at {n} lights: {100 * s[f'aa_share_{n}']:.0f} % of the frame"
            )
    if "ours_fit_top" in s:
        lines.append(
            f"original / ours at {top} lights from the least-squares lines (less "
            f"noisy than one row): {s['original_fit_top'] / s['ours_fit_top']:.1f}x"
        )
    return lines


def feature_costs(rows: list[Row], features: dict[tuple[int, str], float]) -> list[FeatureRow]:
    """Each feature's row at each light count timed, from the medians."""
    by_n = {r.lights: r for r in rows}
    return [
        FeatureRow(name, n, whole, ms, whole - ms, (whole - ms) / whole)
        for (n, name), ms in sorted(features.items())
        if n in by_n
        for whole in (by_n[n].ours_ms,)
    ]


def markdown(
    rows: list[Row],
    s: dict[str, float],
    info: RunInfo,
    costs: Sequence[FeatureRow] = (),
) -> str:
    lines = [
        f"Frame time against lights: {info.renderer}, {info.size[0]}x{info.size[1]}"
        f" offscreen, default scene, shading {info.render.shading}, {info.render.pcf}-tap PCF, "
        f"antialias {info.antialias}, "
        f"{info.render.shadow_map_size}^2 maps, swings moving (each frame the next pose, "
        "1/60 s apart); "
        f"median of {info.frames} rounds; in each round every light count with every renderer "
        f"takes a turn of {BURST} frames back to back, the last one timed, "
        "ctx.finish() inside the timing. "
        f"{info.host} (other work on the machine slows both "
        "renderers alike; the ratio is the robust figure).",
        "",
        *report.markdown_table(Row, rows),
        "",
    ]
    lines += [f"- {x}" for x in summary_lines(s)]
    if costs:
        lines += [
            "",
            "What each feature of the default picture costs: ours with that one feature "
            "turned off (the setting in brackets), timed in the same rounds.",
            "",
            *report.markdown_table(FeatureRow, costs),
        ]
    return "\n".join(lines) + "\n"


def plot(rows: list[Row], path: Path, info: RunInfo, size: tuple[int, int] = (760, 460)) -> None:
    """A line chart of both renderers' frame time against lights, drawn with Pillow."""
    from PIL import Image, ImageDraw

    w, h = size
    left, right, top, bottom = 70, 20, 40, 55
    img = Image.new("RGB", size, (255, 255, 255))
    dr = ImageDraw.Draw(img)
    xs = [r.lights for r in rows]
    ymax = max(max(r.original_ms, r.ours_ms) for r in rows) * 1.08
    xmin, xmax = min(xs), max(max(xs), min(xs) + 1)

    def pt(x: float, y: float) -> tuple[float, float]:
        return (
            left + (x - xmin) / (xmax - xmin) * (w - left - right),
            h - bottom - y / ymax * (h - top - bottom),
        )

    step = _nice_step(ymax)
    y = 0.0
    while y <= ymax:
        a, b = pt(xmin, y), pt(xmax, y)
        dr.line([a, b], fill=(225, 225, 225))
        dr.text((8, a[1] - 6), f"{y:g}", fill=(60, 60, 60))
        y += step
    for x in xs:
        p = pt(x, 0)
        dr.text((p[0] - 4, h - bottom + 6), str(x), fill=(60, 60, 60))
    for ms, label in ((1000 / 60, "60 fps"), (1000 / 30, "30 fps")):
        if ms < ymax:
            a, b = pt(xmin, ms), pt(xmax, ms)
            for x0 in range(int(a[0]), int(b[0]), 12):
                dr.line([(x0, a[1]), (min(x0 + 6, b[0]), a[1])], fill=(120, 160, 120))
            dr.text((b[0] - 44, a[1] - 14), label, fill=(80, 130, 80))
    dr.line([pt(xmin, 0), pt(xmax, 0)], fill=(0, 0, 0))
    dr.line([pt(xmin, 0), pt(xmin, ymax)], fill=(0, 0, 0))
    for k, (method, colour, label) in enumerate(
        (
            (Method.ORIGINAL, (200, 60, 40), "original method"),
            (Method.OURS, (30, 100, 200), "this renderer"),
            (Method.OURS_AA_OFF, (120, 170, 230), "this renderer, antialias off"),
        )
    ):
        pts = [pt(r.lights, r.ms(method)) for r in rows]
        dr.line(pts, fill=colour, width=3)
        for p in pts:
            dr.ellipse([p[0] - 3, p[1] - 3, p[0] + 3, p[1] + 3], fill=colour)
        ly = top + 18 * k
        dr.line([(left + 20, ly + 6), (left + 50, ly + 6)], fill=colour, width=3)
        dr.text((left + 58, ly), label, fill=(0, 0, 0))
    dr.text(
        (left, 10),
        f"frame time (ms, median) vs lights - {info.renderer}, {info.size[0]}x{info.size[1]}",
        fill=(0, 0, 0),
    )
    dr.text((w // 2 - 30, h - 22), "lights", fill=(0, 0, 0))
    img.save(path, compress_level=6)


def _nice_step(span: float) -> float:
    raw = span / 6
    mag: float = 10 ** math.floor(math.log10(raw))
    return next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
