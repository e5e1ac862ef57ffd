"""Undo and redo through the app's own event handlers: every kind of edit undone gives back a
byte-identical saved file, redone gives back the edited one; steps merge; dirty follows the
history position; camera moves enter the history only when recorded."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from app_drive import app_on, click, dispatch, drag, fire, frames, press, slide
from PIL import Image

from game import DEFAULT_SCENE
from game.app.loop import App
from game.systems.input.keymap import symbol_of
from game.world import view as cam


@pytest.fixture
def scene(tmp_path: Path) -> Path:
    path = tmp_path / "scene.toml"
    shutil.copyfile(DEFAULT_SCENE, path)
    return path


def _save(app: App) -> str:
    press(app, "CTRL+S")
    frames(app)
    return app.saved[-1].read_text(encoding="utf-8")


def _wheel(app: App, modifier: str, clicks: float) -> None:
    dispatch(app.window, "on_key_press", symbol_of(f"L{modifier}"), 0)
    dispatch(app.window, "on_mouse_scroll", 100, 100, 0, clicks)
    dispatch(app.window, "on_key_release", symbol_of(f"L{modifier}"), 0)


def _every_kind_of_edit(app: App, image: Path) -> None:
    """Keys, the wheel, drags, a drop, panel sliders and a recorded camera view."""
    fire(app, "ka_up", 3)  # a key step, three times
    _wheel(app, "CTRL", 2.0)  # CTRL+WHEEL: ka of the selection (merges with the keys)
    drag(app, "LEFT", 2, (200, 200), [(8, 3)] * 4)  # CTRL+LEFT_DRAG: turn the light
    fire(app, "light_add")
    fire(app, "light_brighter", 2)
    fire(app, "select_swings")
    fire(app, "color_next")
    fire(app, "hue_up")
    fire(app, "texture_next")  # a shipped texture, saved by name
    fire(app, "select_floor")
    dispatch(app.window, "on_file_drop", 5, 5, [str(image)])  # a user's image
    fire(app, "select_ball")
    fire(app, "ball_faster")
    fire(app, "time_slower")
    fire(app, "shadows")
    fire(app, "shading")
    fire(app, "light_next")
    fire(app, "light_remove")
    drag(app, "LEFT", 0, (300, 300), [(10, -4)] * 3)  # orbit: view, not an edit...
    fire(app, "record_view")  # ...until recorded
    app.world.ui.show_panel = True
    frames(app, 2)
    slide(app, "kd", [0.3, 0.5, 0.7])  # a slider dragged: one edit
    slide(app, "ball_speed", [0.6])
    click(app, "light:0:power", 0.9)
    app.world.ui.show_panel = False
    frames(app)


@pytest.mark.gl
def test_every_edit_undone_gives_the_saved_file_back_byte_for_byte(
    scene: Path, tmp_path: Path
) -> None:
    image = tmp_path / "red.png"
    Image.new("RGB", (8, 8), (200, 30, 30)).save(image)
    with app_on(scene, tmp_path) as app:
        history = app.history
        original = _save(app)
        assert not history.dirty and "*" not in app.title
        _every_kind_of_edit(app, image)
        kinds = {e.label.split(":")[0] for e in history.entries}
        assert len(history.entries) >= 15, [e.label for e in history.entries]
        assert "camera view" in kinds
        edited = _save(app)
        assert edited != original and not history.dirty
        shipped = app.world.swings[0].material.texture
        assert shipped is not None and f'texture = "{shipped.stem}"' in edited
        assert "red.png" in edited
        assert "ball_speed = " in edited
        press(app, "CTRL+Z")  # undo after save: dirty again
        frames(app)
        assert history.dirty and app.title.startswith("saved.toml *")
        while history.can_undo:
            press(app, "CTRL+Z")
        frames(app)
        cam, start = app.world.camera, app.world.config.camera
        offset = [p - t for p, t in zip(cam.position, cam.target, strict=True)]
        start_offset = [p - t for p, t in zip(start.position, start.target, strict=True)]
        assert offset == pytest.approx(start_offset, abs=1e-12)  # followed from the scene's view
        assert _save(app) == original
        while history.can_redo:
            press(app, "CTRL+Y" if history.position % 2 else "CTRL+SHIFT+Z")
        frames(app)
        assert history.dirty  # the last save was the undone scene
        assert _save(app) == edited


@pytest.mark.gl
def test_steps_on_the_same_value_merge_into_one_entry(scene: Path, tmp_path: Path) -> None:
    with app_on(scene, tmp_path) as app:
        history, ka = app.history, app.world.ball.material.ka
        fire(app, "ka_up", 4)
        fire(app, "ka_down")
        assert len(history.entries) == 1 and history.entries[0].count == 5
        fire(app, "kd_up")  # another value: a new entry
        fire(app, "ka_up")  # and back on ka: new again (not consecutive)
        assert [e.count for e in history.entries] == [5, 1, 1]
        press(app, "CTRL+Z")
        press(app, "CTRL+Z")
        press(app, "CTRL+Z")
        assert app.world.ball.material.ka == ka and not history.can_undo
        fire(app, "ka_up")
        fire(app, "ka_down")  # back where it started: no entry left
        assert history.entries == [] and not history.dirty


@pytest.mark.gl
def test_a_slider_drag_is_one_entry_and_letting_go_ends_it(scene: Path, tmp_path: Path) -> None:
    with app_on(scene, tmp_path, panel=True) as app:
        app.world.ui.show_panel = True
        frames(app, 2)
        history = app.history
        ka = app.world.ball.material.ka
        slide(app, "ka", [0.2, 0.4, 0.6, 0.8])
        assert len(history.entries) == 1 and history.entries[0].count >= 3
        assert app.world.ball.material.ka == pytest.approx(0.8, abs=0.05)
        slide(app, "ka", [0.5])  # the same slider again, after letting go: its own entry
        assert len(history.entries) == 2
        press(app, "CTRL+Z")
        press(app, "CTRL+Z")
        assert app.world.ball.material.ka == ka


@pytest.mark.gl
def test_undo_past_a_save_is_dirty_and_redo_back_to_it_is_clean(
    scene: Path, tmp_path: Path
) -> None:
    with app_on(scene, tmp_path) as app:
        h = app.history
        fire(app, "kd_up")
        fire(app, "light_add")
        _save(app)
        assert not h.dirty
        press(app, "CTRL+Z")
        assert h.dirty
        press(app, "CTRL+Y")
        assert not h.dirty
        press(app, "CTRL+Z")
        fire(app, "shadows")  # a new edit after undoing past the save: the saved state is gone
        assert h.dirty and h.saved_at is None and not h.can_redo
        press(app, "CTRL+Z")
        assert h.dirty  # not the saved scene (its light is not there)


@pytest.mark.gl
def test_camera_moves_are_view_until_a_view_is_recorded(scene: Path, tmp_path: Path) -> None:
    text = scene.read_text(encoding="utf-8")
    scene.write_text(text.replace("follow = true", "follow = false"), encoding="utf-8")
    with app_on(scene, tmp_path) as app:  # a still camera: only the user moves it
        w, h = app.world, app.history
        start = w.camera.position
        empty = (40, 560)  # a left drag from empty space orbits (from the ball it grabs it)
        drag(app, "LEFT", 0, empty, [(10, 0)] * 3)
        fire(app, "zoom_in")
        assert w.camera.position != start and h.entries == [] and not h.dirty
        moved = w.camera.position
        fire(app, "record_view")
        assert len(h.entries) == 1 and h.dirty
        fire(app, "record_view")  # nothing new to record
        assert len(h.entries) == 1
        drag(app, "LEFT", 0, empty, [(0, 12)] * 2)
        fire(app, "ka_up")
        press(app, "CTRL+Z")  # undoes ka: the camera stays where it was moved
        assert w.camera.position != moved
        press(app, "CTRL+Z")  # undoes the recorded view: back to the scene's camera
        assert w.camera.position == start
        press(app, "CTRL+Y")
        assert w.camera.position == moved
        assert cam.length(cam.sub(w.camera.position, w.camera.target)) > 0


@pytest.mark.gl
def test_the_history_list_moves_to_the_clicked_entry(scene: Path, tmp_path: Path) -> None:
    with app_on(scene, tmp_path, size=(1280, 800)) as app:
        for action in ("ka_up", "kd_up", "light_add"):
            fire(app, action)
        app.world.ui.show_panel = True
        frames(app, 2)
        h, ball = app.history, app.world.ball
        assert h.position == 3
        click(app, "history:1")  # after the first edit
        m = ball.material
        assert h.position == 1 and m.kd == 0.75 and m.ka == pytest.approx(0.2)
        assert len(app.world.lights) == 2
        click(app, "history:3")
        m = ball.material
        assert h.position == 3 and len(app.world.lights) == 3 and m.kd == pytest.approx(0.8)
        click(app, "history:undo")
        assert h.position == 2
        click(app, "history:0")
        assert h.position == 0 and not h.dirty and len(app.world.lights) == 2
