"""`swingball bench overhead`: frame time against lights, read against the fill-rate floor.

The default scene at a tiny picture (64x36, where pixel shading is nearly free and what is
left is the per-light passes and the work around them) and at 1280x720, 1..MAX_LIGHTS lights
(as `bench lights`). Three ways of drawing it, in rotation with each other and with the
floor's passes in one run: this renderer while the swings move (every frame a new pose from
the physics, precomputed, so shadows must be redrawn), this renderer on a still scene (what
is unchanged since the last frame is reused), and the original's method on the moving scene
(it reuses nothing, so still or moving costs it the same). ctx.finish() inside every timing.

The floor (`fill_rate.py`) is the least a frame of this picture needs on this machine: a
trivial full-screen pass, plus one hardware-compare tap per PCF tap for every covered pixel
(the floor's top reads one texture whatever the light count, every object pixel one per
light), plus per light one depth-map clear and one depth pass of the scene's casters (on a
CPU rasterizer each triangle's setup costs the drawing thread, whatever it covers). Each
row's distance from it is frame / floor.
The read-back of a finished frame is timed the same way: RGB read and flip copy (the old
read_pixels) against the RGBA read flipped by a view (read_pixels now).

In the same rotation: the moving frame broken down per pass (each pass between two
ctx.finish(), PASSES), and the steps that cut the moving frame, each timed against the
renderer with it undone (`step_renderers`: the before of each kept here, beside the bench,
not in the renderer).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Any

import moderngl
import numpy as np

from game.bench import report
from game.bench.lights import START_S, Poses, bench_lights, slope, time_frames
from game.bench.report import column
from game.config.loader import load_scene
from game.config.schema import MAX_LIGHTS, RenderConfig
from game.world.build import build_world
from game.world.components import DirectionalLight
from game.world.world import World

if TYPE_CHECKING:
    from game.systems.render import RenderSystem
    from game.systems.render.meshes import GpuMesh

SIZES = [(64, 36), (1280, 720)]
LIGHTS = list(range(1, MAX_LIGHTS + 1))
QUICK_LIGHTS = [1, 4]
FRAMES = {(64, 36): 31, (1280, 720): 11}
QUICK_FRAMES = 2
#: Frames each job draws back to back in its turn of a round, the last one timed
#: (`time_frames`): the app draws one renderer's frames in a row.
BURST = {(64, 36): 3, (1280, 720): 2}
#: 1280x720 read-backs timed per round (each a few tenths of a millisecond).
READS = 5
#: Light counts the moving frame is broken down per pass at, and the steps are timed at.
PASS_LIGHTS = (1, 2, 16)
STEP_LIGHTS = (2, 16)
#: The passes timed apart (finish()-bracketed), as (label, renderer attribute, method).
PASSES = (
    ("depth maps", "shadows", "update"),
    ("floor light map", "light_map", "update"),
    ("main pass", "scene", "draw"),
    ("sky", "sky", "draw"),
    ("antialiasing", "antialias", "end"),
)
OTHER = "rest (CPU work, state, upload)"
PASS_LABELS = tuple(label for label, _, _ in PASSES)


class Method(Enum):
    """The ways the scene is drawn."""

    MOVING = "ours, moving"
    STILL = "ours, still"
    ORIGINAL = "original, moving"


@dataclass(frozen=True)
class Floor:
    """The fill-rate floor's parts at one picture size (ms) and the picture's pixels."""

    screen_ms: float
    tap_ns: float
    clear_ms: float
    floor_pixels: int
    object_pixels: int
    pcf: int
    #: One light's casters drawn once into a depth map, beyond its clear (ms), and their
    #: triangles.
    caster_ms: float = 0.0
    caster_triangles: int = 0

    def ms(self, lights: int) -> float:
        taps = self.pcf * (self.floor_pixels + lights * self.object_pixels)
        per_light = self.clear_ms + self.caster_ms
        return self.screen_ms + taps * self.tap_ns * 1e-6 + lights * per_light


@dataclass(frozen=True)
class Row:
    """One picture size and light count: each method's median frame and the floor (ms)."""

    width: int = column("width", md=None)
    height: int = column("height", md=None)
    lights: int = column("lights")
    moving_ms: float = column("moving_ms", ".3f", md=f"{Method.MOVING.value} ms", md_spec=".2f")
    still_ms: float = column("still_ms", ".3f", md=f"{Method.STILL.value} ms", md_spec=".2f")
    original_ms: float = column(
        "original_ms", ".3f", md=f"{Method.ORIGINAL.value} ms", md_spec=".2f"
    )
    floor_ms: float = column("floor_ms", ".3f", md="floor ms", md_spec=".2f")
    moving_over_floor: float = column(
        "moving_over_floor", ".2f", md=f"{Method.MOVING.value} / floor", md_spec=".1f", suffix="x"
    )
    still_over_floor: float = column(
        "still_over_floor", ".2f", md=f"{Method.STILL.value} / floor", md_spec=".1f", suffix="x"
    )
    original_over_floor: float = column(
        "original_over_floor",
        ".2f",
        md=f"{Method.ORIGINAL.value} / floor",
        md_spec=".1f",
        suffix="x",
    )

    @classmethod
    def of(cls, size: tuple[int, int], lights: int, ms: dict[Method, float], floor: float) -> Row:
        """A row, each frame's distance from the floor taken from its times."""
        moving, still, original = (ms[m] for m in Method)
        return cls(
            *size,
            lights,
            moving,
            still,
            original,
            floor,
            moving / floor,
            still / floor,
            original / floor,
        )

    @property
    def size(self) -> tuple[int, int]:
        return (self.width, self.height)

    @property
    def ms(self) -> dict[Method, float]:
        return dict(zip(Method, (self.moving_ms, self.still_ms, self.original_ms), strict=True))

    def over_floor(self, method: Method) -> float:
        return self.ms[method] / self.floor_ms


