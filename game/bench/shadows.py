"""`swingball bench shadows`: frame time beside shadow error, for each map size and PCF setting.

Time: the default scene at 1280x720 with its own lights, the swings moving from SIM_TIME on
(a 60 fps frame apart), every setting timed in rotation (ctx.finish() inside). Error: the
scene lit by its first light alone (flat shading, so a planar receiver's normal is exact),
each floor and board-top pixel unprojected through the depth buffer and classified as
shadowed from its colour (the Phong formula gives its lit and its unlit value); the truth
casts a ray from the point toward the light against the full-detail meshes (trimesh).
Reported: mismatched pixels over all receiver pixels, and over those outside a one-texel
penumbra band (points whose truth changes within one texel). And for the board tops: each
pixel's visibility against the truth averaged over SUPERSAMPLE^2 rays through it, what a
camera records there. Where a top is seen nearly edge-on a pixel covers a long strip of
it, and the pixel-centre truth counts a sub-pixel shadow line's rows of dots as right.
"""

from __future__ import annotations

import argparse
import os
import statistics
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import moderngl
import numpy as np
from numpy.typing import NDArray

from game.bench import report
from game.bench.floor_paths import FloorPathRenderer, FloorShadows
from game.bench.lights import Poses, time_frames
from game.bench.report import column
from game.config.loader import load_scene
from game.config.schema import Antialias, ShadingMode, ToneMap
from game.config.schema import MaterialConfig as Material
from game.systems.render.colour import srgb_to_linear
from game.world.build import build_world
from game.world.components import EntityKind
from game.world.world import World

if TYPE_CHECKING:
    from game.systems.render import RenderSystem


@dataclass(frozen=True)
class Row:
    """One setting: its frame time and its shadow error figures (ErrorProbe.measure)."""

    setting: str = column("setting", md="map / PCF taps")
    map: int = column("map", "d", md=None)
    pcf: int = column("pcf", "d", md=None)
    floor: str = column("floor", md=None)
    ms: float = column("ms", ".3f", md="frame ms", md_spec=".1f")
    mismatch_pct: float = column("mismatch_pct", ".3f", md="mismatch %", md_spec=".2f")
    outside_band_pct: float = column(
        "outside_band_pct", ".3f", md="outside 1-texel band %", md_spec=".2f"
    )
    shadowed_pct: float = column("shadowed_pct", ".3f", md=None)
    texel_mm: float = column("texel_mm", ".3f", md="texel mm", md_spec=".1f")
    pixels: int = column("pixels", "d", md=None)
    top_area_error: float = column(
        "top_area_error", ".3f", md="board tops: mean area error", md_spec=".3f"
    )
    top_off_pct: float = column(
        "top_off_pct", ".3f", md="board tops off area truth %", md_spec=".1f"
    )
    top_pixels: int = column("top_pixels", "d", md=None)


SIZE = (1280, 720)
SIM_TIME = 1.2
SIZES = [512, 1024, 2048, 4096]
QUICK_SIZES = [512]
PCF = [1, 4, 9, 16]
QUICK_PCF = [1, 4]
FRAMES = 9
QUICK_FRAMES = 2


#: Sub-samples per pixel side for the board tops' area-averaged truth.
SUPERSAMPLE = 6
#: At most this many board-top pixels get the supersampled truth (evenly spread): the
#: follow camera sees the tops whole, ~10^5 pixels, and 36 rays each would take minutes.
AREA_PIXELS = 12000
#: Rays cast per call of the ray test.
RAY_CHUNK = 65536
#: A board-top pixel is "off" when its visibility is this far from the area-averaged truth.
AREA_TOLERANCE = 0.35
#: Board-top pixels count for the area truth where the top fills this share of the pixel.
AREA_MIN_COVER = 0.3


@dataclass(frozen=True)
class Top:
    """A board's top face: its centre, normal, long axis and size (off the rounded edges)."""

    centre: np.ndarray
    normal: np.ndarray
    along: np.ndarray
    length: float
    deep: float

    def contains(self, p: np.ndarray) -> np.ndarray:
        """Points (..., 3) on the face's plane that lie on the face, 3 cm inside its edges."""
        rel = p - self.centre
        inside: np.ndarray = (np.abs(rel @ self.along) < self.length / 2 - 0.03) & (
            np.abs(rel[..., 2]) < self.deep / 2 - 0.03
        )
        return inside


