"""The meshes entities draw, and the colliders made from them when the world is built.

The physics gets plain data (`Collider`: convex vertex lists and mass properties), computed
here once from the mesh the renderer draws, at the same size and placement, so the drawn
shape is the simulated one. The silhouette is the mesh projected along z (see
`game.assets.silhouette`). Mass properties are those of the mesh as a solid of uniform
density where the mesh is closed (its volume is defined): the centre of mass and the moment
about the z axis through it; for an open mesh, those of the silhouette as a uniform lamina.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from game.assets import BALL_MESH, BOARD_MESH
from game.assets.placement import Placement
from game.config.schema import BallCollider, BallConfig, BoardCollider, MeshConfig, SwingConfig
from game.world.components import Collider, MeshRef

if TYPE_CHECKING:
    from game.assets.mesh import MeshData

#: Above this many triangles the silhouette's pieces come from the shadow caster (at most
#: 2,000 triangles, the same bounds): the union takes about 0.1 s per 1,000 triangles.
OUTLINE_TRIANGLES = 4_000


def mesh_ref(cfg: MeshConfig | None, default: Path, size: tuple[float, float, float]) -> MeshRef:
    """The mesh an entity draws: the scene's file and placement, or the shipped `default`
    as it has always been drawn (stretched to `size`)."""
    if cfg is None:
        return MeshRef(default, size)
    return MeshRef(cfg.file, size, Placement(cfg.fit, cfg.up, cfg.rotate))


def ball_collider(cfg: BallConfig) -> Collider | None:
    """None for a sphere (a circle of `radius`); else the ball mesh's hull or pieces."""
    if cfg.collider is BallCollider.SPHERE:
        return None
    d = 2 * cfg.radius
    ref = mesh_ref(cfg.mesh, BALL_MESH, (d, d, d))
    return _collider(ref, cfg.mass, hull=cfg.collider is BallCollider.HULL)


def board_collider(cfg: SwingConfig) -> Collider | None:
    """None for the rounded box; else the board mesh's silhouette: its convex hull, or its
    convex pieces (a flat sheet's slab where it has no area, `silhouette.sheet_slab`)."""
    if cfg.collider is BoardCollider.BOX:
        return None
    ref = mesh_ref(cfg.mesh, BOARD_MESH, cfg.board)
    return _collider(ref, cfg.mass, hull=cfg.collider is BoardCollider.HULL, sheet=True)


def _collider(ref: MeshRef, mass: float, hull: bool, sheet: bool = False) -> Collider:
    # Imported here: a scene of spheres and boxes (`simulate` on the default) needs none.
    from game.assets import silhouette as sil
    from game.assets.mesh import caster_mesh, load_mesh

    mesh = load_mesh(ref.path, ref.size, placement=ref.placement)
    slab = sil.sheet_slab(mesh.positions) if sheet else None
    if slab is not None and not sil.has_area(mesh.positions, mesh.indices):
        pieces: tuple[np.ndarray, ...] = (slab,)
    elif hull:
        pieces = (sil.convex_hull(mesh.positions),)
    else:
        outline = mesh
        if mesh.triangle_count > OUTLINE_TRIANGLES:
            outline = caster_mesh(ref.path, ref.size, placement=ref.placement)
        pieces = sil.convex_pieces(outline.positions, outline.indices, outline.closed)
    area, centroid, polar = sil.mass_properties(pieces)
    centre, moment = _solid(mesh, mass) or (centroid, mass / area * polar if area > 0 else 0.0)
    return Collider(
        pieces=tuple(tuple((float(x), float(y)) for x, y in p) for p in pieces),
        center=(float(centre[0]), float(centre[1])),
        moment=float(moment),
        min_width=min(sil.min_width(p) for p in pieces),
    )


def _solid(mesh: MeshData, mass: float) -> tuple[np.ndarray, float] | None:
    """(centre of mass x, y; moment about z through it) of a closed mesh as a uniform solid,
    or None where the mesh is open or has no volume."""
    if not mesh.closed:
        return None
    import trimesh

    props = trimesh.Trimesh(
        np.asarray(mesh.positions, dtype=np.float64), np.asarray(mesh.indices), process=False
    ).mass_properties
    volume = float(props["volume"])
    if not volume > 0:
        return None
    return np.asarray(props["center_mass"])[:2], mass / volume * float(props["inertia"][2][2])