def run(args: argparse.Namespace) -> int:
    from game.bench.baseline.original import max_lights
    from game.systems.render import create_headless, read_limits
    from game.systems.render.context import offscreen_framebuffer

    load_before = os.getloadavg()[0]
    world = build_world(load_scene(Path(args.config)))
    base = list(world.lights)
    ctx, big = create_headless(SIZES[-1])
    targets = {SIZES[-1]: big}
    for size in SIZES[:-1]:
        targets[size] = offscreen_framebuffer(ctx, size)
    most = max_lights(read_limits(ctx))
    counts = [n for n in (QUICK_LIGHTS if args.quick else LIGHTS) if n <= most]
    rounds = {s: QUICK_FRAMES if args.quick else FRAMES[s] for s in SIZES}
    poses = Poses(build_world(load_scene(Path(args.config))), max(rounds.values()) + 2)
    light_sets = {n: bench_lights(base, n) for n in counts}
    rows: list[Row] = []
    floors: dict[tuple[int, int], Floor] = {}
    reads: dict[str, float] = {}
    breakdown: list[PassRow] = []
    steps: list[StepRow] = []
    for size in SIZES:
        med, floors[size] = measure(
            ctx, targets[size], world, poses, light_sets, rounds[size], size == SIZES[-1]
        )
        breakdown += pass_rows(med, size)
        steps += step_rows(med, size)
        for n in counts:
            row = Row.of(size, n, {m: med[(n, m)] for m in Method}, floors[size].ms(n))
            rows.append(row)
            print(
                f"{size[0]}x{size[1]} {n:2d} lights: "
                + "   ".join(f"{m.value} {row.ms[m]:6.2f} ms" for m in Method)
                + f"   floor {row.floor_ms:5.2f} ms",
                flush=True,
            )
        reads.update({name: med[name] / READS for name in READ_NAMES if name in med})
    for fbo in targets.values():
        fbo.release()
    info = RunInfo(
        renderer=str(ctx.info.get("GL_RENDERER", "?")),
        rounds=rounds,
        render=world.render,
        host=report.host(load_before),
    )
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    report.write_csv(out / "overhead.csv", Row, rows)
    (out / "overhead.md").write_text(
        markdown(rows, floors, reads, info, breakdown, steps), encoding="utf-8"
    )
    for line in summary_lines(rows, floors, reads):
        print(line)
    for line in pass_lines(breakdown) + step_lines(steps):
        print(line)
    print(f"wrote {out / 'overhead.csv'}, {out / 'overhead.md'}")
    return 0


