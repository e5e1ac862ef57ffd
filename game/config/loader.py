"""Load and validate a scene TOML file into a `SceneConfig`, once, at the edge.

Every key is read by its declaration in `game.config.schema` (type, range, unit), so the
bounds here are the ones the edits and the panel use. Every error is a `ConfigError` naming
the file, the key path, what was found and what was expected. Bounds are the range in which
the physics and renderer are known to behave.

A mesh or texture is a shipped asset's name (`texture = "wood"`, `mesh = "ball"`) or a path
relative to the scene file's folder. A mesh is `mesh = "file"` or a table `mesh = { file =
"...", fit = "uniform", up = "z", rotate = [x, y, z] }`; a mesh file that is not shipped is
parsed here (once: the mesh loader keeps the result for the renderer and the colliders), so
every command refuses a broken one the same way: `scene.toml: ball.mesh: horse.ply: ...`.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Callable
from dataclasses import fields, replace
from pathlib import Path
from typing import Any

from game.assets import BALL_MESH, BOARD_MESH, finders
from game.assets.placement import Placement
from game.config.reader import REQUIRED, Table
from game.config.schema import (
    ARRAYS,
    PARAMS,
    SECTIONS,
    BallCollider,
    BallConfig,
    BoardCollider,
    CameraConfig,
    Look,
    MaterialConfig,
    MeshConfig,
    SceneConfig,
    SwingConfig,
    SwingKind,
    Vec3,
    default_board_collider,
    default_fit,
    section_params,
)
from game.errors import AssetError, AssetKeyError, ConfigError

#: The largest file read as TOML: more is not a scene or key file (a video, /dev/zero), and
#: is refused before it fills the memory.
MAX_TOML_BYTES = 64 << 20


def read_bytes(path: Path) -> bytes:
    """A file's bytes, with I/O problems (and a file over MAX_TOML_BYTES) as ConfigErrors."""
    try:
        with path.open("rb") as f:
            raw = f.read(MAX_TOML_BYTES + 1)
    except FileNotFoundError:
        found = "no such file"
    except IsADirectoryError:
        found = "a folder"
    except OSError as exc:
        found = f"an unreadable file ({exc.strerror})"
    else:
        if len(raw) <= MAX_TOML_BYTES:
            return raw
        most = f"{MAX_TOML_BYTES >> 20} MiB"
        raise ConfigError(path, "", f"more than {most}", f"a TOML file of at most {most}")
    raise ConfigError(path, "", found, "a readable TOML file")


def read_toml(path: Path, raw: bytes | None = None) -> dict[str, Any]:
    """Parse a TOML file (or `raw`, its bytes as already read), turning I/O, encoding and
    syntax problems into ConfigErrors."""
    raw = read_bytes(path) if raw is None else raw
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            path, "", f"bytes that are not UTF-8 at offset {exc.start}", "a UTF-8 TOML file"
        ) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(path, "", f"invalid TOML ({exc})", "valid TOML syntax") from None
    except RecursionError:
        raise ConfigError(path, "", "nesting too deep to parse", "valid TOML syntax") from None


#: The top-level key of a scene file that states only its differences from another file.
BASE_KEY = "base"
#: What `base` must be, for its errors.
BASE_EXPECTED = "the path of a scene file (relative to this file's folder) as a string"


