"""The scene as a document, driven through the app's event handlers: opening (the panel's
field, the HUD line, a dropped file), reloading, watching the file (an invalid edit keeps the
running scene), the unsaved-edits question on quit, Esc's order, and the window title."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from app_drive import app_on, click, dispatch, fire, frames, messages, press, type_text
from imgui_bundle import imgui

from game import DEFAULT_SCENE
from game.app.loop import App
from game.cli import build_parser
from game.config.loader import load_scene
from game.world.components import Prompt

BROKEN = "[simulation]\ngravity = -3\n"


@pytest.fixture
def scene(tmp_path: Path) -> Path:
    path = tmp_path / "scene.toml"
    shutil.copyfile(DEFAULT_SCENE, path)
    return path


def _with_ka(source: Path, target: Path, ka: float) -> Path:
    """`source`'s text with the ball's ka set to `ka`, written to `target` (a new mtime)."""
    text = source.read_text(encoding="utf-8")
    head, sep, tail = text.partition("[ball.material]")
    lines = tail.splitlines(keepends=True)
    lines = [f"ka = {ka}\n" if line.startswith("ka =") else line for line in lines]
    target.write_text(head + sep + "".join(lines), encoding="utf-8")
    stat = target.stat()
    os.utime(target, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))
    return target


def _later(app: App, seconds: float = 0.6) -> None:
    app.clock.now += seconds
    frames(app)


@pytest.mark.gl
def test_ctrl_o_puts_the_keyboard_in_the_panels_path_field(scene: Path, tmp_path: Path) -> None:
    other = _with_ka(scene, tmp_path / "other.toml", 0.55)
    with app_on(scene, tmp_path) as app:
        assert not app.world.ui.show_panel
        press(app, "CTRL+O")
        frames(app, 3)  # the panel appears, then its field takes the keyboard
        assert app.world.ui.show_panel and app.panel.wants_keyboard
        press(app, "CTRL+A")  # into the field: select its text (the current path)...
        frames(app)
        type_text(app, str(other))  # ...and type over it
        frames(app)
        press(app, "RETURN")
        frames(app, 2)
        assert app.world.source == other and app.world.ball.material.ka == 0.55
        assert app.title == "other.toml - SwingBall" and "opened other.toml" in messages(app)


@pytest.mark.gl
def test_without_the_panel_ctrl_o_types_into_a_hud_line(scene: Path, tmp_path: Path) -> None:
    other = _with_ka(scene, tmp_path / "other.toml", 0.45)
    with app_on(scene, tmp_path, panel=False) as app:
        press(app, "CTRL+O")
        frames(app)
        assert app.world.ui.prompt is Prompt.OPEN and "open scene: _" in app.prompt.text
        ka = app.world.ball.material.ka
        type_text(app, str(other) + "x")
        press(app, "A")  # a bound key while typing: typed, not ka +0.05
        type_text(app, "a")
        frames(app)
        assert app.prompt.text.startswith(f"open scene: {other}xa_")
        assert app.world.ball.material.ka == ka
        press(app, "BACKSPACE")
        press(app, "BACKSPACE")
        press(app, "RETURN")
        frames(app)
        assert app.world.source == other and app.world.ball.material.ka == 0.45
        assert app.world.ui.prompt is None and app.prompt.text == ""


@pytest.mark.gl
def test_a_file_that_does_not_load_keeps_the_running_scene(scene: Path, tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(BROKEN, encoding="utf-8")
    with app_on(scene, tmp_path) as app:
        world = app.world
        fire(app, "ka_up")
        app.world.requests.open = bad
        frames(app)  # read before asking about the unsaved edit: no question for it
        assert app.world.ui.prompt is None and app.history.dirty
        assert app.world is world and app.document.path == scene
        assert f"{bad}: simulation.gravity: found -3" in messages(app)
        dispatch(app.window, "on_file_drop", 5, 5, [str(tmp_path / "missing.toml")])
        frames(app)
        assert app.world is world and "missing.toml: found 'no such file'" in messages(app)


@pytest.mark.gl
def test_a_dropped_scene_file_opens(scene: Path, tmp_path: Path) -> None:
    other = _with_ka(scene, tmp_path / "dropped.toml", 0.35)
    with app_on(scene, tmp_path) as app:
        dispatch(app.window, "on_file_drop", 5, 5, [str(other)])
        frames(app)
        assert app.world.source == other and app.world.ball.material.ka == 0.35


@pytest.mark.gl
def test_reload_takes_the_file_as_it_is_now_and_asks_over_unsaved_edits(
    scene: Path, tmp_path: Path
) -> None:
    with app_on(scene, tmp_path) as app:
        _with_ka(scene, scene, 0.65)
        press(app, "CTRL+R")
        frames(app)
        assert app.world.ball.material.ka == 0.65 and "reloaded scene.toml" in messages(app)
        fire(app, "kd_up")
        _with_ka(scene, scene, 0.75)
        press(app, "CTRL+R")
        frames(app)
        assert app.world.ui.prompt is Prompt.UNSAVED and app.world.ball.material.ka == 0.65
        press(app, "ESCAPE")  # cancel: nothing reloaded, the edit kept
        frames(app)
        assert app.world.ui.prompt is None and app.history.dirty
        press(app, "CTRL+R")
        frames(app)
        press(app, "D")
        frames(app)
        assert app.world.ball.material.ka == 0.75 and not app.history.dirty


@pytest.mark.gl
def test_watching_reloads_a_changed_file_and_survives_an_invalid_edit(
    scene: Path, tmp_path: Path
) -> None:
    with app_on(scene, tmp_path, watch=True) as app:
        _with_ka(scene, scene, 0.6)
        frames(app)  # not looked at yet: at most twice a second
        assert app.world.ball.material.ka != 0.6
        _later(app)
        assert app.world.ball.material.ka == 0.6 and "reloaded scene.toml" in messages(app)
        running = app.world
        scene.write_text(BROKEN, encoding="utf-8")
        _later(app)
        assert app.world is running and "simulation.gravity: found -3" in messages(app)
        steps = app.world.clock.steps
        frames(app, 5)
        assert app.world.clock.steps > steps  # the running scene goes on
        _with_ka(DEFAULT_SCENE, scene, 0.3)
        _later(app)
        assert app.world is not running and app.world.ball.material.ka == 0.3
        fire(app, "kd_up")  # unsaved edits: a change on disk is only announced
        _with_ka(DEFAULT_SCENE, scene, 0.25)
        _later(app)
        assert app.world.ball.material.ka == 0.3 and "changed on disk" in messages(app)
        assert not app.history.entries[0].label.startswith("reload")


@pytest.mark.gl
def test_the_panel_toggles_watching_and_saving_does_not_reload(scene: Path, tmp_path: Path) -> None:
    with app_on(scene, tmp_path, size=(1280, 900), save_path=scene) as app:
        app.world.ui.show_panel = True
        frames(app, 2)
        click(app, "file")  # open the File section
        click(app, "file:watch")
        assert app.world.ui.watch and "watching the scene file" in messages(app)
        fire(app, "ka_up")
        world = app.world
        press(app, "CTRL+S")  # our own write is not a change to reload
        _later(app)
        assert app.world is world and not app.history.dirty
        assert "reloaded" not in messages(app)


def test_the_watch_flag_of_play() -> None:
    args = build_parser().parse_args(["play", "--watch", "--record", "run.swb"])
    assert args.watch is True and args.record == "run.swb"


@pytest.mark.gl
def test_quitting_with_unsaved_edits_asks_save_discard_or_cancel(
    scene: Path, tmp_path: Path
) -> None:
    saved = tmp_path / "saved.toml"
    with app_on(scene, tmp_path) as app:
        press(app, "CTRL+Q")
        frames(app)
        assert app.closing  # nothing unsaved: quits at once
    with app_on(scene, tmp_path) as app:
        fire(app, "ka_up")
        press(app, "CTRL+Q")
        frames(app, 3)  # asked; the modal appears, then settles in the middle
        assert app.world.ui.prompt is Prompt.UNSAVED and not app.closing
        assert "answer:save" in app.panel.rects  # the ImGui modal, without the Edit window
        assert "window" not in app.panel.rects
        fire(app, "ka_up")  # keys do nothing behind the question
        assert len(app.history.entries) == 1 and app.history.entries[0].count == 1
        click(app, "answer:cancel")
        assert app.world.ui.prompt is None and not app.closing
        dispatch(app.window, "on_close")  # the window's close button asks too
        frames(app, 3)
        assert app.world.ui.prompt is Prompt.UNSAVED
        edited_ka = app.world.ball.material.ka
        click(app, "answer:save")
        assert app.closing and saved.is_file()
    # What was saved is the edit: one ka step up from the scene's.
    original_ka = load_scene(scene).ball.material.ka
    assert edited_ka == pytest.approx(original_ka + 0.05)
    assert load_scene(saved).ball.material.ka == pytest.approx(edited_ka, abs=1e-9)
    saved.unlink()
    with app_on(scene, tmp_path) as app:
        fire(app, "ka_up")
        dispatch(app.window, "on_close")
        frames(app, 3)
        click(app, "answer:discard")
        assert app.closing and not saved.exists()


@pytest.mark.gl
def test_without_the_panel_the_question_is_a_hud_prompt_answered_by_keys(
    scene: Path, tmp_path: Path
) -> None:
    with app_on(scene, tmp_path, panel=False) as app:
        fire(app, "kd_up")
        press(app, "CTRL+Q")
        frames(app, 2)
        assert "scene.toml has unsaved edits (quitting drops them)" in app.prompt.text
        assert "S: save to saved.toml   D: discard   Esc: cancel" in app.prompt.text
        press(app, "ESCAPE")
        frames(app, 2)
        assert app.prompt.text == "" and not app.closing
        press(app, "CTRL+Q")
        frames(app)
        press(app, "S")
        frames(app)
        assert app.closing and (tmp_path / "saved.toml").is_file()


@pytest.mark.gl
def test_escape_closes_a_popup_then_the_help_then_the_panel_then_quits(
    scene: Path, tmp_path: Path
) -> None:
    with app_on(scene, tmp_path) as app:
        ui = app.world.ui
        ui.show_panel = ui.show_help = True
        frames(app, 2)
        click(app, "colour:ball")  # opens the colour picker popup
        imgui.set_current_context(app.panel.context)
        any_popup = imgui.PopupFlags_.any_popup_id | imgui.PopupFlags_.any_popup_level
        assert imgui.is_popup_open("", any_popup)
        press(app, "ESCAPE")
        frames(app)
        assert not imgui.is_popup_open("", any_popup) and ui.show_help and ui.show_panel
        press(app, "ESCAPE")
        assert not ui.show_help and ui.show_panel
        press(app, "ESCAPE")
        assert not ui.show_panel and not app.world.requests.quit
        fire(app, "ka_up")
        press(app, "ESCAPE")
        frames(app, 2)
        assert ui.prompt is Prompt.UNSAVED and not app.closing  # through the guard
        press(app, "ESCAPE")
        frames(app)
        assert ui.prompt is None and not app.closing  # the question closes first
        press(app, "ESCAPE")
        frames(app)
        press(app, "D")
        frames(app)
        assert app.closing


@pytest.mark.gl
def test_the_title_names_the_file_and_marks_unsaved_edits(scene: Path, tmp_path: Path) -> None:
    with app_on(scene, tmp_path) as app:
        assert app.title == "scene.toml - SwingBall"
        fire(app, "light_add")
        frames(app)
        assert app.title == "scene.toml * - SwingBall"
        press(app, "CTRL+Z")
        frames(app)
        assert app.title == "scene.toml - SwingBall"
        press(app, "CTRL+Y")
        press(app, "CTRL+S")
        frames(app)
        assert app.title == "saved.toml - SwingBall" and app.document.path.name == "saved.toml"
