"""A session recorded before the undo history kept scene documents (commit 412798f, its
changes to the world as undo and redo put them back): it replays to the recorded state bit
for bit, and performing its actions again (undo and redo through today's history) records
the same lines, the undo and redo puts and the final state hash included.

`undo_session.toml` is the default scene without textures (a shipped texture's path is
absolute, so it would tie the recording to one checkout)."""

from __future__ import annotations

from pathlib import Path

from game.app.document import editing
from game.app.recording import Recorder, Replay, decode, read_recording, scene_for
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
