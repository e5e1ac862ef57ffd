"""The undo history on its own (world and editor, no window): what makes an entry, the
limit, an entry that can no longer be applied, labels for values no message describes."""

from __future__ import annotations

from dataclasses import replace

import pytest

from game.config.schema import SwingConfig, SwingKind
from game.world import state
from game.world.build import world_to_config
from game.world.components import Selection
from game.world.edits import Assign, Editor, Refused
from game.world.history import LIMIT, Entry, History, Snapshot, changes, describe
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


def test_dirty_compares_the_document_with_the_saved_one(world: World, editor: Editor) -> None:
    h = _history(editor)
    editor.perform(world, "shadows")
    assert h.dirty and len(h.entries) == 1
    editor.perform(world, "shadows")  # a second entry that puts the saved value back
    assert len(h.entries) == 2 and not h.dirty and h.saved_at == 2
    editor.perform(world, "undo")
    assert h.dirty and h.saved_at == 0  # the saved document is the loaded one (and ahead)
    h.mark_saved()
    assert not h.dirty and h.saved_at == 1


def test_an_undone_swing_removal_brings_the_same_entity_back(world: World, editor: Editor) -> None:
    ids = [e.id for e in world.swings]
    editor.perform(world, "select_swing")  # swing 0
    editor.perform(world, "select_swing")  # swing 1
    editor.perform(world, "swing_remove")
    kept = world.swings[0]
    kept.swing.angle, kept.swing.omega = 0.3, -0.7  # the first swing is moving
    assert [e.id for e in world.swings] == [ids[0], *ids[2:]]
    editor.perform(world, "undo")
    assert [e.id for e in world.swings] == ids
    assert world.swings[0] is kept and (kept.swing.angle, kept.swing.omega) == (0.3, -0.7)
    assert not _history(editor).dirty


def test_documents_share_the_tables_an_edit_did_not_change(world: World, editor: Editor) -> None:
    h = _history(editor)
    before = h.document.scene
    editor.perform(world, "select_swings")
    editor.perform(world, "kd_up")  # every swing's material
    after = h.document.scene
    assert after.lights is not before.lights and after.lights == before.lights  # a new tuple
    assert all(a is b for a, b in zip(after.lights, before.lights, strict=True))
    assert after.simulation is before.simulation and after.ball is before.ball
    assert after.floor is before.floor
    assert all(
        s.material.kd > b.material.kd for s, b in zip(after.swings, before.swings, strict=True)
    )
    assert [path for path, _ in changes(h.at(0), h.document)] == [
        f"swing[{i}].material.kd" for i in range(len(world.swings))
    ]


def test_a_swing_given_another_kind_is_one_change_of_the_chain_for_edits_and_history(
    world: World, editor: Editor
) -> None:
    """The editor's snapshots and the history's documents find the same change: a swing that
    keeps its entity but turns fixed (no key of its own says so) changes the chain whole."""
    h = _history(editor)
    before, document = state.snapshot(world), h.document
    first, (second, *values), *rest = state.get(world, "swings")
    pendulum = state.table(SwingConfig, values)
    assert pendulum.kind is SwingKind.PENDULUM
    fixed = replace(pendulum, kind=SwingKind.FIXED)
    state.put(world, "swings", (first, state.swing_row(second, fixed), *rest))
    swing = world.swings[1].swing
    assert world.swings[1].id == second and swing is not None and not swing.is_pendulum
    (change,) = state.diff(before, state.snapshot(world))
    assert change.path == "swings" and change.old == before["swings"]
    after = Snapshot(world_to_config(world, document.scene.camera), document.swing_ids)
    assert changes(document, after) == [("swings", change.new)]
    state.restore(world, before)
    swing = world.swings[1].swing
    assert swing is not None and swing.is_pendulum and state.snapshot(world) == before


def test_a_swing_table_holds_the_material_the_entity_shows(world: World, editor: Editor) -> None:
    editor.perform(world, "select_swings")
    editor.perform(world, "color_next")
    for swing in world.swings:
        assert swing.swing is not None and swing.swing.cfg.material is swing.material
    swing = world.swings[0]
    swing.material = replace(swing.material, ka=0.55)
    assert swing.swing is not None and swing.swing.cfg.material.ka == 0.55


def test_the_ball_table_holds_the_material_the_entity_shows(world: World, editor: Editor) -> None:
    ball = world.ball
    assert ball is not None and ball.ball is not None
    before = ball.material
    editor.perform(world, "select_ball")
    editor.perform(world, "color_next")
    assert ball.material != before and ball.ball.cfg.material is ball.material
    assert world_to_config(world).ball is ball.ball.cfg  # saved as the table holds it
    editor.perform(world, "undo")
    assert ball.ball.cfg.material == before


def test_undo_puts_back_the_selection_an_edit_made(world: World, editor: Editor) -> None:
    editor.perform(world, "select_swing")  # swing 0
    editor.perform(world, "swing_add")  # hung after it, and selected
    assert world.ui.selected == Selection.swing(1)
    editor.perform(world, "undo")
    assert world.ui.selected == Selection.swing(0)
    editor.perform(world, "redo")
    assert world.ui.selected == Selection.swing(1)
    last = len(world.lights) - 1
    world.ui.light_index = last
    editor.perform(world, "light_remove")  # the last light: the one before it is selected
    assert world.ui.light_index == last - 1
    editor.perform(world, "undo")
    assert world.ui.light_index == last and len(world.lights) == last + 1


def test_a_redo_that_takes_the_selected_swing_away_selects_the_last_one(
    world: World, editor: Editor
) -> None:
    """Redoing a swing removal while the last swing is selected: the selection moves to the
    new last swing (as removing it would), not a swing the scene no longer has."""
    count = len(world.swings)
    editor.perform(world, "pick", Selection.swing(1))
    editor.perform(world, "swing_remove")
    editor.perform(world, "undo")
    editor.perform(world, "pick", Selection.swing(count - 1))
    editor.perform(world, "redo")
    assert len(world.swings) == count - 1
    assert world.ui.selected == Selection.swing(count - 2)
    assert editor.perform(world, "ka_up").message.startswith(f"swing {count - 2}: ka")
