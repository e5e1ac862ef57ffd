"""A session recorded before the undo history kept scene documents (commit 412798f, its
changes to the world as undo and redo put them back): it replays to the recorded state bit
for bit, and performing its actions again (undo and redo through today's history) records
the same lines, the undo and redo puts and the final state hash included.

`undo_session.toml` is the default scene without textures (a shipped texture's path is
absolute, so it would tie the recording to one checkout)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from game.app.document import editing
from game.app.recording import Recorder, Replay, decode, read_recording, scene_for
from game.cli import main
from game.config.loader import load_scene
from game.systems.physics import PhysicsSystem
from game.world.build import build_world

DATA = Path(__file__).resolve().parents[1] / "data" / "recordings"
RUN, SCENE = DATA / "undo_session.swb", DATA / "undo_session.toml"


def test_the_stored_session_replays_to_its_recorded_state() -> None:
    rec = read_recording(RUN)
    replay = Replay(rec, *scene_for(rec, SCENE))
    replay.advance_to(None)
    matches, recorded, replayed = replay.verdict()
    assert matches, (recorded, replayed)


def test_its_actions_performed_again_record_the_same_session(tmp_path: Path) -> None:
    rec = read_recording(RUN)
    scene, data = scene_for(rec, SCENE)
    world = build_world(load_scene(scene, data))
    history, editor = editing(tmp_path / "saved.toml")
    history.clear(world)
    again = Recorder(tmp_path / "again.swb", scene, data, clock=lambda: 0.0)
    editor.listeners.append(again.on_outcome)
    physics = PhysicsSystem(world)
    done = {"undo": 0, "redo": 0}
    for _, entry in rec.entries[:-1]:
        if "run" in entry:
            physics.update(world, 0.0, int(entry["run"]))
            again.ran(int(entry["run"]))
        else:
            editor.perform(world, entry["do"], decode(entry.get("value")))
            done[entry["do"]] = done.get(entry["do"], 0) + 1
    assert done["undo"] >= 5 and done["redo"] >= 3
    lines = [entry for _, entry in read_recording(again.finish(world)).entries]
    assert lines == [entry for _, entry in rec.entries]


@pytest.mark.parametrize(
    ("line", "edit", "words"),
    [
        (-1, {"end": [True]}, ':59: a malformed end line (expected {"end": {"steps": ...'),
        (37, {"run": float("inf"), "wall": 0.0}, ":38: a malformed entry (cannot convert float"),
        (37, {"run": 1e300, "wall": 0.0}, ":38: a run of 1e+300 steps, past the recorded end"),
        (37, {"run": 10**8, "wall": 0.0}, ":38: a run of 100000000 steps, past the recorded end"),
        (
            26,
            {"do": "ka_up", "value": {"$type": "Assign", "fields": [1]}, "at": 400},
            ":27: a malformed entry (a 'Assign' whose fields are not an object)",
        ),
        (
            30,
            {"do": "undo", "put": [[[], 0.75]], "at": 464},
            ":31: a malformed entry (a change to [], expected a key path)",
        ),
        (
            0,
            lambda header: {**header, "scene": "x"},
            ':1: a malformed header (its scene is \'x\', expected {"path": ..., "sha256": ...})',
        ),
    ],
    ids=[
        "end not an object",
        "infinite run",
        "run past the end",
        "long run",
        "fields a list",
        "put to a list",
        "scene a string",
    ],
)
def test_a_recording_edited_by_hand_is_refused_in_one_line(
    tmp_path: Path, capsys, line: int, edit, words: str
) -> None:
    """Not a traceback (AttributeError, OverflowError) nor a replay that never ends."""
    lines = RUN.read_text(encoding="utf-8").splitlines()
    lines[line] = json.dumps(edit(json.loads(lines[line])) if callable(edit) else edit)
    run = tmp_path / "edited.swb"
    run.write_text("\n".join(lines) + "\n", encoding="utf-8")
    assert main(["replay", str(run), "--scene", str(SCENE)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"swingball: {run}{words}") and err.count("\n") == 1, err


def test_a_scene_given_that_cannot_be_read_is_named_as_the_one_given(
    tmp_path: Path, capsys
) -> None:
    """Not 'the recorded scene DIR cannot be read; give it with --scene PATH' to a user who
    gave it with --scene."""
    assert main(["replay", str(RUN), "--scene", str(tmp_path)]) == 2
    assert capsys.readouterr().err == (
        f"swingball: {RUN}: the scene {tmp_path} cannot be read (Is a directory)\n"
    )
