"""Load a PNG/JPEG (or any Pillow format) as RGBA8 rows laid out for OpenGL texture upload.

Row 0 of `ImageData.rgba` is the image's BOTTOM row (OpenGL's texture origin), so UV (0, 0)
samples the picture's bottom-left corner and `ctx.texture((w, h), 4, img.rgba.tobytes())`
shows the image upright. Every failure becomes `AssetError(file, problem)`. Also what the
mesh and image loaders share: a file's cache stamp, read-only arrays and a bounded LRU cache.
"""

from __future__ import annotations

import warnings
from collections import OrderedDict
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

import numpy as np

from game.errors import AssetError

if TYPE_CHECKING:
    from PIL.Image import Image

#: Images above this many pixels are refused before decoding (a 16k x 16k image).
MAX_PIXELS = 16384 * 16384
CACHE_ENTRIES = 32

K = TypeVar("K")
V = TypeVar("V")


@dataclass(frozen=True, eq=False)
class ImageData:
    """RGBA8 pixels, (height, width, 4) uint8, C-contiguous, read-only, row 0 = bottom."""

    rgba: np.ndarray
    width: int
    height: int
    path: Path
    #: Set when the image was changed on the way in (e.g. downscaled to max_size).
    note: str | None = None


#: (resolved path, mtime_ns, bytes, max_size) -> decoded image.
_CACHE: OrderedDict[tuple[str, int, int, int], ImageData] = OrderedDict()


def load_image(path: Path | str, max_size: int = 8192) -> ImageData:
    """Decode `path` to RGBA8; an image wider or taller than `max_size` is downscaled
    (aspect kept, Lanczos) to fit, and `note` says so. Grey, grey+alpha, 16-bit, paletted,
    CMYK, RGB and RGBA inputs are all converted; JPEG EXIF orientation is applied."""
    file = Path(path).expanduser()
    stamp = file_stamp(file, "an image file (.png, .jpg)")
    return cached(_CACHE, (*stamp, max_size), lambda: _open(file, max_size), CACHE_ENTRIES)


def image_from_pil(im: Image, source: Path, max_size: int = 8192) -> ImageData:
    """An already opened Pillow image (a texture embedded in a GLB) as `load_image` gives
    it; `source` names it in errors and notes. Raises AssetError naming `source` when the
    pixels cannot be decoded."""
    with _decoding(source):
        return _image_data(im, source, max_size, upright=False)


def clear_cache() -> None:
    _CACHE.clear()


def _open(file: Path, max_size: int) -> ImageData:
    from PIL import Image

    with _decoding(file), warnings.catch_warnings():
        warnings.simplefilter("error", Image.DecompressionBombWarning)
        with Image.open(file) as im:
            return _image_data(im, file, max_size, upright=True)


@contextmanager
def _decoding(source: Path) -> Iterator[None]:
    """Pillow's failures to open or decode an image as AssetError naming `source`."""
    from PIL import Image, UnidentifiedImageError

    try:
        yield
    except AssetError:
        raise
    except UnidentifiedImageError:
        raise AssetError(source, "not an image Pillow can read (expected PNG or JPEG)") from None
    except (Image.DecompressionBombError, Image.DecompressionBombWarning):
        raise AssetError(source, "image is too large (decompression bomb guard)") from None
    except MemoryError:
        raise AssetError(source, "image is too large to load into memory") from None
    except Exception as exc:  # truncated or corrupt data: Pillow raises OSError/ValueError/...
        raise AssetError(
            source, f"corrupt or truncated image: {type(exc).__name__}: {exc}"
        ) from None


def _image_data(im: Image, source: Path, max_size: int, upright: bool) -> ImageData:
    """The opened image's pixels, row 0 at the bottom, fitted to `max_size`; `upright`
    applies a file's EXIF orientation."""
    from PIL import ImageOps

    w, h = im.size
    if w < 1 or h < 1 or w * h > MAX_PIXELS:
        raise AssetError(source, f"image is {w}x{h}, expected 1 to {MAX_PIXELS:,} pixels")
    im.load()
    rgba, note = _fit(_to_rgba(ImageOps.exif_transpose(im) if upright else im), max_size)
    rgba = frozen(rgba[::-1], np.uint8)
    return ImageData(rgba, rgba.shape[1], rgba.shape[0], source, note)


def _fit(rgba: np.ndarray, max_size: int) -> tuple[np.ndarray, str | None]:
    """Downscale (aspect kept, Lanczos) so neither side exceeds `max_size`."""
    from PIL import Image

    h, w = rgba.shape[:2]
    if max(w, h) <= max_size:
        return rgba, None
    f = max_size / max(w, h)
    nw, nh = max(1, round(w * f)), max(1, round(h * f))
    rgba = np.asarray(Image.fromarray(rgba, "RGBA").resize((nw, nh), Image.Resampling.LANCZOS))
    return rgba, f"downscaled from {w}x{h} to {nw}x{nh} (max_size {max_size})"


def _to_rgba(im: Image) -> np.ndarray:
    """Any Pillow mode to (H, W, 4) uint8; high-bit-depth grey is scaled, not clipped."""
    mode = im.mode
    if mode in ("I;16", "I;16L", "I;16B", "I;16N", "I", "F"):
        a = np.asarray(im, dtype=np.float64)
        peak = (
            1.0
            if mode == "F" and a.max(initial=0) <= 1.0
            else (255.0 if mode in ("I", "F") and a.max(initial=0) <= 255 else 65535.0)
        )
        grey = np.clip(np.round(a / peak * 255.0), 0, 255).astype(np.uint8)
        return np.dstack([grey, grey, grey, np.full_like(grey, 255)])
    return np.asarray(im.convert("RGBA"), dtype=np.uint8)


# --- what the mesh and image loaders share -------------------------------------------------


def file_stamp(file: Path, expected: str) -> tuple[str, int, int]:
    """(resolved path, mtime_ns, bytes): a cache key that changes when the file does.

    A missing, unreadable, folder or empty path raises AssetError naming `file`; `expected`
    is what a folder is told it should have been (e.g. "an image file (.png, .jpg)").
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
    if info.st_size == 0:
        raise AssetError(file, "file is empty (0 bytes)")
    return str(resolved), info.st_mtime_ns, info.st_size


def frozen(a: np.ndarray, dtype: type) -> np.ndarray:
    """`a` as a C-contiguous, read-only array of `dtype`."""
    out: np.ndarray = np.ascontiguousarray(a, dtype=dtype)
    out.setflags(write=False)
    return out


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
