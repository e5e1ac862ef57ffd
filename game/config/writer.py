"""Write a `SceneConfig` back as TOML that `load_scene` reads to the same config, atomically.

Atomic: the text goes to a temporary file in the target's folder, is flushed and fsynced,
then `os.replace`d over the target, so a crash leaves the old file or the new one, never half;
the file keeps the old one's permissions (a new one gets the umask's, as `open()` would).
Keys are written in their declaration order (`game.config.schema`); shipped meshes and
textures by their name, other files relative to the saved file's folder (posix separators).

Numbers read like a person wrote them: a value that still loads to what the scene file it
came from said (`SceneConfig.source`: a value the user never touched) is written as that
file wrote it, `[0.5, -0.8, -0.6]` for a light's direction the loader normalised; any other
is rounded to the precision its parameter declares (`Param.written`: 4 decimals for metres,
3 for degrees, 6 significant digits for the rest) and written in the fewest digits that
read back to that.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import stat
import tempfile
from collections.abc import Iterator, Sequence
from dataclasses import fields, replace
from enum import Enum
from pathlib import Path
from typing import Any

from game.assets import finders
from game.config.params import Kind, Param
from game.config.reader import Table
from game.config.schema import (
    ARRAYS,
    PARAMS,
    Look,
    MaterialConfig,
    MeshConfig,
    SceneConfig,
    SwingConfig,
    default_fit,
    section_params,
)
from game.errors import ConfigError, UserError

#: The kinds whose values are numbers, written at their parameter's precision.
_NUMERIC = (Kind.NUMBER, Kind.VECTOR, Kind.COLOR, Kind.DIRECTION)


def _num(value: float | int) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if not math.isfinite(value):
        raise ValueError(f"cannot write {value!r} to a scene file")
    return repr(float(value))  # shortest text that reads back to the same float


def _vec(values: Sequence[float]) -> str:
    return "[" + ", ".join(_num(v) for v in values) + "]"


def _as_read(p: Param, raw: Any, value: Any) -> str | None:
    """The source file's text of `p` if it loads to `value` (the user never changed it):
    the loader accepts only a number or a list of numbers for a numeric key."""
    try:
        loaded = Table({p.key: raw}, Path("<source>")).param(p, p.default)
    except ConfigError:
        return None
    if loaded != (tuple(value) if isinstance(value, list) else value):
        return None
    return _vec(raw) if isinstance(raw, list) else _num(raw)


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
        # each component at the precision `p` declares, its digits counted from the largest
        values = tuple(float(v) for v in value)
        scale = max((abs(v) for v in values), default=0.0)
        return _vec(tuple(p.written(v, scale) for v in values))
    if p.kind is Kind.NUMBER:
        return _num(p.written(float(value)))
    return _num(value)


def _key_line(p: Param, value: Any, folder: Path, source: Any) -> str:
    """`key = value`; a number kept as `source` (the table it was read from) wrote it, where
    that still reads back to `value`."""
    raw = _sub(source, p.key) if p.kind in _NUMERIC else None
    text = None if raw is None else _as_read(p, raw, value)
    return f"{p.key} = {text or value_text(p, value, folder)}"


def _fields(lines: list[str], section: str, cfg: object, folder: Path, source: Any) -> None:
    """`key = value` for every declared key of `section` (unset optional files, and keys of
    the other kind of swing, left out); `source`: the table the values were read from, whose
    numbers are kept as written where they still hold."""
    kind = getattr(cfg, "kind", None)
    for p in section_params(section):
        value = getattr(cfg, p.key)
        if (p.only is not None and p.only != kind) or (p.kind is Kind.ASSET and value is None):
            continue
        if section == "material" and p.key == "look" and value is Look.SCENE:
            continue  # implied: the table always has its colour (see `mesh_text`)
        lines.append(_key_line(p, value, folder, source))
    mesh = getattr(cfg, "mesh", None)
    if isinstance(mesh, MeshConfig):
        text = mesh_text(mesh, folder, section == "swing", _sub(source, "mesh"))
        lines.append(f"mesh = {text}")


def mesh_text(mesh: MeshConfig, folder: Path, on_swing: bool = False, source: Any = None) -> str:
    """`"file"` when the placement is the file's default, else an inline table with the
    keys that differ from it; `source`: the mesh table it was read from, whose numbers are
    kept as written where they still hold (as `_fields` keeps a table's). (A material table
    is always written with its `color`, which makes `look = "scene"` the loader's default
    there, so only `look = "mesh"` is written.)"""
    file = value_text(PARAMS["mesh.file"], mesh.file, folder)
    defaults = MeshConfig(file=mesh.file, fit=default_fit(mesh.file, on_swing))
    extra = []
    for p in section_params("mesh"):
        value = getattr(mesh, p.key)
        if p.key == "file" or value == getattr(defaults, p.key):
            continue
        extra.append(_key_line(p, value, folder, source))
    return f"{{ file = {file}, {', '.join(extra)} }}" if extra else file


def _table(lines: list[str], section: str, cfg: Any, folder: Path, source: Any) -> None:
    """`[section]` (`[[section]]` for a swing or a light) and its keys, then its material's
    table where it has one; `source`: the table it was read from."""
    many = section in ("swing", "light")
    lines += ["", f"[[{section}]]" if many else f"[{section}]"]
    _fields(lines, section, cfg, folder, source)
    material = getattr(cfg, "material", None)
    if isinstance(material, MaterialConfig):
        lines += ["", f"[{section}.material]"]
        _fields(lines, "material", material, folder, _sub(source, "material"))


def _sub(table: Any, key: str) -> Any:
    return table.get(key) if isinstance(table, dict) else None


def _source(cfg: SceneConfig) -> dict[str, Any]:
    """The scene file the config was read from, its base merged in, as TOML data ({} if
    there is none now)."""
    if cfg.source is None:
        return {}
    from game.config.loader import read_scene_document

    try:
        return read_scene_document(cfg.source)
    except ConfigError:
        return {}


def _held(swing: SwingConfig) -> SwingConfig:
    """The swing with its corner radius at most half its board's thickness as written (the
    loader's rule across the two keys, which rounding each on its own could break). A swing
    that breaks the rule before rounding is written as it is, for the loader to refuse."""
    half = PARAMS["swing.board"].written(swing.board[1]) / 2
    held = swing.corner_radius <= swing.board[1] / 2
    if held and PARAMS["swing.corner_radius"].written(swing.corner_radius) > half:
        return replace(swing, corner_radius=half)
    return swing


def scene_to_toml(cfg: SceneConfig, folder: Path) -> str:
    """The TOML text of a scene; paths are made relative to `folder`."""
    folder = Path(folder).resolve()
    src = _source(cfg)
    lines = ["# SwingBall scene, saved by the app. Units: metres, kilograms, seconds, degrees."]
    for f in fields(SceneConfig)[1:]:  # the loader's order, after `source`
        value = getattr(cfg, f.name)
        if f.name in ARRAYS:
            section = ARRAYS[f.name][0]
            below = _sub(src, section)
            for i, item in enumerate(value):
                item = _held(item) if isinstance(item, SwingConfig) else item
                ok = isinstance(below, list) and i < len(below)
                _table(lines, section, item, folder, below[i] if ok else None)
        elif value is not None:
            _table(lines, f.name, value, folder, _sub(src, f.name))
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
    with contextlib.suppress(OSError):  # make the rename itself durable
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)


def temporary_beside(out: Path, what: str) -> Path:
    """A new empty file beside `out`, of its suffix (the encoder's format) and the mode a
    new `out` would get, to write into before it replaces `out` (`replace_file`)."""
    try:
        fd, name = tempfile.mkstemp(prefix=f".{out.stem}.", suffix=out.suffix, dir=out.parent)
        os.close(fd)
        os.chmod(name, file_mode(out))
    except OSError as exc:
        raise UserError(f"{out}: cannot write the {what} ({exc.strerror or exc})") from None
    return Path(name)


def replace_file(tmp: Path, out: Path, what: str) -> None:
    try:
        os.replace(tmp, out)
    except OSError as exc:
        raise UserError(f"{out}: cannot write the {what} ({exc.strerror or exc})") from None


@contextlib.contextmanager
def replacing(out: Path, what: str) -> Iterator[Path]:
    """A temporary file to write the whole of `out` into: it replaces `out` when the block
    ends, and is removed if the block fails or is interrupted (Ctrl-C), so that `out` is the
    old file or the new one, never part of one."""
    tmp = temporary_beside(out, what)
    try:
        try:
            yield tmp
        except OSError as exc:
            raise UserError(f"{out}: cannot write the {what} ({exc.strerror or exc})") from None
        replace_file(tmp, out, what)
    finally:
        tmp.unlink(missing_ok=True)


def save_scene(cfg: SceneConfig, path: Path | str) -> Path:
    """Write `cfg` to `path` atomically; UserError (one line) if the folder is not writable."""
    path = Path(path).expanduser().resolve()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(path, scene_to_toml(cfg, path.parent))
    except OSError as exc:
        raise UserError(f"{path}: cannot save the scene ({exc.strerror or exc})") from None
    return path