def measure(
    ctx: moderngl.Context,
    fbo: moderngl.Framebuffer,
    world: World,
    poses: Poses,
    light_sets: dict[int, list[DirectionalLight]],
    rounds: int,
    reads: bool,
) -> tuple[dict[object, float], Floor]:
    """Median ms of every (lights, method) frame, floor pass and (if `reads`) read-back at
    `fbo`'s size, all in rotation; and the floor they give."""
    from game.bench.baseline import OriginalRenderer
    from game.systems.render import RenderSystem

    vp = (0, 0, *fbo.size)
    renderers: dict[tuple[int, Method], RenderSystem | OriginalRenderer] = {
        (n, m): (OriginalRenderer(ctx) if m is Method.ORIGINAL else RenderSystem(ctx))
        for n in light_sets
        for m in Method
    }
    frame_of = dict.fromkeys(renderers, 0)

    def draw(key: tuple[int, Method]) -> Callable[[], None]:
        def go() -> None:
            # The still scene is frame 0's poses; a moving one steps a frame each time.
            poses.apply(world, 0 if key[1] is Method.STILL else frame_of[key])
            frame_of[key] += 1
            world.lights = light_sets[key[0]]
            renderers[key].update(world, fbo, vp)

        return go

    probe = FloorProbe(ctx, fbo, world)
    jobs: dict[object, Callable[[], object]] = {key: draw(key) for key in renderers}
    jobs.update(probe.jobs)
    if reads:
        jobs.update(read_jobs(fbo, vp))
    with step_renderers(ctx) as steps:
        passes = PassJobs(ctx, fbo, world, poses, light_sets, steps)
        jobs.update(passes.jobs)
        try:
            times = time_frames(ctx, jobs, rounds, BURST[fbo.size])
            med = {k: statistics.median(v) for k, v in times.items()}
            med.update(passes.medians())
            poses.apply(world, 0)
            return med, probe.floor(med, world)
        finally:
            probe.release()
            passes.release()
            for r in renderers.values():
                r.release()


#: The display transform's sRGB encode before the polynomial (shaders/output.glsl): the
#: "before" of that step, put back into a copy of the shaders for the steps table.
POW_ENCODE = """vec3 srgb_encode(vec3 c) {
    vec3 hi = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
    return mix(hi, c * 12.92, lessThanEqual(c, vec3(0.0031308)));
}"""
ENCODE = re.compile(r"vec3 srgb_encode\(vec3 c\) \{.*?\n\}", re.S)


@dataclass(frozen=True)
class Step:
    """One change measured by undoing it: `make(ctx)` builds the renderer as it was
    before the change and every change listed above it."""

    name: str
    make: Callable[[moderngl.Context], RenderSystem]


