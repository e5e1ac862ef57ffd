"""Texture loading: every common pixel format to RGBA8, bottom row first, and bad files."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

from game.assets.image import load_image
from game.errors import AssetError

# A 2 x 3 (w x h) picture whose top row is red and bottom row blue.
TOP, MIDDLE, BOTTOM = (255, 0, 0), (0, 255, 0), (0, 0, 255)


def _rgb() -> np.ndarray:
    return np.array([[TOP, TOP], [MIDDLE, MIDDLE], [BOTTOM, BOTTOM]], dtype=np.uint8)


def test_rgb_png_is_flipped_so_row_zero_is_the_bottom(tmp_path) -> None:
    path = tmp_path / "rgb.png"
    Image.fromarray(_rgb(), "RGB").save(path)
    img = load_image(path)
    assert (img.width, img.height) == (2, 3)
    assert img.rgba.shape == (3, 2, 4) and img.rgba.dtype == np.uint8
    assert img.rgba.flags.c_contiguous and not img.rgba.flags.writeable
    assert tuple(img.rgba[0, 0]) == (*BOTTOM, 255)
    assert tuple(img.rgba[2, 1]) == (*TOP, 255)
    assert img.note is None


def test_rgba_keeps_alpha(tmp_path) -> None:
    a = np.zeros((2, 2, 4), dtype=np.uint8)
    a[0, 0] = (10, 20, 30, 40)  # top-left
    path = tmp_path / "rgba.png"
    Image.fromarray(a, "RGBA").save(path)
    img = load_image(path)
    assert tuple(img.rgba[1, 0]) == (10, 20, 30, 40)


def test_greyscale_and_grey_alpha(tmp_path) -> None:
    path = tmp_path / "grey.png"
    Image.fromarray(np.array([[0, 128], [200, 255]], dtype=np.uint8), "L").save(path)
    img = load_image(path)
    assert tuple(img.rgba[1, 1]) == (128, 128, 128, 255)
    path = tmp_path / "la.png"
    Image.fromarray(np.array([[[90, 30]]], dtype=np.uint8), "LA").save(path)
    assert tuple(load_image(path).rgba[0, 0]) == (90, 90, 90, 30)


def test_sixteen_bit_grey_is_scaled_not_clipped(tmp_path) -> None:
    values = np.array([[0, 257 * 100], [65535, 32896]], dtype=np.uint16)
    path = tmp_path / "grey16.png"
    Image.fromarray(values).save(path)
    assert Image.open(path).mode.startswith("I")
    img = load_image(path)
    # 16-bit v maps to round(v / 65535 * 255): 0, 100, 255, 128 (rows flipped).
    assert img.rgba[1, :, 0].tolist() == [0, 100]
    assert img.rgba[0, :, 0].tolist() == [255, 128]
    assert np.all(img.rgba[..., 3] == 255)


def test_paletted_with_transparency(tmp_path) -> None:
    im = Image.new("P", (2, 1))
    im.putpalette([255, 0, 0, 0, 255, 0] + [0] * 762)
    im.putpixel((0, 0), 0)
    im.putpixel((1, 0), 1)
    im.info["transparency"] = 1
    path = tmp_path / "pal.png"
    im.save(path, transparency=1)
    img = load_image(path)
    assert tuple(img.rgba[0, 0]) == (255, 0, 0, 255)
    assert img.rgba[0, 1, 3] == 0


def test_one_by_one(tmp_path) -> None:
    path = tmp_path / "dot.png"
    Image.new("RGB", (1, 1), (1, 2, 3)).save(path)
    img = load_image(path)
    assert (img.width, img.height) == (1, 1) and tuple(img.rgba[0, 0]) == (1, 2, 3, 255)


def test_jpeg(tmp_path) -> None:
    path = tmp_path / "photo.jpg"
    Image.fromarray(np.repeat(_rgb(), 8, axis=0).repeat(8, axis=1), "RGB").save(path, quality=95)
    img = load_image(path)
    assert (img.width, img.height) == (16, 24)
    # Lossy, so compare the centres of the top and bottom bands within JPEG error.
    assert np.abs(img.rgba[2, 8, :3].astype(int) - BOTTOM).max() < 12
    assert np.abs(img.rgba[21, 8, :3].astype(int) - TOP).max() < 12


def test_large_images_are_downscaled_with_a_note(tmp_path) -> None:
    path = tmp_path / "wide.png"
    Image.new("RGB", (64, 16), (9, 9, 9)).save(path)
    img = load_image(path, max_size=32)
    assert (img.width, img.height) == (32, 8)
    assert img.note == "downscaled from 64x16 to 32x8 (max_size 32)"
    assert tuple(img.rgba[4, 16]) == (9, 9, 9, 255)


@pytest.mark.parametrize(
    ("name", "data", "problem"),
    [
        ("empty.png", b"", "file is empty"),
        ("garbage.png", b"this is not an image at all" * 10, "not an image"),
    ],
)
def test_bad_image_files(tmp_path, name, data, problem) -> None:
    path = tmp_path / name
    path.write_bytes(data)
    with pytest.raises(AssetError, match=problem) as err:
        load_image(path)
    assert err.value.file == str(path)


def test_truncated_png_and_jpeg(tmp_path) -> None:
    noisy = np.random.default_rng(1).integers(0, 255, (64, 64, 3), dtype=np.uint8)
    for fmt, name in (("PNG", "cut.png"), ("JPEG", "cut.jpg")):
        buf = io.BytesIO()
        Image.fromarray(noisy, "RGB").save(buf, fmt)
        path = tmp_path / name
        path.write_bytes(buf.getvalue()[: len(buf.getvalue()) // 2])
        with pytest.raises(AssetError, match="corrupt or truncated"):
            load_image(path)


def test_missing_image(tmp_path) -> None:
    with pytest.raises(AssetError, match="file not found"):
        load_image(tmp_path / "missing.png")


def test_cmyk_jpeg(tmp_path) -> None:
    path = tmp_path / "print.jpg"
    Image.new("CMYK", (8, 8), (0, 255, 255, 0)).save(path, quality=95)  # pure red in CMYK
    img = load_image(path)
    r, g, b, a = (int(c) for c in img.rgba[4, 4])
    assert r > 230 and g < 25 and b < 25 and a == 255
