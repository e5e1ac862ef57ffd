"""Procedural textures for the shipped assets (placeholder; filled in below)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

TEXTURES: dict[Path, Callable[[], np.ndarray]] = {}


def save_png(rgb: np.ndarray, path: Path) -> None:
    from PIL import Image

    Image.fromarray(rgb).save(path, optimize=True)