@contextmanager
def step_renderers(ctx: moderngl.Context) -> Iterator[list[Step]]:
    """The renderer as it is, then with each change undone in turn (newest first), so
    that each step's before and after are neighbours; the shader copies live while the
    context manager is open."""
    from game import SHADERS_DIR
    from game.systems.render import RenderSystem
    from game.systems.render import scene as scene_module

    folder = Path(tempfile.mkdtemp(prefix="swingball-steps-"))
    try:
        # The display transform's encode as pow().
        pow_shaders = folder / "pow"
        shutil.copytree(SHADERS_DIR, pow_shaders)
        out = pow_shaders / "output.glsl"
        text, found = ENCODE.subn(POW_ENCODE, out.read_text(encoding="utf-8"), count=1)
        assert found == 1, "shaders/output.glsl has no srgb_encode to replace"
        out.write_text(text, encoding="utf-8")

        def current(ctx: moderngl.Context) -> RenderSystem:
            return RenderSystem(ctx)

        def four_taps(ctx: moderngl.Context, gpu_textures: bool = False) -> RenderSystem:
            if gpu_textures:  # sRGB, trilinear albedo, as on a GPU
                real = getattr(scene_module, "cpu_rasterizer")  # noqa: B009
                setattr(scene_module, "cpu_rasterizer", lambda ctx: False)  # noqa: B010
                try:
                    rs = RenderSystem(ctx)
                finally:
                    setattr(scene_module, "cpu_rasterizer", real)  # noqa: B010
            else:
                rs = RenderSystem(ctx)
            # Never prefiltered: the floor takes its taps on the map itself.
            light_map = rs.light_map
            setattr(light_map, "prefilter", lambda pcf: setattr(light_map, "prefiltered", False))  # noqa: B010
            return rs

        def gpu_textures(ctx: moderngl.Context) -> RenderSystem:
            return four_taps(ctx, gpu_textures=True)

        def floor_first(ctx: moderngl.Context) -> RenderSystem:
            rs = gpu_textures(ctx)
            parts = rs._main_parts

            def first(*args: Any) -> Any:
                drawn = parts(*args)
                return [p for p in drawn if p.item.floor] + [p for p in drawn if not p.item.floor]

            setattr(rs, "_main_parts", first)  # noqa: B010
            return rs

        def pow_encode(ctx: moderngl.Context) -> RenderSystem:
            rs = floor_first(ctx)
            rs.scene.programs._folder = pow_shaders
            return rs

        yield [
            Step("now", current),
            Step("floor light map prefiltered for the floor's taps: one tap, not four", four_taps),
            Step(
                "albedo on a CPU rasterizer: display values, nearer mip level, decoded after "
                "filtering (not sRGB, trilinear)",
                gpu_textures,
            ),
            Step("the floor drawn after the objects (early depth test), not first", floor_first),
            Step("sRGB encode as a polynomial in c^(1/4), not pow()", pow_encode),
        ]
    finally:
        shutil.rmtree(folder, ignore_errors=True)


