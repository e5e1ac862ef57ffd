"""Fixtures for asset tests: the mesh corpus in the repo and a fresh loader cache."""

from __future__ import annotations

import importlib.util
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import pytest
from meshcheck import CORPUS

from game import ROOT
from game.assets import image, mesh


@pytest.fixture(autouse=True)
def fresh_caches() -> Iterator[None]:
    mesh.clear_cache()
    image.clear_cache()
    yield
    mesh.clear_cache()
    image.clear_cache()


@pytest.fixture
def corpus() -> Path:
    return CORPUS


@pytest.fixture(scope="session")
def make_test_meshes() -> ModuleType:
    """tools/make_test_meshes.py as a module (it is a script, not part of the package)."""
    spec = importlib.util.spec_from_file_location(
        "make_test_meshes", ROOT / "tools" / "make_test_meshes.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
