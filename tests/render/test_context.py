"""A context without what the renderer needs fails at start with one clear message."""

from __future__ import annotations

import pytest

from game.systems.render.context import RenderError, check_capabilities


class FakeContext:
    def __init__(self, version: int, **info: int) -> None:
        self.version_code = version
        self.info = {"GL_RENDERER": "FakeGL", **info}


def test_gl_below_3_3_is_named():
    with pytest.raises(RenderError, match=r"OpenGL 3\.3 core is required.*3\.2.*FakeGL"):
        check_capabilities(FakeContext(320))


def test_too_few_texture_units_is_named():
    with pytest.raises(RenderError, match="16 fragment texture units.*needs 21"):
        check_capabilities(FakeContext(450, GL_MAX_TEXTURE_IMAGE_UNITS=16))


def test_a_capable_context_passes(ctx):
    check_capabilities(ctx)
