"""The floor light map: all lights' shadowed floor irradiance in one texture.

Checked against the ray-cast truth per light (several lights, shadows that overlap within
one light and across lights: each light's term must be removed exactly once), against the
per-light masks it replaces, and for when it is (not) used.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import trimesh
from helpers_render import (
    ball_entity,
    board_entity,
    display,
    floor_entity,
    free_target,
    make_world,
    material,
    srgb_decode,
    to_light,
)

from game.assets.mesh import load_mesh
from game.bench.floor_paths import FloorPathRenderer, FloorShadows
from game.bench.shadow_truth import mesh_data, penumbra_band, read_depth, unproject
from game.config.schema import MAX_LIGHTS, CameraConfig
from game.systems.render import (
    RenderSystem,
    ShadowPath,
    floor_light,
    read_pixels,
)
from game.systems.render.camera import look_at, perspective
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.items import build_items
from game.systems.render.meshes import top_face_first
from game.systems.render.scene import FAR, NEAR
from game.world.components import Camera, DirectionalLight

SIZE = (256, 256)
MAT = material(color=(0.7, 0.6, 0.5), ka=0.3, kd=0.8, ks=0.0)
LIGHTS = [
    DirectionalLight((0.9, -1.0, 0.45), 0.5, (1.0, 0.9, 0.8)),
    DirectionalLight((-0.5, -1.0, 0.2), 0.4, (0.6, 0.8, 1.0)),
    DirectionalLight((0.1, -1.0, -0.6), 0.3, (1.0, 1.0, 1.0)),
]


def _world(mat=MAT, lights=LIGHTS):
    entities = [
        floor_entity(1, size=(4.0, 4.0), mat=mat),
        board_entity(2, center=(0.25, 0.9), board=(1.4, 0.06, 0.8), tilt=0.12, mat=MAT),
        ball_entity(3, pos=(0.05, 1.25), radius=0.18, z=0.1, mat=MAT),
    ]
    cam = Camera.placed(CameraConfig((0.3, 3.6, 1.2), (0.0, 0.0, -0.1), 55.0))
    return make_world(
        entities, list(lights), cam, shading="phong", shadow_map_size=1024, pcf=4, ambient=1.0
    )


def _render(ctx, world, floor_shadows=FloorShadows.AUTO):
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = FloorPathRenderer(ctx, floor_shadows=floor_shadows)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        img = read_pixels(fbo, (0, 0, *SIZE)).astype(np.float64)
        depth = read_depth(fbo, (0, 0, *SIZE))
        info = {
            "texel": rs.light_map.texel,
            "map": rs.light_map.texture is not None,
            "masks": len(rs.masks.groups),
        }
    finally:
        rs.release()
        free_target(ctx, fbo)
    return img, depth, info


def _casters(world) -> trimesh.Trimesh:
    parts = []
    for it in build_items(world)[0]:
        if it.floor:
            continue
        data = mesh_data(it)
        parts.append(
            trimesh.Trimesh(
                data.positions @ it.model[:3, :3].T + it.model[:3, 3], data.indices, process=False
            )
        )
    return trimesh.util.concatenate(parts)


@pytest.mark.slow
def test_light_map_equals_the_per_light_ray_cast_truth(ctx):
    world = _world()
    img, depth, info = _render(ctx, world)
    assert info["map"] and info["masks"] == 0
    cam = world.camera
    pts = unproject(
        depth,
        perspective(cam.cfg.fov_y, SIZE[0] / SIZE[1], NEAR, FAR)
        @ look_at(cam.position, cam.target, cam.up),
    )
    valid = (
        (np.abs(pts[..., 1]) < 2e-3) & (np.abs(pts[..., 0]) < 1.95) & (np.abs(pts[..., 2]) < 1.95)
    )
    assert valid.sum() > 20000
    casters = _casters(world)
    up = np.array([0.0, 1.0, 0.0])

    expected = np.full((int(valid.sum()), 3), 1.0 * MAT.ka)  # ambient 1.0
    band = np.zeros(valid.shape, dtype=bool)
    shadowed_by = []
    for light in LIGHTS:
        lvec = to_light(light)

        def cast(p, n, lvec=lvec):
            dirs = np.ascontiguousarray(np.broadcast_to(lvec, p.shape))
            return casters.ray.intersects_any(p + n * 1e-4, dirs)

        truth = np.zeros(valid.shape, dtype=bool)
        truth[valid] = cast(pts[valid], np.broadcast_to(up, pts[valid].shape))
        shadowed_by.append(truth)
        band |= penumbra_band(
            pts, np.broadcast_to(up, pts.shape), truth, valid, info["texel"], cast
        )
        term = srgb_decode(light.color) * light.power * max(float(lvec[1]), 0.0)
        expected += MAT.kd * np.where(truth[valid][:, None], 0.0, term)
    expected = display(expected * srgb_decode(MAT.color))

    # The scene must test what can go wrong: one light's shadows overlapping each other
    # (board and ball) and shadows of different lights overlapping.
    two = (np.sum(shadowed_by, axis=0) >= 2) & valid
    assert two.sum() > 200, "shadows of different lights must overlap"

    outside = valid & ~band
    err = np.abs(img[valid] - expected).max(axis=1)[outside[valid]]
    assert (err > 3).mean() < 0.005, f"{(err > 3).sum()} of {len(err)} floor pixels differ"
    assert np.median(err) <= 1.0


def test_light_map_matches_the_masks_it_replaces(ctx):
    """Same picture as the per-light masks, up to their different texel grids."""
    world = _world()
    with_map, _, info = _render(ctx, world, FloorShadows.AUTO)
    with_masks, _, masks_info = _render(ctx, world, FloorShadows.MASKS)
    assert info["map"] and masks_info["masks"] == 1 and not masks_info["map"]
    diff = np.abs(with_map - with_masks).max(axis=2)
    assert (diff > 3).mean() < 0.01
    assert np.median(diff) == 0


def test_shiny_floor_uses_masks_and_no_shadows_use_neither(ctx):
    shiny = material(color=(0.7, 0.6, 0.5), ka=0.3, kd=0.8, ks=0.4)
    _, _, info = _render(ctx, _world(mat=shiny))
    assert not info["map"] and info["masks"] == 1
    world = _world()
    world.render = replace(world.render, shadows=False)
    _, _, info = _render(ctx, world)
    assert not info["map"] and info["masks"] == 0


@pytest.mark.parametrize("count", [1, MAX_LIGHTS])
def test_light_map_holds_one_to_max_lights(ctx, count):
    """Up to MAX_LIGHTS lights (each a depth layer in the map's pass); light below the horizon
    and grazing light are never subtracted."""
    lights = [
        DirectionalLight((np.cos(k), -1.0 + 0.05 * k, np.sin(k)), 0.05, (1.0, 1.0, 1.0))
        for k in range(count - 1)
    ]
    lights.append(DirectionalLight((0.0, 1.0, 0.0), 0.5, (1.0, 1.0, 1.0)))  # from below
    world = _world(lights=lights)
    img, depth, info = _render(ctx, world)
    assert info["map"]
    without_below, _, _ = _render(ctx, _world(lights=lights[:-1]))
    unlit, _, _ = _render(ctx, _world(lights=[]))
    cam = world.camera
    pts = unproject(
        depth,
        perspective(cam.cfg.fov_y, SIZE[0] / SIZE[1], NEAR, FAR)
        @ look_at(cam.position, cam.target, cam.up),
    )
    floor = np.abs(pts[..., 1]) < 2e-3
    assert floor.sum() > 20000
    # The light from below reaches no floor pixel: with it or without, the floor is the same.
    assert np.abs(img - without_below)[floor].max() <= 1
    # No light takes any away: every pixel at least as bright as with no light at all.
    assert (img >= unlit - 1).all()
    if count > 1:  # and the grazing lights do light the floor
        assert np.median((img - unlit)[floor].sum(axis=-1)) >= 30


def test_top_face_first_splits_a_box():
    data = load_mesh(floor_entity(1).mesh.path, (4.0, 0.1, 4.0))
    idx, top = top_face_first(data.positions, data.indices)
    assert top == 2 and len(idx) == len(data.indices)
    tri = data.positions[idx[:top]]
    assert np.allclose(tri[..., 1], data.positions[:, 1].max())
    assert not np.allclose(data.positions[idx[top:]][..., 1], data.positions[:, 1].max())


def test_floor_sides_skip_shadows_only_when_nothing_can_shadow_them(ctx):
    """A ball beyond the floor's front edge shadows the front face (the light comes from
    the front): then the sides are shadowed as with depth maps everywhere; with every
    caster over the floor they cannot be and are drawn without shadow taps."""
    from game.systems.render.meshes import on_box_faces

    light = DirectionalLight((0.0, -0.5, -1.0), 1.0, (1.0, 1.0, 1.0))
    cam = Camera.placed(CameraConfig((0.3, 0.25, 3.2), (0.0, -0.05, 2.0), 40.0))
    mat = material(color=(0.7, 0.7, 0.7), ka=0.2, kd=0.8, ks=0.0)

    def render(ball_z: float, floor_shadows: FloorShadows = FloorShadows.AUTO):
        entities = [
            floor_entity(1, size=(4.0, 4.0), mat=mat),
            ball_entity(2, pos=(0.0, 0.1), radius=0.08, z=ball_z, mat=mat),
        ]
        world = make_world(
            entities, [light], cam, shading="phong", shadow_map_size=1024, pcf=4, ambient=1.0
        )
        fbo = offscreen_framebuffer(ctx, SIZE)
        rs = FloorPathRenderer(ctx, floor_shadows=floor_shadows)
        try:
            paths = rs.update(world, fbo, (0, 0, *SIZE)).shadow_paths
            # With the light map the floor's top face reads it and its sides the depth maps
            # or nothing; the ball always reads the depth maps.
            skipped = paths.get(ShadowPath.NONE, 0) == 1
            if floor_shadows is FloorShadows.AUTO:
                assert paths[ShadowPath.FLOOR_LIGHT] == 1
                assert paths[ShadowPath.DEPTH_MAPS] == (1 if skipped else 2)
            return read_pixels(fbo, (0, 0, *SIZE)).astype(int), skipped
        finally:
            rs.release()
            free_target(ctx, fbo)

    beyond, skipped = render(2.3)
    maps, _ = render(2.3, FloorShadows.MAPS)
    away, _ = render(-5.0)
    assert not skipped
    darker = (away - beyond).max(axis=2) > 40
    assert darker.sum() > 50, "the ball must shadow the floor's front face"
    assert (np.abs(beyond - maps).max(axis=2)[darker] <= 3).mean() > 0.97
    _, skipped = render(0.0)
    assert skipped

    box = load_mesh(floor_entity(1).mesh.path, (4.0, 0.1, 4.0))
    idx, top = top_face_first(box.positions, box.indices)
    assert on_box_faces(box.positions, idx[top:])
    step = np.vstack([box.positions, [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.0, 0.5]]])
    assert not on_box_faces(step, np.array([[len(step) - 3, len(step) - 2, len(step) - 1]]))


def _maps(ctx, pcf: int, monkeypatch) -> tuple[np.ndarray, np.ndarray | None, bool]:
    """The light map and its prefiltered copy (used part, float levels) after one frame,
    prefiltered wherever the taps allow (this small frame would not be worth it)."""
    monkeypatch.setattr(floor_light, "worth_prefiltering", lambda pcf, pixels, texels: True)
    world = _world()
    world.render = replace(world.render, pcf=pcf)
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        fl = rs.light_map
        w, h = fl.used
        cw, ch = fl.capacity

        def used(tex) -> np.ndarray:
            raw = np.frombuffer(tex.read(), dtype=np.uint8).reshape(ch, cw, 4)
            return raw[:h, :w].astype(np.float64)

        assert fl.texture is not None and fl.filtered is not None
        assert fl.sampled is (fl.filtered if fl.prefiltered else fl.texture)
        return used(fl.texture), used(fl.filtered) if fl.prefiltered else None, fl.prefiltered
    finally:
        rs.release()
        free_target(ctx, fbo)


@pytest.mark.parametrize("pcf", [4, 16])
def test_prefiltered_map_holds_the_block_means_the_taps_average(ctx, pcf, monkeypatch):
    """For K x K taps (K even), texel k of the prefiltered map is the mean of the K x K map
    texels around the corner after texel k: the value the floor's taps average there."""
    raw, filtered, prefiltered = _maps(ctx, pcf, monkeypatch)
    assert prefiltered and filtered is not None
    k = int(round(pcf**0.5))
    h, w = raw.shape[:2]
    lo = k // 2 - 1  # first texel whose block lies inside the map
    want = np.zeros((h - k + 1, w - k + 1, 3))
    for dy in range(k):
        for dx in range(k):
            want += raw[dy : dy + h - k + 1, dx : dx + w - k + 1, :3]
    want /= k * k
    got = filtered[lo : lo + h - k + 1, lo : lo + w - k + 1, :3]
    assert np.abs(got - want).max() <= 1.0  # one 8-bit rounding
    assert (raw[..., :3] < 250).mean() > 0.01  # shadows fell on the map
    assert not np.array_equal(got, raw[lo : lo + h - k + 1, lo : lo + w - k + 1, :3])


