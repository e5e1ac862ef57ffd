"""The mesh file formats the loader reads, by suffix: a module of its own so that the scene
loader can name them without importing the mesh loader (which `simulate` needs only for a
scene that names a mesh file)."""

from __future__ import annotations

#: What `game.assets.meshfiles.read_mesh` reads, by file suffix.
SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf", ".3mf")
#: How errors name each format: its suffix in capitals (glTF as its authors write it).
FORMAT_NAMES = {s: s[1:].upper() for s in SUFFIXES} | {".gltf": "glTF"}
