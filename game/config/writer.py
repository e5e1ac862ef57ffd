"""Write a `SceneConfig` back as TOML that `load_scene` reads to the same config, atomically.

Atomic: the text goes to a temporary file in the target's folder, is flushed and fsynced,
then `os.replace`d over the target, so a crash leaves the old file or the new one, never half;
the file keeps the old one's permissions (a new one gets the umask's, as `open()` would).
Keys are written in their declaration order (`game.config.schema`); shipped meshes and
textures by their name, other files relative to the saved file's folder (posix separators).
"""

from __future__ import annotations

import json
import math
import os
import stat
import tempfile
from enum import Enum
from pathlib import Path
from typing import Any

from game.assets import finders
from game.config.params import Kind, Param
from game.config.schema import (
    PARAMS,
    Look,
    MeshConfig,
    SceneConfig,
    default_fit,
    section_params,
)
from game.errors import UserError


def _num(value: float | int) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if not math.isfinite(value):
        raise ValueError(f"cannot write {value!r} to a scene file")
    return repr(float(value))  # shortest text that reads back to the same float


def _vec(values: tuple[float, ...]) -> str:
    return "[" + ", ".join(_num(v) for v in values) + "]"


def _str(text: str) -> str:
    return json.dumps(text, ensure_ascii=False)  # JSON string escapes are valid TOML


def _path(path: Path, folder: Path) -> str:
    """A shipped asset by its name; another file relative to the saved file's folder."""
    name = finders.asset_name(path)
    if name is not None:
        return _str(name)
    try:
        return _str(Path(os.path.relpath(path, folder)).as_posix())
    except ValueError:  # another drive on Windows
        return _str(path.as_posix())


def value_text(p: Param, value: Any, folder: Path) -> str:
    """The TOML text of one value of parameter `p`."""
    if p.kind is Kind.CHOICE:
        return _str(str(value.value if isinstance(value, Enum) else value))
    if p.kind is Kind.ASSET:
        return _path(value, folder)
    if p.kind in (Kind.VECTOR, Kind.COLOR, Kind.DIRECTION):
        return _vec(tuple(value))
    if p.kind is Kind.NUMBER:
        return _num(float(value))
    return _num(value)


def _fields(lines: list[str], section: str, cfg: object, folder: Path, kind: str = "") -> None:
    """`key = value` for every declared key of `section` (unset optional files left out)."""
    for p in section_params(section):
        value = getattr(cfg, p.key)
        if (p.only is not None and p.only != kind) or (p.kind is Kind.ASSET and value is None):
            continue
        if section == "material" and p.key == "look" and value is Look.SCENE:
            continue  # implied: the table always has its colour (see `mesh_text`)
        lines.append(f"{p.key} = {value_text(p, value, folder)}")
    mesh = getattr(cfg, "mesh", None)
    if isinstance(mesh, MeshConfig):
        lines.append(f"mesh = {mesh_text(mesh, folder, on_swing=section == 'swing')}")


def mesh_text(mesh: MeshConfig, folder: Path, on_swing: bool = False) -> str:
    """`"file"` when the placement is the file's default, else an inline table with the
    keys that differ from it. (A material table is always written with its `color`, which
    makes `look = "scene"` the loader's default there, so only `look = "mesh"` is written.)"""
    file = value_text(PARAMS["mesh.file"], mesh.file, folder)
    defaults = MeshConfig(file=mesh.file, fit=default_fit(mesh.file, on_swing))
    extra = [
        f"{p.key} = {value_text(p, getattr(mesh, p.key), folder)}"
        for p in section_params("mesh")
        if p.key != "file" and getattr(mesh, p.key) != getattr(defaults, p.key)
    ]
    return f"{{ file = {file}, {', '.join(extra)} }}" if extra else file


def _table(
    lines: list[str], header: str, section: str, cfg: object, folder: Path, kind: str = ""
) -> None:
    lines += ["", header]
    _fields(lines, section, cfg, folder, kind)


def scene_to_toml(cfg: SceneConfig, folder: Path) -> str:
    """The TOML text of a scene; paths are made relative to `folder`."""
    folder = Path(folder).resolve()
    lines = ["# SwingBall scene, saved by the app. Units: metres, kilograms, seconds, degrees."]
    _table(lines, "[simulation]", "simulation", cfg.simulation, folder)
    if cfg.ball is not None:
        _table(lines, "[ball]", "ball", cfg.ball, folder)
        _table(lines, "[ball.material]", "material", cfg.ball.material, folder)
    for swing in cfg.swings:
        _table(lines, "[[swing]]", "swing", swing, folder, kind=swing.kind)
        _table(lines, "[swing.material]", "material", swing.material, folder)
    for light in cfg.lights:
        _table(lines, "[[light]]", "light", light, folder)
    _table(lines, "[camera]", "camera", cfg.camera, folder)
    if cfg.floor is not None:
        _table(lines, "[floor]", "floor", cfg.floor, folder)
        _table(lines, "[floor.material]", "material", cfg.floor.material, folder)
    _table(lines, "[scene]", "scene", cfg.scene, folder)
    _table(lines, "[render]", "render", cfg.render, folder)
    return "\n".join(lines) + "\n"


def _umask() -> int:
    """The process's umask: from /proc on Linux, else by setting it and putting it back
    (which another thread could see for an instant)."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def file_mode(path: Path) -> int:
    """The permissions a rewrite of `path` keeps: the old file's, or for a new file what
    `open()` would give one (0o666 less the umask: 0o644 with the usual 022)."""
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        return 0o666 & ~_umask()


def atomic_write(path: Path, text: str) -> None:
    """Replace `path` with `text` so that readers see the old or the new file, never part.

    The temporary file is made private (mkstemp's 0o600) and given the target's mode
    (`file_mode`) before it replaces it, so the result is a normal user file.
    """
    path = Path(path)
    mode = file_mode(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            os.chmod(tmp, mode)
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    try:  # make the rename itself durable
        dir_fd = os.open(path.parent, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass
    finally:
        os.close(dir_fd)


def save_scene(cfg: SceneConfig, path: Path | str) -> Path:
    """Write `cfg` to `path` atomically; UserError (one line) if the folder is not writable."""
    path = Path(path).expanduser().resolve()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(path, scene_to_toml(cfg, path.parent))
    except OSError as exc:
        raise UserError(f"{path}: cannot save the scene ({exc.strerror or exc})") from None
    return path
