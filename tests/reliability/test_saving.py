"""Saving a scene (game/config/writer.py): atomic, survives interruption at every point,
reloads equal to what was saved, and a folder that cannot be written gives a message.

Interruptions are simulated two ways: each step of the write (create the temporary file,
write, flush, fsync, rename, fsync the folder) is made to fail in turn, and a subprocess that
saves in a loop is killed with SIGKILL at arbitrary moments.
"""

from __future__ import annotations

import errno
import os
import random
import signal
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import pytest
from cli_runs import cli_env
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scene_mutations import default_scene, mutate, to_toml

from game import DEFAULT_SCENE, ROOT
from game.config import load_scene
from game.config.schema import SceneConfig
from game.config.writer import save_scene
from game.errors import ConfigError, UserError


def _same(a: SceneConfig, b: SceneConfig) -> bool:
    return replace(a, source=None) == replace(b, source=None)


@pytest.fixture
def old_and_new(tmp_path: Path) -> tuple[Path, str, SceneConfig]:
    """A saved scene file (its text) and a different scene to save over it."""
    path = tmp_path / "scene.toml"
    save_scene(load_scene(DEFAULT_SCENE), path)
    new = replace(load_scene(DEFAULT_SCENE), lights=())
    return path, path.read_text(encoding="utf-8"), new


