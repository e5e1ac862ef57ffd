"""Reading frames back: read_pixels is a view of an RGBA read, row 0 at the top, equal to
GL's RGB read flipped; to_image and to_rgba write it out with the same pixels."""

from __future__ import annotations

import numpy as np
from helpers_render import free_target
from PIL import Image

from game.systems.render import read_pixels, read_rgba, to_image, to_rgba
from game.systems.render.context import offscreen_framebuffer

SIZE = (37, 23)  # odd sizes: no row padding can hide a wrong stride


def _target(ctx):
    fbo = offscreen_framebuffer(ctx, SIZE)
    fbo.use()
    fbo.clear(0.1, 0.2, 0.3, 1.0)
    rng = np.random.default_rng(7)
    # A picture whose rows and columns all differ: blocks of random colour via scissors.
    for _ in range(40):
        x, y = int(rng.integers(0, SIZE[0])), int(rng.integers(0, SIZE[1]))
        c = rng.random(3)
        fbo.clear(*c, 1.0, viewport=(x, y, int(rng.integers(1, 9)), int(rng.integers(1, 9))))
    return fbo


def test_read_pixels_is_the_rgb_read_flipped_without_a_copy(ctx):
    fbo = _target(ctx)
    try:
        rgb = np.frombuffer(fbo.read(components=3, alignment=1), np.uint8)
        expected = rgb.reshape(SIZE[1], SIZE[0], 3)[::-1]
        got = read_pixels(fbo)
        assert got.shape == (SIZE[1], SIZE[0], 3) and np.array_equal(got, expected)
        assert not got.flags.owndata and got.strides[0] < 0  # a flipped view, not a copy
        sub = (3, 4, 20, 11)
        part = read_pixels(fbo, sub)
        assert np.array_equal(part, expected[SIZE[1] - 4 - 11 : SIZE[1] - 4, 3:23])
        rgba = read_rgba(fbo)
        assert np.array_equal(rgba[..., :3], expected) and (rgba[..., 3] == 255).all()
    finally:
        free_target(ctx, fbo)


def test_images_and_encoder_frames_have_the_read_back_pixels(ctx):
    fbo = _target(ctx)
    try:
        view = read_pixels(fbo)
        copy = np.array(view)
        image = to_image(view)
        assert image.mode == "RGB" and image.size == SIZE
        assert np.array_equal(np.asarray(image), copy)
        assert np.array_equal(np.asarray(to_image(copy)), copy)  # any (H, W, 3) array
        frame = to_rgba(view)
        assert frame.flags.c_contiguous and frame.shape == (SIZE[1], SIZE[0], 4)
        assert np.array_equal(frame[..., :3], copy) and (frame[..., 3] == 255).all()
        assert np.array_equal(to_rgba(copy), frame)
        assert np.array_equal(np.asarray(to_image(view[2:, 1:])), copy[2:, 1:])  # a sub-view
        assert np.array_equal(
            np.asarray(Image.fromarray(copy).convert("RGB")), np.asarray(to_image(view))
        )
    finally:
        free_target(ctx, fbo)
