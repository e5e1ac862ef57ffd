"""`swingball play` from the command line: headless runs, the key list, the no-display
fallback and bad input, each in a fresh process as a user would start it."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import imageio_ffmpeg
import pytest

from game import DEFAULT_KEYS
from game.config.keys import load_key_bindings


def _run(
    args: list[str], cwd: Path, display: bool = False, timeout: float = 120, code: str = ""
) -> subprocess.CompletedProcess:
    """`swingball ARGS` in a fresh process (or `python -c CODE ARGS` when `code` is given)."""
    env = dict(os.environ)
    if not display:
        env.pop("DISPLAY", None)
        env.pop("WAYLAND_DISPLAY", None)
    return subprocess.run(
        [sys.executable, *(["-c", code] if code else ["-m", "game"]), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def video_frames(path: Path) -> tuple[int, tuple[int, int]]:
    """How many frames ffmpeg decodes from the video at `path`, and their size."""
    reader = imageio_ffmpeg.read_frames(str(path))
    size = tuple(next(reader)["size"])
    return sum(1 for _ in reader), (int(size[0]), int(size[1]))


@pytest.mark.gl
def test_headless_play_runs_n_frames_and_saves_a_screenshot(tmp_path: Path) -> None:
    from PIL import Image

    proc = _run(
        [
            "play",
            "--headless",
            "--frames",
            "6",
            "--size",
            "200x150",
            "--panel",
            "--screenshot",
            "shot.png",
        ],
        tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert len(lines) == 1 and "6 headless frames at 200x150, median ms" in lines[0]
    with Image.open(tmp_path / "shot.png") as im:
        assert im.size == (200, 150)


@pytest.mark.gl
@pytest.mark.slow
def test_no_display_says_so_in_one_line_and_renders_a_video(tmp_path: Path) -> None:
    proc = _run([], tmp_path)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    video = tmp_path / "swingball.mp4"
    assert len(lines) == 1 and "no display" in lines[0] and str(video) in lines[0]
    assert "a 5 s 1280x720 video" in lines[0]
    # Decoded by ffmpeg: 5 s at 30 fps of the window's default size.
    assert video_frames(video) == (150, (1280, 720))


@pytest.mark.gl
def test_no_display_video_takes_the_windows_size_and_frames(tmp_path: Path) -> None:
    proc = _run(["play", "--frames", "4", "--size", "320x180"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    (line,) = proc.stdout.strip().splitlines()
    assert "no display" in line and "a 4-frame 320x180 video" in line
    assert video_frames(tmp_path / "swingball.mp4") == (4, (320, 180))


def test_list_keys_prints_every_binding(tmp_path: Path) -> None:
    proc = _run(["play", "--list-keys"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    bindings = load_key_bindings(DEFAULT_KEYS)
    rows = proc.stdout.splitlines()[2:]
    assert len(rows) == len(bindings.keys) + len(bindings.mouse)
    for chords in [*bindings.keys.values(), *bindings.mouse.values()]:
        for chord in chords:
            assert chord.pretty() in proc.stdout


def test_bad_keys_file_is_one_clear_line(tmp_path: Path) -> None:
    keys = tmp_path / "keys.toml"
    keys.write_text('[keys]\npause = ["CTRL+NOPE"]\n', encoding="utf-8")
    proc = _run(["play", "--headless", "--keys", str(keys)], tmp_path)
    assert proc.returncode == 2
    err = proc.stderr.strip().splitlines()
    assert len(err) == 1 and "keys.toml: keys.pause" in err[0] and "Traceback" not in err[0]


def test_bad_frame_count(tmp_path: Path) -> None:
    proc = _run(["play", "--headless", "--frames", "0"], tmp_path)
    assert proc.returncode == 2 and "--frames 0" in proc.stderr


@pytest.mark.parametrize(
    ("name", "words"),
    [
        ("shots", "is a folder, expected an image file name such as shot.png"),
        ("shot", "expected an image file name such as shot.png, found no suffix"),
        ("shot.xyz", "expected an image file name such as shot.png, found '.xyz'"),
    ],
)
def test_a_screenshot_name_that_is_no_image_is_refused_before_the_frames(
    tmp_path: Path, capsys, name: str, words: str
) -> None:
    """Not a traceback from Pillow (unknown file extension) after every frame has run."""
    from game.cli import main

    (tmp_path / "shots").mkdir()
    shot = tmp_path / name
    assert main(["play", "--headless", "--frames", "2", "--screenshot", str(shot)]) == 2
    assert capsys.readouterr().err == f"swingball: --screenshot {shot}: {words}\n"
    assert [p.name for p in tmp_path.iterdir()] == ["shots"]


@pytest.mark.parametrize(
    ("first", "second"), [("record", "profile"), ("save", "record"), ("profile", "screenshot")]
)
def test_two_outputs_of_one_name_are_refused_at_start(
    tmp_path: Path, capsys, monkeypatch, first: str, second: str
) -> None:
    """Not a profile written under the recording's name and then replaced by it."""
    from game.cli import main

    monkeypatch.chdir(tmp_path)
    name = "out.png" if second == "screenshot" else "out.swb"
    argv = ["play", "--headless", "--frames", "2", f"--{first}", name, f"--{second}", name]
    assert main(argv) == 2
    assert capsys.readouterr().err == (
        f"swingball: --{second} {name}: the same file as --{first}, expected another file\n"
    )
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("option", ["profile", "save"])
def test_a_profile_or_save_that_is_a_folder_is_refused_at_start(
    tmp_path: Path, capsys, option: str
) -> None:
    """Not every frame run and the profile lost at the end ('cannot write it: Is a
    directory')."""
    from game.cli import main

    argv = ["play", "--headless", "--frames", "2", f"--{option}", str(tmp_path)]
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert (out, err) == (
        "",
        f"swingball: --{option} {tmp_path}: is a folder, expected a file name\n",
    )


