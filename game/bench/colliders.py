"""How long the world takes to make a ball collider from each corpus mesh (hull and mesh).

`python -m game.bench.colliders`: one process, imports warmed first (scipy, shapely,
trimesh), the mesh loaded once (the parse is not what is timed), best of 5 per collider.
Prints one row per mesh and collider: triangles, milliseconds, pieces, their vertices and
the narrowest piece.
"""

from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from game import ROOT
from game.assets import BALL_MESH
from game.assets.mesh import load_mesh
from game.assets.placement import Placement
from game.bench import report
from game.bench.report import column
from game.config.schema import BallCollider, BallConfig, MeshConfig, default_fit
from game.world.meshes import ball_collider

CORPUS = ROOT / "tests" / "data" / "meshes"
MESHES = [
    CORPUS / "blender_box.obj",
    CORPUS / "teapot.obj",
    CORPUS / "tower.stl",
    BALL_MESH,
    CORPUS / "monkey.obj",
    CORPUS / "eared_blob.ply",
]
RADIUS = 0.1


def _config(file: Path, kind: BallCollider) -> BallConfig:
    return BallConfig(radius=RADIUS, collider=kind, mesh=MeshConfig(file, default_fit(file)))


@dataclass(frozen=True)
class Row:
    """One mesh made into one kind of ball collider: its best time and what it made."""

    mesh: str = column("mesh")
    triangles: int = column("triangles", ",")
    collider: BallCollider = column("collider")
    ms: float = column("ms", ".1f")
    pieces: int = column("pieces", "d")
    vertices: int = column("vertices", "d")
    narrowest_mm: float = column("narrowest piece (mm)", ".1f")


def main() -> int:
    ball_collider(_config(CORPUS / "teapot.obj", BallCollider.HULL))
    ball_collider(_config(CORPUS / "teapot.obj", BallCollider.MESH))
    print(f"load average {os.getloadavg()[0]:.1f}; best of 5, ms")
    print("\n".join(report.markdown_table(Row, [])))  # the header; each row as it is measured
    for file in MESHES:
        cfg = _config(file, BallCollider.HULL)
        assert cfg.mesh is not None
        size = (2 * RADIUS,) * 3
        mesh = load_mesh(file, size, placement=Placement(cfg.mesh.fit, cfg.mesh.up))
        for kind in (BallCollider.HULL, BallCollider.MESH):
            best = math.inf
            collider = None
            for _ in range(5):
                start = time.perf_counter()
                collider = ball_collider(_config(file, kind))
                best = min(best, time.perf_counter() - start)
            assert collider is not None
            row = Row(
                mesh=file.name,
                triangles=mesh.triangle_count,
                collider=kind,
                ms=best * 1e3,
                pieces=len(collider.pieces),
                vertices=sum(len(p) for p in collider.pieces),
                narrowest_mm=collider.min_width * 1e3,
            )
            print(report.markdown_table(Row, [row])[-1], flush=True)
    print(f"load average {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
