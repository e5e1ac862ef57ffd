"""Pixel truth: lit colours equal the Phong formula in numpy, the background is exact, and a
textured quad shows its texture."""

from __future__ import annotations

import numpy as np
import pytest
from helpers_render import (
    FLOOR_THICKNESS,
    board_entity,
    floor_entity,
    free_target,
    hit_plane_y,
    make_world,
    material,
    oblique_camera,
    phong,
    phong_terms,
    pixel,
    pixel_rays,
    to_light,
    unit,
)
from PIL import Image

from game.bench.shadow_truth import mesh_data
from game.config.schema import ToneMap
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.items import build_items
from game.world.components import DirectionalLight

SIZE = (160, 120)
#: 8-bit output: the formula's value rounds to the nearest level, plus one level for the
#: float32 vs float64 evaluation and interpolation order -> 2/255 as the issue asks.
TOL = 2


def _render(ctx, world, **kw):
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx, **kw)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        return read_pixels(fbo, (0, 0, *SIZE)).astype(np.int32)
    finally:
        rs.release()
        free_target(ctx, fbo)


LIGHTS = [
    DirectionalLight((0.3, -1.0, -0.4), 0.8, (1.0, 0.9, 0.8)),
    DirectionalLight((-0.6, -0.7, 0.2), 0.5, (0.4, 0.6, 1.0)),
]


def _interior(mask: np.ndarray, margin: int = 2) -> np.ndarray:
    """Pixels whose whole neighbourhood is in `mask` (no edge pixels)."""
    out = mask.copy()
    for dy in range(-margin, margin + 1):
        for dx in range(-margin, margin + 1):
            out &= np.roll(np.roll(mask, dy, 0), dx, 1)
    return out


def _gouraud_expected(
    mesh, model_y: float, points: np.ndarray, eye: np.ndarray, mat, lights
) -> tuple[np.ndarray, np.ndarray]:
    """Per-vertex (d, s) terms interpolated with the point's barycentrics in its triangle
    of the top face (world-space barycentrics are the perspective-correct weights)."""
    pos = mesh.positions.astype(np.float64) + np.array([0.0, model_y, 0.0])
    nrm = unit(mesh.normals.astype(np.float64))
    tris = mesh.indices
    top = np.all(np.abs(pos[tris][:, :, 1] - pos[:, 1].max()) < 1e-6, axis=1)
    tris = tris[top]
    p = points.reshape(-1, 3)
    d_out = np.zeros((len(lights), len(p)))
    s_out = np.zeros((len(lights), len(p)))
    found = np.zeros(len(p), dtype=bool)
    for tri in tris:
        a, b, c = pos[tri][:, [0, 2]]
        m = np.array([[b[0] - a[0], c[0] - a[0]], [b[1] - a[1], c[1] - a[1]]])
        if abs(np.linalg.det(m)) < 1e-12:
            continue
        uv = np.linalg.solve(m, (p[:, [0, 2]] - a).T).T
        w = np.column_stack([1 - uv.sum(1), uv])
        inside = np.all(w >= -1e-9, axis=1) & ~found
        if not inside.any():
            continue
        found |= inside
        for li, light in enumerate(lights):
            vdir = unit(eye - pos[tri])
            d, s = phong_terms(nrm[tri], vdir, to_light(light), mat.shininess)
            d_out[li, inside] = w[inside] @ d
            s_out[li, inside] = w[inside] @ s
    shape = points.shape[:-1]
    return d_out.reshape(len(lights), *shape), s_out.reshape(len(lights), *shape)


#: Tone maps with an exposure that pushes the lit floor into their compressing range.
TONES = [(ToneMap.NONE, 0.0), (ToneMap.NEUTRAL, 1.5), (ToneMap.ACES, 0.5)]