def test_odd_taps_read_the_map_itself(ctx, monkeypatch):
    raw, filtered, prefiltered = _maps(ctx, 9, monkeypatch)
    assert not prefiltered and filtered is None


def test_prefiltering_is_chosen_where_it_saves_taps():
    """The prefilter costs PREFILTER_TEXEL_COST floor taps a texel and saves pcf - 1 taps a
    floor pixel: worth it for a full-size frame's floor, not for a small one, never for an
    odd side of taps."""
    texels = 250_000
    cost = floor_light.PREFILTER_TEXEL_COST
    assert floor_light.worth_prefiltering(4, 700_000, texels)
    assert not floor_light.worth_prefiltering(4, 175_000, texels)
    edge = cost * texels / 3
    assert floor_light.worth_prefiltering(4, edge * 1.01, texels)
    assert not floor_light.worth_prefiltering(4, edge * 0.99, texels)
    # 16 taps: 15 saved a pixel, 4 taps a texel to prefilter.
    assert floor_light.worth_prefiltering(16, cost * 4 * texels / 15 * 1.01, texels)
    assert not floor_light.worth_prefiltering(9, 10**9, texels)
    assert not floor_light.worth_prefiltering(1, 10**9, texels)


def test_the_prefilter_choice_holds_within_its_band(ctx, monkeypatch):
    """As the camera moves the floor's pixel estimate wanders about the balance point; the
    map switches between prefiltered and raw only once the estimate is PREFILTER_BAND past
    it, so the floor does not swap between one tap and four from frame to frame."""
    world = _world()
    world.render = replace(world.render, pcf=4)
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    pixels = [0.0]
    monkeypatch.setattr(type(rs), "_floor_pixels", lambda self, items, view, size: pixels[0])
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        w, h = rs.light_map.used
        edge = floor_light.PREFILTER_TEXEL_COST * w * h / 3  # the balance point, 4 taps
        band = 1.0 + floor_light.PREFILTER_BAND
        seen = []
        for f in (0.0, 1.1, band * 1.02, 1.0, 1.0 / band * 1.02, 1.0 / band / 1.02, 1.1):
            pixels[0] = edge * f
            world.lights[0] = replace(world.lights[0], power=world.lights[0].power * 0.99)
            rs.update(world, fbo, (0, 0, *SIZE))  # (a new light power: the map is redrawn)
            assert rs.light_map.used == (w, h)
            seen.append(rs.light_map.prefiltered)
        assert seen == [False, False, True, True, True, False, False]
    finally:
        rs.release()
        free_target(ctx, fbo)


