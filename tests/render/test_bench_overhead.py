"""`swingball bench overhead --quick`: frame times of all three ways and the floor at both
picture sizes, each row's distance from its floor, in the CSV and the markdown table; the
floor's pixel counts against a ray cast of the floor's top, the floor against its printed
parts, and the per-pass breakdown and the steps tables."""

from __future__ import annotations

import csv
import re

import numpy as np
import pytest

from game.bench.overhead import OTHER, PASSES
from game.cli import DEFAULT_SCENE, main
from game.config.loader import load_scene
from game.systems.render.camera import look_at, perspective
from game.systems.render.items import build_items
from game.systems.render.scene import FAR, NEAR
from game.world.build import build_world

pytestmark = pytest.mark.gl

PARTS = re.compile(
    r"(\d+)x(\d+): floor parts: full-screen pass ([\d.]+) ms, one shadow tap ([\d.]+) ns a "
    r"pixel, depth clear ([\d.]+) ms, casters' depth pass ([\d.]+) ms \((\d+) triangles\); "
    r"(\d+) floor-top and (\d+) object pixels, (\d+) taps"
)


def floor_top_hits(size: tuple[int, int]) -> int:
    """Pixels whose centre's camera ray meets the default scene's floor top (nothing else
    in the way considered): a ray cast, not the depth buffer the bench reads."""
    world = build_world(load_scene(DEFAULT_SCENE))
    _, floor = build_items(world)
    assert floor is not None
    cam = world.camera
    w, h = size
    inv = np.linalg.inv(
        perspective(cam.cfg.fov_y, w / h, NEAR, FAR) @ look_at(cam.position, cam.target, cam.up)
    )
    x, y = np.meshgrid((np.arange(w) + 0.5) / w * 2 - 1, (np.arange(h) + 0.5) / h * 2 - 1)
    far = np.stack([x, y, np.ones_like(x), np.ones_like(x)], axis=-1) @ inv.T
    far = far[..., :3] / far[..., 3:]
    eye = np.asarray(cam.position, dtype=np.float64)
    d = far - eye
    t = (floor.y - eye[1]) / np.where(np.abs(d[..., 1]) > 1e-12, d[..., 1], np.nan)
    p = eye + t[..., None] * d
    hit = (t > 0) & (p[..., 0] > floor.x0) & (p[..., 0] < floor.x1)
    hit &= (p[..., 2] > floor.z0) & (p[..., 2] < floor.z1)
    return int(np.nansum(hit))


def caster_triangles() -> int:
    """The triangles the renderer's shadow passes draw for the default scene."""
    from game.systems.render import RenderSystem, create_headless

    ctx, fbo = create_headless((16, 16))
    rs = RenderSystem(ctx)
    try:
        rs.update(build_world(load_scene(DEFAULT_SCENE)), fbo, (0, 0, 16, 16))
        return rs.casters.n_closed + rs.casters.n_open
    finally:
        rs.release()
        fbo.release()


def test_quick_overhead_bench_writes_rows_against_the_floor(tmp_path, capsys):
    assert main(["bench", "overhead", "--quick", "--out-dir", str(tmp_path)]) == 0
    with (tmp_path / "overhead.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [(r["width"], r["lights"]) for r in rows] == [
        ("64", "1"),
        ("64", "4"),
        ("1280", "1"),
        ("1280", "4"),
    ]
    text = (tmp_path / "overhead.md").read_text()
    parts = {(int(m[1]), int(m[2])): m for m in PARTS.finditer(text)}
    assert set(parts) == {(64, 36), (1280, 720)}
    for r in rows:
        m = parts[(int(r["width"]), int(r["height"]))]
        screen, tap_ns, clear, casters = (float(m[k]) for k in (3, 4, 5, 6))
        floor_px, object_px, taps = int(m[8]), int(m[9]), int(m[10])
        n = int(r["lights"])
        # The floor is its parts: the pass, a tap per PCF tap of every covered pixel (the
        # floor top's once, each object pixel's once per light), per light a clear and a
        # depth pass of the casters.
        per_light = clear + casters
        floor = screen + taps * (floor_px + n * object_px) * tap_ns * 1e-6 + n * per_light
        # (the parts are printed rounded: a tap's 0.005 ns over ~4 M taps is 0.02 ms)
        assert float(r["floor_ms"]) == pytest.approx(floor, rel=0.01, abs=0.03)
        for m_ in ("moving", "still", "original"):
            ms = float(r[f"{m_}_ms"])
            assert ms > 0
            assert float(r[f"{m_}_over_floor"]) == pytest.approx(
                ms / float(r["floor_ms"]), rel=0.01
            )
    for size, m in parts.items():
        # The depth buffer's floor-top pixels are the ray cast's hits less those an object
        # hides, so they lie between the hits less the object pixels and the hits (give or
        # take the pixels on the floor's outline, where either may round a centre).
        floor_px, object_px = int(m[8]), int(m[9])
        # The probe's casters are the renderer's shadow batch, triangle for triangle.
        assert int(m[7]) == caster_triangles()
        hits = floor_top_hits(size)
        edge = 2 * (size[0] + size[1]) // 8
        assert hits - object_px - edge <= floor_px <= hits + edge, (size, hits, floor_px)
        assert floor_px > 0.5 * size[0] * size[1]  # the floor is most of the picture
    # Per-pass breakdown: every pass named, each frame's rest (frame less its passes, all
    # inside the same finish() brackets) never negative, the shadow passes really timed.
    table = text.split("**Moving frame per pass**")[1].split("**Steps**")[0]
    header = next(line for line in table.splitlines() if line.startswith("| size"))
    assert [c.strip() for c in header.strip("|").split("|")][3:] == [p[0] for p in PASSES] + [OTHER]
    body = [line for line in table.splitlines() if re.match(r"\| \d+x\d+ \|", line)]
    assert len(body) == 4
    for line in body:
        cells = [float(c) for c in line.strip("|").split("|")[2:]]
        frame, passes, rest = cells[0], cells[1:-1], cells[-1]
        assert rest >= 0 and all(p > 0 for p in passes[:3]), line
        assert sum(passes) <= frame * 1.5, line  # medians of parts, not of sums
    steps = [line for line in text.split("**Steps**")[1].splitlines() if line.count("|") == 7]
    names = {line.split(" | ")[0][2:] for line in steps[2:]}
    assert any("sRGB encode" in name for name in names)
    # A row each step, size and light count (quick: the most lights only), times > 0.
    assert len(steps) - 2 == len(names) * 2
    assert all(float(c) > 0 for line in steps[2:] for c in line.split("|")[4:6])
    out = capsys.readouterr().out
    assert "ms per added light" in out and "read-back" in out and "per pass" in out
