"""Regenerate the shipped meshes and their shadow casters (assets/meshes/*.obj) and the
textures (assets/textures/*.png).

Deterministic: running it twice gives byte-identical files. `make assets` runs it.
"""

from __future__ import annotations

import sys

import shipped_meshes
import texgen
from game import ASSETS_DIR, assets


def main() -> int:
    assets.MESHES_DIR.mkdir(parents=True, exist_ok=True)
    assets.TEXTURES_DIR.mkdir(parents=True, exist_ok=True)
    for path in [*shipped_meshes.MESHES, *shipped_meshes.CASTERS]:
        g, text = shipped_meshes.shipped(path)
        path.write_text(text, encoding="ascii")
        print(
            f"{path.relative_to(ASSETS_DIR.parent)}: {len(g.faces)} triangles, "
            f"{path.stat().st_size / 1024:.0f} KiB"
        )
    for path, paint in texgen.TEXTURES.items():
        texgen.save_png(paint(), path)
        print(f"{path.relative_to(ASSETS_DIR.parent)}: {path.stat().st_size / 1024:.0f} KiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
