"""Mesh load time: a 600k-triangle OBJ through `load_mesh`, side by side with a baseline.

    python -m game.bench.mesh_load                 # this tree vs trimesh's OBJ reader alone
    python -m game.bench.mesh_load --against REV   # this tree vs the loader at git REV

Each round runs every variant once, in turn, each in a fresh process with its imports done
before the clock starts, so a busy machine slows all variants alike; medians and the ratio
are printed. The test mesh (`grid_obj`) is written to a temporary folder.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
from io import BytesIO
from pathlib import Path

import numpy as np

from game import ROOT

#: Run in a child process: load the mesh with the `game` package found first on sys.path.
CHILD = """
import json, sys, time
import numpy, trimesh, scipy.sparse.csgraph  # imports are not what is measured
from game.assets import mesh
path, lod = sys.argv[1], sys.argv[2]
if lod == "trimesh":
    t, c = time.perf_counter(), time.process_time()
    trimesh.load(path, process=False)
else:
    mesh.load_mesh(path, (1.0, 1.0, 0.1))
    t, c = time.perf_counter(), time.process_time()
    if lod == "caster":
        mesh.load_mesh(path, (1.0, 1.0, 0.1), lod="caster")
    else:
        mesh.clear_cache()
        mesh.load_mesh(path, (1.0, 1.0, 0.1))
print(json.dumps([time.perf_counter() - t, time.process_time() - c]))
"""


def grid_obj(path: Path, n: int = 549) -> int:
    """An n x n vertex height field as a bare OBJ (v and f only): 2 (n - 1)^2 triangles,
    600,608 at n = 549. Returns the triangle count."""
    i = np.arange(n * n).reshape(n, n) + 1
    a, b, c, d = i[:-1, :-1].ravel(), i[:-1, 1:].ravel(), i[1:, :-1].ravel(), i[1:, 1:].ravel()
    faces = np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, c], 1)])
    ys, xs = np.divmod(np.arange(n * n), n)
    verts = np.stack([xs / n, ys / n, 0.05 * np.sin(xs * 0.1)], 1)
    with path.open("w") as fh:
        np.savetxt(fh, verts, fmt="v %.5f %.5f %.5f")
        np.savetxt(fh, faces, fmt="f %d %d %d")
    return len(faces)


def run(tree: Path, path: Path, lod: str) -> tuple[float, float]:
    env = dict(os.environ, PYTHONPATH=str(tree))
    out = subprocess.run(
        [sys.executable, "-c", CHILD, str(path), lod],
        env=env,
        cwd=tree,
        capture_output=True,
        text=True,
        check=True,
    )
    wall, cpu = json.loads(out.stdout.strip().splitlines()[-1])
    return float(wall), float(cpu)


def checkout(rev: str, into: Path) -> Path:
    """The `game` package (and assets) at `rev`, unpacked into `into`."""
    data = subprocess.run(
        ["git", "-C", str(ROOT), "archive", rev, "game", "assets", "shaders", "config"],
        capture_output=True,
        check=True,
    ).stdout
    with tarfile.open(fileobj=BytesIO(data)) as tar:
        tar.extractall(into, filter="data")
    return into


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--against", metavar="REV", help="git revision of the baseline loader")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--size", type=int, default=549, help="grid side (549: 600,608 tris)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "grid.obj"
        triangles = grid_obj(path, args.size)
        variants: dict[str, tuple[Path, str]] = {"this tree: load_mesh": (ROOT, "full")}
        if args.against:
            base = checkout(args.against, Path(tmp) / "base")
            variants[f"{args.against}: load_mesh"] = (base, "full")
            variants[f"{args.against}: caster"] = (base, "caster")
        else:
            variants["trimesh.load alone"] = (ROOT, "trimesh")
        variants["this tree: caster"] = (ROOT, "caster")
        print(
            f"{triangles:,} triangles, {path.stat().st_size / 2**20:.1f} MiB OBJ, "
            f"{args.rounds} rounds, {os.cpu_count()} CPUs"
        )
        times: dict[str, list[tuple[float, float]]] = {k: [] for k in variants}
        for _ in range(args.rounds):
            for name, (tree, lod) in variants.items():
                times[name].append(run(tree, path, lod))
    medians = {k: statistics.median(w for w, _ in v) for k, v in times.items()}
    for name, v in times.items():
        cpu = statistics.median(c for _, c in v)
        print(f"{name:28s} {medians[name]:6.2f} s wall  {cpu:6.2f} s cpu   (median)")
    first, second = list(medians)[:2]
    print(f"ratio {second} / {first}: {medians[second] / medians[first]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
