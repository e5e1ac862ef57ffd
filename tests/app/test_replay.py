"""Record and replay: a session using every kind of edit, driven through the app's event
handlers at uneven frame times, replays (in another process) to the recorded state hash bit
for bit; a changed recording does not; another program version, physics engine or scene
content is refused in one line with exit status 2."""

from __future__ import annotations

import json
import random
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
from app_drive import app_on, click, dispatch, drag, fire, frames, press, slide
from PIL import Image

from game import DEFAULT_SCENE
from game.app import recording
from game.app.recording import Replay, read_recording, scene_for
from game.systems.input.keymap import symbol_of
from game.world import view as cam
from game.world.components import Selection, Target
from game.world.digest import state_hash
from game.world.edits import Assign
from game.world.gizmo_row import handle_points

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def session(tmp_path_factory) -> dict:
    """Record one session with every kind of edit; return paths and the live end hash."""
    folder = tmp_path_factory.mktemp("session")
    scene = folder / "scene.toml"
    shutil.copyfile(DEFAULT_SCENE, scene)
    other = folder / "other.toml"
    other.write_text(
        DEFAULT_SCENE.read_text(encoding="utf-8").replace("gravity = 9.81", "gravity = 7.5"),
        encoding="utf-8",
    )
    image = folder / "blue.png"
    Image.new("RGB", (8, 8), (20, 40, 200)).save(image)
    run = folder / "run.swb"
    rng = random.Random(7)

    def some_frames(app, n: int) -> None:
        for _ in range(n):  # uneven frame times, some with no physics step at all
            dt = rng.choice([1 / 60, 1 / 30, 1 / 144, 0.0, 0.1])
            app.clock.now += dt  # the wall clock the recording paces a replay by
            app.frame(dt)

    def hold(app, mods: int, start, moves) -> None:
        """A left drag in the scene with frames between its moves."""
        x, y = start
        dispatch(app.window, "on_mouse_press", x, y, 1, mods)
        for dx, dy in moves:
            x, y = x + dx, y + dy
            dispatch(app.window, "on_mouse_drag", x, y, dx, dy, 1, mods)
            some_frames(app, 1)
        dispatch(app.window, "on_mouse_release", x, y, 1, mods)

    with app_on(scene, folder, record=run) as app:
        some_frames(app, 5)
        fire(app, "ka_up", 2)
        some_frames(app, 3)
        fire(app, "ball_faster")
        fire(app, "time_slower")
        some_frames(app, 6)
        dispatch(app.window, "on_key_press", symbol_of("LCTRL"), 0)
        dispatch(app.window, "on_mouse_scroll", 100, 100, 0, 1.0)  # CTRL+WHEEL: ka
        dispatch(app.window, "on_key_release", symbol_of("LCTRL"), 0)
        drag(app, "LEFT", 0, (300, 300), [(9, 2)] * 3)  # orbit
        drag(app, "RIGHT", 0, (300, 300), [(4, -3)] * 2)  # pan
        drag(app, "LEFT", 2, (300, 300), [(7, 1)] * 3)  # CTRL+LEFT_DRAG: turn the light
        fire(app, "record_view")
        some_frames(app, 4)
        w = app.world
        b = w.ball.transform.at(w.clock.alpha)
        x, y = cam.project(w.camera, (b.x, b.y, 0.0), *app.window_size())
        fire(app, "select_floor")
        drag(app, "LEFT", 0, (x, y), [])  # a click: pick the ball
        # Hands on, frames between the moves (the spring acts in them): grab the ball and
        # throw it, push a swing, aim a light by its arrow, move a mount (Alt), build the chain.
        # First the whole chain in view, the camera still (the default scene follows close).
        fire(app, "view_chain")
        frames(app, 90)
        size = app.window_size()
        b = w.ball.transform.at(w.clock.alpha)
        hold(app, 0, cam.project(w.camera, (b.x, b.y, 0.0), *size), [(0, 8)] * 4 + [(12, 0)] * 6)
        board = w.swings[3].transform.at(w.clock.alpha)
        hold(app, 0, cam.project(w.camera, (board.x, board.y, 0.0), *size), [(6, 0)] * 5)
        press(app, "F7")  # the light gizmos: their arrows can be taken
        some_frames(app, 1)
        arrow = handle_points(*size, len(w.lights))[0]
        hold(app, 0, arrow[:2], [(5, 2)] * 4)
        board = w.swings[2].transform.at(w.clock.alpha)
        hold(app, 4, cam.project(w.camera, (board.x, board.y, 0.0), *size), [(8, 3)] * 3)
        fire(app, "select_swing", 2)  # swing 1
        fire(app, "swing_add")
        some_frames(app, 4)
        fire(app, "swing_remove")
        some_frames(app, 2)
        press(app, "CTRL+Z")  # the removed swing back, by its recorded values
        fire(app, "light_add")
        fire(app, "hue_up")
        fire(app, "texture_next")
        dispatch(app.window, "on_file_drop", 5, 5, [str(image)])
        some_frames(app, 8)
        fire(app, "pause")
        app.frame(1 / 60)  # paused: an update of no steps, between two edits
        fire(app, "step", 3)
        some_frames(app, 3)
        fire(app, "pause")
        press(app, "CTRL+Z")
        press(app, "CTRL+Z")
        press(app, "CTRL+Y")
        some_frames(app, 5)
        app.world.ui.show_panel = True
        frames(app, 2)
        slide(app, "kd", [0.2, 0.6, 0.9])
        slide(app, "ball_speed", [0.7])
        click(app, "light:0:power", 0.3)
        app.world.ui.show_panel = False
        fire(app, "reset")
        some_frames(app, 10)
        fire(app, "light_remove")
        press(app, "CTRL+S")
        some_frames(app, 3)
        dispatch(app.window, "on_file_drop", 5, 5, [str(other)])  # opens: a load entry
        some_frames(app, 12)
        fire(app, "ball_slower")
        press(app, "CTRL+Z")
        some_frames(app, 20)
        live = state_hash(app.world)
        steps = app.world.clock.steps
    return {"run": run, "scene": scene, "live": live, "steps": steps, "folder": folder}