class PassJobs:
    """Moving frames of the renderer broken down per pass (each pass bracketed by
    ctx.finish(), so passes do not overlap the CPU work between them as in a plain frame),
    and moving frames of each step's renderers: jobs for `time_frames` in its rotation."""

    def __init__(
        self,
        ctx: moderngl.Context,
        fbo: moderngl.Framebuffer,
        world: World,
        poses: Poses,
        light_sets: dict[int, list[DirectionalLight]],
        steps: list[Step],
    ) -> None:
        self.ctx = ctx
        self._renderers: list[RenderSystem] = []
        self._samples: dict[object, list[float]] = {}
        #: The frame being drawn's ms per pass.
        self._current: dict[str, float] = {}
        self.jobs: dict[object, Callable[[], object]] = {}
        counts = sorted(light_sets)
        pass_counts = [n for n in PASS_LIGHTS if n in light_sets]
        if len(pass_counts) < 2:  # (the quick run's light counts)
            pass_counts = counts
        step_counts = [n for n in STEP_LIGHTS if n in light_sets] or counts[-1:]
        for n in pass_counts:
            rs = steps[0].make(ctx)
            self._time_passes(rs)
            self.jobs[("passes", n)] = self._frame(rs, fbo, world, poses, light_sets[n], n)
        for step in steps:
            for n in step_counts:
                rs = step.make(ctx)
                self.jobs[("step", step.name, n)] = self._frame(
                    rs, fbo, world, poses, light_sets[n], None
                )

    def _frame(
        self,
        rs: RenderSystem,
        fbo: moderngl.Framebuffer,
        world: World,
        poses: Poses,
        lights: list[DirectionalLight],
        passes: int | None,
    ) -> Callable[[], None]:
        self._renderers.append(rs)
        vp = (0, 0, *fbo.size)
        frame = [0]

        def go() -> None:
            poses.apply(world, frame[0])
            frame[0] += 1
            world.lights = lights
            if passes is None:
                rs.update(world, fbo, vp)
                return
            self._current = {label: 0.0 for label, _, _ in PASSES}
            self.ctx.finish()
            t0 = time.perf_counter()
            rs.update(world, fbo, vp)
            self.ctx.finish()
            frame_ms = (time.perf_counter() - t0) * 1000.0
            self._samples.setdefault(("frame", passes), []).append(frame_ms)
            for label, ms in self._current.items():
                self._samples.setdefault(("pass", passes, label), []).append(ms)
            rest = frame_ms - sum(self._current.values())
            self._samples.setdefault(("pass", passes, OTHER), []).append(rest)

        return go

    def _time_passes(self, rs: RenderSystem) -> None:
        """Wrap the renderer's pass methods in finish()-bracketed timers."""
        ctx = self.ctx
        for label, attr, name in PASSES:
            owner = getattr(rs, attr)
            method = getattr(owner, name)

            def timed(*a: object, _m: Callable[..., object] = method, _l: str = label) -> object:
                ctx.finish()
                t0 = time.perf_counter()
                out = _m(*a)
                ctx.finish()
                self._current[_l] += (time.perf_counter() - t0) * 1000.0
                return out

            setattr(owner, name, timed)

    def medians(self) -> dict[object, float]:
        """Median ms of each pass and of the frames they are part of (every frame drawn,
        the bursts' first ones too, each timed the same way)."""
        return {k: statistics.median(v) for k, v in self._samples.items()}

    def release(self) -> None:
        for rs in self._renderers:
            rs.release()


def _picture(size: tuple[int, int]) -> str:
    return f"{size[0]}x{size[1]}"


@dataclass(frozen=True)
class PassRow:
    """One light count's moving frame and its passes (ms, finish()-bracketed), a field a
    pass in the order of PASSES."""

    picture: str = column("size")
    lights: int = column("lights")
    frame_ms: float = column("frame ms", ".2f")
    depth_maps_ms: float = column(PASSES[0][0], ".2f")
    floor_light_map_ms: float = column(PASSES[1][0], ".2f")
    main_pass_ms: float = column(PASSES[2][0], ".2f")
    sky_ms: float = column(PASSES[3][0], ".2f")
    antialiasing_ms: float = column(PASSES[4][0], ".2f")
    #: The frame less its timed passes (the median of each frame's rest).
    rest_ms: float = column(OTHER, ".2f")

    @classmethod
    def of(
        cls, picture: str, lights: int, frame: float, passes: list[float], rest: float
    ) -> PassRow:
        """A row from the passes' times in the order of PASSES."""
        depth, light_map, main, sky, antialias = passes
        return cls(picture, lights, frame, depth, light_map, main, sky, antialias, rest)

    @property
    def passes(self) -> dict[str, float]:
        """Each pass's time by its label."""
        return dict(zip(PASS_LABELS, self.pass_times, strict=True))

    @property
    def pass_times(self) -> tuple[float, ...]:
        return (
            self.depth_maps_ms,
            self.floor_light_map_ms,
            self.main_pass_ms,
            self.sky_ms,
            self.antialiasing_ms,
        )


@dataclass(frozen=True)
class StepRow:
    """One change's moving frame before and after it (ms), measured side by side."""

    step: str = column("step")
    picture: str = column("size")
    lights: int = column("lights")
    before_ms: float = column("before ms", ".2f")
    after_ms: float = column("after ms", ".2f")
    ratio: float = column("after / before", ".2f")

    @classmethod
    def of(
        cls, size: tuple[int, int], step: str, lights: int, before: float, after: float
    ) -> StepRow:
        return cls(step, _picture(size), lights, before, after, after / before)


