"""The context's limits: with GL 3.3's 16 fragment texture units every feature still renders
(16 lights' depth maps share textures as tiles), and where even tiles cannot hold the lights
they are capped with a message naming the limits. The limits are simulated by handing the
renderer smaller ones than llvmpipe's (32 units, 16384-texel textures)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from helpers_render import (
    ball_entity,
    board_entity,
    floor_entity,
    free_target,
    make_world,
    material,
    oblique_camera,
    samplers,
)
from PIL import Image

from game.bench.baseline import OriginalRenderer
from game.bench.baseline.original import max_lights
from game.bench.floor_paths import FloorPathRenderer, FloorShadows
from game.config.schema import MAX_LIGHTS
from game.systems.render import GlLimits, read_limits, read_pixels
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.limits import shadow_layout
from game.world.components import DirectionalLight

SIZE = (160, 120)
GL33_UNITS = 16


def _lights(count: int) -> list[DirectionalLight]:
    """Lights from all round the sky, so every map has its own shadows on the floor."""
    return [
        DirectionalLight(
            (0.8 * np.cos(2.4 * k), -1.0, 0.8 * np.sin(2.4 * k)), 0.12, (1.0, 0.9 - 0.02 * k, 0.8)
        )
        for k in range(count)
    ]


def _world(tmp_path, count: int = MAX_LIGHTS, **render: object):
    tex = tmp_path / "checker.png"
    checker = (np.indices((32, 32)).sum(axis=0) // 8 % 2 * 150 + 60).astype(np.uint8)
    Image.fromarray(np.dstack([checker] * 3)).save(tex)
    # A floor much larger than the casters' shadows: most of it lies outside every light's
    # fitted map, where a look-up must not stray into a neighbouring tile.
    entities = [
        floor_entity(1, size=(6.0, 6.0), mat=material(ks=0.0)),
        board_entity(2, mat=material(texture=tex)),
        ball_entity(3, pos=(0.1, 1.3)),
    ]
    return make_world(entities, _lights(count), oblique_camera(), **render)


def _gl33(ctx) -> GlLimits:
    return replace(read_limits(ctx), texture_units=GL33_UNITS, combined_texture_units=48)


def _render(ctx, world, limits, floor=FloorShadows.AUTO):
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = FloorPathRenderer(ctx, floor_shadows=floor, limits=limits)
    try:
        stats = rs.update(world, fbo, (0, 0, *SIZE))
        image = read_pixels(fbo, (0, 0, *SIZE)).astype(int)
        most = max(samplers(prog) for prog in rs.scene.programs.compiled())
        return image, stats, rs.shadows.layout, most, rs.notices()
    finally:
        rs.release()
        free_target(ctx, fbo)


@pytest.mark.parametrize("floor", list(FloorShadows))
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_sixteen_texture_units_render_every_feature_as_the_full_context(
    ctx, tmp_path, floor, shading
):
    """16 lights on 16 units: the maps go two to a texture and no shader samples more than
    16 textures, yet the picture (texture, shadows of all 16 lights, the floor's light map
    or masks, debug view and gizmos) is the one the full context renders."""
    world = _world(tmp_path, shading=shading, shadow_debug=True, gizmos=True)
    full, full_stats, full_layout, full_most, _ = _render(ctx, world, read_limits(ctx), floor)
    image, stats, layout, most, notices = _render(ctx, world, _gl33(ctx), floor)
    assert full_layout.per_texture == 1 and full_most == 1 + MAX_LIGHTS  # the untiled path
    assert layout.per_texture == 2 and layout.textures == MAX_LIGHTS // 2
    assert most <= GL33_UNITS
    assert stats.lights == stats.shadow_maps == MAX_LIGHTS and not notices
    assert stats.draws == full_stats.draws
    # The same sums in float32 (tiles at halves of the texture add exact offsets).
    assert np.abs(image - full).max() <= 1
    world.render = replace(world.render, shadows=False)
    unshadowed, *_ = _render(ctx, world, _gl33(ctx), floor)
    assert (np.abs(unshadowed - image).max(axis=2) > 10).sum() > 200, "shadows must show"


def test_lights_beyond_what_the_limits_can_shadow_are_capped_with_a_message(ctx, tmp_path):
    """5 units leave 4 depth-map textures, and a 4096-texel map fills a 4096-texel texture:
    4 lights get shadows, the rest are left out, and the message names both limits."""
    world = _world(tmp_path, shadow_map_size=4096)
    limits = replace(read_limits(ctx), texture_units=5, max_texture_size=4096)
    image, stats, layout, most, notices = _render(ctx, world, limits)
    assert stats.lights == stats.shadow_maps == layout.lights == 4
    assert most <= 5
    assert len(notices) == 1
    note = notices[0]
    for needle in ("4 of 16 lights", "GL_MAX_TEXTURE_IMAGE_UNITS", "GL_MAX_TEXTURE_SIZE 4096"):
        assert needle in note
    assert "shadow_map_size 2048 keeps all 16" in note
    # What it says works: at 2048 the 16 maps tile four to a texture.
    assert shadow_layout(16, 2048, limits).lights == 16
    assert np.isfinite(image).all() and image.max() > 0


@pytest.mark.parametrize(
    "lights,size,units,max_size,per,cols,rows,kept",
    [
        (16, 512, 32, 16384, 1, 1, 1, 16),  # llvmpipe: a texture per light
        (15, 512, 16, 4096, 1, 1, 1, 15),  # 15 maps + albedo = 16 units
        (16, 512, 16, 4096, 2, 2, 1, 16),
        (16, 4096, 16, 8192, 2, 2, 1, 16),
        (16, 1024, 5, 4096, 4, 4, 1, 16),  # 4 textures of 4 tiles
        (16, 4096, 16, 4096, 1, 1, 1, 15),  # no room for a second tile: capped
        (16, 2048, 2, 4096, 4, 2, 2, 4),  # one texture, 2 x 2 tiles: capped
    ],
)
def test_shadow_layout(ctx, lights, size, units, max_size, per, cols, rows, kept):
    limits = replace(read_limits(ctx), texture_units=units, max_texture_size=max_size)
    layout = shadow_layout(lights, size, limits)
    assert (layout.per_texture, layout.cols, layout.rows, layout.lights) == (per, cols, rows, kept)
    assert layout.textures <= units - 1
    assert bool(layout.note) == (kept < lights)
    assert cols * size <= max_size and rows * size <= max_size


def test_the_baseline_fits_its_lights_into_the_limits(ctx, tmp_path):
    """The original's method needs a texture per light: on 16 units it shadows 15."""
    assert max_lights(read_limits(ctx)) == MAX_LIGHTS
    assert max_lights(_gl33(ctx)) == GL33_UNITS - 1
    world = _world(tmp_path)
    fbo = offscreen_framebuffer(ctx, SIZE)
    baseline = OriginalRenderer(ctx, limits=_gl33(ctx))
    try:
        stats = baseline.update(world, fbo, (0, 0, *SIZE))
        most = max(samplers(prog) for prog in baseline.scene.programs.compiled())
    finally:
        baseline.release()
        free_target(ctx, fbo)
    assert stats.lights == stats.shadow_maps == GL33_UNITS - 1
    assert most <= GL33_UNITS