def _files(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_save_goes_through_a_synced_temporary_file_in_the_same_folder(
    old_and_new, monkeypatch
) -> None:
    path, _, new = old_and_new
    calls: list[tuple] = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(fd: int) -> None:
        calls.append(("fsync", os.path.realpath(f"/proc/self/fd/{fd}")))
        real_fsync(fd)

    def rename(src, dst) -> None:
        calls.append(("replace", str(src), str(dst)))
        real_replace(src, dst)

    monkeypatch.setattr(os, "fsync", fsync)
    monkeypatch.setattr(os, "replace", rename)
    save_scene(new, path)
    kinds = [c[0] for c in calls]
    assert kinds == ["fsync", "replace", "fsync"], calls  # file, rename, then the folder
    temp = calls[1][1]
    assert calls[0][1] == temp and Path(temp).parent == path.parent
    assert Path(temp).name.startswith(".scene.toml.") and calls[1][2] == str(path)
    assert calls[2][1] == str(path.parent)
    assert _same(load_scene(path), new)
    assert _files(path.parent) == ["scene.toml"]


class _FailingFile:
    """A file object that writes `keep` characters of the text, then fails like a full disk."""

    def __init__(self, real, keep: int, fail: str) -> None:
        self._real, self._keep, self._fail = real, keep, fail

    def write(self, text: str) -> int:
        self._real.write(text[: self._keep])
        if self._fail == "write":
            raise OSError(errno.ENOSPC, "No space left on device")
        return len(text)

    def flush(self) -> None:
        self._real.flush()
        if self._fail == "flush":
            raise OSError(errno.EIO, "Input/output error")

    def fileno(self) -> int:
        return self._real.fileno()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self._real.close()


def _fail_with(exc: BaseException):
    def fail(*args, **kwargs):
        raise exc

    return fail


#: Each step of a save, made to fail in turn (how: see the test), and Ctrl+C mid-save.
STEPS = ["mkstemp", "write-half", "write-nothing", "flush", "fsync", "replace", "interrupt"]


@pytest.mark.parametrize("step", STEPS)
def test_a_save_interrupted_at_any_step_leaves_the_previous_file(
    old_and_new, monkeypatch, step: str
) -> None:
    path, old_text, new = old_and_new
    real_fdopen = os.fdopen
    error: type[BaseException] = UserError
    if step == "mkstemp":
        monkeypatch.setattr(
            tempfile, "mkstemp", _fail_with(OSError(errno.EROFS, "Read-only file system"))
        )
    elif step.startswith("write"):
        keep = 0 if step == "write-nothing" else len(old_text) // 2
        monkeypatch.setattr(
            os, "fdopen", lambda *a, **k: _FailingFile(real_fdopen(*a, **k), keep, "write")
        )
    elif step == "flush":
        monkeypatch.setattr(
            os, "fdopen", lambda *a, **k: _FailingFile(real_fdopen(*a, **k), 10**9, "flush")
        )
    elif step == "fsync":
        monkeypatch.setattr(os, "fsync", _fail_with(OSError(errno.EIO, "Input/output error")))
    elif step == "replace":
        monkeypatch.setattr(os, "replace", _fail_with(OSError(errno.EXDEV, "Cross-device")))
    else:  # Ctrl+C (or any BaseException) in the middle of the write
        monkeypatch.setattr(os, "fsync", _fail_with(KeyboardInterrupt()))
        error = KeyboardInterrupt
    with pytest.raises(error) as caught:
        save_scene(new, path)
    monkeypatch.undo()
    if error is UserError:
        message = str(caught.value)
        assert message.startswith(f"{path}: cannot save the scene (") and "\n" not in message
    assert path.read_text(encoding="utf-8") == old_text
    assert _files(path.parent) == ["scene.toml"]  # no temporary file left behind


def test_a_failing_folder_sync_after_the_rename_keeps_the_new_file(
    old_and_new, monkeypatch
) -> None:
    """Past the rename the new file is complete; syncing the folder is best effort."""
    path, _, new = old_and_new
    real_open = os.open

    def open_(file, flags, *args, **kwargs):
        if os.path.isdir(file):
            raise OSError(errno.EACCES, "Permission denied")
        return real_open(file, flags, *args, **kwargs)

    monkeypatch.setattr(os, "open", open_)
    save_scene(new, path)
    monkeypatch.undo()
    assert _same(load_scene(path), new)


SAVER = """
import sys
from dataclasses import replace
from game import DEFAULT_SCENE
from game.config import load_scene
from game.config.writer import save_scene
a = load_scene(DEFAULT_SCENE)
b = replace(a, lights=a.lights[:1])
save_scene(a, sys.argv[1])
print("ready", flush=True)
i = 0
while True:
    save_scene(b if i % 2 else a, sys.argv[1])
    i += 1
"""


def test_killing_a_process_mid_save_leaves_a_whole_file(tmp_path: Path) -> None:
    """SIGKILL at arbitrary moments of a save loop: the file is always one whole scene."""
    import subprocess

    path = tmp_path / "scene.toml"
    a = load_scene(DEFAULT_SCENE)
    b = replace(a, lights=a.lights[:1])
    rng = random.Random(5)
    for _ in range(4):
        proc = subprocess.Popen(
            [sys.executable, "-c", SAVER, str(path)],
            cwd=ROOT,
            env=cli_env(),
            stdout=subprocess.PIPE,
            text=True,
        )
        try:
            assert proc.stdout is not None and proc.stdout.readline().strip() == "ready"
            time.sleep(rng.uniform(0.01, 0.2))
        finally:
            proc.send_signal(signal.SIGKILL)
            proc.communicate(timeout=30)
        back = load_scene(path)
        assert _same(back, a) or _same(back, b)
    # A kill can leave a temporary file beside the scene; it is never the scene itself.
    assert all(n == "scene.toml" or n.startswith(".scene.toml.") for n in _files(tmp_path))


BASE = default_scene()


@settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(choices=st.lists(st.integers(0, 10**6), min_size=12, max_size=12))
def test_any_loadable_scene_saves_and_reloads_equal(tmp_path: Path, choices: list[int]) -> None:
    """Load a mutant of the shipped scene; if it loads, what is saved reloads equal."""
    it = iter(choices * 4)
    source = tmp_path / "in.toml"
    source.write_text(to_toml(mutate(BASE, lambda n: next(it) % n)), encoding="utf-8")
    try:
        cfg = load_scene(source)
    except ConfigError:
        return
    saved = save_scene(cfg, tmp_path / "out" / "saved.toml")
    assert _same(load_scene(saved), cfg)


def test_unwritable_destinations_give_one_line_not_a_crash(tmp_path: Path) -> None:
    cfg = load_scene(DEFAULT_SCENE)
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    for path in (
        blocker / "scene.toml",
        Path("/proc/swingball-no-such/scene.toml"),
        tmp_path / "folder-named-like-the-file",
    ):
        if path.name.startswith("folder"):
            path.mkdir()
        with pytest.raises(UserError) as caught:
            save_scene(cfg, path)
        message = str(caught.value)
        assert (
            message.startswith(f"{path.resolve()}: cannot save the scene") and "\n" not in message
        ), message


def test_a_missing_folder_is_created(tmp_path: Path) -> None:
    cfg = load_scene(DEFAULT_SCENE)
    saved = save_scene(cfg, tmp_path / "new" / "deeper" / "scene.toml")
    assert _same(load_scene(saved), cfg)


@pytest.mark.gl
def test_the_app_reports_a_failed_save_in_the_hud_and_keeps_running(tmp_path: Path) -> None:
    from game import DEFAULT_KEYS
    from game.app.loop import App, AppOptions
    from game.app.window import open_window
    from game.config.keys import load_key_bindings
    from game.world.build import build_world, world_to_config

    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    gl = open_window((64, 48), headless=True)
    app = App(
        gl,
        build_world(load_scene(DEFAULT_SCENE)),
        load_key_bindings(DEFAULT_KEYS),
        AppOptions(save_path=blocker / "scene.toml", fixed_dt=1 / 60, panel=False),
    )
    try:
        before = replace(world_to_config(app.world), source=None)
        app.world.requests.save = blocker / "scene.toml"
        app.frame()
        texts = [m.text for m in app.world.ui.messages]
        assert any("cannot save the scene" in t for t in texts), texts
        assert replace(world_to_config(app.world), source=None) == before
        app.frame()
        assert not app.closing and app.ctx.error == "GL_NO_ERROR"
    finally:
        app.release()
        gl.close()