def _replay(run: Path, *args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "game", "replay", str(run), *args],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=cwd or ROOT,
    )


def _lines(run: Path) -> list[dict]:
    return [json.loads(line) for line in run.read_text(encoding="utf-8").splitlines()]


def _write(path: Path, lines: list[dict]) -> Path:
    path.write_text("".join(json.dumps(e) + "\n" for e in lines), encoding="utf-8")
    return path


@pytest.mark.gl
def test_the_recording_holds_every_kind_of_edit(session: dict) -> None:
    lines = _lines(session["run"])
    done = {e["do"] for e in lines if "do" in e}
    for action in (
        "ka_up",
        "ka",
        "orbit",
        "pan",
        "turn_light",
        "pick",
        "record_view",
        "light_add",
        "texture",
        "texture_next",
        "step",
        "undo",
        "redo",
        "set",
        "reset",
        "save",
        "open_file",
        "grab",
        "aim_light",
        "move",
        "swing_add",
        "swing_remove",
    ):
        assert action in done, action
    grabs = [e for e in lines if e.get("do") == "grab"]
    held = {e["value"]["fields"]["held"]["value"] for e in grabs if e["value"] is not None}
    assert held == {"ball", "swing"} and sum(e["value"] is None for e in grabs) == 2
    assert any("load" in e for e in lines)
    assert lines[-1]["end"]["hash"] == session["live"]
    assert any(e.get("run") == 0 for e in lines)  # an update of no steps is kept
    assert lines[0]["scene"]["path"] == str(session["scene"])


@pytest.mark.gl
def test_a_replay_in_another_process_reaches_the_recorded_state_bit_for_bit(
    session: dict,
) -> None:
    proc = _replay(session["run"])
    assert proc.returncode == 0, proc.stderr
    assert "the final state matches the recording" in proc.stdout
    assert f"sha256 {session['live'][:16]}" in proc.stdout
    rec = read_recording(session["run"])
    replay = Replay(rec, *scene_for(rec))
    replay.advance_to(None)
    assert replay.verdict() == (True, session["live"], session["live"])
    assert replay.world.clock.steps == session["steps"] > 0
    assert replay.world.simulation.gravity == 7.5  # the opened scene, from the recording


@pytest.mark.gl
def test_a_replay_paced_by_wall_time_ends_the_same(session: dict) -> None:
    """Splitting the recorded runs into video frames changes nothing."""
    rec = read_recording(session["run"])
    replay = Replay(rec, *scene_for(rec))
    t = 0.0
    while replay.advance_to(t):
        t += 1 / 24
    assert replay.verdict()[0]


@pytest.mark.gl
def test_a_changed_recording_does_not_match(session: dict, tmp_path: Path) -> None:
    lines = _lines(session["run"])
    load = next(i for i, e in enumerate(lines) if "load" in e)
    early = [e for i, e in enumerate(lines) if not (i < load and e.get("do") == "reset")]
    proc = _replay(_write(tmp_path / "early.swb", early))  # before the scene was replaced
    assert proc.returncode == 1, proc.stderr
    assert f"the state DIFFERS from the recording at line {load}" in proc.stdout
    last_undo = max(i for i, e in enumerate(lines) if e.get("do") == "undo")
    late = lines[:last_undo] + lines[last_undo + 1 :]
    proc = _replay(_write(tmp_path / "late.swb", late))
    assert proc.returncode == 1, proc.stderr
    assert "the final state DIFFERS from the recording (recorded" in proc.stdout


