"""Shared fixtures: paths to the shipped scene and a temporary scene writer."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from game import DEFAULT_SCENE

# Helper modules imported by the tests get pytest's assertion details too (values shown on
# failure), not only the test modules and conftest files.
pytest.register_assert_rewrite("app_expect", "cli_runs", "helpers_render", "scene_mutations")


@pytest.fixture
def default_scene() -> Path:
    return DEFAULT_SCENE


@pytest.fixture
def write_scene(tmp_path: Path) -> Callable[[str], Path]:
    """Write TOML text to a scene file in a temporary folder and return its path."""

    def write(text: str, name: str = "scene.toml") -> Path:
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        return path

    return write


#: Fixtures that hand a test an OpenGL context (tests/render's and tests/reliability's).
GL_FIXTURES = frozenset({"gl_context", "ctx"})
#: Fixtures that start an Xvfb X server (tests/app/test_xvfb.py's and tests/platform's).
XVFB_FIXTURES = frozenset({"display", "xvfb_display"})


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Mark tests by the fixtures they use: `gl` for a GL context, `xvfb` for an X server.
    Tests that make a context another way (a headless window, a subprocess that renders)
    carry the `gl` mark themselves; docs/testing.md says how the marks are checked."""
    for item in items:
        names = set(getattr(item, "fixturenames", ()))
        if names & XVFB_FIXTURES:
            item.add_marker(pytest.mark.xvfb)
        if names & GL_FIXTURES:
            item.add_marker(pytest.mark.gl)
