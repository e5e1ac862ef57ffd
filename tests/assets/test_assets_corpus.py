"""The mesh corpus: what tools/make_test_meshes.py writes, and every file of it loads cleanly."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from meshcheck import CORPUS, edge_counts, normals_agree, signed_volume

from game.assets.mesh import load_mesh

MESHES = sorted(p.name for p in CORPUS.iterdir() if p.suffix not in (".mtl", ".png", ".bin", ".md"))
#: Corpus files that are broken on purpose.
BROKEN = {"dangling.ply"}


def test_the_committed_corpus_is_what_the_tool_writes(make_test_meshes, tmp_path: Path) -> None:
    made = make_test_meshes.corpus()
    on_disk = {p.name for p in CORPUS.iterdir() if p.name != "README.md"}
    assert set(made) == on_disk, "run `python tools/make_test_meshes.py`"
    for name, make in made.items():
        assert make() == (CORPUS / name).read_bytes(), f"{name}: run tools/make_test_meshes.py"


def test_the_readme_lists_every_file() -> None:
    readme = (CORPUS / "README.md").read_text(encoding="utf-8")
    for p in CORPUS.iterdir():
        if p.name != "README.md":
            assert f"`{p.name}`" in readme, p.name


@pytest.mark.parametrize("name", [n for n in MESHES if n not in BROKEN])
def test_every_corpus_mesh_loads_well_formed(name: str) -> None:
    m = load_mesh(CORPUS / name, (1.0, 1.0, 1.0))
    assert m.triangle_count > 0 and len(m.positions) > 0
    assert int(m.indices.max()) < len(m.positions)
    assert np.all(np.isfinite(m.positions)) and np.all(np.isfinite(m.uvs))
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-5)
    assert np.all(normals_agree(m)), "every triangle's normals face the way it is wound"
    # The parts cover the triangles in order, without gaps.
    assert [p.first for p in m.parts] == list(np.cumsum([0] + [p.count for p in m.parts])[:-1])
    assert sum(p.count for p in m.parts) == m.triangle_count
    if m.closed:
        boundary, nonmanifold = edge_counts(m)
        assert boundary == nonmanifold == 0
        assert signed_volume(m) > 0, "closed meshes face out"