@pytest.mark.parametrize("tone_map,exposure", TONES)
@pytest.mark.parametrize("ks", [0.5, 0.0])  # ks = 0 compiles the specular term out
@pytest.mark.parametrize("receiver", ["floor", "board"])
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_lit_colour_matches_phong_formula(ctx, shading, receiver, ks, tone_map, exposure):
    """The picture is decode -> Phong on linear light -> exposure -> tone map -> encode."""
    mat = material(color=(0.7, 0.55, 0.4), ka=0.3, kd=0.6, ks=ks, shininess=6.0)
    cam = oblique_camera()
    if receiver == "floor":
        entity = floor_entity(1, size=(6.0, 6.0), mat=mat)
        top, size = 0.0, (6.0, FLOOR_THICKNESS, 6.0)
        centre_y = -FLOOR_THICKNESS / 2
    else:
        entity = board_entity(1, center=(0.0, 0.0), board=(5.0, 0.1, 5.0), mat=mat)
        top, size, centre_y = 0.05, (5.0, 0.1, 5.0), 0.0
    world = make_world(
        [entity], LIGHTS, cam, shading=shading, ambient=0.9, tone_map=tone_map, exposure=exposure
    )
    img = _render(ctx, world)

    rays = pixel_rays(cam, SIZE)
    pts, ok = hit_plane_y(rays, top)
    half = np.array(size) / 2 - 0.08  # stay off the rounded edges
    on = ok & (np.abs(pts[..., 0]) < half[0]) & (np.abs(pts[..., 2]) < half[2])
    on = _interior(on)
    assert on.sum() > 2000
    n = np.broadcast_to([0.0, 1.0, 0.0], pts.shape)
    v = unit(rays.origin - pts)
    if shading == "gouraud":
        mesh = mesh_data(build_items(world)[0][0])
        d_terms, s_terms = _gouraud_expected(mesh, centre_y, pts, rays.origin, mat, LIGHTS)
    else:
        terms = [phong_terms(n, v, to_light(lt), mat.shininess) for lt in LIGHTS]
        d_terms, s_terms = [t[0] for t in terms], [t[1] for t in terms]
    want = np.round(
        pixel(
            mat.color,
            mat.ka,
            mat.kd,
            mat.ks,
            0.9,
            LIGHTS,
            d_terms,
            s_terms,
            exposure=exposure,
            tone_map=tone_map,
        )
    )
    err = np.abs(img - want)[on]
    assert err.max() <= TOL, f"max error {err.max()} levels at {shading}/{receiver}"
    if ks > 0:
        # The highlight must actually vary across the plane, or the test proves little.
        assert np.ptp(want[on], axis=0).max() > 20
    if tone_map is ToneMap.NEUTRAL:
        # Some pixels must lie in the compressing part of the curve (peak above 0.76).
        lin = (
            phong(mat.color, mat.ka, mat.kd, mat.ks, 0.9, LIGHTS, d_terms, s_terms) * 2.0**exposure
        )
        assert (lin[on].max(axis=-1) > 0.8).any()


def test_shading_modes_differ_where_they_should(ctx):
    """Gouraud interpolates the highlight across a two-triangle floor; Phong does not."""
    mat = material(ks=0.8, shininess=40.0)
    cam = oblique_camera()
    # Travelling toward the camera: the mirror highlight lands mid-floor.
    light = DirectionalLight((0.0, -0.8, 0.9), 1.0, (1.0, 1.0, 1.0))
    imgs = {}
    for shading in ("gouraud", "phong"):
        world = make_world(
            [floor_entity(1, size=(6.0, 6.0), mat=mat)], [light], cam, shading=shading
        )
        imgs[shading] = _render(ctx, world)
    assert np.abs(imgs["gouraud"] - imgs["phong"]).max() > 10


def test_background_is_exact(ctx):
    bg = (0.13, 0.5, 0.91)
    world = make_world([floor_entity(1, size=(1.0, 1.0))], LIGHTS, oblique_camera(), background=bg)
    img = _render(ctx, world)
    want = np.round(np.array(bg) * 255)
    assert (img[0, 0] == want).all() and (img[0, -1] == want).all()
    assert (img[-1, 0] == want).all()