def pass_rows(med: dict[object, float], size: tuple[int, int]) -> list[PassRow]:
    counts = sorted(k[1] for k in med if isinstance(k, tuple) and k[:1] == ("passes",))
    return [
        PassRow.of(
            _picture(size),
            n,
            med[("frame", n)],
            [med[("pass", n, label)] for label in PASS_LABELS],
            med[("pass", n, OTHER)],
        )
        for n in counts
    ]


def step_rows(med: dict[object, float], size: tuple[int, int]) -> list[StepRow]:
    """Each step's before (its renderer) against its after (the one listed above it)."""
    names: list[str] = []
    for k in med:
        if isinstance(k, tuple) and k[:1] == ("step",) and k[1] not in names:
            names.append(k[1])
    counts = sorted({k[2] for k in med if isinstance(k, tuple) and k[:1] == ("step",)})
    return [
        StepRow.of(size, names[i], n, med[("step", names[i], n)], med[("step", names[i - 1], n)])
        for i in range(1, len(names))
        for n in counts
    ]


def pass_lines(rows: list[PassRow]) -> list[str]:
    """Per size: each pass's ms per added light between the fewest and most lights."""
    lines = []
    for size in SIZES:
        sel = [r for r in rows if r.picture == _picture(size)]
        if len(sel) < 2:
            continue
        lo, hi = sel[0], sel[-1]
        span = hi.lights - lo.lights
        parts = {
            **{k: hi.passes[k] - lo.passes[k] for k in hi.passes},
            OTHER: hi.rest_ms - lo.rest_ms,
        }
        lines.append(
            f"{size[0]}x{size[1]}: moving, ms per added light per pass ({lo.lights}..{hi.lights}): "
            + ", ".join(f"{k} {v / span:.3f}" for k, v in parts.items())
            + f"; frame {(hi.frame_ms - lo.frame_ms) / span:.3f}"
        )
    return lines


def step_lines(rows: list[StepRow]) -> list[str]:
    return [
        f"{r.picture} {r.lights} lights, {r.step}: {r.before_ms:.2f} -> "
        f"{r.after_ms:.2f} ms ({r.after_ms / r.before_ms - 1:+.0%})"
        for r in rows
    ]


@dataclass(frozen=True)
class RunInfo:
    renderer: str
    rounds: dict[tuple[int, int], int]
    #: The scene's render settings (shading, PCF taps, map size).
    render: RenderConfig
    #: `report.host`: the CPUs and the load average over the run.
    host: str


#: How many depth clears one timing of the clear probe makes (one alone is mostly the
#: finish() round trip).
CLEARS = 16


class FloorProbe:
    """The fill-rate passes as jobs for `time_frames`, and the floor they add up to."""

    def __init__(self, ctx: moderngl.Context, fbo: moderngl.Framebuffer, world: World) -> None:
        from game.bench.fill_rate import FillRate
        from game.systems.render.shadows import light_directions

        size = world.render.shadow_map_size
        self.fill = FillRate(ctx, size, CLEARS)
        first = light_directions(world.lights[:1])[0]
        self.fill.set_casters(shadow_casters(ctx, world), first, size)
        self.fbo = fbo
        self.jobs: dict[object, Callable[[], object]] = {
            "floor: screen": lambda: self.fill.screen(fbo),
            "floor: tap": lambda: self.fill.tap(fbo),
            "floor: clears": lambda: self.fill.clear_depth(),
            "floor: caster passes": lambda: self.fill.caster_passes(),
        }

    def floor(self, med: dict[object, float], world: World) -> Floor:
        """The floor from the passes' median times and the pixels `world` covers."""
        floor_px, object_px = covered_pixels(world, self.fbo)
        w, h = self.fbo.size
        tap_ns = max(med["floor: tap"] - med["floor: screen"], 0.0) / (w * h) * 1e6
        return Floor(
            screen_ms=med["floor: screen"],
            tap_ns=tap_ns,
            clear_ms=med["floor: clears"] / CLEARS,
            floor_pixels=floor_px,
            object_pixels=object_px,
            pcf=world.render.pcf,
            caster_ms=max(med["floor: caster passes"] - med["floor: clears"], 0.0) / CLEARS,
            caster_triangles=self.fill.caster_triangles,
        )

    def release(self) -> None:
        self.fill.release()


