"""The undo history on its own (world and editor, no window): what makes an entry, the
limit, an entry that can no longer be applied, labels for values no message describes."""

from __future__ import annotations

from dataclasses import replace

import pytest

from game.world import state
from game.world.edits import Assign, Editor, Refused
from game.world.history import LIMIT, Entry, History, Snapshot, describe
from game.world.state import Change
from game.world.world import World


def _history(editor: Editor) -> History:
    history = editor.env.history
    assert isinstance(history, History)
    return history


def test_view_state_makes_no_entry(world: World, editor: Editor) -> None:
    for action in ("select_swings", "pause", "physics_debug", "help", "zoom_in", "light_next"):
        editor.perform(world, action)
    editor.perform(world, "orbit", (5.0, 2.0))
    assert _history(editor).entries == [] and not _history(editor).dirty


def test_toggles_and_structure_do_not_merge(world: World, editor: Editor) -> None:
    h = _history(editor)
    editor.perform(world, "shadows")
    editor.perform(world, "shadows")
    editor.perform(world, "light_add")
    editor.perform(world, "light_add")
    assert [e.count for e in h.entries] == [1, 1, 1, 1]
    editor.perform(world, "undo", 4)
    assert len(world.lights) == 2 and world.render.shadows and not h.dirty


def test_the_history_keeps_its_last_entries_and_knows_the_save_is_gone(
    world: World, editor: Editor
) -> None:
    h = _history(editor)
    editor.perform(world, "light_add")  # never taken back: no kept document is the loaded one
    for i in range(LIMIT + 10):
        editor.perform(world, "shadows" if i % 2 else "gizmos")
    assert len(h.entries) == LIMIT and h.position == LIMIT
    assert h.saved_at is None and h.dirty  # the loaded state is out of reach
    editor.perform(world, "undo", LIMIT)
    assert h.position == 0 and h.dirty
    with pytest.raises(Refused, match="nothing to undo"):
        editor.perform(world, "undo")


def test_an_entry_that_cannot_be_put_back_is_refused_and_changes_nothing(
    world: World, editor: Editor
) -> None:
    h = _history(editor)
    editor.perform(world, "ka_up")
    scene = h.document.scene
    assert scene.ball is not None
    stale = replace(scene, ball=replace(scene.ball, radius=scene.ball.radius * 2))  # no edit does
    h.push(Entry("stale", Snapshot(stale, h.document.swing_ids), ("ball.radius",)))
    before = state.snapshot(world)
    with pytest.raises(Refused, match="cannot undo stale"):
        editor.perform(world, "undo", 2)
    assert h.position == 2 and state.snapshot(world) == before


def test_labels_for_panel_edits_and_unknown_paths(world: World, editor: Editor) -> None:
    editor.perform(world, "set", Assign(("light[0].power",), 2.5))
    assert _history(editor).entries[-1].label == "light[0].power = 2.50"
    paths = tuple(f"swing[{i}].material.ka" for i in range(3))
    editor.perform(world, "set", Assign(paths, 0.3))
    assert _history(editor).entries[-1].label == "swing[0].material.ka (+2) = 0.30"
    assert describe((Change("boards", (), (1,)),)) == "edit"  # not saved: no label needed
    assert describe((Change("swings", ((1, None),), ()),)) == "swings 1 -> 0"  # the chain
