"""The loader's data: what a reader hands to the cleaner (`RawMesh`: parts as the file gave
them, nothing repaired) and its result (`MeshData`: render-ready arrays and their parts)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from game.assets.materials import Material

Lod = Literal["full", "caster"]


@dataclass
class RawPart:
    """One part (a material group, a glTF primitive): its own vertices and triangles.

    positions (n, 3) float64; faces (m, 3) int64 into them, counter-clockwise meant as the
    front; normals (n, 3) and uvs (n, 2) float64 when the file gave them for this part.
    """

    positions: np.ndarray
    faces: np.ndarray
    normals: np.ndarray | None = None
    uvs: np.ndarray | None = None
    material: Material | None = None
    name: str = ""


@dataclass
class RawMesh:
    parts: list[RawPart]
    notes: list[str] = field(default_factory=list)


@dataclass(frozen=True, eq=False)
class MeshPart:
    """A run of triangles with one material: `indices[first : first + count]`.

    `material` is the file's own look (None when the file names none, or the material could
    not be found); `file_uvs` is False where the part had no UVs and got box-projected ones.
    """

    first: int
    count: int
    material: Material | None = None
    name: str = ""
    file_uvs: bool = True


@dataclass(frozen=True, eq=False)
class MeshData:
    """A triangle mesh ready for a vertex buffer; arrays are read-only and C-contiguous.

    positions (N,3) float32 metres, centred on the bounding-box centre; normals (N,3) float32
    unit length, outward for closed meshes and agreeing with the winding; uvs (N,2) float32
    (v up: (0,0) is the image's bottom-left as `load_image` lays it out); indices (M,3)
    uint32, counter-clockwise seen from the front. `closed` is True when the surface is
    watertight and consistently wound, so back faces can be culled. `bounds` is (min, max)
    after centring and scaling. `parts` cover the indices in order, one per material.
    """

    positions: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray
    indices: np.ndarray
    closed: bool
    bounds: tuple[np.ndarray, np.ndarray]
    source: Path
    lod: Lod = "full"
    notes: tuple[str, ...] = field(default=())
    parts: tuple[MeshPart, ...] = field(default=())

    @property
    def triangle_count(self) -> int:
        return int(self.indices.shape[0])

    def interleaved(self) -> np.ndarray:
        """(N, 8) float32 rows of position xyz, normal xyz, uv: one buffer, stride 32 bytes."""
        return np.ascontiguousarray(
            np.hstack([self.positions, self.normals, self.uvs]), dtype=np.float32
        )