@dataclass(frozen=True)
class Setting:
    size: int
    pcf: int
    #: How the floor gets its shadows (AUTO: the floor light map in this scene).
    floor: FloorShadows = FloorShadows.AUTO

    @property
    def label(self) -> str:
        return f"{self.size} / {self.pcf}" + (
            "" if self.floor is FloorShadows.AUTO else f" ({self.floor.value} on floor)"
        )


def settings(quick: bool) -> list[Setting]:
    out = [
        Setting(s, p)
        for s in (QUICK_SIZES if quick else SIZES)
        for p in (QUICK_PCF if quick else PCF)
    ]
    if not quick:
        out += [
            Setting(s, 4, f) for f in (FloorShadows.MASKS, FloorShadows.MAPS) for s in (512, 1024)
        ]
    return out


def scene_at(config: Path, t: float) -> World:
    from game.commands.render import Director

    world = build_world(load_scene(config))
    Director(world, 1.0).seek(t)
    return world


def run(args: argparse.Namespace) -> int:
    from game.systems.render import create_headless

    load = os.getloadavg()[0]
    world = scene_at(Path(args.config), SIM_TIME)
    ctx, fbo = create_headless(SIZE)
    vp = (0, 0, *SIZE)
    cases = settings(args.quick)
    renderers = {c: FloorPathRenderer(ctx, floor_shadows=c.floor) for c in cases}
    frames = QUICK_FRAMES if args.quick else FRAMES
    # Timed with the swings moving from SIM_TIME on, so no frame reuses the last one's maps.
    poses = Poses(build_world(load_scene(Path(args.config))), frames + 2, start=SIM_TIME)
    frame_of = dict.fromkeys(cases, 0)

    def draw(c: Setting) -> Callable[[], None]:
        def go() -> None:
            poses.apply(world, frame_of[c])
            frame_of[c] += 1
            world.render = replace(world.render, shadow_map_size=c.size, pcf=c.pcf)
            renderers[c].update(world, fbo, vp)

        return go

    times = time_frames(ctx, {c.label: draw(c) for c in cases}, frames)
    poses.apply(world, 0)  # the scene at SIM_TIME again, for the error
    probe = ErrorProbe(world, ctx, fbo)
    rows: list[Row] = []
    for c in cases:
        err = probe.measure(renderers[c], c)
        rows.append(
            Row(
                setting=c.label,
                map=c.size,
                pcf=c.pcf,
                floor=c.floor.value,
                ms=statistics.median(times[c.label]),
                **err,
            )
        )
        print(
            f"{c.label:28s} {rows[-1].ms:6.1f} ms   mismatch {err['mismatch_pct']:.2f} % "
            f"(outside band {err['outside_band_pct']:.2f} %)   board tops off area truth "
            f"{err['top_off_pct']:.1f} %",
            flush=True,
        )
        renderers[c].release()
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _write(rows, out, str(ctx.info.get("GL_RENDERER", "?")), (load, os.getloadavg()[0]))
    print(f"wrote {out / 'shadows.csv'}, {out / 'shadows.md'}")
    return 0


