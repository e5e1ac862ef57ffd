"""Shared fixtures: paths to the shipped scene, a temporary scene writer, a private Xvfb X
server for the tests that need a real display."""

from __future__ import annotations

import shutil
import subprocess
import time
from collections.abc import Callable, Iterator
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


@pytest.fixture(scope="session")
def xvfb_display() -> Iterator[str]:
    """The DISPLAY name of an Xvfb started for this session (skips if Xvfb is absent)."""
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb)")
    number = next(
        n
        for n in range(150, 250)
        if not Path(f"/tmp/.X11-unix/X{n}").exists() and not Path(f"/tmp/.X{n}-lock").exists()
    )
    server = subprocess.Popen(
        ["Xvfb", f":{number}", "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    socket = Path(f"/tmp/.X11-unix/X{number}")
    deadline = time.monotonic() + 10
    while not socket.exists():
        if server.poll() is not None or time.monotonic() > deadline:
            server.kill()
            pytest.fail(f"Xvfb :{number} did not start")
        time.sleep(0.05)
    yield f":{number}"
    server.terminate()
    server.wait(timeout=10)


#: Fixtures that hand a test an OpenGL context (tests/render's and tests/reliability's).
GL_FIXTURES = frozenset({"gl_context", "ctx"})
#: Fixtures that use the Xvfb X server (`xvfb_display`; `display` names it in tests/app).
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
