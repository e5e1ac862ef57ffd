"""What the mesh and image loaders share: a file's cache stamp and a bounded LRU cache."""

from __future__ import annotations

from collections import OrderedDict
from pathlib import Path
from typing import TypeVar

from game.errors import AssetError

K = TypeVar("K")
V = TypeVar("V")


def file_stamp(file: Path, expected: str) -> tuple[str, int, int]:
    """(resolved path, mtime_ns, bytes): a cache key that changes when the file does.

    A missing, unreadable or folder path raises AssetError naming `file`; `expected` is what
    a folder is told it should have been (e.g. "an image file (.png, .jpg)").
    """
    try:
        resolved = file.resolve()
        info = resolved.stat()
    except FileNotFoundError:
        raise AssetError(file, "file not found") from None
    except OSError as exc:
        raise AssetError(file, f"cannot be read ({exc.strerror or exc})") from None
    if resolved.is_dir():
        raise AssetError(file, f"is a folder, expected {expected}")
    return str(resolved), info.st_mtime_ns, info.st_size


def recall(cache: OrderedDict[K, V], key: K) -> V | None:
    """The entry for `key`, made the most recent; None when there is none."""
    hit = cache.get(key)
    if hit is not None:
        cache.move_to_end(key)
    return hit


def remember(cache: OrderedDict[K, V], key: K, value: V, limit: int) -> None:
    """Insert as most recent, dropping the least recent entries beyond `limit`."""
    cache[key] = value
    while len(cache) > limit:
        cache.popitem(last=False)
