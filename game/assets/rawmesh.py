"""What a mesh reader hands to the cleaner: parts as the file gave them, nothing repaired."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from game.assets.materials import Material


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