@pytest.mark.parametrize("option", ["record", "profile", "screenshot", "save"])
def test_an_output_name_too_long_is_one_line(tmp_path: Path, capsys, option: str) -> None:
    """Not an OSError traceback (File name too long) from a check of the name."""
    from game.cli import main

    name = str(tmp_path / ("x" * 300 + ".png"))
    assert main(["play", "--headless", "--frames", "2", f"--{option}", name]) == 2
    out, err = capsys.readouterr()
    assert (out, err) == (
        "",
        f"swingball: --{option} {name}: cannot write there (File name too long)\n",
    )


def test_readme_key_table_is_the_generated_one(tmp_path: Path) -> None:
    from keys_table import readme_table

    proc = _run(["play", "--list-keys"], tmp_path)
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    assert readme_table(readme) == proc.stdout  # regenerate with tools/keys_table.py


@pytest.mark.gl
def test_a_scene_naming_an_unusable_texture_stops_at_start(tmp_path: Path) -> None:
    from game import DEFAULT_SCENE

    (tmp_path / "broken.png").write_bytes(b"\x89PNG\r\n\x1a\n not really")
    text = DEFAULT_SCENE.read_text(encoding="utf-8").replace(
        "[ball.material]", '[ball.material]\ntexture = "broken.png"', 1
    )
    scene = tmp_path / "scene.toml"
    scene.write_text(text, encoding="utf-8")
    proc = _run(["play", "--headless", "--frames", "3", "--config", str(scene)], tmp_path)
    assert proc.returncode == 2
    err = proc.stderr.strip().splitlines()
    assert len(err) == 1 and "broken.png" in err[0] and "Traceback" not in proc.stderr


def _profile_rows(path: Path) -> tuple[str, list[dict[str, str]]]:
    import csv

    lines = path.read_text().splitlines()
    return lines[0], list(csv.DictReader(lines[1:]))


