"""A missing EGL, GL, X11, FreeType or fontconfig library stops a command with one line naming
the library and the package to install, never a loader's traceback.

The failures are made the way a machine without the package makes them: the loader is given
a library name that does not exist (glcontext's own GLCONTEXT_LINUX_LIB* variables), or
ctypes is made unable to find or open the library before the command starts.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from game import native

pytestmark = pytest.mark.skipif(
    not sys.platform.startswith("linux"), reason="the checked libraries are Linux's"
)

#: Runs `python -c HIDE LIB args...`: the command with libLIB neither findable nor loadable.
HIDE = """
import ctypes, ctypes.util, sys
hidden = sys.argv.pop(1)
real_find, real_init = ctypes.util.find_library, ctypes.CDLL.__init__
ctypes.util.find_library = lambda name: None if name == hidden else real_find(name)
def init(self, name, *args, **kwargs):
    if name and f"lib{hidden}." in str(name):
        raise OSError(f"{name}: cannot open shared object file: No such file or directory")
    real_init(self, name, *args, **kwargs)
ctypes.CDLL.__init__ = init
from game.cli import main
raise SystemExit(main(sys.argv[1:]))
"""


def _swingball(
    args: list[str], cwd: Path, hide: str | None = None, **env: str
) -> subprocess.CompletedProcess[str]:
    full_env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    full_env.update(env)
    prefix = ["-c", HIDE, hide] if hide else ["-m", "game"]
    return subprocess.run(
        [sys.executable, *prefix, *args],
        cwd=cwd,
        env=full_env,
        capture_output=True,
        text=True,
        timeout=120,
    )


def _one_line(proc: subprocess.CompletedProcess[str]) -> str:
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    (line,) = proc.stderr.strip().splitlines()
    return line


def test_the_libraries_this_machine_has_are_found() -> None:
    assert native.missing(native.BY_NAME.values()) is None


def test_a_library_that_cannot_be_loaded_is_named_with_its_package(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv(native.EGL.variable, "libEGL.so.404")
    line = native.missing(native.HEADLESS)
    assert line is not None
    assert line.startswith("cannot load libEGL.so.404 (the EGL library, for headless OpenGL)")
    assert "sudo apt-get install libegl1" in line


@pytest.mark.parametrize(("library", "package"), [(native.EGL, "libegl1"), (native.GL, "libgl1")])
def test_render_without_egl_or_gl_is_one_line(
    tmp_path: Path, library: native.Library, package: str
) -> None:
    gone = f"lib{library.name}.so.404"
    proc = _swingball(["render", "--out", "x.png"], tmp_path, **{library.variable: gone})
    line = _one_line(proc)
    assert line.startswith(f"swingball: cannot load {gone} (the {library.name} library")
    assert f"sudo apt-get install {package}" in line
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize(
    ("hidden", "package"),
    [
        ("EGL", "libegl1"),
        # the fonts load after the headless window opens, which takes a working EGL driver
        pytest.param("freetype", "libfreetype6", marks=pytest.mark.gl),
        pytest.param("fontconfig", "libfontconfig1", marks=pytest.mark.gl),
    ],
)
def test_headless_play_without_a_library_is_one_line(
    tmp_path: Path, hidden: str, package: str
) -> None:
    """EGL is loaded with the window; FreeType and fontconfig when the HUD makes its text."""
    line = _one_line(_swingball(["play", "--headless", "--frames", "2"], tmp_path, hide=hidden))
    assert f"lib{hidden}.so.* is not installed (the {hidden} library" in line
    assert f"sudo apt-get install {package}" in line


def test_simulate_needs_no_gl_library(tmp_path: Path) -> None:
    proc = _swingball(["simulate", "--seconds", "0.5"], tmp_path, hide="GL")
    assert proc.returncode == 0, proc.stderr
    assert '"samples"' in proc.stdout


@pytest.mark.xvfb
def test_window_without_libgl_is_one_line(tmp_path: Path, xvfb_display: str) -> None:
    line = _one_line(
        _swingball(["play", "--frames", "2"], tmp_path, hide="GL", DISPLAY=xvfb_display)
    )
    assert "libGL.so.* is not installed (the GL library, for OpenGL)" in line
    assert "install libgl1" in line


def test_no_libx11_means_no_display_and_says_which_package(tmp_path: Path) -> None:
    """Without libX11 pyglet cannot open a display: the fallback line names the package."""
    code = (
        HIDE.replace("from game.cli import main", "from game.app.window import display_problem")
        .replace("raise SystemExit(main(sys.argv[1:]))", "print(display_problem())")
        .strip()
    )
    proc = subprocess.run(
        [sys.executable, "-c", code, "X11"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("libX11.so.* is not installed (the X11 library")
    assert "install libx11-6" in proc.stdout


def test_only_pyglets_library_errors_are_explained() -> None:
    assert native.explain_import_error(ImportError("No module named 'imgui_bundle'")) is None
    line = native.explain_import_error(ImportError('Library "xkbcommon" not found.'))
    assert line is not None and "the xkbcommon library (libxkbcommon.so.*)" in line
