"""Shipped meshes and textures, and loaders for users' own files (no GL here).

`game.assets.mesh.load_mesh` and `game.assets.image.load_image` turn files into plain arrays;
`meshgen` builds the boards fitted to a swing at run time, and
`tools/make_assets.py` regenerates the shipped files. The mesh loader's steps each have a
module: `meshfiles` (formats; OBJ in `objfile`, polygons in `polygons`, text in `textfile`),
`cleanup`, `materials`, `placement` (fit, up, rotate), `meshdata` (the parts read, and the
result).
"""

from __future__ import annotations

from pathlib import Path

from game import ASSETS_DIR

MESHES_DIR = ASSETS_DIR / "meshes"
TEXTURES_DIR = ASSETS_DIR / "textures"

#: UV sphere, unit diameter, poles on +-y.
BALL_MESH = MESHES_DIR / "ball.obj"
#: Rounded box, unit extents; length x, thickness y, depth z.
BOARD_MESH = MESHES_DIR / "board.obj"
#: Thin slab, unit extents; the top face's UVs span [0, 10] x [0, 4] (REPEAT wrap).
FLOOR_MESH = MESHES_DIR / "floor.obj"
#: Closed cylinder, unit diameter and height, axis along y.
ROD_MESH = MESHES_DIR / "rod.obj"
#: Bracket the rod hangs from: a top plate with an axle along z below it; unit extents.
MOUNT_MESH = MESHES_DIR / "mount.obj"
#: Arrow for light gizmos, pointing along -z; extents 0.25 x 0.25 x 1.
ARROW_MESH = MESHES_DIR / "arrow.obj"

SHIPPED_MESHES: list[Path] = [BALL_MESH, BOARD_MESH, FLOOR_MESH, ROD_MESH, MOUNT_MESH, ARROW_MESH]
#: The low-poly stand-ins the shadow passes draw for shipped meshes (`caster_mesh`): an
#: icosphere of 320 triangles, the board with one segment per rounding, 6-sided rod and axle.
SHIPPED_CASTERS: dict[Path, Path] = {
    m: MESHES_DIR / f"{m.stem}_caster.obj" for m in (BALL_MESH, BOARD_MESH, ROD_MESH, MOUNT_MESH)
}

WOOD_TEXTURE = TEXTURES_DIR / "wood.png"
BALL_TEXTURE = TEXTURES_DIR / "ball.png"
FLOOR_TEXTURE = TEXTURES_DIR / "floor.png"
MARBLE_TEXTURE = TEXTURES_DIR / "marble.png"
METAL_TEXTURE = TEXTURES_DIR / "metal.png"

#: The mesh file formats `game.assets.meshfiles.read_mesh` reads, by file suffix: here, so
#: that the scene loader can name them without importing the mesh loader (which `simulate`
#: needs only for a scene that names a mesh file).
SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf", ".3mf")
#: How errors name each format: its suffix in capitals (glTF as its authors write it).
FORMAT_NAMES = {s: s[1:].upper() for s in SUFFIXES} | {".gltf": "glTF"}

SHIPPED_TEXTURES: list[Path] = [
    WOOD_TEXTURE,
    BALL_TEXTURE,
    FLOOR_TEXTURE,
    MARBLE_TEXTURE,
    METAL_TEXTURE,
]