@pytest.mark.parametrize(
    ("change", "words"),
    [
        (lambda h: h.update(program="0.0.1"), "recorded by swingball 0.0.1, this is"),
        (lambda h: h.update(pymunk="1.0.0"), "recorded with pymunk 1.0.0"),
        (lambda h: h["scene"].update(sha256="0" * 64), "is not the one recorded"),
        (lambda h: h["scene"].update(path="/nowhere/scene.toml"), "cannot be read"),
        (lambda h: h.update(version=99), "recording format 99"),
    ],
    ids=["program", "pymunk", "scene content", "scene missing", "format"],
)
@pytest.mark.gl
def test_a_mismatch_is_refused_in_one_line(session: dict, tmp_path: Path, change, words) -> None:
    lines = _lines(session["run"])
    change(lines[0])
    proc = _replay(_write(tmp_path / "other.swb", lines))
    assert proc.returncode == 2
    assert words in proc.stderr and proc.stderr.count("\n") == 1, proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.mark.gl
def test_a_changed_scene_file_is_refused(session: dict, tmp_path: Path) -> None:
    scene = tmp_path / "scene.toml"
    scene.write_text(session["scene"].read_text(encoding="utf-8") + "\n# edited\n")
    proc = _replay(session["run"], "--scene", str(scene))
    assert proc.returncode == 2 and "is not the one recorded" in proc.stderr
    shutil.copyfile(session["scene"], scene)  # the same content elsewhere: accepted
    proc = _replay(session["run"], "--scene", str(scene))
    assert proc.returncode == 0, proc.stderr


@pytest.mark.gl
def test_broken_recordings_are_refused_in_one_line(session: dict, tmp_path: Path) -> None:
    lines = _lines(session["run"])
    cases = {
        "no end": "".join(json.dumps(e) + "\n" for e in lines[:-1]),
        "not json": json.dumps(lines[0]) + "\n{nope\n",
        "not a recording": "[scene]\n",
    }
    words = {
        "no end": "has no end line",
        "not json": ":2: not a recording line",
        "not a recording": "not a recording line",
    }
    for name, text in cases.items():
        path = tmp_path / f"{name.replace(' ', '_')}.swb"
        path.write_text(text, encoding="utf-8")
        proc = _replay(path)
        assert proc.returncode == 2 and words[name] in proc.stderr, (name, proc.stderr)
    proc = _replay(tmp_path / "absent.swb")
    assert proc.returncode == 2 and "no such recording" in proc.stderr
    proc = _replay(session["run"], "--video", str(tmp_path / "r.gif"), "--fps", "1e300")
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr == "swingball: --fps: found 1e+300, expected a number in (0, 1000]\n"


@pytest.mark.gl
def test_a_replay_renders_a_video(session: dict, tmp_path: Path) -> None:
    out = tmp_path / "replay.gif"
    proc = _replay(session["run"], "--video", str(out), "--size", "64x48", "--fps", "8")
    assert proc.returncode == 0, proc.stderr
    from PIL import Image as PILImage

    with PILImage.open(out) as im:
        assert im.size == (64, 48) and im.n_frames >= 8  # a second or more of session


@dataclass(frozen=True)
class Throw:
    """What a new action's value could look like: a body and a target point."""

    body: int
    target: tuple[float, float]


def test_values_round_trip_exactly_and_new_types_can_be_registered() -> None:
    values = [
        None,
        True,
        3,
        0.1 + 0.2,
        -1e-300,
        (0.8899999856948853, 2.0),
        Path("/some/where.png"),
        Selection(Target.SWING, 2),
        Assign(("ball.material.color",), (0.1, 0.2, 0.3)),
        "text",
    ]
    for value in values:
        text = json.dumps(recording.encode(value))
        assert recording.decode(json.loads(text)) == value
    with pytest.raises(TypeError, match="register it"):
        recording.encode(Throw(1, (0.5, 1.5)))
    recording.register(Throw)
    grab = Throw(1, (0.5, 1.0000000000000002))
    assert recording.decode(json.loads(json.dumps(recording.encode(grab)))) == grab


@pytest.mark.gl
def test_a_recording_that_could_not_be_written_is_refused_at_start(tmp_path: Path) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    proc = subprocess.run(
        [sys.executable, "-m", "game", "play", "--headless", "--frames", "3"]
        + ["--record", str(blocker / "run.swb")],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert proc.returncode == 2 and "cannot write there" in proc.stderr, proc.stderr
    assert proc.stderr.count("\n") == 1 and "headless frames" not in proc.stdout