def shadow_casters(ctx: moderngl.Context, world: World) -> list[tuple[GpuMesh, np.ndarray]]:
    """The casters (mesh, model) the renderer's shadow passes draw for `world`: their
    low-poly variants (CPU-side data, which outlives the renderer that loaded them)."""
    from game.systems.render import RenderSystem
    from game.systems.render.modes import MeshDetail

    rs = RenderSystem(ctx)
    try:
        items, _ = rs.scene.items(world)
        return [(rs.meshes.of(it, MeshDetail.CASTER), it.model) for it in items if it.caster]
    finally:
        rs.release()


def covered_pixels(world: World, fbo: moderngl.Framebuffer) -> tuple[int, int]:
    """(floor-top pixels, object pixels) of `world`'s picture in `fbo`: the depth buffer
    unprojected, floor top within a millimetre of its plane, objects above it."""
    from game.bench.shadow_truth import read_depth, unproject
    from game.systems.render import RenderSystem
    from game.systems.render.camera import look_at, perspective
    from game.systems.render.items import build_items
    from game.systems.render.scene import FAR, NEAR

    vp = (0, 0, *fbo.size)
    rs = RenderSystem(fbo.ctx)
    try:
        rs.update(world, fbo, vp)
        depth = read_depth(fbo, vp)
    finally:
        rs.release()
    cam = world.camera
    pts = unproject(
        depth,
        perspective(cam.cfg.fov_y, vp[2] / vp[3], NEAR, FAR)
        @ look_at(cam.position, cam.target, cam.up),
    )
    covered = depth < 1.0
    _, plane = build_items(world)
    floor_y = plane.y if plane is not None else -np.inf
    top = covered & (np.abs(pts[..., 1] - floor_y) < 1e-3)
    objects = covered & (pts[..., 1] > floor_y + 1e-3)
    return int(top.sum()), int(objects.sum())


READ_NAMES = ("read: RGB + flip copy", "read: RGBA, flipped view")


def read_jobs(
    fbo: moderngl.Framebuffer, vp: tuple[int, int, int, int]
) -> dict[object, Callable[[], object]]:
    """The old read_pixels (RGB, then a copy to flip) and the new one, READS times each."""
    from game.systems.render import read_pixels

    def old() -> None:
        for _ in range(READS):
            raw = fbo.read(viewport=vp, components=3, alignment=1)
            img = np.frombuffer(raw, dtype=np.uint8).reshape(vp[3], vp[2], 3)
            np.ascontiguousarray(img[::-1])

    def new() -> None:
        for _ in range(READS):
            read_pixels(fbo, vp)

    return {READ_NAMES[0]: old, READ_NAMES[1]: new}


def fits(rows: list[Row], size: tuple[int, int]) -> dict[str, float]:
    """Least-squares slopes (ms per added light) over the rows of one size."""
    sel = [r for r in rows if r.size == size]
    if len(sel) < 2:
        return {}
    xs = [float(r.lights) for r in sel]
    out = {m.value: slope(xs, [r.ms[m] for r in sel]) for m in Method}
    out["floor"] = slope(xs, [r.floor_ms for r in sel])
    return out


