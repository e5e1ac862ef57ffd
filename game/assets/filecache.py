"""What the mesh and image loaders share: a file's cache stamp and a bounded LRU cache."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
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


def cached(cache: OrderedDict[K, V], key: K, make: Callable[[], V], limit: int) -> V:
    """`cache[key]`, made by `make()` and remembered on a miss; a hit becomes the most recent,
    and the least recent entries beyond `limit` are dropped."""
    hit = cache.get(key)
    if hit is None:
        hit = cache[key] = make()
        while len(cache) > limit:
            cache.popitem(last=False)
    else:
        cache.move_to_end(key)
    return hit
