"""`swingball render`: a still PNG and tiny videos, headless; bad input is one clear line."""

from __future__ import annotations

import os
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pytest
from PIL import Image

from game.cli import main

pytestmark = pytest.mark.gl


def test_still_png(tmp_path, capsys):
    out = tmp_path / "frame.png"
    assert main(["render", "--time", "0.5", "--size", "160x90", "--out", str(out)]) == 0
    img = np.asarray(Image.open(out))
    assert img.shape == (90, 160, 3)
    # Not a blank frame: background, floor, boards and shadows give many colours.
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50
    assert "wrote" in capsys.readouterr().out


def test_time_moves_the_scene(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    main(["render", "--time", "0", "--size", "96x64", "--out", str(a)])
    main(["render", "--time", "1.5", "--size", "96x64", "--out", str(b)])
    assert not np.array_equal(np.asarray(Image.open(a)), np.asarray(Image.open(b)))


@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_tiny_video(tmp_path, suffix):
    out = tmp_path / f"clip{suffix}"
    assert (
        main(["render", "--size", "64x48", "--video", str(out), "--seconds", "0.3", "--fps", "10"])
        == 0
    )
    if suffix == ".gif":
        with Image.open(out) as im:
            assert im.n_frames == 3
            frames = []
            for i in range(im.n_frames):
                im.seek(i)
                frames.append(np.asarray(im.convert("RGB"), dtype=int))
    else:
        # Decoded by ffmpeg itself: 0.3 s at 10 fps is three 64x48 frames.
        reader = imageio_ffmpeg.read_frames(str(out))
        meta = next(reader)
        assert tuple(meta["size"]) == (64, 48)
        frames = [np.frombuffer(f, np.uint8).reshape(48, 64, 3).astype(int) for f in reader]
        assert len(frames) == 3
    # Pictures of the scene, and the scene moves from one frame to the next.
    assert all(len(np.unique(f.reshape(-1, 3), axis=0)) > 20 for f in frames)
    assert all(np.abs(a - b).max() > 8 for a, b in zip(frames, frames[1:], strict=False))


def test_an_mp4_of_odd_size_is_drawn_one_pixel_wider_not_stretched(tmp_path, capfd):
    out = tmp_path / "odd.mp4"
    assert main(["render", "--size", "65x47", "--video", str(out), "--seconds", "0.1"]) == 0
    said = capfd.readouterr()
    assert "(3 frames, 66x48, 30 fps)" in said.out
    assert "WARNING" not in said.err  # the encoder resized nothing
    reader = imageio_ffmpeg.read_frames(str(out))
    assert tuple(next(reader)["size"]) == (66, 48)
    assert sum(1 for _ in reader) == 3


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--size", "12by4"], "WIDTHxHEIGHT"),
        (["--size", "0x10"], "between 1 and"),
        (["--time", "-1"], "--time"),
        (["--video", "x.avi"], ".mp4, .gif or .webp"),
        (["--scale", "0.1"], "--scale: found 0.1, expected a number from 0.25 to 1"),
        (["--scale", "nan"], "--scale"),
        # A day at most: not an hour-long hang stepping the physics to t = 1e300.
        (["--time", "1e300"], "--time: found 1e+300, expected a number from 0 to 86400"),
    ],
)
def test_bad_arguments_give_one_line(tmp_path, capsys, args, needle):
    if "--video" in args:
        args = ["--video", str(tmp_path / "x.avi"), "--seconds", "0.1", "--size", "32x32"]
    assert main(["render", "--out", str(tmp_path / "f.png"), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1


def test_a_still_and_a_video_at_once_is_one_line(tmp_path, capsys):
    """--out names a still and --video a video: given both, neither is silently dropped."""
    out, clip = tmp_path / "f.png", tmp_path / "c.gif"
    args = ["--out", str(out), "--video", str(clip), "--seconds", "0.1", "--size", "32x32"]
    assert main(["render", *args]) == 2
    assert capsys.readouterr().err == (
        "swingball: --out and --video: choose one (--out names a still, --video a video)\n"
    )
    assert not out.exists() and not clip.exists()


@pytest.mark.parametrize("name", ["still.jpg", "still.mp4", "still"])
def test_a_still_named_as_another_format_is_one_line(tmp_path, capsys, name):
    """Not PNG bytes written under a .jpg (or .mp4) name."""
    out = tmp_path / name
    assert main(["render", "--size", "32x32", "--out", str(out)]) == 2
    assert capsys.readouterr().err == (
        f"swingball: --out {out}: expected a .png file name (a still is a PNG)\n"
    )
    assert not out.exists()
    assert main(["render", "--size", "32x32", "--out", str(tmp_path / "STILL.PNG")]) == 0


@pytest.mark.parametrize(
    "extra,needle",
    [
        (["--fps", "0"], "--fps: found 0, expected a number in (0, 1000]"),
        (["--seconds", "0"], "--seconds: found 0, expected a number in (0, 86400]"),
    ],
)
def test_a_video_needs_frames_and_a_still_ignores_them(tmp_path, capsys, extra, needle):
    """A video of no frames per second or no seconds is one clear line (not a division by
    zero); a still, which has no frame rate or length, takes the same values."""
    clip = ["--video", str(tmp_path / "x.gif"), "--size", "32x32", "--seconds", "0.1", *extra]
    assert main(["render", *clip]) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1
    assert not (tmp_path / "x.gif").exists()
    still = tmp_path / "still.png"
    assert main(["render", "--size", "32x32", "--out", str(still), *extra]) == 0
    assert Image.open(still).size == (32, 32)


@pytest.mark.parametrize(
    "extra,needle",
    [
        (["--fps", "1e300"], "--fps: found 1e+300, expected a number in (0, 1000]"),
        (["--seconds", "1e300"], "--seconds: found 1e+300, expected a number in (0, 86400]"),
    ],
)
def test_a_video_of_endless_frames_is_one_line(tmp_path, capsys, extra, needle):
    """A rate or length no video could hold is refused at once, before any frame is drawn,
    instead of a frame count of 1e300 (a hang, then an OverflowError)."""
    clip = ["--video", str(tmp_path / "x.mp4"), "--size", "32x32", "--seconds", "0.1", *extra]
    assert main(["render", *clip]) == 2
    assert capsys.readouterr().err == f"swingball: {needle}\n"
    assert not (tmp_path / "x.mp4").exists()


@pytest.mark.parametrize("fps", ["60", "0.0015"])
def test_a_gif_at_a_rate_it_cannot_play_is_one_line(tmp_path, capsys, fps):
    """Not a GIF of 60 fps whose frames are held 1/100 s (10/100 s in a browser), nor an
    OverflowError traceback from Pillow for a frame held past 655.35 s."""
    out = tmp_path / "x.gif"
    args = ["--video", str(out), "--fps", fps, "--seconds", "1", "--size", "32x32"]
    assert main(["render", *args]) == 2
    assert capsys.readouterr().err == (
        f"swingball: --fps: found {fps}, expected 0.001526 to 50 for a GIF (it holds a frame "
        "for whole hundredths of a second, browsers for at least 2); an .mp4 or .webp takes "
        "any rate\n"
    )
    assert not out.exists()


def test_mp4_falls_back_to_gif_when_ffmpeg_cannot_start(tmp_path, monkeypatch, capsys):
    import imageio_ffmpeg

    def broken(*args, **kwargs):
        raise RuntimeError("no ffmpeg binary")

    monkeypatch.setattr(imageio_ffmpeg, "write_frames", broken)
    out = tmp_path / "clip.mp4"
    assert (
        main(["render", "--size", "48x32", "--video", str(out), "--seconds", "0.2", "--fps", "10"])
        == 0
    )
    assert not out.exists() and (tmp_path / "clip.gif").stat().st_size > 100
    assert "clip.gif instead" in capsys.readouterr().err


def test_render_draws_every_pixel_unless_told_a_scale(tmp_path):
    """The scene's own scale (even auto) is not used offline: the picture is the same on any
    machine; `--scale` draws at fewer pixels, upscaled, close to the full picture."""
    from game import DEFAULT_SCENE

    text = DEFAULT_SCENE.read_text(encoding="utf-8")
    scaled_scene = tmp_path / "scaled.toml"
    scaled_scene.write_text(
        text.replace("[render]\n", '[render]\nrender_scale = 0.5\nauto_scale = "on"\n', 1)
    )
    shots = {}
    for name, args in {
        "default": ["--config", str(DEFAULT_SCENE)],
        "scene at 0.5": ["--config", str(scaled_scene)],
        "--scale 0.5": ["--config", str(DEFAULT_SCENE), "--scale", "0.5"],
    }.items():
        out = tmp_path / f"{len(shots)}.png"
        assert main(["render", *args, "--time", "1", "--size", "160x90", "--out", str(out)]) == 0
        shots[name] = np.asarray(Image.open(out)).astype(int)
    assert np.array_equal(shots["default"], shots["scene at 0.5"])
    half = shots["--scale 0.5"]
    assert not np.array_equal(half, shots["default"])
    assert np.abs(half - shots["default"]).mean() < 8


@pytest.mark.parametrize("name", ["clip.mp4", "clip.gif", "frame.png"])
def test_an_interrupted_render_leaves_the_old_file_whole_and_no_part(tmp_path, monkeypatch, name):
    """Ctrl-C while a video is encoded (or a file saved) keeps the file already under that
    name as it was: the new one is written beside it and replaces it only once complete."""
    from PIL import Image as PILImage

    from game.commands import render

    out = tmp_path / name
    out.write_bytes(b"the old file")
    frame = np.zeros((32, 32, 4), np.uint8)

    def frames():
        yield from [frame] * 3
        raise KeyboardInterrupt

    if name != "clip.mp4":  # Pillow writes part of the file, then the interrupt comes

        def save(self, fp, *args, **kwargs):
            Path(fp).write_bytes(b"half a")
            raise KeyboardInterrupt

        monkeypatch.setattr(PILImage.Image, "save", save)
    with pytest.raises(KeyboardInterrupt):
        if name == "frame.png":
            render.save_png(frame, out)
        else:
            render.write_video(
                frames() if name == "clip.mp4" else [frame] * 3, out, (32, 32), 10, 3
            )
    assert out.read_bytes() == b"the old file"
    assert [p.name for p in tmp_path.iterdir()] == [name]


def test_a_finished_render_has_the_mode_of_a_new_file(tmp_path):
    out = tmp_path / "frame.png"
    assert main(["render", "--size", "32x32", "--out", str(out)]) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["frame.png"]
    umask = os.umask(0)
    os.umask(umask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~umask


@pytest.mark.parametrize("name,fps,tick", [("x.gif", 30, 10), ("x.gif", 7, 10), ("x.webp", 30, 1)])
def test_an_animation_keeps_the_frame_rate_asked_for(tmp_path, name, fps, tick):
    """Frame k of a GIF or WebP starts at k / fps to the nearest tick its format counts
    (GIF: 10 ms, WebP: 1 ms), read back from the file: 30 fps is not played at 33.3."""
    from game.commands import render

    count = 12
    frames = [np.full((8, 8, 4), 20 * k, np.uint8) for k in range(count)]  # all different
    out = render.write_video(frames, tmp_path / name, (8, 8), fps, count)
    with Image.open(out) as clip:
        held = []
        for k in range(clip.n_frames):
            clip.seek(k)
            clip.load()  # WebP reads a frame's duration with its pixels
            held.append(clip.info["duration"])
    assert len(held) == count
    starts = np.cumsum([0, *held])
    wanted = np.arange(count + 1) * 1000.0 / fps
    assert np.abs(starts - wanted).max() <= tick / 2 + 1e-9
    assert sum(held) == pytest.approx(count * 1000.0 / fps, abs=tick / 2)