class ErrorProbe:
    """Shadow error of a renderer against the ray-cast truth (see the module docstring)."""

    def __init__(self, world: World, ctx: moderngl.Context, fbo: moderngl.Framebuffer) -> None:
        import trimesh

        from game.bench.shadow_truth import mesh_data
        from game.systems.render.items import build_items

        self.ctx, self.fbo = ctx, fbo
        light = replace(world.lights[0], power=1.0)
        self.light = light
        self.world = world
        self.lights_backup = list(world.lights)
        items, floor = build_items(world)
        meshes = []
        for it in items:
            if it.caster:
                data = mesh_data(it)
                pos = data.positions @ it.model[:3, :3].T + it.model[:3, 3]
                meshes.append(trimesh.Trimesh(pos, data.indices, process=False))
        casters = trimesh.util.concatenate(meshes)
        assert isinstance(casters, trimesh.Trimesh)
        self.casters = casters
        self.floor_y = floor.y if floor else 0.0
        self._truth_cache: tuple[np.ndarray, np.ndarray] | None = None
        self._area_cache: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        #: The boards' top faces, and which one each pixel shows (-1: none).
        self.tops: list[Top] = []
        self.top_idx = np.zeros((0, 0), dtype=int)

    def _render(self, renderer: RenderSystem, setting: Setting) -> tuple[np.ndarray, np.ndarray]:
        from game.bench.shadow_truth import read_depth
        from game.systems.render import read_pixels

        w = self.world
        # The probe's picture is one light on untextured materials, with the display
        # transform reduced to the sRGB encode (no exposure, tone map or antialiasing), so
        # each pixel's colour gives back its visibility through the Phong formula.
        rs = w.render
        lights, textures = w.lights, [e.material.texture for e in w.entities]
        w.render = replace(
            rs, shading=ShadingMode.FLAT, shadow_map_size=setting.size, pcf=setting.pcf
        )
        w.render = replace(w.render, exposure=0.0, tone_map=ToneMap.NONE, antialias=Antialias.OFF)
        w.lights = [self.light]
        for e in w.entities:
            e.material = replace(e.material, texture=None)
        try:
            renderer.update(w, self.fbo, (0, 0, *SIZE))
            img = read_pixels(self.fbo, (0, 0, *SIZE)).astype(np.float64)
            depth = read_depth(self.fbo, (0, 0, *SIZE))
        finally:
            w.render = rs
            w.lights = lights
            for e, t in zip(w.entities, textures, strict=True):
                e.material = replace(e.material, texture=t)
        return img, depth

    def _receivers(
        self, depth: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[Material], np.ndarray]:
        """World points, normals, materials of floor and board-top pixels."""
        from game.bench.shadow_truth import unproject
        from game.systems.render.camera import look_at, perspective
        from game.systems.render.scene import FAR, NEAR

        cam = self.world.camera
        pts = unproject(
            depth,
            perspective(cam.cfg.fov_y, SIZE[0] / SIZE[1], NEAR, FAR)
            @ look_at(cam.position, cam.target, cam.up),
        )
        normals = np.zeros_like(pts)
        mat_idx = np.full(depth.shape, -1)
        mats: list[Material] = []
        self.tops = []
        self.top_idx = np.full(depth.shape, -1)
        for e in self.world.entities:
            pose = e.transform.at(self.world.clock.alpha)
            if e.kind is EntityKind.FLOOR:
                sel = (np.abs(pts[..., 1] - self.floor_y) < 2e-3) & (depth < 1)
                n = np.array([0.0, 1.0, 0.0])
            elif e.kind is EntityKind.SWING and e.swing is not None:
                length, thick, deep = e.swing.cfg.board
                n = np.array([-np.sin(pose.angle), np.cos(pose.angle), 0.0])
                t = np.array([np.cos(pose.angle), np.sin(pose.angle), 0.0])
                rel = pts - (np.array([pose.x, pose.y, e.transform.z]) + n * thick / 2)
                top = Top(
                    np.array([pose.x, pose.y, e.transform.z]) + n * thick / 2, n, t, length, deep
                )
                sel = (np.abs(rel @ n) < 2e-3) & top.contains(pts)
                self.top_idx[sel] = len(self.tops)
                self.tops.append(top)
            else:
                continue
            mat_idx[sel] = len(mats)
            normals[sel] = n
            mats.append(e.material)
        valid = mat_idx >= 0
        return pts, normals, mat_idx, mats, valid

    def _truth(self, pts: np.ndarray, normals: np.ndarray) -> np.ndarray:
        d = np.asarray(self.light.direction, dtype=np.float64)
        to_light = -d / np.linalg.norm(d)
        out = np.zeros(len(pts), dtype=bool)
        # trimesh's ray intersectors (embree and triangle) have no annotations: one bool per ray.
        intersects_any = cast(
            "Callable[[np.ndarray, np.ndarray], NDArray[np.bool_]]",
            self.casters.ray.intersects_any,
        )
        # In chunks: trimesh's ray test holds per-ray candidate lists, and the follow view's
        # ~800k receiver pixels at once took more than 20 GB.
        for lo in range(0, len(pts), RAY_CHUNK):
            p, n = pts[lo : lo + RAY_CHUNK], normals[lo : lo + RAY_CHUNK]
            dirs = np.ascontiguousarray(np.broadcast_to(to_light, p.shape))
            out[lo : lo + RAY_CHUNK] = intersects_any(p + n * 1e-4, dirs)
        return out

    def measure(self, renderer: RenderSystem, setting: Setting) -> dict[str, Any]:
        img, depth = self._render(renderer, setting)
        pts, normals, mat_idx, mats, valid = self._receivers(depth)
        if self._truth_cache is None:
            truth = np.zeros(valid.shape, dtype=bool)
            truth[valid] = self._truth(pts[valid], normals[valid])
            self._truth_cache = (valid, truth)
        valid0, truth = self._truth_cache
        valid = valid & valid0
        vis = self._visibility(img, pts, normals, mat_idx, mats, valid)
        shadowed = vis < 0.5
        texel = self._texel(renderer, setting)
        band = self._band(pts, normals, truth, valid, texel)
        mism = (shadowed != truth) & valid
        outside = valid & ~band
        rows, cols, area_truth = self._area_truth()
        area_err = np.abs(vis[rows, cols] - area_truth)
        return {
            "pixels": int(valid.sum()),
            "shadowed_pct": 100.0 * truth[valid].mean(),
            "mismatch_pct": 100.0 * mism.sum() / max(valid.sum(), 1),
            "outside_band_pct": 100.0 * (mism & outside).sum() / max(outside.sum(), 1),
            "texel_mm": 1000.0 * texel,
            "top_pixels": len(rows),
            "top_area_error": float(area_err.mean()) if len(rows) else 0.0,
            "top_off_pct": 100.0 * float((area_err > AREA_TOLERANCE).mean()) if len(rows) else 0.0,
        }

    def _area_truth(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rows, cols, visibility) of board-top pixels, the visibility averaged over
        SUPERSAMPLE^2 rays through each pixel that meet its top: what a camera sees there
        (a face seen nearly edge-on covers a long strip of it in one pixel). Pixels the top
        fills less than AREA_MIN_COVER of are left out; cached (the scene does not move)."""
        if self._area_cache is not None:
            return self._area_cache
        from game.systems.render.camera import look_at, perspective
        from game.systems.render.scene import FAR, NEAR

        cam = self.world.camera
        inv = np.linalg.inv(
            perspective(cam.cfg.fov_y, SIZE[0] / SIZE[1], NEAR, FAR)
            @ look_at(cam.position, cam.target, cam.up)
        )
        rows, cols = np.nonzero(self.top_idx >= 0)
        if len(rows) > AREA_PIXELS:  # evenly spread over the tops, in reading order
            pick = np.linspace(0, len(rows) - 1, AREA_PIXELS).round().astype(int)
            rows, cols = rows[pick], cols[pick]
        sub = (np.arange(SUPERSAMPLE) + 0.5) / SUPERSAMPLE
        shape = (len(rows), SUPERSAMPLE, SUPERSAMPLE)
        x = np.broadcast_to((cols[:, None, None] + sub[None, None, :]) / SIZE[0] * 2 - 1, shape)
        y = np.broadcast_to(1 - (rows[:, None, None] + sub[None, :, None]) / SIZE[1] * 2, shape)
        ndc = np.stack([x, y, np.ones(shape), np.ones(shape)], axis=-1).reshape(-1, 4)
        far = ndc @ inv.T
        eye = np.asarray(cam.position, dtype=np.float64)
        rays = far[:, :3] / far[:, 3:] - eye
        which = np.repeat(self.top_idx[rows, cols], SUPERSAMPLE * SUPERSAMPLE)
        hits = np.zeros_like(rays)
        inside = np.zeros(len(rays), dtype=bool)
        normals = np.zeros_like(rays)
        for k, top in enumerate(self.tops):
            sel = which == k
            r = rays[sel]
            hits[sel] = eye + r * (((top.centre - eye) @ top.normal) / (r @ top.normal))[:, None]
            inside[sel] = top.contains(hits[sel])
            normals[sel] = top.normal
        blocked = np.zeros(len(rays), dtype=bool)
        blocked[inside] = self._truth(hits[inside], normals[inside])
        on = inside.reshape(len(rows), -1)
        dark = blocked.reshape(len(rows), -1) & on
        keep = on.mean(axis=1) >= AREA_MIN_COVER
        vis = 1.0 - dark.sum(axis=1) / np.maximum(on.sum(axis=1), 1)
        self._area_cache = (rows[keep], cols[keep], vis[keep])
        return self._area_cache

    def _visibility(
        self,
        img: np.ndarray,
        pts: np.ndarray,
        normals: np.ndarray,
        mat_idx: np.ndarray,
        mats: list[Material],
        valid: np.ndarray,
    ) -> np.ndarray:
        """Each valid pixel's visibility of the light, from its colour and the Phong
        formula in linear light (0 unlit, 1 lit; NaN elsewhere)."""
        d = np.asarray(self.light.direction, dtype=np.float64)
        lvec = -d / np.linalg.norm(d)
        eye = np.asarray(self.world.camera.position, dtype=np.float64)
        out = np.full(valid.shape, np.nan)
        rad = srgb_to_linear(self.light.color) * self.light.power
        amb = self.world.scene.ambient
        linear = srgb_to_linear(img / 255.0)
        for k, m in enumerate(mats):
            sel = valid & (mat_idx == k)
            if not sel.any():
                continue
            n = normals[sel]
            v = eye - pts[sel]
            v /= np.linalg.norm(v, axis=1, keepdims=True)
            ndl = n @ lvec
            r = 2 * ndl[:, None] * n - lvec
            spec = np.where(ndl > 0, np.maximum(np.sum(r * v, 1), 0) ** m.shininess, 0.0)
            albedo = srgb_to_linear(m.color)
            dark = amb * m.ka * albedo * np.ones((len(n), 3))
            lit = dark + rad * (m.kd * np.maximum(ndl, 0)[:, None] * albedo + m.ks * spec[:, None])
            lit, dark = np.clip(lit, 0, 1), np.clip(dark, 0, 1)
            out[sel] = ((linear[sel] - dark) / np.maximum(lit - dark, 1e-6)).mean(axis=1)
        return out

    def _texel(self, renderer: RenderSystem, setting: Setting) -> float:
        if setting.floor is FloorShadows.AUTO and renderer.light_map.texture is not None:
            return renderer.light_map.texel
        if setting.floor is FloorShadows.MASKS and renderer.masks.groups:
            return 1.0 / (renderer.masks.size * renderer.masks.groups[0].rect[2])
        return renderer.shadows.lights[0].texel if renderer.shadows.lights else 0.0

    def _band(
        self,
        pts: np.ndarray,
        normals: np.ndarray,
        truth: np.ndarray,
        valid: np.ndarray,
        texel: float,
    ) -> np.ndarray:
        from game.bench.shadow_truth import penumbra_band

        return penumbra_band(pts, normals, truth, valid, texel, self._truth)


def _write(rows: list[Row], out: Path, renderer: str, load: tuple[float, float]) -> None:
    report.write_csv(out / "shadows.csv", Row, rows)
    lines = [
        f"Shadow quality against speed: {renderer}, {SIZE[0]}x{SIZE[1]}, default scene at "
        f"t = {SIM_TIME} s. Time: median frame with the scene's lights, the swings moving "
        "(each frame the next pose, 1/60 s apart), all settings timed in rotation. Error: "
        "floor and board-top pixels lit by the first light, classified shadowed or not and "
        "compared with a ray cast to the light from the pixel's centre "
        f"({rows[0].pixels} pixels, {rows[0].shadowed_pct:.1f} % truly shadowed); and "
        f"the board tops' visibility against a truth averaged over {SUPERSAMPLE}x{SUPERSAMPLE} "
        f"rays a pixel ({rows[0].top_pixels} pixels; off: more than {AREA_TOLERANCE} away). "
        f"{os.cpu_count()} CPUs, load average {load[0]:.1f} -> {load[1]:.1f}.",
        "",
        *report.markdown_table(Row, rows),
    ]
    (out / "shadows.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