@pytest.mark.gl
@pytest.mark.parametrize("timing", ["auto", "cpu"])
def test_headless_profile_writes_a_row_a_frame_with_every_pass(tmp_path: Path, timing: str) -> None:
    frames = 5
    proc = _run(
        [
            "play",
            "--headless",
            "--frames",
            str(frames),
            "--size",
            "200x150",
            "--panel",
            "--profile",
            "out.csv",
            "--profile-timing",
            timing,
        ],
        tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    note, rows = _profile_rows(tmp_path / "out.csv")
    assert len(rows) == frames
    if timing == "cpu":  # the fallback without timer queries says so
        assert note.startswith("# timing: cpu") and "CPU timers only" in note
    else:
        assert note.startswith("# timing: ")
    columns = set(rows[0])
    assert {
        "frame_ms",
        "physics_ms",
        "world_update_ms",
        "shadow_maps_ms",
        "floor_light_map_ms",
        "main_pass_ms",
        "sky_ms",
        "antialias_ms",
        "hud_ms",
        "panel_build_ms",
        "panel_ms",
    } <= columns
    sections = [c for c in rows[0] if c not in ("frame", "frame_ms")]
    for row in rows:
        values = [float(row[c]) for c in sections if row[c] != ""]
        assert all(v >= 0 for v in values)
        if "other_ms" in columns:  # CPU-clocked: the sections lie inside the frame
            assert sum(values) == pytest.approx(float(row["frame_ms"]), rel=1e-3, abs=0.01)
    assert "swingball: profile (" in proc.stdout and "main pass" in proc.stdout


#: Runs `swingball play` with Ctrl-C arriving inside frame 8, after an edit at frame 4: what
#: a terminal's SIGINT does, at a frame the test chooses rather than a moment it guesses.
INTERRUPT_AT_FRAME = """
import sys
from game.app.loop import App
from game.cli import main

real_frame = App.frame

def frame(self, *args, **kwargs):
    if self.frames == 4:
        self.input.fire(self.world, "ball_faster")
    if self.frames == 8:
        raise KeyboardInterrupt
    return real_frame(self, *args, **kwargs)

App.frame = frame
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.gl
def test_ctrl_c_keeps_the_recording_and_the_profile(tmp_path: Path) -> None:
    """Ctrl-C ends `play` with status 130 and keeps what was asked for: the recording, which
    replays to the same end, and the profile of the frames run. Unsaved edits are named as
    not saved, and no scene file is written that was not asked for."""
    args = ["play", "--headless", "--frames", "500", "--size", "160x120", "--record", "run.swb"]
    proc = _run([*args, "--profile", "p.csv"], tmp_path, timeout=180, code=INTERRUPT_AT_FRAME)
    assert proc.returncode == 130, proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.stderr.splitlines()[-2:] == [
        "swingball: unsaved edits were not saved",
        "swingball: interrupted",
    ]
    assert f"recorded the session to {tmp_path / 'run.swb'}" in proc.stdout
    _, rows = _profile_rows(tmp_path / "p.csv")
    assert 1 <= len(rows) <= 8  # the frames before the interrupt (the first one not profiled)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.csv", "run.swb"]
    replay = _run(["replay", "run.swb"], tmp_path)
    assert replay.returncode == 0, replay.stderr
    assert "1 edit in" in replay.stdout and "matches the recording" in replay.stdout


#: `swingball play` with a screenshot key's shot at frame 1 (key.png) written, and the
#: write of `--screenshot s.png` failing as on a full disk.
SCREENSHOT_FAILS = """
import sys
from pathlib import Path
from game.app.loop import App
from game.cli import main

real_frame, real_screenshot = App.frame, App.screenshot

def frame(self, *args, **kwargs):
    if self.frames == 1:
        self.world.requests.screenshot = Path("key.png")
    return real_frame(self, *args, **kwargs)

def screenshot(self, path):
    if Path(path).name == "s.png":
        raise OSError(28, "No space left on device")
    real_screenshot(self, path)

App.frame, App.screenshot = frame, screenshot
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.gl
def test_a_screenshot_that_cannot_be_written_fails_the_run(tmp_path: Path) -> None:
    """`--screenshot` is what the run was asked for: when it cannot be written the run says
    why on stderr and exits 1, instead of a message in a HUD nobody sees and status 0; a
    screenshot key's shot taken in the same run does not stand in for it."""
    args = ["play", "--headless", "--frames", "4", "--size", "64x48", "--screenshot", "s.png"]
    proc = _run(args, tmp_path, code=SCREENSHOT_FAILS)
    assert proc.returncode == 1, proc.stderr
    assert proc.stderr.splitlines()[-1] == (
        "swingball: --screenshot s.png: not written ([Errno 28] No space left on device)"
    )
    assert not (tmp_path / "s.png").exists()
    assert (tmp_path / "key.png").is_file()


def test_a_screenshot_in_a_window_needs_a_frame_count(tmp_path: Path, capsys) -> None:
    """In a window, `--screenshot` is the last of `--frames N` frames: without N there is
    no last frame to take, so it is refused at start rather than never written."""
    from game.cli import main

    assert main(["play", "--screenshot", str(tmp_path / "s.png")]) == 2
    assert capsys.readouterr().err == (
        "swingball: --screenshot: in a window it saves the last of --frames N frames; "
        "give --frames N (or --headless)\n"
    )


@pytest.mark.gl
def test_a_screenshot_replaces_an_old_file_and_leaves_no_part_file(tmp_path: Path) -> None:
    (tmp_path / "s.png").write_bytes(b"an old screenshot")
    args = ["play", "--headless", "--frames", "3", "--size", "64x48", "--screenshot", "s.png"]
    proc = _run(args, tmp_path)
    assert proc.returncode == 0, proc.stderr
    from PIL import Image

    assert Image.open(tmp_path / "s.png").size == (64, 48)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.png"]
