"""Albedo textures on a CPU rasterizer: display values with a mip chain averaged in linear
light, filtered within the nearer mip level and decoded in the shader after filtering
(shaders/lighting.glsl, albedo_at). The picture must stay near the one a GPU's sRGB,
trilinear textures give, and every 8-bit level must decode to its value."""

from __future__ import annotations

from pathlib import Path

import moderngl
import numpy as np
import pytest
from helpers_render import floor_entity, free_target, make_world, material, srgb_decode

from game import ASSETS_DIR, SHADERS_DIR
from game.config.schema import CameraConfig, ToneMap
from game.systems.render import RenderSystem, read_pixels
from game.systems.render import scene as scene_module
from game.systems.render.colour import linear_to_srgb
from game.systems.render.context import cpu_rasterizer, offscreen_framebuffer
from game.systems.render.programs import shared_defines, source
from game.systems.render.resources import Resources
from game.systems.render.textures import TextureCache, linear_mip_chain
from game.world.components import Camera

VERT = """#version 330
in vec2 in_position;
void main() { gl_Position = vec4(in_position, 0.0, 1.0); }
"""
FRAG = """
#include "lighting.glsl"
out vec4 f_out;
void main() {
    f_out = vec4(albedo_at((gl_FragCoord.xy) / vec2(256.0, 1.0)), 1.0);
}
"""


def _decoded_on_gpu(ctx: moderngl.Context, folder: Path) -> np.ndarray:
    """albedo_at of a 256 x 1 display-value texture holding every 8-bit level (red)."""
    frag = folder / "albedo.frag"
    frag.write_text(FRAG, encoding="utf-8")
    defines = {**shared_defines(), "ALBEDO_DISPLAY": "1", "NUM_LIGHTS": "0"}
    prog = ctx.program(vertex_shader=VERT, fragment_shader=source(str(frag), defines, SHADERS_DIR))
    quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype="f4"))
    vao = ctx.vertex_array(prog, [(quad, "2f", "in_position")])
    levels = np.zeros((1, 256, 4), dtype=np.uint8)
    levels[0, :, 0] = np.arange(256)
    tex = ctx.texture((256, 1), 4, levels.tobytes())
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    out = ctx.texture((256, 1), 4, dtype="f4")
    fbo = ctx.framebuffer([out])
    try:
        fbo.use()
        ctx.viewport = (0, 0, 256, 1)
        tex.use(0)
        prog["u_albedo"].value = 0
        vao.render(moderngl.TRIANGLE_STRIP)
        return np.frombuffer(fbo.read(components=4, dtype="f4"), dtype="f4")[0::4].astype(float)
    finally:
        free_target(ctx, fbo)
        for obj in (vao, quad, prog, tex, out):
            obj.release()


def test_every_8_bit_level_decodes_within_its_stated_error(ctx, tmp_path):
    """Within 0.2 % of the sRGB curve (the shader says 0.17 %), white exactly 1, and each
    level re-encoded lands within 0.05 of an 8-bit step of itself."""
    got = _decoded_on_gpu(ctx, tmp_path)
    want = srgb_decode(np.arange(256) / 255.0)
    assert got[255] == pytest.approx(1.0, abs=1e-6)
    assert np.all(np.abs(got - want) <= 0.002 * want + 1e-7)
    again = linear_to_srgb(np.clip(got, 0.0, 1.0)) * 255.0
    assert np.abs(again - np.arange(256)).max() < 0.05


def test_mip_levels_are_averaged_in_linear_light():
    """Black and white texels average to linear 0.5, display 188, not the display mean 128."""
    checker = np.zeros((4, 4, 4), dtype=np.uint8)
    checker[..., 3] = 255
    checker[0::2, 0::2, :3] = checker[1::2, 1::2, :3] = 255
    chain = linear_mip_chain(checker)
    assert [level.shape for level in chain] == [(2, 2, 4), (1, 1, 4)]
    assert np.all(chain[0][..., :3] == 188) and np.all(chain[1][..., :3] == 188)
    assert np.all(chain[0][..., 3] == 255)


def test_the_uploaded_texture_holds_the_linear_chain(ctx):
    """What the GL texture's levels hold is the chain above, not the driver's mipmaps."""
    rng = np.random.default_rng(4)
    rgba = rng.integers(0, 256, (16, 32, 4), dtype=np.uint8)
    cache = TextureCache(Resources(ctx), srgb=False, linear_mips=True)
    tex = cache.upload(rgba)
    try:
        for level, want in enumerate(linear_mip_chain(rgba), start=1):
            h, w = want.shape[:2]
            got = np.frombuffer(tex.read(level=level), dtype=np.uint8).reshape(h, w, 4)
            assert np.array_equal(got, want), f"level {level}"
    finally:
        tex.release()
        cache.white.release()


def _floor_picture(ctx, path: Path) -> np.ndarray:
    mat = material(color=(1.0, 1.0, 1.0), texture=path, ka=1.0, kd=0.0, ks=0.0)
    cam = Camera.placed(CameraConfig((0.0, 0.6, 2.0), (0.0, 0.0, -2.0), 50.0), (0.0, 1.0, 0.0))
    world = make_world(
        [floor_entity(1, size=(10.0, 8.0), mat=mat)],
        [],
        cam,
        ambient=1.0,
        tone_map=ToneMap.NONE,
        exposure=0.0,
    )
    size = (240, 160)
    fbo = offscreen_framebuffer(ctx, size)
    rs = RenderSystem(ctx)
    try:
        rs.update(world, fbo, (0, 0, *size))
        return read_pixels(fbo, (0, 0, *size)).astype(np.int32)[..., :3]
    finally:
        rs.release()
        free_target(ctx, fbo)


#: Mean and 99th-percentile difference (8-bit levels) allowed per shipped texture between
#: the CPU rasterizer's albedo (display values, filtered within the nearer mip level, then
#: decoded) and a GPU's (sRGB, trilinear). Measured on llvmpipe: floor 0.32 / 3, wood 0.75 /
#: 4, marble 0.62 / 6, metal 0.38 / 2, ball 2.9 / 44 (its high-contrast pattern laid over a
#: floor to the distance, where it aliases either way). The bounds add about a third.
SHIPPED = {
    "floor": (0.45, 4),
    "wood": (1.0, 6),
    "marble": (0.85, 8),
    "metal": (0.5, 3),
    "ball": (4.0, 60),
}


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_display_values_show_the_srgb_textures_picture(ctx, monkeypatch, name):
    """A shipped texture on a floor running to the distance (every mip level in view): the
    CPU path and a GPU's (sRGB textures, trilinear) give the same picture within SHIPPED."""
    if not cpu_rasterizer(ctx):
        pytest.skip("the display-value path is a CPU rasterizer's")
    path = ASSETS_DIR / "textures" / f"{name}.png"
    display = _floor_picture(ctx, path)
    monkeypatch.setattr(scene_module, "cpu_rasterizer", lambda ctx: False)
    srgb = _floor_picture(ctx, path)
    diff = np.abs(display - srgb)
    mean, p99 = SHIPPED[name]
    assert not np.array_equal(display, srgb)  # both paths ran
    assert diff.mean() <= mean
    assert np.percentile(diff, 99) <= p99
