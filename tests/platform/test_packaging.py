"""The wheel carries the whole product: every Python package, and the shaders, assets and
config files beside the package, found through importlib.resources once installed.

The slow test builds the wheel from a copy of the source files, installs it into a fresh
virtual environment outside the repository (dependencies from the package index), and runs
`swingball render` and `swingball simulate` from another folder: both must write the same
output as the checkout does.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tomllib
import venv
import zipfile
from pathlib import Path

import pytest
from PIL import Image

import game

REPO = Path(__file__).resolve().parents[2]
PYPROJECT = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
SETUPTOOLS = PYPROJECT["tool"]["setuptools"]
DATA_FOLDERS = ("shaders", "assets", "config")
#: What the wheel is built from: pyproject.toml reads nothing else.
SOURCE = ("pyproject.toml", "README.md", "LICENSE", "game", *DATA_FOLDERS)


def _package_folder(package: str) -> Path:
    """The source folder setuptools builds `package` from (package-dir mapping applied)."""
    mapping = SETUPTOOLS.get("package-dir", {})
    parts = package.split(".")
    for i in range(len(parts), 0, -1):
        prefix = ".".join(parts[:i])
        if prefix in mapping:
            return REPO / mapping[prefix] / Path(*parts[i:])
    return REPO / Path(*parts)


def test_every_python_package_is_listed() -> None:
    on_disk = {
        ".".join(p.parent.relative_to(REPO).parts)
        for p in (REPO / "game").rglob("*.py")
        if "__pycache__" not in p.parts
    }
    listed = {p for p in SETUPTOOLS["packages"] if not p.startswith("game.data")}
    assert listed == on_disk, "update [tool.setuptools] packages in pyproject.toml"


def test_every_data_file_is_package_data() -> None:
    covered = set()
    for package, patterns in SETUPTOOLS["package-data"].items():
        folder = _package_folder(package)
        for pattern in patterns:
            covered |= {p for p in folder.glob(pattern) if p.is_file()}
    shipped = {p for name in DATA_FOLDERS for p in (REPO / name).rglob("*") if p.is_file()}
    assert shipped - covered == set(), "add a [tool.setuptools.package-data] pattern"
    assert (REPO / "game" / "py.typed") in covered


def test_checkout_finds_the_data_beside_the_package() -> None:
    assert game.ROOT == REPO
    assert game.DEFAULT_SCENE.is_file() and game.DEFAULT_KEYS.is_file()
    assert sorted(game.SHADERS_DIR.glob("*.frag"))


def _copy_source(into: Path) -> Path:
    into.mkdir()
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info")
    for name in SOURCE:
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, into / name, ignore=ignore)
        else:
            shutil.copy2(src, into / name)
    return into


def _env() -> dict[str, str]:
    """The environment without anything pointing back at the checkout or its venv."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    bin_dir = str(Path(sys.executable).parent)
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep) if p != bin_dir)
    return env


def _run(cmd: list[str | Path], cwd: Path, timeout: float = 600) -> str:
    proc = subprocess.run(
        [str(c) for c in cmd],
        cwd=cwd,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert proc.returncode == 0, f"{cmd}: {proc.stdout}\n{proc.stderr}"
    return proc.stdout


@pytest.mark.gl
@pytest.mark.slow
def test_wheel_installs_into_a_fresh_venv_and_both_commands_run(tmp_path: Path) -> None:
    src = _copy_source(tmp_path / "src")
    dist = tmp_path / "dist"
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-w", dist, src], tmp_path)
    (wheel,) = dist.glob("swingball-*.whl")
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
    for folder in DATA_FOLDERS:
        for path in (REPO / folder).rglob("*"):
            if path.is_file():
                assert f"game/data/{path.relative_to(REPO).as_posix()}" in names
    assert "game/py.typed" in names
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)

    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True).create(env_dir)
    python = env_dir / "bin" / "python"
    _run([python, "-m", "pip", "install", "--quiet", wheel], tmp_path)

    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    where = _run([python, "-c", "import game; print(game.ROOT)"], elsewhere).strip()
    assert Path(where).is_relative_to(env_dir) and Path(where).name == "data"

    swingball = env_dir / "bin" / "swingball"
    _run([swingball, "render", "--size", "160x90", "--time", "1.5", "--out", "a.png"], elsewhere)
    _run([swingball, "simulate", "--seconds", "2", "--out", "a.json"], elsewhere)

    # The same two commands from the checkout's own environment write the same files.
    here = [sys.executable, "-m", "game"]
    _run([*here, "render", "--size", "160x90", "--time", "1.5", "--out", "b.png"], elsewhere)
    _run([*here, "simulate", "--seconds", "2", "--out", "b.json"], elsewhere)
    with Image.open(elsewhere / "a.png") as a, Image.open(elsewhere / "b.png") as b:
        assert a.size == (160, 90)
        assert a.tobytes() == b.tobytes()
    trajectory = (elsewhere / "a.json").read_text(encoding="utf-8")
    assert '"samples"' in trajectory
    assert trajectory == (elsewhere / "b.json").read_text(encoding="utf-8")
