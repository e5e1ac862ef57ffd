"""Turn what a user typed (a shipped asset's name, or a path) into an existing file's path.

"wood" means assets/textures/wood.png and "ball" assets/meshes/ball.obj (or the ball
texture, for `find_texture`); anything with a suffix or a folder in it is a path, taken
relative to `base` (e.g. the scene file's folder) when not absolute. The scene loader reads
`mesh` and `texture` keys through these, and the writer writes shipped files back by name
(`asset_name`), so a saved scene does not depend on where the program is installed.
"""

from __future__ import annotations

from pathlib import Path

from game.assets import SHIPPED_MESHES, SHIPPED_TEXTURES
from game.errors import AssetError

MESH_NAMES: dict[str, Path] = {p.stem: p for p in SHIPPED_MESHES}
TEXTURE_NAMES: dict[str, Path] = {p.stem: p for p in SHIPPED_TEXTURES}


def find_mesh(name_or_path: str | Path, base: Path | None = None) -> Path:
    """A shipped mesh by name (ball, board, floor, rod, mount, arrow) or a mesh file path."""
    return _find(name_or_path, base, MESH_NAMES, "mesh")


def find_texture(name_or_path: str | Path, base: Path | None = None) -> Path:
    """A shipped texture by name (wood, ball, floor, marble, metal) or an image file path."""
    return _find(name_or_path, base, TEXTURE_NAMES, "texture")


def asset_name(path: Path) -> str | None:
    """The name a shipped mesh or texture is known by ("wood"), or None for other files."""
    shipped = (*MESH_NAMES.items(), *TEXTURE_NAMES.items())
    return next((name for name, file in shipped if file == path), None)


def _find(value: str | Path, base: Path | None, names: dict[str, Path], kind: str) -> Path:
    text = str(value).strip()
    expected = f"expected one of {', '.join(sorted(names))} or a file path"
    if not text:
        raise AssetError(text, f"empty {kind} name, {expected}")
    path = Path(text).expanduser()
    if isinstance(value, str) and path.suffix == "" and len(path.parts) == 1:
        shipped = names.get(text.lower())
        if shipped is None:
            raise AssetError(text, f"no shipped {kind} of that name, {expected}")
        return shipped
    if not path.is_absolute() and base is not None:
        path = base / path
    problem = file_problem(path)
    if problem is not None:
        raise AssetError(path, problem)
    return path.resolve()


def file_problem(path: Path) -> str | None:
    """None where `path` is a file; else what it is instead: "file not found", "is a folder,
    expected a file", or why it cannot even be looked at (a name longer than the file
    system takes, a folder it may not enter), where `Path.is_file` raises."""
    try:
        if path.is_file():
            return None
        return "is a folder, expected a file" if path.is_dir() else "file not found"
    except OSError as exc:
        return f"cannot be read ({exc.strerror or exc})"