def test_textured_quad_shows_its_texture(ctx, tmp_path):
    """A floor with a four-colour texture, seen from straight above, lit only by ambient
    (ka = 1, no lights): each texture quadrant appears in its place and colour."""
    colours = np.array([[230, 40, 40], [40, 200, 60], [50, 70, 220], [240, 220, 50]])
    tex = np.zeros((64, 64, 3), dtype=np.uint8)
    tex[:32, :32], tex[:32, 32:], tex[32:, :32], tex[32:, 32:] = colours
    path = tmp_path / "quad.png"
    Image.fromarray(tex).save(path)
    mat = material(color=(1.0, 1.0, 1.0), texture=path, ka=1.0, kd=0.0, ks=0.0)
    # The shipped floor's top UVs span 0..10 x 0..4 over its extent: make one tile 1 m.
    cam_h = 1.2
    from game.config.schema import CameraConfig
    from game.world.components import Camera

    cam = Camera.placed(CameraConfig((0.5, cam_h, 0.5001), (0.5, 0.0, 0.5), 40.0), (0.0, 0.0, -1.0))
    world = make_world([floor_entity(1, size=(10.0, 4.0), mat=mat)], [], cam, ambient=1.0)
    img = _render(ctx, world)
    rays = pixel_rays(cam, SIZE)
    pts, _ = hit_plane_y(rays, 0.0)
    # u = x + 5 and v = z + 2 up to orientation; find each quadrant's centre by colour.
    u = np.mod(pts[..., 0] + 5.0, 1.0)
    v = np.mod(pts[..., 2] + 2.0, 1.0)
    found = []
    for uc in (0.25, 0.75):
        for vc in (0.25, 0.75):
            sel = (np.abs(u - uc) < 0.1) & (np.abs(v - vc) < 0.1)
            assert sel.sum() > 50
            mean = img[sel].mean(axis=0)
            dist = np.abs(colours - mean).max(axis=1)
            assert dist.min() <= 3, f"quadrant ({uc}, {vc}) shows {mean}"
            found.append(int(dist.argmin()))
    assert sorted(found) == [0, 1, 2, 3]


def test_srgb_texture_round_trips_byte_exact(ctx, tmp_path):
    """A texture of known sRGB values (every level in every channel), unlit with ka = 1,
    tone map "none" at exposure 0: decoded to linear (by the sRGB texture format, or on a
    CPU rasterizer by the shader after filtering), then encoded once at the output, each
    texel comes back as the same bytes."""
    from game.config.schema import CameraConfig
    from game.world.components import Camera

    levels = np.arange(256)
    block = np.stack([levels, 255 - levels, (37 * levels) % 256], axis=-1).astype(np.uint8)
    grid = block.reshape(16, 16, 3)  # 16 x 16 blocks, block (i, j) holds level 16 i + j
    tex = np.repeat(np.repeat(grid, 8, axis=0), 8, axis=1)  # 128 x 128 texels
    path = tmp_path / "levels.png"
    Image.fromarray(tex).save(path)
    mat = material(color=(1.0, 1.0, 1.0), texture=path, ka=1.0, kd=0.0, ks=0.0)
    size = (320, 320)
    cam = Camera.placed(CameraConfig((0.5, 1.5, 0.5001), (0.5, 0.0, 0.5), 40.0), (0.0, 0.0, -1.0))
    world = make_world(
        [floor_entity(1, size=(10.0, 4.0), mat=mat)],
        [],
        cam,
        ambient=1.0,
        tone_map=ToneMap.NONE,
        exposure=0.0,
    )
    fbo = offscreen_framebuffer(ctx, size)
    rs = RenderSystem(ctx)
    try:
        rs.update(world, fbo, (0, 0, *size))
        img = read_pixels(fbo, (0, 0, *size)).astype(np.int32)
    finally:
        rs.release()
        free_target(ctx, fbo)
    pts, _ = hit_plane_y(pixel_rays(cam, size), 0.0)
    # The floor's top face: u = x + 5, v = 2 - z over its 10 x 4 m (one repeat a metre);
    # v = 0 is the image's bottom row.
    col = np.mod(pts[..., 0] + 5.0, 1.0) * 128
    row = (1.0 - np.mod(2.0 - pts[..., 2], 1.0)) * 128
    inner = (np.abs(np.mod(col, 8) - 4) < 2.5) & (np.abs(np.mod(row, 8) - 4) < 2.5)
    want = tex[np.clip(row.astype(int), 0, 127), np.clip(col.astype(int), 0, 127)]
    assert inner.sum() > 20000
    assert len(np.unique(want[inner][:, 0])) == 256  # every level is checked
    bad = np.any(img[inner] != want[inner], axis=1)
    assert not bad.any(), (
        f"{bad.sum()} pixels differ, e.g. {img[inner][bad][:3]} for {want[inner][bad][:3]}"
    )
