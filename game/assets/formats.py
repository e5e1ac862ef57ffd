"""The mesh file formats the loader reads, by suffix: a module of its own so that the scene
loader can name them without importing the mesh loader (which `simulate` needs only for a
scene that names a mesh file)."""

from __future__ import annotations

#: What `game.assets.meshfiles.read_mesh` reads, by file suffix.
SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf", ".3mf")
FORMAT_NAMES = {
    ".obj": "OBJ",
    ".stl": "STL",
    ".ply": "PLY",
    ".off": "OFF",
    ".glb": "GLB",
    ".gltf": "glTF",
    ".3mf": "3MF",
}
