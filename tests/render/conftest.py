"""A headless EGL context shared by the render tests; every test must leave no GL error."""

from __future__ import annotations

from collections.abc import Iterator

import moderngl
import pytest

from game.systems.render import create_headless


@pytest.fixture(scope="session")
def gl_context() -> Iterator[moderngl.Context]:
    ctx, home = create_headless((8, 8))
    # Tests bind `home` before freeing their own targets: moderngl re-binds the last bound
    # framebuffer after creating objects, and re-binding a deleted one is an invalid operation.
    ctx.extra = {"home": home}
    yield ctx
    home.release()
    ctx.release()


@pytest.fixture
def ctx(gl_context: moderngl.Context) -> Iterator[moderngl.Context]:
    # Other tests (the render command) make their own contexts current: take ours back.
    with gl_context:
        assert gl_context.error == "GL_NO_ERROR"
        yield gl_context
        assert gl_context.error == "GL_NO_ERROR", "a GL error was raised during the test"