def test_a_full_size_default_view_prefilters_and_a_small_one_does_not(ctx):
    """The app's choice on the default scene: its 1280x720 frame's floor is worth the
    prefilter, the same view at 320x180 is not."""
    from game import DEFAULT_SCENE
    from game.config.loader import load_scene
    from game.world.build import build_world

    for size, want in (((1280, 720), True), ((320, 180), False)):
        world = build_world(load_scene(DEFAULT_SCENE))
        fbo = offscreen_framebuffer(ctx, size)
        rs = RenderSystem(ctx)
        try:
            rs.update(world, fbo, (0, 0, *size))
            assert rs.light_map.prefiltered is want, size
        finally:
            rs.release()
            free_target(ctx, fbo)


@pytest.mark.parametrize("pcf", [4, 16])
def test_the_floor_takes_its_taps_whether_or_not_the_map_is_prefiltered(ctx, pcf, monkeypatch):
    """Prefiltering only moves where the floor's K x K taps are averaged (once a texel, not
    once a pixel): the default view's picture with the raw map, read K^2 times a pixel, is
    the prefiltered one's to an 8-bit rounding. (One tap of the raw map, which a small
    frame read before, moved shadow edges by up to 62 levels.)"""
    from game import DEFAULT_SCENE
    from game.config.loader import load_scene
    from game.systems.render.frame import read_rgba
    from game.world.build import build_world

    size = (320, 180)
    world = build_world(load_scene(DEFAULT_SCENE))
    world.render = replace(world.render, pcf=pcf)
    fbo = offscreen_framebuffer(ctx, size)
    shots = {}
    try:
        for worth in (True, False):
            monkeypatch.setattr(floor_light, "worth_prefiltering", lambda p, n, t, w=worth: w)
            rs = RenderSystem(ctx)
            try:
                rs.update(world, fbo, (0, 0, *size))
                assert rs.light_map.prefiltered is worth
                shots[worth] = read_rgba(fbo).astype(np.int16)
            finally:
                rs.release()
    finally:
        free_target(ctx, fbo)
    assert np.abs(shots[True] - shots[False]).max() <= 2
    # The shadows fell on the floor: the taps had edges to filter.
    assert (shots[False][..., :3].max(axis=2) < 0.6 * shots[False][..., :3].max()).mean() > 0.01
