"""Write a `SceneConfig` back as TOML that `load_scene` reads to the same config, atomically.

Atomic: the text goes to a temporary file in the target's folder, is flushed and fsynced,
then `os.replace`d over the target, so a crash leaves the old file or the new one, never half.
File paths are written relative to the saved file's folder (posix separators).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

from game.config.schema import MaterialConfig, SceneConfig, SwingConfig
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
    try:
        return _str(Path(os.path.relpath(path, folder)).as_posix())
    except ValueError:  # another drive on Windows
        return _str(path.as_posix())


def _material(lines: list[str], name: str, m: MaterialConfig, folder: Path) -> None:
    lines += ["", f"[{name}]", f"color = {_vec(m.color)}"]
    if m.texture is not None:
        lines.append(f"texture = {_path(m.texture, folder)}")
    lines += [
        f"ka = {_num(m.ka)}",
        f"kd = {_num(m.kd)}",
        f"ks = {_num(m.ks)}",
        f"shininess = {_num(m.shininess)}",
    ]


def _swing(lines: list[str], s: SwingConfig, index: int, folder: Path) -> None:
    lines += ["", "[[swing]]", f"kind = {_str(s.kind)}"]
    if s.kind == "pendulum":
        lines += [
            f"mount = {_vec(s.mount)}",
            f"rod_length = {_num(s.rod_length)}",
            f"angle = {_num(s.angle)}",
            f"damping = {_num(s.damping)}",
            f"drive = {_num(s.drive)}",
        ]
    else:
        lines.append(f"center = {_vec(s.center)}")
    lines += [
        f"board = {_vec(s.board)}",
        f"corner_radius = {_num(s.corner_radius)}",
        f"tilt = {_num(s.tilt)}",
        f"mass = {_num(s.mass)}",
        f"friction = {_num(s.friction)}",
        f"elasticity = {_num(s.elasticity)}",
    ]
    if s.mesh is not None:
        lines.append(f"mesh = {_path(s.mesh, folder)}")
    _material(lines, "swing.material", s.material, folder)


def scene_to_toml(cfg: SceneConfig, folder: Path) -> str:
    """The TOML text of a scene; paths are made relative to `folder`."""
    folder = Path(folder).resolve()
    s = cfg.simulation
    lines = [
        "# SwingBall scene, saved by the app. Units: metres, kilograms, seconds, degrees.",
        "",
        "[simulation]",
        f"gravity = {_num(s.gravity)}",
        f"step_hz = {_num(s.step_hz)}",
        f"max_substeps = {_num(s.max_substeps)}",
        f"iterations = {_num(s.iterations)}",
        f"time_scale = {_num(s.time_scale)}",
        f"stall_speed = {_num(s.stall_speed)}",
        f"stall_seconds = {_num(s.stall_seconds)}",
        f"speed_safety = {_num(s.speed_safety)}",
    ]
    if cfg.ball is not None:
        b = cfg.ball
        lines += [
            "",
            "[ball]",
            f"radius = {_num(b.radius)}",
            f"mass = {_num(b.mass)}",
            f"friction = {_num(b.friction)}",
            f"elasticity = {_num(b.elasticity)}",
            f"position = {_vec(b.position)}",
            f"velocity = {_vec(b.velocity)}",
        ]
        if b.mesh is not None:
            lines.append(f"mesh = {_path(b.mesh, folder)}")
        _material(lines, "ball.material", b.material, folder)
    for index, swing in enumerate(cfg.swings):
        _swing(lines, swing, index, folder)
    for light in cfg.lights:
        lines += [
            "",
            "[[light]]",
            f"direction = {_vec(light.direction)}",
            f"power = {_num(light.power)}",
            f"color = {_vec(light.color)}",
        ]
    c = cfg.camera
    lines += [
        "",
        "[camera]",
        f"position = {_vec(c.position)}",
        f"target = {_vec(c.target)}",
        f"fov_y = {_num(c.fov_y)}",
    ]
    if cfg.floor is not None:
        f = cfg.floor
        lines += ["", "[floor]", f"y = {_num(f.y)}", f"size = {_vec(f.size)}"]
        _material(lines, "floor.material", f.material, folder)
    r = cfg.render
    lines += [
        "",
        "[scene]",
        f"background = {_vec(cfg.scene.background)}",
        f"ambient = {_num(cfg.scene.ambient)}",
        "",
        "[render]",
        f"shading = {_str(r.shading)}",
        f"shadows = {_num(r.shadows)}",
        f"shadow_map_size = {_num(r.shadow_map_size)}",
        f"pcf = {_num(r.pcf)}",
        f"render_scale = {_num(r.render_scale)}",
        f"auto_scale = {_num(r.auto_scale)}",
        f"target_fps = {_num(r.target_fps)}",
        f"gizmos = {_num(r.gizmos)}",
    ]
    return "\n".join(lines) + "\n"


def atomic_write(path: Path, text: str) -> None:
    """Replace `path` with `text` so that readers see the old or the new file, never part."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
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
