"""`Editor.perform` is the one way edits happen, reports exactly what changed, and can be
undone from its report: the seam undo/redo and recording build on."""

from __future__ import annotations

import copy
from dataclasses import replace

import pytest

from game.config.actions import ACTIONS, KEY_ACTION_NAMES
from game.world import state
from game.world.build import world_to_config
from game.world.components import Answer, Selection
from game.world.edits import Assign, Editor, Outcome, Refused
from game.world.grab import Grab, Held
from game.world.selection import BALL, SWINGS
from game.world.state import Change
from game.world.world import World


def _scene(world: World):
    return replace(world_to_config(world), source=None)


def test_an_edit_reports_path_old_and_new(world: World, editor: Editor) -> None:
    ka = world.ball.material.ka
    outcome = editor.perform(world, "ka_up")
    assert outcome.changes == (Change("ball.material.ka", ka, round(ka + 0.05, 6)),)
    assert outcome.message == f"the ball: ka {ka + 0.05:.2f}" and outcome.changes[0].saved


def test_a_selection_is_a_change_of_view_not_of_the_scene(world: World, editor: Editor) -> None:
    (change,) = editor.perform(world, "select_swings").changes
    assert change == Change("ui.selected", BALL, SWINGS) and not change.saved


def test_adding_a_light_is_one_change_of_the_light_list(world: World, editor: Editor) -> None:
    before = state.get(world, "lights")
    outcome = editor.perform(world, "light_add")
    paths = [c.path for c in outcome.changes]
    assert paths == ["lights", "ui.light_index"]
    assert outcome.changes[0].old == before and len(outcome.changes[0].new) == len(before) + 1


def test_one_set_edits_every_selected_swing_at_once(world: World, editor: Editor) -> None:
    paths = tuple(f"swing[{i}].material.kd" for i in range(len(world.swings)))
    outcome = editor.perform(world, "set", Assign(paths, 7.0))  # past the range: held at 1
    assert [c.path for c in outcome.changes] == sorted(paths)
    assert all(s.material.kd == 1.0 for s in world.swings)


@pytest.mark.parametrize("action", KEY_ACTION_NAMES)
def test_putting_back_the_old_values_undoes_any_key_action(
    action: str, world: World, editor: Editor
) -> None:
    world.ui.selected = Selection.swing(1)
    editor.perform(world, "light_add")  # three lights, so removing one leaves some
    if action == "redo":
        editor.perform(world, "undo")  # something to redo
    before_scene, before = _scene(world), state.snapshot(world)
    outcome = editor.perform(world, action)
    after = state.snapshot(world)
    for change in reversed(outcome.changes):  # undo
        state.put(world, change.path, change.old)
    assert state.snapshot(world) == before
    assert _scene(world) == before_scene
    for change in outcome.changes:  # redo
        state.put(world, change.path, change.new)
    assert state.snapshot(world) == after


def test_listeners_see_every_edit_and_no_refusal(world: World, editor: Editor) -> None:
    seen: list[Outcome] = []
    editor.listeners.append(lambda w, outcome: seen.append(outcome))
    editor.perform(world, "ka_up")
    editor.perform(world, "zoom", 1.0)
    world.lights.clear()
    with pytest.raises(Refused):
        editor.perform(world, "light_up")
    assert [o.action for o in seen] == ["ka_up", "zoom"]
    assert seen[1].changes[0].path == "camera.position"


def test_a_failed_edit_leaves_nothing_changed(world: World, editor: Editor) -> None:
    before = copy.deepcopy(state.snapshot(world))
    bad = Assign(("ball.material.ka", "ball.material.nope"), 0.5)  # the second path is wrong
    with pytest.raises(KeyError):
        editor.perform(world, "set", bad)
    assert state.snapshot(world) == before
    with pytest.raises(ValueError, match="no action named 'fly'"):
        editor.perform(world, "fly")


def test_every_path_reads_what_the_snapshot_holds(world: World) -> None:
    snap = state.snapshot(world)
    assert sorted(snap) == sorted(list(state.snapshot(world)))
    assert {path: state.get(world, path) for path in list(state.snapshot(world))} == snap


def test_revision_counts_structure_not_values(world: World, editor: Editor) -> None:
    r = world.revision
    editor.perform(world, "ka_up")
    editor.perform(world, "light_brighter")
    assert world.revision == r  # values edited in place
    editor.perform(world, "light_add")
    editor.perform(world, "light_remove")
    editor.perform(world, "reset")
    assert world.revision == r + 3
    swings = list(world.swings)
    world.replace_swings(swings[1:])  # a swing taken out, then put back
    world.replace_swings(swings)
    assert world.revision == r + 5


def test_every_declared_action_is_performed(world: World, editor: Editor) -> None:
    """Each catalogued action runs (value-taking ones with a sample value)."""
    samples = {
        "orbit": (5.0, 2.0),
        "pan": (5.0, 2.0, 240),
        "turn_light": (5.0, 2.0),
        "pick": SWINGS,
        "select": BALL,
        "light_select": 1,
        "set": Assign(("simulation.time_scale",), 2.0),
        "texture": None,
        "zoom": 1.0,
        "ka": 1.0,
        "kd": -1.0,
        "ks": 1.0,
        "shininess": 1.0,
        "open_file": "other.toml",
        "save_as": "elsewhere.toml",
        "watch": True,
        "answer": Answer.CANCEL,
        "aim_light": (1, (0.3, -1.0, 0.2)),
        "grab": Grab(Held.BALL, 0, (0.0, 0.0), (0.0, 2.0)),
        "move": (2, (0.5, 3.0)),
    }
    before = {"undo": ["ka_up"], "redo": ["ka_up", "undo"]}  # something to undo, to redo
    for name, action in ACTIONS.items():
        value = samples.get(name)
        assert value is not None or action.gesture.value in ("key", "value"), name
        world.ui.selected = Selection.swing(1) if name == "swing_remove" else BALL
        for first in before.get(name, ()):
            editor.perform(world, first)
        editor.perform(world, name, value)
