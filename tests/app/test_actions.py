"""Every key action does what its help line says; impossible ones change nothing and say why."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest
from app_expect import EXPECT, prepare, snapshot

from game import DEFAULT_SCENE
from game.config.actions import KEY_ACTION_NAMES
from game.config.loader import load_scene
from game.config.schema import MAX_LIGHTS
from game.systems.input.keymap import MOD_BITS
from game.systems.input.system import InputSystem
from game.world.build import build_world, world_to_config
from game.world.components import Selection
from game.world.edits import Editor, Env
from game.world.selection import BACKGROUND, BALL, SWINGS, Refused
from game.world.world import World


def test_every_catalogued_action_has_an_expectation() -> None:
    assert set(EXPECT) == set(KEY_ACTION_NAMES)


@pytest.mark.parametrize("action", KEY_ACTION_NAMES)
def test_action_does_what_help_says(action: str, world: World, editor: Editor, env: Env) -> None:
    check = EXPECT[action][1]
    prepare(action, world, editor)
    before = snapshot(world)
    editor.perform(world, action)
    check(before, world, env)


def _scene(world: World):
    return replace(world_to_config(world), source=None)


def _input(bindings, editor: Editor) -> InputSystem:
    return InputSystem(bindings, editor, clock=lambda: 0.0)


def _refused(world: World, inp: InputSystem, action: str, words: str) -> None:
    before = _scene(world)
    ui_before = (world.ui.selected, world.ui.light_index)
    assert not inp.fire(world, action)
    assert _scene(world) == before
    assert (world.ui.selected, world.ui.light_index) == ui_before
    assert words in world.ui.messages[-1].text


@pytest.mark.gl
def test_remove_without_lights_is_refused(world: World, bindings, editor: Editor) -> None:
    world.lights.clear()
    _refused(world, _input(bindings, editor), "light_remove", "no light to remove")


@pytest.mark.gl
def test_add_past_the_maximum_is_refused(world: World, bindings, editor: Editor) -> None:
    while len(world.lights) < MAX_LIGHTS:
        editor.perform(world, "light_add")
    _refused(world, _input(bindings, editor), "light_add", f"at most {MAX_LIGHTS}")
    assert len(world.lights) == MAX_LIGHTS


@pytest.mark.gl
@pytest.mark.parametrize("action", ["ka_up", "shininess_down", "texture_next"])
def test_background_has_no_material(world: World, bindings, editor: Editor, action: str) -> None:
    world.ui.selected = BACKGROUND
    _refused(world, _input(bindings, editor), action, "has no material")


@pytest.mark.gl
@pytest.mark.parametrize("action", ["ka_up", "texture_next", "color_next"])
def test_material_edits_in_a_scene_without_the_selected_thing_say_it_is_not_there(
    bindings, editor: Editor, action: str
) -> None:
    """A scene with no ball (the selection starts on the ball), and a selection of swings
    that are gone: the refusal says what the scene lacks, not that it "has no material"."""
    world = build_world(replace(load_scene(DEFAULT_SCENE), ball=None))
    inp = _input(bindings, editor)
    assert world.ui.selected == BALL
    _refused(world, inp, action, "this scene has no ball")
    world.ui.selected = Selection.swing(len(world.swings))
    _refused(world, inp, action, f"this scene has no swing {len(world.swings)}")
    world.entities = [e for e in world.entities if e.swing is None]
    world.ui.selected = SWINGS
    _refused(world, inp, action, "this scene has no swings")


@pytest.mark.gl
@pytest.mark.parametrize(
    "action", ["light_left", "light_brighter", "light_color", "light_next", "select_light"]
)
def test_light_actions_without_lights_are_refused(
    world: World, bindings, editor: Editor, action: str
) -> None:
    world.lights.clear()
    _refused(world, _input(bindings, editor), action, "no lights")


@pytest.mark.gl
def test_unreadable_texture_is_refused(
    world: World, bindings, editor: Editor, tmp_path: Path
) -> None:
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"not a png at all")
    inp = _input(bindings, editor)
    before = _scene(world)
    assert not inp.on_file_drop(world, [str(bad)])
    assert _scene(world) == before
    assert "broken.png" in world.ui.messages[-1].text
    assert not inp.on_file_drop(world, [str(tmp_path / "missing.png")])
    assert "no such file" in world.ui.messages[-1].text
    assert _scene(world) == before


@pytest.mark.gl
def test_dropped_folder_is_refused_as_a_folder(
    world: World, bindings, editor: Editor, tmp_path: Path
) -> None:
    """A folder dropped on the window is named as one, not as a missing file."""
    folder = tmp_path / "pictures"
    folder.mkdir()
    inp = _input(bindings, editor)
    before = _scene(world)
    assert not inp.on_file_drop(world, [str(folder)])
    assert (
        world.ui.messages[-1].text
        == "cannot use pictures as a texture: a folder, not an image file"
    )
    assert _scene(world) == before


@pytest.mark.gl
def test_dropped_image_textures_the_selection(
    world: World, bindings, editor: Editor, env: Env
) -> None:
    world.ui.selected = Selection.swing(2)
    before = [s.material.texture for s in world.swings]
    assert before[2] != env.textures[1]
    assert _input(bindings, editor).on_file_drop(world, [str(env.textures[1])])
    assert world.swings[2].material.texture == env.textures[1]
    assert all(s.material.texture == before[i] for i, s in enumerate(world.swings) if i != 2)


def test_swings_selection_edits_every_swing(world: World, editor: Editor) -> None:
    world.ui.selected = SWINGS
    before = [s.material.kd for s in world.swings]
    editor.perform(world, "kd_down")
    assert [s.material.kd for s in world.swings] == pytest.approx([k - 0.05 for k in before])


def test_select_swing_cycles_and_wraps(world: World, editor: Editor) -> None:
    seen = []
    for _ in range(len(world.swings) + 1):
        editor.perform(world, "select_swing")
        seen.append(world.ui.selected)
    assert seen == [Selection.swing(i) for i in range(len(world.swings))] + [Selection.swing(0)]


def test_material_values_stay_in_bounds(world: World, editor: Editor) -> None:
    for _ in range(40):
        editor.perform(world, "ka_up")
        editor.perform(world, "shininess_down")
    m = world.ball.material
    assert m.ka == 1.0 and m.shininess == 1.0


def test_removing_the_last_light_keeps_index_valid(world: World, editor: Editor) -> None:
    world.ui.light_index = 1
    editor.perform(world, "light_remove")
    assert world.ui.light_index == 0 and len(world.lights) == 1
    editor.perform(world, "light_remove")
    assert world.lights == [] and world.ui.light_index == 0


def test_refusal_raises_before_any_change(world: World, editor: Editor) -> None:
    world.lights.clear()
    with pytest.raises(Refused):
        editor.perform(world, "light_up")


@pytest.mark.gl
def test_held_keys_repeat_until_released(world: World, bindings) -> None:
    from game.bench.soak.app import chord_for
    from game.systems.input.system import REPEAT_DELAY, REPEAT_RATE

    now = [100.0]
    inp = InputSystem(bindings, clock=lambda: now[0])
    symbol, mods = chord_for("light_brighter", bindings)
    power = world.lights[0].power
    inp.on_key_press(world, symbol, mods)
    assert world.lights[0].power == pytest.approx(power + 0.1)
    now[0] += REPEAT_DELAY - 0.01
    inp.update(world)
    assert world.lights[0].power == pytest.approx(power + 0.1)  # not yet
    now[0] += 0.01
    for _ in range(60):  # one second of 60 Hz frames
        now[0] += 1 / 60
        inp.update(world)
    repeats = round((world.lights[0].power - power) / 0.1) - 1
    assert repeats in (int(REPEAT_RATE), int(REPEAT_RATE) + 1)  # 15 a second, +1 at t = 0
    inp.on_key_release(world, symbol, mods)
    now[0] += 1.0
    inp.update(world)
    assert world.lights[0].power == pytest.approx(power + 0.1 * (1 + repeats))
    # toggles never repeat
    symbol, mods = chord_for("pause", bindings)
    inp.on_key_press(world, symbol, mods)
    now[0] += 2.0
    inp.update(world)
    assert world.clock.paused


@pytest.mark.gl
@pytest.mark.parametrize("clicks", [1e6, -1e6, float("inf"), float("nan")])
def test_a_wheel_event_of_any_size_moves_a_value_at_most_to_its_end(
    world: World, bindings, editor: Editor, clicks: float
) -> None:
    """One scroll event of a million clicks (a driver's or a device's bad report) saturates
    the shininess and the zoom at their ends instead of overflowing `1.25 ** clicks`; a
    value that is no number moves nothing."""
    from game.config.schema import PARAMS

    inp = _input(bindings, editor)
    shininess, distance = world.ball.material.shininess, _distance(world)
    inp.set_modifiers(MOD_BITS["SHIFT"])
    inp.on_mouse_scroll(world, clicks)  # SHIFT+WHEEL: shininess
    inp.set_modifiers(0)
    inp.on_mouse_scroll(world, clicks)  # WHEEL: zoom
    now = world.ball.material.shininess
    if clicks != clicks:
        assert (now, _distance(world)) == (shininess, distance)
        return
    assert now == PARAMS["material.shininess"].bounds[clicks > 0]
    assert (_distance(world) < distance) == (clicks > 0) and math.isfinite(_distance(world))


def _distance(world: World) -> float:
    return math.dist(world.camera.position, world.camera.target)
