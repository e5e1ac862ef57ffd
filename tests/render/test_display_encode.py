"""The display transform's sRGB encode (shaders/output.glsl) against IEC 61966-2-1's formula:
a polynomial stands in for the power segment, held here to a small part of an 8-bit step."""

from __future__ import annotations

from pathlib import Path

import moderngl
import numpy as np
import pytest
from helpers_render import free_target, srgb_decode, srgb_encode

from game import SHADERS_DIR
from game.systems.render.programs import shared_defines, source

pytestmark = pytest.mark.gl

VERT = """
in vec2 in_position;
void main() { gl_Position = vec4(in_position, 0.0, 1.0); }
"""
FRAG = """
#include "output.glsl"
uniform sampler2D u_values;
out vec4 f_out;
void main() {
    float c = texelFetch(u_values, ivec2(gl_FragCoord.xy), 0).r;
    f_out = vec4(srgb_encode(vec3(c)).r, 0.0, 0.0, 1.0);
}
"""


def encode_on_gpu(ctx: moderngl.Context, values: np.ndarray, folder: Path) -> np.ndarray:
    """srgb_encode of each value, as the GPU computes it (float32 in, float32 out); the
    test shader is written to `folder` and includes shaders/output.glsl."""
    values = np.ascontiguousarray(values, dtype="f4").reshape(1, -1)
    w = values.shape[1]
    frag = folder / "encode.frag"
    frag.write_text(FRAG, encoding="utf-8")
    fs = source(str(frag), {**shared_defines(), "TONE_MAP": "TONE_MAP_NONE"}, SHADERS_DIR)
    vs = "#version 330\n" + VERT
    prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
    quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype="f4"))
    vao = ctx.vertex_array(prog, [(quad, "2f", "in_position")])
    src = ctx.texture((w, 1), 1, values.tobytes(), dtype="f4")
    src.filter = (moderngl.NEAREST, moderngl.NEAREST)
    out = ctx.texture((w, 1), 1, dtype="f4")
    fbo = ctx.framebuffer([out])
    try:
        fbo.use()
        ctx.viewport = (0, 0, w, 1)
        src.use(0)
        if "u_values" in prog:
            prog["u_values"].value = 0
        vao.render(moderngl.TRIANGLE_STRIP)
        return np.frombuffer(fbo.read(components=1, dtype="f4"), dtype="f4").astype(np.float64)
    finally:
        free_target(ctx, fbo)
        for obj in (vao, quad, prog, src, out):
            obj.release()


def test_encode_is_within_a_thirtieth_of_an_8_bit_step_of_the_formula(ctx, tmp_path):
    # Dense over 0..1 and around the linear segment's end (0.0031308).
    values = np.concatenate([np.linspace(0.0, 1.0, 4001), np.linspace(0.002, 0.005, 301)])
    got = encode_on_gpu(ctx, values, tmp_path)
    err = np.abs(got - srgb_encode(values)) * 255.0
    assert err.max() < 0.03, f"worst {err.max():.4f} of a step at {values[err.argmax()]:.5f}"


def test_every_8_bit_level_decoded_encodes_back_to_itself(ctx, tmp_path):
    levels = np.arange(256) / 255.0
    got = encode_on_gpu(ctx, srgb_decode(levels), tmp_path)
    assert np.array_equal(np.round(got * 255.0), np.arange(256))
