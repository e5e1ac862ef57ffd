"""Fixtures for asset tests: the shared real-world models and a fresh loader cache."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from game import ROOT
from game.assets import image, mesh

#: Real OBJ files from users' tools; CI gets a copy of shared/ beside the clone.
SHARED_MODELS = (ROOT / ".." / "shared" / "models").resolve()


@pytest.fixture(autouse=True)
def fresh_caches() -> Iterator[None]:
    mesh.clear_cache()
    image.clear_cache()
    yield
    mesh.clear_cache()
    image.clear_cache()


@pytest.fixture
def shared_models() -> Path:
    return SHARED_MODELS
