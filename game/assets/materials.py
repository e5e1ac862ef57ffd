"""A mesh part's own look as its file states it: base colour and base-colour texture.

Read from OBJ's MTL files (`Kd`, `d`/`Tr`, `map_Kd`) and from glTF/GLB materials
(`baseColorFactor`, `baseColorTexture`, embedded or external) as trimesh decodes them. A
texture that cannot be found or decoded is a note, not an error: the part keeps its colour.
The scene's material, when it sets one, overrides all of this.
"""

from __future__ import annotations

import shlex
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from game.assets.finders import file_problem
from game.assets.image import ImageData, image_from_pil, load_image
from game.assets.textfile import decode_text, is_number
from game.errors import AssetError

Rgba = tuple[float, float, float, float]
WHITE: Rgba = (1.0, 1.0, 1.0, 1.0)


@dataclass(frozen=True, eq=False)
class Material:
    """Base colour (RGBA in [0, 1], as written in the file: glTF's factor is linear, MTL's
    Kd has no stated colour space) and an optional base-colour texture, which multiplies the
    colour. `texture_source` names the texture for messages: a file path, or the material
    inside the mesh file for an embedded image."""

    name: str
    color: Rgba = WHITE
    texture: ImageData | None = None
    texture_source: str | None = None
    #: The colour is linear light (glTF's factor), not a display value as scenes write them.
    linear: bool = False


def display_rgb(material: Material) -> tuple[float, float, float]:
    """The material's colour as the renderer takes a scene colour: a display (sRGB) value.
    A linear colour (glTF) is encoded with the sRGB transfer function, so a glTF factor of
    0.5 looks as it does in glTF viewers (188 of 255), not darker; MTL's Kd is used as
    written. Alpha is dropped: meshes are drawn opaque."""
    r, g, b = material.color[:3]
    encode = _srgb if material.linear else float
    return (encode(r), encode(g), encode(b))


def _srgb(c: float) -> float:
    c = min(max(float(c), 0.0), 1.0)
    return 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


# --- MTL -----------------------------------------------------------------------------------


def read_mtl(mtl: Path, notes: list[str]) -> dict[str, Material]:
    """Materials by name from an MTL file; a missing or unreadable file or texture is noted
    in `notes` and leaves the materials it affects at their colour (or white)."""
    try:
        text = decode_text(mtl.read_bytes())
    except OSError:
        notes.append(f"material library {mtl.name} not found: parts keep the default look")
        return {}
    found: dict[str, dict[str, object]] = {}
    current: dict[str, object] | None = None
    for line in text.split("\n"):
        words = line.strip().split(None, 1)
        if not words or words[0].startswith("#"):
            continue
        key, rest = words[0].lower(), (words[1] if len(words) > 1 else "")
        if key == "newmtl":
            current = found.setdefault(rest.strip(), {})
        elif current is None:
            continue
        elif key == "kd":
            current["kd"] = _numbers(rest, 3)
        elif key == "d":
            current["alpha"] = _numbers(rest, 1)
        elif key == "tr":
            tr = _numbers(rest, 1)
            current["alpha"] = None if tr is None else (1.0 - tr[0],)
        elif key == "map_kd":
            current["map"] = _map_file(rest)
    return {name: _mtl_material(name, entry, mtl, notes) for name, entry in found.items()}


def _numbers(text: str, count: int) -> tuple[float, ...] | None:
    try:
        values = tuple(float(t) for t in text.split()[:count])
    except ValueError:
        return None
    if len(values) == 1 and count == 3:  # "Kd 0.5" means grey
        values = values * 3
    if len(values) != count or not all(np.isfinite(values)):
        return None
    return values


#: map_Kd options and how many values each takes (the file name comes after them).
_MAP_OPTIONS = {"-blendu": 1, "-blendv": 1, "-bm": 1, "-boost": 1, "-cc": 1, "-clamp": 1}
_MAP_OPTIONS |= {"-imfchan": 1, "-mm": 2, "-o": 3, "-s": 3, "-t": 3, "-texres": 1}


def _map_file(text: str) -> str | None:
    """The file name in `map_Kd [-options ...] file name.png` (spaces allowed in the name)."""
    try:
        words = shlex.split(text.replace("\\", "/"), posix=True)
    except ValueError:
        words = text.split()
    i = 0
    while i < len(words) and words[i].lower() in _MAP_OPTIONS:
        n = _MAP_OPTIONS[words[i].lower()]
        i += 1
        while n and i < len(words) and is_number(words[i]):  # -o/-s/-t take 1 to 3 values
            i, n = i + 1, n - 1
    return " ".join(words[i:]) or None


def _mtl_material(name: str, entry: dict[str, object], mtl: Path, notes: list[str]) -> Material:
    kd = entry.get("kd") or (1.0, 1.0, 1.0)
    alpha = entry.get("alpha") or (1.0,)
    color = tuple(float(np.clip(c, 0.0, 1.0)) for c in (*kd, *alpha))  # type: ignore[misc]
    texture, source = None, None
    map_name = entry.get("map")
    if isinstance(map_name, str):
        texture, source = _texture_file(mtl.parent, map_name, name, notes)
    return Material(name, color, texture, source)  # type: ignore[arg-type]


def _texture_file(
    folder: Path, name: str, material: str, notes: list[str]
) -> tuple[ImageData | None, str | None]:
    """The texture `name` (relative to `folder`, or absolute); tries the bare file name in
    `folder` too, since exporters often write the modeller's absolute paths."""
    written = Path(name)
    for path in (written if written.is_absolute() else folder / written, folder / written.name):
        if file_problem(path) is None:  # a name too long to look up is not found either
            try:
                return load_image(path), str(path)
            except AssetError as exc:
                notes.append(f"material {material!r}: texture {exc}")
                return None, str(path)
    notes.append(f"material {material!r}: texture {name} not found")
    return None, name


# --- glTF / trimesh ------------------------------------------------------------------------


def from_trimesh(visual: object, file: Path, index: int, notes: list[str]) -> Material | None:
    """The material trimesh decoded for one part (glTF's PBR or a simple material)."""
    material = getattr(visual, "material", None)
    if material is None:
        return None
    name = str(getattr(material, "name", None) or f"material {index}")
    factor = getattr(material, "baseColorFactor", None)
    image = getattr(material, "baseColorTexture", None)
    linear = hasattr(material, "baseColorFactor")  # PBR (glTF): factors are linear
    if factor is None and image is None:  # trimesh's SimpleMaterial
        factor = getattr(material, "diffuse", None)
        image = getattr(material, "image", None)
    color = WHITE if factor is None else _rgba(factor)
    texture, source = None, None
    if image is not None:
        source = f"{file.name}: {name} base colour texture"
        try:
            texture = image_from_pil(image, Path(source))
        except AssetError as exc:
            notes.append(f"{exc}: the part keeps its colour")
    return Material(name, color, texture, source, linear)


def _rgba(factor: object) -> Rgba:
    """trimesh stores colours as uint8 0-255 or floats 0-1; either way, floats in [0, 1]."""
    a = np.asarray(factor).reshape(-1)
    values = a.astype(np.float64) / 255.0 if a.dtype.kind in "ui" else a.astype(np.float64)
    values = np.clip(np.concatenate([values, [1.0, 1.0, 1.0, 1.0]])[:4], 0.0, 1.0)
    return (float(values[0]), float(values[1]), float(values[2]), float(values[3]))
