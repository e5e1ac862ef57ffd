"""How a loaded mesh is turned and sized: which way is up, extra rotation, and how it fits a size.

A `Placement` is a frozen, hashable value (it is part of the mesh cache's key). The default,
`Placement()`, is what the loader always did: the file's own axes (y up) and each axis
stretched to the requested size. A scene can ask for `Fit.UNIFORM` (proportions kept, inside
the size box), `Fit.LENGTH` (proportions kept, the longest side the size's x) and `Up.AUTO`
(z-up for formats whose convention is z-up, such as STL and 3MF).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

Vec3 = tuple[float, float, float]


class Fit(Enum):
    """How the mesh's bounding box is mapped onto a requested size."""

    #: Each axis scaled on its own so the extents equal the size exactly.
    STRETCH = "stretch"
    #: One factor for all axes, the largest that keeps the mesh inside the size box;
    #: proportions are kept and the box's other extents are not filled.
    UNIFORM = "uniform"
    #: One factor for all axes, the one that makes the mesh's longest side as long as the
    #: size's x (a board's length, along the chain): a plank or a teapot on a swing is as
    #: long as the board it replaces, its thickness and depth following its own proportions;
    #: a tall column stands as tall as the board is long rather than towering over the chain.
    LENGTH = "length"


class Up(Enum):
    """Which of the file's axes points up (the app's up is +y)."""

    Y = "y"
    #: +z is up (CAD tools, 3D printing): turned -90 degrees about x, so +z becomes +y.
    Z = "z"
    #: z for formats whose convention is z-up (see `Z_UP_SUFFIXES`), else y.
    AUTO = "auto"


#: Formats whose files are z-up by convention (3MF says so in its specification; STL files
#: come from CAD and slicers, which are z-up). OBJ, PLY, OFF and glTF (y-up by spec) are y-up.
Z_UP_SUFFIXES = frozenset({".stl", ".3mf"})


@dataclass(frozen=True)
class Placement:
    """Orientation and fitting applied after loading, before centring on the bounding box.

    Order: `up` turns the file's up axis onto +y, then `rotate` turns by x, then y, then z
    degrees about the fixed axes (extrinsic x-y-z, right-handed, counter-clockwise seen from
    the positive axis), then the result is centred and fitted by `fit`.
    """

    fit: Fit = Fit.STRETCH
    up: Up = Up.Y
    rotate: Vec3 = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not isinstance(self.fit, Fit) or not isinstance(self.up, Up):
            raise TypeError("Placement.fit must be a Fit and Placement.up an Up")
        angles = tuple(float(a) for a in self.rotate)
        if len(angles) != 3 or not all(math.isfinite(a) for a in angles):
            raise ValueError(f"Placement.rotate must be three finite angles, got {self.rotate!r}")
        object.__setattr__(self, "rotate", angles)

    def z_up(self, suffix: str) -> bool:
        """Whether a file with this suffix (".stl") is treated as z-up."""
        return self.up is Up.Z or (self.up is Up.AUTO and suffix.lower() in Z_UP_SUFFIXES)

    def matrix(self, suffix: str) -> np.ndarray:
        """The 3x3 rotation applied to positions (and normals) of a file with this suffix."""
        m = np.eye(3)
        if self.z_up(suffix):
            m = _axis_rotation(0, -90.0) @ m
        for axis, degrees in enumerate(self.rotate):
            if degrees:
                m = _axis_rotation(axis, degrees) @ m
        return m


def _axis_rotation(axis: int, degrees: float) -> np.ndarray:
    """Counter-clockwise rotation about x (0), y (1) or z (2); quarter turns are exact."""
    quarter = degrees / 90.0
    if quarter == round(quarter):
        c, s = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)][round(quarter) % 4]
    else:
        c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def fit_scale(extent: np.ndarray, size: Vec3 | np.ndarray | None, fit: Fit) -> np.ndarray:
    """Per-axis factors mapping `extent` onto `size` (ones when size is None).

    A flat axis (zero extent, a plane) cannot be stretched: it keeps factor 1 under STRETCH
    and takes the common factor under UNIFORM and LENGTH.
    """
    if size is None:
        return np.ones(3)
    target = np.asarray(size, dtype=np.float64)
    solid = extent > 0
    if fit is Fit.STRETCH:
        return np.where(solid, target / np.where(solid, extent, 1.0), 1.0)
    if not np.any(solid):
        return np.ones(3)
    if fit is Fit.LENGTH:
        return np.full(3, float(target[0] / extent.max()))
    return np.full(3, float(np.min(target[solid] / extent[solid])))