def summary_lines(
    rows: list[Row], floors: dict[tuple[int, int], Floor], reads: dict[str, float]
) -> list[str]:
    lines = []
    for size in SIZES:
        sel = [r for r in rows if r.size == size]
        if not sel:
            continue
        tag = f"{size[0]}x{size[1]}"
        f = fits(rows, size)
        if f:
            lo, hi = sel[0].lights, sel[-1].lights
            lines.append(
                f"{tag}: ms per added light (least squares, {lo}..{hi}): "
                + ", ".join(f"{k} {v:.3f}" for k, v in f.items())
            )
        top = sel[-1]
        lines.append(
            f"{tag}: {top.lights} lights: "
            + ", ".join(f"{m.value} {top.ms[m]:.2f} ms" for m in Method)
            + f", floor {top.floor_ms:.2f} ms"
        )
        lines.append(
            f"{tag}: most frame / floor over the light counts: "
            + ", ".join(f"{m.value} {max(r.over_floor(m) for r in sel):.1f}x" for m in Method)
        )
        fl = floors[size]
        lines.append(
            f"{tag}: floor parts: full-screen pass {fl.screen_ms:.3f} ms, one shadow tap "
            f"{fl.tap_ns:.2f} ns a pixel, depth clear {fl.clear_ms:.3f} ms, casters' depth pass "
            f"{fl.caster_ms:.3f} ms ({fl.caster_triangles} triangles); "
            f"{fl.floor_pixels} floor-top and {fl.object_pixels} object pixels, {fl.pcf} taps"
        )
    if reads:
        lines.append(
            "1280x720 read-back: "
            + ", ".join(f"{k.removeprefix('read: ')} {v:.2f} ms" for k, v in reads.items())
        )
    return lines


def markdown(
    rows: list[Row],
    floors: dict[tuple[int, int], Floor],
    reads: dict[str, float],
    info: RunInfo,
    breakdown: list[PassRow] | None = None,
    steps: list[StepRow] | None = None,
) -> str:
    rounds = ", ".join(
        f"{s[0]}x{s[1]}: {n}, {BURST[s]} frames a turn" for s, n in info.rounds.items()
    )
    lines = [
        f"Per-light overhead: {info.renderer}, default scene, shading {info.render.shading}, "
        f"{info.render.pcf}-tap PCF, {info.render.shadow_map_size}^2 maps. "
        f"Median of rounds ({rounds}): in "
        "each round every light count with every method and each floor pass takes a turn, "
        "drawing that many frames back to back of which the last is timed, as the app "
        "draws one renderer's frames in a row; "
        "ctx.finish() inside every timing. *Moving*: each frame the next pose of the swings "
        f"(precomputed physics, {START_S:g} s on, 1/60 s apart); *still*: the same pose every "
        "frame. Floor: full-screen pass + one shadow tap per PCF tap of every covered pixel "
        "(floor top once, objects once per light) + per light one depth-map clear and one "
        "depth pass of the scene's casters (the triangles any shadow-map method draws from "
        f"each light), each measured in the same run. {info.host}.",
        "",
    ]
    for size in SIZES:
        sel = [r for r in rows if r.size == size]
        if not sel:
            continue
        lines += [f"**{size[0]}x{size[1]}**", "", *report.markdown_table(Row, sel), ""]
    lines += [f"- {x}" for x in summary_lines(rows, floors, reads)]
    if breakdown:
        lines += [
            "",
            "**Moving frame per pass** (ctx.finish() before and after each pass, so a pass "
            "does not overlap the CPU work around it as in a plain frame: the frame is longer "
            "than the table's above; in the same rotation)",
            "",
            *report.markdown_table(PassRow, breakdown),
        ]
        lines += ["", *(f"- {x}" for x in pass_lines(breakdown))]
    if steps:
        lines += [
            "",
            "**Steps** (moving frames; each step's before is the renderer with that change "
            "and the ones below it undone, its after the one with them kept; all in the same "
            "rotation)",
            "",
            *report.markdown_table(StepRow, steps),
        ]
    return "\n".join(lines) + "\n"
