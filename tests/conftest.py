"""Shared fixtures: paths to the shipped scene and a temporary scene writer."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from game import DEFAULT_SCENE


@pytest.fixture
def default_scene() -> Path:
    return DEFAULT_SCENE


@pytest.fixture
def write_scene(tmp_path: Path) -> Callable[[str], Path]:
    """Write TOML text to a scene file in a temporary folder and return its path."""

    def write(text: str, name: str = "scene.toml") -> Path:
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        return path

    return write
