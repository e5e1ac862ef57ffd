"""A context without what the renderer needs fails at start with one clear message."""

from __future__ import annotations

import numpy as np
import pytest

from game.systems.render.context import RenderError, check_capabilities, texture_anisotropy

#: What a minimal GL 3.3 context reports, but for a texture size the renderer can use.
GL33 = {
    "GL_MAX_TEXTURE_IMAGE_UNITS": 16,
    "GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS": 48,
    "GL_MAX_TEXTURE_SIZE": 4096,
    "GL_MAX_FRAGMENT_INPUT_COMPONENTS": 128,
}


class FakeContext:
    def __init__(self, version: int, **info: int) -> None:
        self.version_code = version
        self.info = {"GL_RENDERER": "FakeGL", **GL33, **info}


def test_gl_below_3_3_is_named():
    with pytest.raises(RenderError, match=r"OpenGL 3\.3 core is required.*3\.2.*FakeGL"):
        check_capabilities(FakeContext(320))


def test_gl_3_3s_sixteen_texture_units_are_enough():
    check_capabilities(FakeContext(330), required=())


@pytest.mark.parametrize(
    "key,have,needs",
    [
        # The albedo and the four floor masks of 16 lights (depth maps can share one).
        ("GL_MAX_TEXTURE_IMAGE_UNITS", 4, r"4 fragment texture units.*needs 5"),
        # Bound at once: albedo, 15 depth-map textures, 4 floor masks.
        ("GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS", 19, r"19 combined texture units.*needs 20"),
        ("GL_MAX_FRAGMENT_INPUT_COMPONENTS", 64, r"64 fragment input components.*needs 88"),
    ],
)
def test_a_limit_below_the_renderers_need_is_named(key, have, needs):
    with pytest.raises(RenderError, match=rf"{needs} \(FakeGL\)"):
        check_capabilities(FakeContext(450, **{key: have}), required=())


def test_a_capable_context_passes(ctx):
    check_capabilities(ctx)


def test_shader_includes_expand_in_place_and_refuse_loops(tmp_path):
    """`#include "file"` (GLSL has none) pastes a file from the shader folder; line numbers
    after it stay the including file's, and files that include each other are refused."""
    from game.systems.render.programs import source

    (tmp_path / "lib.glsl").write_text("float twice(float x) { return 2.0 * x; }\n")
    (tmp_path / "a.frag").write_text('// a\n#include "lib.glsl"\nvoid main() {}\n')
    text = source("a.frag", {"N": "3"}, tmp_path)
    lines = text.splitlines()
    assert lines[:3] == ["#version 330 core", "#define N 3", "#line 1"]
    assert "float twice(float x) { return 2.0 * x; }" in lines
    assert lines[lines.index("void main() {}") - 1] == "#line 3"
    (tmp_path / "b.glsl").write_text('#include "c.glsl"\n')
    (tmp_path / "c.glsl").write_text('#include "b.glsl"\n')
    with pytest.raises(RenderError, match="include each other"):
        source("b.glsl", None, tmp_path)
    with pytest.raises(RenderError, match="cannot be read"):
        (tmp_path / "d.frag").write_text('#include "missing.glsl"\n')
        source("d.frag", None, tmp_path)


class AnisoContext:
    """What texture_anisotropy reads: the renderer's name and the extension's limit."""

    def __init__(self, renderer: str) -> None:
        self.info = {"GL_RENDERER": renderer}
        self.extensions = {"GL_EXT_texture_filter_anisotropic"}
        self.max_anisotropy = 16.0


@pytest.mark.parametrize(
    "renderer,want",
    [
        ("llvmpipe (LLVM 15.0.6, 256 bits)", 1.0),
        ("SwiftShader Device (LLVM 10.0.0)", 1.0),
        ("NVIDIA GeForce RTX 3060/PCIe/SSE2", 16.0),
        ("Mesa Intel(R) UHD Graphics 620 (KBL GT2)", 16.0),
    ],
)
def test_textures_are_anisotropic_on_a_gpu_and_trilinear_on_a_cpu(renderer, want):
    assert texture_anisotropy(AnisoContext(renderer)) == want  # type: ignore[arg-type]


def test_the_scene_textures_use_the_contexts_anisotropy(ctx):
    from game.systems.render import RenderSystem

    renderer = RenderSystem(ctx)
    try:
        texture = renderer.scene.textures.upload(np.zeros((4, 4, 4), np.uint8))
        assert texture.anisotropy == texture_anisotropy(ctx)
    finally:
        renderer.release()
