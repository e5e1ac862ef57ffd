"""Antialiasing against a 16x-supersampled render of the same frame: every method lowers
the error over the edge pixels, each by at least what it can promise here (llvmpipe)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from helpers_render import ball_entity, board_entity, floor_entity, make_world, material

from game.bench.antialias import edge_mask, error, render, supersampled
from game.config.schema import Antialias, CameraConfig, SkyMode, ToneMap
from game.systems.render.antialias import EdgeSource, edge_sources
from game.systems.render.context import is_software
from game.world.components import Camera, DirectionalLight

SIZE = (1280, 720)
LIGHTS = [
    DirectionalLight((-0.3, -1.0, -0.5), 2.0, (1.0, 0.96, 0.88)),
    DirectionalLight((0.5, -0.8, -0.6), 0.4, (0.6, 0.7, 1.0)),
]
#: Edge error of "off" over each method's, at least (measured here: 5.0x, 2.9x, 1.5x).
#: GPAA's area coverage of straight edges is near exact and llvmpipe's MSAA has 4 samples
#: (2x is drawn as 4x); FXAA has only the picture's luma to go on. The default method must
#: cut the error 3x.
GAIN = {Antialias.GPAA: 3.0, Antialias.MSAA4: 2.5, Antialias.FXAA: 1.2}


def _world():
    entities = [
        floor_entity(1, size=(6.0, 6.0), mat=material(color=(0.6, 0.6, 0.58), ks=0.0)),
        board_entity(
            2,
            center=(-0.2, 0.8),
            board=(1.4, 0.08, 0.5),
            tilt=math.radians(-12.0),
            mat=material(color=(0.8, 0.55, 0.3), ks=0.1),
        ),
        board_entity(
            3,
            center=(0.6, 1.35),
            board=(1.6, 0.03, 0.3),
            tilt=math.radians(25.0),
            mat=material(color=(0.75, 0.5, 0.3), ks=0.1),
        ),
        ball_entity(4, pos=(0.3, 1.0), radius=0.12, mat=material(color=(0.85, 0.18, 0.12))),
    ]
    cam = Camera.placed(CameraConfig((0.4, 1.9, 3.2), (0.1, 0.9, 0.0), 45.0))
    return make_world(
        entities,
        LIGHTS,
        cam,
        background=(0.3, 0.48, 0.72),
        tone_map=ToneMap.NEUTRAL,
        exposure=-1.0,
        sky=SkyMode.GRADIENT,
    )


@pytest.fixture(scope="module")
def truth(gl_context):
    with gl_context:
        world = _world()
        return world, supersampled(gl_context, world, SIZE), edge_mask(gl_context, world, SIZE)


def _edge_error(ctx, truth, method: Antialias) -> float:
    world, reference, mask = truth
    world.render = replace(world.render, antialias=method)
    return error(render(ctx, world, SIZE), reference, mask)


def test_the_scene_has_edges_to_antialias(ctx, truth):
    _, _, mask = truth
    assert 2000 < mask.sum() < 0.05 * SIZE[0] * SIZE[1]
    assert _edge_error(ctx, truth, Antialias.OFF) > 6.0


@pytest.mark.parametrize("method", list(GAIN))
def test_each_method_cuts_the_edge_error(ctx, truth, method):
    off = _edge_error(ctx, truth, Antialias.OFF)
    err = _edge_error(ctx, truth, method)
    assert off / err >= GAIN[method], f"{method.value}: {off:.2f} -> {err:.2f} levels"


def test_antialiasing_leaves_flat_areas_alone(ctx, truth):
    """Where the picture without antialiasing already equals the supersampled one (two
    pixels clear of any pixel that does not), GPAA and MSAA change nothing."""
    world, reference, _ = truth
    world.render = replace(world.render, antialias=Antialias.OFF)
    off = render(ctx, world, SIZE).astype(int)
    detail = np.abs(off - reference).max(axis=-1) > 1.5
    near = detail.copy()
    for dy in (-2, -1, 0, 1, 2):
        for dx in (-2, -1, 0, 1, 2):
            near |= np.roll(np.roll(detail, dy, 0), dx, 1)
    assert (~near).mean() > 0.5
    for method in (Antialias.GPAA, Antialias.MSAA4):
        world.render = replace(world.render, antialias=method)
        img = render(ctx, world, SIZE).astype(int)
        changed = np.abs(img - off).max(axis=-1) > 2
        assert (changed & ~near).mean() < 1e-3, method.value


def test_auto_is_gpaa_on_llvmpipe_and_msaa_on_a_gpu(ctx):
    from game.systems.render import RenderSystem

    rs = RenderSystem(ctx)
    try:
        want = Antialias.GPAA if is_software(ctx.info["GL_RENDERER"]) else Antialias.MSAA4
        assert rs.antialias.method(Antialias.AUTO) is want
        assert is_software("llvmpipe (LLVM 15.0.6, 256 bits)")
        assert not is_software("NVIDIA GeForce RTX 3060/PCIe/SSE2")
        # More samples than the context has: the most it has, said in one line.
        if ctx.max_samples < 8:
            assert rs.antialias.method(Antialias.MSAA8) is not Antialias.MSAA8
            assert "GL_MAX_SAMPLES" in rs.antialias.note
    finally:
        rs.release()


def test_edge_sources_draw_each_item_once(ctx):
    """The floor's top face and sides are two parts of one mesh: its edges count once."""
    from game.systems.render import RenderSystem
    from game.systems.render.context import offscreen_framebuffer

    world = _world()
    rs = RenderSystem(ctx)
    fbo = offscreen_framebuffer(ctx, SIZE)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        items, _ = rs.scene.items(world)
        view = rs.scene.view(world.camera, (0, 0, *SIZE))
        from game.systems.render.scene import Part

        pairs = zip(items, rs.scene.lod_meshes(items, view), strict=True)
        parts = [Part(it, mesh, 0, 1, None) for it, mesh in pairs for _ in (0, 1)]
        sources = edge_sources(parts)
        assert len(sources) == len(items)
        assert all(isinstance(s, EdgeSource) for s in sources)
    finally:
        rs.release()
        ctx.extra["home"].use()
        fbo.release()