def merge_tables(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """`base` with `over` laid on it: tables merged key by key (recursively), every other
    value, arrays of tables ([[swing]], [[light]]) included, replaced whole."""
    return base | {
        key: merge_tables(base[key], value)
        if isinstance(value, dict) and isinstance(base.get(key), dict)
        else value
        for key, value in over.items()
    }


#: The keys that name a file (a shipped asset's name or a path): a base's relative paths are
#: taken against the base's folder, as they would be if it were loaded alone.
PATH_KEYS = ("mesh", "texture", "file")


def rebase_paths(data: Any, folder: Path) -> Any:
    """`data` (a TOML document's value) with every relative file path under a PATH_KEYS key
    made absolute against `folder`; names of shipped assets and everything else kept."""
    if isinstance(data, list):
        return [rebase_paths(v, folder) for v in data]
    if not isinstance(data, dict):
        return data
    return {key: _rebased(key, value, folder) for key, value in data.items()}


def _rebased(key: str, value: Any, folder: Path) -> Any:
    """A mesh or texture value that is a relative path (`finders`: a suffix or a folder in
    it) taken against `folder`; any other value through `rebase_paths`."""
    if key not in PATH_KEYS or not isinstance(value, str):
        return rebase_paths(value, folder)
    path = Path(value.strip()).expanduser()
    named = path.suffix == "" and len(path.parts) <= 1  # a shipped asset's name, or empty
    return value if named or path.is_absolute() else str(folder / path)


def read_scene_document(
    path: Path, raw: bytes | None = None, chain: tuple[Path, ...] = ()
) -> dict[str, Any]:
    """The TOML document of the scene file `path`, its `base` (if it names one) merged in.
    The base is validated on its own first, so its errors name it; a circle of bases, or a
    `base` that is not a path string, is an error naming `path` and the key."""
    data = read_toml(path, raw)
    if BASE_KEY not in data:
        return data
    name = data.pop(BASE_KEY)
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(path, BASE_KEY, name, BASE_EXPECTED)
    base = (path.parent / name).expanduser().resolve()
    if base == path or base in chain:
        raise ConfigError(
            path, BASE_KEY, f"{name!r}, which includes this file", "a base that does not"
        )
    try:
        found = base.is_file()
    except OSError as exc:  # a name longer than the file system takes, a folder it may not enter
        expected = f"{BASE_EXPECTED}; this one cannot be read ({exc.strerror})"
        raise ConfigError(path, BASE_KEY, name, expected) from None
    if not found:
        what = "a folder" if base.is_dir() else "no such file"
        raise ConfigError(path, BASE_KEY, f"{name!r} ({what})", BASE_EXPECTED)
    data_below = read_bytes(base)  # read once: the bytes validated are the bytes merged
    load_scene(base, data_below, (*chain, path))
    below = rebase_paths(read_scene_document(base, data_below, (*chain, path)), base.parent)
    return merge_tables(below, data)


def load_scene(
    path: Path | str, raw: bytes | None = None, chain: tuple[Path, ...] = ()
) -> SceneConfig:
    """Read, validate and type one scene file; `raw`: its bytes, already read (a replay, or a
    reload that must hash exactly what it loads). A file with a top-level `base = "file"`
    states only its differences from that file (`read_scene_document`); `chain`: the files
    that include this one."""
    path = Path(path).expanduser().resolve()
    root = Table(read_scene_document(path, raw, chain), path)
    values: dict[str, Any] = {}
    for f in fields(SceneConfig)[1:]:  # in file order, after `source`
        if f.name in ARRAYS:
            section, most = ARRAYS[f.name]
            values[f.name] = tuple(_section(t, section) for t in root.tables(section, most))
        else:
            t = root.table(f.name)
            values[f.name] = None if t is None and f.name in _OPTIONAL else _section(t, f.name)
    root.finish()
    return SceneConfig(source=path, **values)


#: The tables whose object is absent without them (no [ball]: no ball).
_OPTIONAL = ("ball", "floor")


def _section(t: Table | None, section: str, defaults: Any = None) -> Any:
    """One table: its declared keys (defaults: `defaults`, else the section's dataclass'; a
    key of the other kind of swing, `Param.only`, refused), its mesh and material where its
    config has them, then the rules across its keys (`_RULES`)."""
    defaults = SECTIONS[section]() if defaults is None else defaults
    if t is None:
        return defaults
    values: dict[str, Any] = {}
    for p in section_params(section):
        if p.only is not None and p.only != values["kind"]:  # `kind` is read first
            if t.has(p.key):
                raise t.error(p.key, t.data[p.key], _wrong_kind(values["kind"]))
            continue
        values[p.key] = t.param(p, getattr(defaults, p.key))
    if hasattr(defaults, "mesh"):
        values["mesh"] = _mesh(t, on_swing=section == "swing")
    if isinstance(getattr(defaults, "material", None), MaterialConfig):
        values["material"] = _material(t.table("material"), defaults.material)
    cfg = type(defaults)(**values)
    if section in _RULES:
        cfg = _RULES[section](t, cfg)
    t.finish()
    return cfg


def _material(t: Table | None, default: MaterialConfig) -> MaterialConfig:
    """A material table; `look` defaults to SCENE when the table sets a colour or texture
    (what a scene sets explicitly wins over the mesh file's own look), else MESH."""
    if t is None:
        return default
    look = Look.SCENE if t.has("color") or t.has("texture") else Look.MESH
    material: MaterialConfig = _section(t, "material", replace(default, look=look))
    return material


_MESH_FILE = PARAMS["mesh.file"]
_MESH_FORMS = (
    "a shipped mesh's name, a mesh file, or a table "
    '{ file = "...", fit = "uniform" | "length" | "stretch", up = "y" | "z" | "auto", '
    "rotate = [x, y, z] }"
)


def _mesh(t: Table, on_swing: bool) -> MeshConfig | None:
    """`mesh = "file"` or `mesh = { file = ..., fit = ..., up = ..., rotate = [...] }`; the
    file is parsed here unless it is shipped (see the module docstring)."""
    value = t.value("mesh", None)
    if value is None:
        return None
    if isinstance(value, dict):
        sub = t.table("mesh")
        assert sub is not None
        file = sub.param(_MESH_FILE, REQUIRED)
        cfg: MeshConfig = _section(
            sub, "mesh", MeshConfig(file=file, fit=default_fit(file, on_swing))
        )
        key = sub.key(_MESH_FILE.key)
    elif isinstance(value, str):
        file = t.param(replace(_MESH_FILE, key="mesh"), None)
        cfg, key = MeshConfig(file=file, fit=default_fit(file, on_swing)), t.key("mesh")
    else:
        raise t.error("mesh", value, _MESH_FORMS)
    if finders.asset_name(cfg.file) is None:  # the shipped meshes are trusted
        from game.assets.mesh import check_mesh  # only for a scene that names a mesh file

        try:
            check_mesh(cfg.file)
        except AssetError as exc:
            raise AssetKeyError(t.file, key, exc) from None
    return cfg


# -- rules across the keys of a table ----------------------------------------------------------
def _ball(t: Table, cfg: BallConfig) -> BallConfig:
    if cfg.collider is not BallCollider.SPHERE:
        size = 2 * cfg.radius
        _check_silhouette(t, cfg, BALL_MESH, (size, size, size))
    return cfg


def _check_silhouette(t: Table, cfg: BallConfig | SwingConfig, default: Path, size: Vec3) -> None:
    """A collider from a mesh needs a silhouette: the mesh (`default` without one), placed as
    it is drawn, must cover some area seen along z (a flat sheet in x-z does not), or on a
    board be a sheet the ball can ride on its slab (at most 45 degrees from level,
    `sheet_slab`)."""
    from game.assets.mesh import load_mesh
    from game.assets.silhouette import has_area, sheet_slab

    collider, mesh = cfg.collider, cfg.mesh
    placement = Placement() if mesh is None else Placement(mesh.fit, mesh.up, mesh.rotate)
    data = load_mesh(default if mesh is None else mesh.file, size, placement=placement)
    if has_area(data.positions, data.indices):
        return
    if isinstance(collider, BoardCollider):
        if sheet_slab(data.positions) is not None:
            return  # a flat sheet seen edge-on: ridden on its slab
        said = "" if t.has("collider") else " (the default for a mesh file)"
        raise t.error(
            "collider",
            f"{collider.value}{said}",
            "a mesh the ball can ride: seen from the front nothing of this one faces up (it "
            "is edge-on to the physics plane, steeper than 45 degrees): turn it with rotate, "
            'or set collider = "box"',
        )
    raise t.error(
        "collider",
        collider.value,
        "a mesh that covers some area seen from the front (this one is edge-on to the "
        "physics plane: turn it with rotate, or use the default collider)",
    )


def _swing(t: Table, cfg: SwingConfig) -> SwingConfig:
    if not t.has("collider"):
        cfg = replace(cfg, collider=default_board_collider(cfg.mesh))
    if cfg.collider is not BoardCollider.BOX:
        _check_silhouette(t, cfg, BOARD_MESH, cfg.board)
    half_thickness = cfg.board[1] / 2
    if cfg.corner_radius > half_thickness:
        raise t.error(
            "corner_radius",
            cfg.corner_radius,
            f"at most half the board thickness ({half_thickness:g} m)",
        )
    return cfg


def _wrong_kind(kind: SwingKind) -> str:
    if kind is SwingKind.FIXED:
        return 'no such key on a fixed board (kind = "fixed" takes center, board, tilt, ...)'
    return 'no "center" on a pendulum: it hangs from mount by rod_length'


def _camera(t: Table, cfg: CameraConfig) -> CameraConfig:
    if math.dist(cfg.position, cfg.target) < 1e-6:
        raise t.error("target", list(cfg.target), "a point different from camera.position")
    return cfg


#: The tables whose keys have rules across them, checked once the table is read.
_RULES: dict[str, Callable[[Table, Any], Any]] = {"ball": _ball, "swing": _swing, "camera": _camera}
