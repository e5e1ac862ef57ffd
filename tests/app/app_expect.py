"""For every key action: how to set the world up, and what must be true after it fires.

Shared by the pure action tests and the window tests (which fire the same actions by
dispatching the bound key to a headless window), so each binding is checked against the
effect its help line promises.
"""

from __future__ import annotations

import colorsys
import copy
import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

from app_drive import SteadyFrames

from game import DEFAULT_KEYS, DEFAULT_SCENE
from game.app.loop import App, AppOptions
from game.app.window import open_window
from game.config.keys import load_key_bindings
from game.config.loader import load_scene
from game.config.schema import CameraConfig
from game.world import framing
from game.world import view as cam
from game.world.build import build_world
from game.world.components import Camera, HudMode, Prompt, Selection
from game.world.edits import Editor, Env, light_angles
from game.world.edits.lights import new_light
from game.world.edits.materials import LIGHT_PRESETS, PRESETS
from game.world.edits.settings import SHADOW_QUALITY
from game.world.history import History
from game.world.selection import BACKGROUND, BALL, FLOOR, LIGHT, SWINGS
from game.world.world import World

Check = Callable[[World, World, Env], None]


def close(a: float, b: float, tol: float = 1e-9) -> bool:
    return abs(a - b) <= tol


def _toggled(path: str) -> Check:
    def check(b: World, a: World, env: Env) -> None:
        obj_b, obj_a = b, a
        *parents, attr = path.split(".")
        for p in parents:
            obj_b, obj_a = getattr(obj_b, p), getattr(obj_a, p)
        assert getattr(obj_a, attr) is (not getattr(obj_b, attr))

    return check


def _material(field: str, delta: float = 0.0, factor: float = 1.0) -> Check:
    def check(b: World, a: World, env: Env) -> None:
        before = getattr(b.ball.material, field)
        after = getattr(a.ball.material, field)
        assert close(after, before * factor + delta, 1e-6), (before, after)

    return check


def _hsv(channel: int, delta: float) -> Check:
    def check(b: World, a: World, env: Env) -> None:
        hb = colorsys.rgb_to_hsv(*b.ball.material.color)[channel]
        ha = colorsys.rgb_to_hsv(*a.ball.material.color)[channel]
        want = (hb + delta) % 1.0 if channel == 0 else hb + delta
        assert close(ha, want, 1e-4), (hb, ha)

    return check


def _light_angle(index: int, delta_deg: float) -> Check:
    def check(b: World, a: World, env: Env) -> None:
        ab = light_angles(b.lights[0].direction)[index]
        aa = light_angles(a.lights[0].direction)[index]
        diff = (aa - ab + math.pi) % (2 * math.pi) - math.pi
        assert close(math.degrees(diff), delta_deg, 1e-6)
        assert close(math.dist(a.lights[0].direction, (0, 0, 0)), 1.0, 1e-12)

    return check


def _select(sel: Selection) -> Check:
    def check(b: World, a: World, env: Env) -> None:
        assert b.ui.selected != sel and a.ui.selected == sel

    return check


def _distance(world: World) -> float:
    return cam.length(cam.sub(world.camera.position, world.camera.target))


def _check_light_added(b: World, a: World, env: Env) -> None:
    assert len(a.lights) == len(b.lights) + 1 and a.ui.light_index == len(b.lights)
    new = a.lights[-1]
    assert all(math.dist(new.direction, old.direction) > 0.1 for old in b.lights)
    assert a.revision > b.revision


def _check_light_removed(b: World, a: World, env: Env) -> None:
    assert len(a.lights) == len(b.lights) - 1
    assert a.lights[0] == b.lights[1]  # light 0 was selected and is the one gone


def _setup_time_half(w: World) -> None:
    w.simulation = replace(w.simulation, time_scale=0.5)


def _setup_camera_moved(w: World) -> None:
    w.camera = Camera.placed(CameraConfig((3.0, 4.0, 2.0), (1.0, 0.0, 0.0), 60.0))


def _setup_select(sel: Selection) -> Callable[[World], None]:
    def setup(w: World) -> None:
        w.ui.selected = sel

    return setup


def _check_screenshot(b: World, a: World, e: Env) -> None:
    assert a.requests.screenshot is not None and a.requests.screenshot.suffix == ".png"


def _check_save(b: World, a: World, e: Env) -> None:
    assert a.requests.save == e.save_path


def _check_quit(b: World, a: World, e: Env) -> None:
    assert a.requests.quit and (not b.requests.quit)


def _check_step(b: World, a: World, e: Env) -> None:
    assert a.clock.paused and a.requests.steps == b.requests.steps + 1


def _check_reset(b: World, a: World, e: Env) -> None:
    assert a.requests.reset and (not b.requests.reset)


def _check_ball_faster(b: World, a: World, e: Env) -> None:
    assert close(a.simulation.ball_speed, b.simulation.ball_speed * 1.25)


def _check_ball_slower(b: World, a: World, e: Env) -> None:
    assert close(a.simulation.ball_speed, b.simulation.ball_speed / 1.25)


def _check_time_faster(b: World, a: World, e: Env) -> None:
    assert close(a.simulation.time_scale, 2 * b.simulation.time_scale)


def _check_time_slower(b: World, a: World, e: Env) -> None:
    assert close(a.simulation.time_scale, b.simulation.time_scale / 2)


def _check_time_normal(b: World, a: World, e: Env) -> None:
    assert a.simulation.time_scale == 1.0


def _preset_neighbour(color: tuple[float, float, float], step: int) -> tuple[float, ...]:
    """The preset `step` along from `color`'s own (the first or last if it is none)."""
    colors = [c for _, c in PRESETS]
    if color not in colors:
        return colors[0 if step > 0 else -1]
    return colors[(colors.index(color) + step) % len(colors)]


def _check_color_next(b: World, a: World, e: Env) -> None:
    assert b.ball.material.color in [c for _, c in PRESETS]  # so next and prev differ
    assert a.ball.material.color == _preset_neighbour(b.ball.material.color, 1)


def _check_color_prev(b: World, a: World, e: Env) -> None:
    assert b.ball.material.color in [c for _, c in PRESETS]
    assert a.ball.material.color == _preset_neighbour(b.ball.material.color, -1)


def _check_texture_next(b: World, a: World, e: Env) -> None:
    assert b.ball.material.texture is None and a.ball.material.texture == Path(e.textures[0])


def _check_texture_prev(b: World, a: World, e: Env) -> None:
    assert b.ball.material.texture is None and a.ball.material.texture == Path(e.textures[-1])


def _setup_four_lights(w: World) -> None:
    """Four lights, the second selected: next and previous lead to different lights, and
    neither is the one at either end of the list."""
    while len(w.lights) < 4:
        w.lights.append(new_light(len(w.lights)))
    w.ui.light_index = 1


def _check_light_next(b: World, a: World, e: Env) -> None:
    assert (len(b.lights), b.ui.light_index, a.ui.light_index) == (4, 1, 2)


def _check_light_prev(b: World, a: World, e: Env) -> None:
    assert (len(b.lights), b.ui.light_index, a.ui.light_index) == (4, 1, 0)


def _check_light_brighter(b: World, a: World, e: Env) -> None:
    assert close(a.lights[0].power, b.lights[0].power + 0.1)


def _check_light_dimmer(b: World, a: World, e: Env) -> None:
    assert close(a.lights[0].power, b.lights[0].power - 0.1)


def _check_light_color(b: World, a: World, e: Env) -> None:
    assert a.lights[0].color != b.lights[0].color and a.lights[0].color in [
        c for _, c in LIGHT_PRESETS
    ]


def _check_shading(b: World, a: World, e: Env) -> None:
    assert b.render.shading == "phong" and a.render.shading == "flat"


def _check_shadow_quality(b: World, a: World, e: Env) -> None:
    assert (a.render.shadow_map_size, a.render.pcf) in SHADOW_QUALITY and (
        a.render.shadow_map_size,
        a.render.pcf,
    ) != (b.render.shadow_map_size, b.render.pcf)


def _check_swing_added(b: World, a: World, e: Env) -> None:
    assert len(a.swings) == len(b.swings) + 1 and a.ui.selected == Selection.swing(3)
    assert [s.id for s in a.swings[:3]] == [s.id for s in b.swings[:3]]
    assert a.swings[3].id not in {s.id for s in b.swings} and a.revision > b.revision


def _check_swing_removed(b: World, a: World, e: Env) -> None:
    ids = [s.id for s in b.swings]
    assert [s.id for s in a.swings] == ids[:2] + ids[3:] and a.ui.selected == Selection.swing(2)


def _check_view_reset(b: World, a: World, e: Env) -> None:
    assert (
        a.camera.position == a.config.camera.position and a.camera.target == a.config.camera.target
    )


def _check_hud(b: World, a: World, e: Env) -> None:
    assert (b.ui.hud, a.ui.hud) == (HudMode.SHORT, HudMode.LONG)


def _check_view_preset(angles: tuple[float, float]) -> Check:
    """The view turns to (yaw, pitch) `angles`."""

    def check(b: World, a: World, e: Env) -> None:
        assert b.rig.turn is None and a.rig.turn == angles
        assert a.camera.cfg.follow == b.camera.cfg.follow  # a turn keeps following

    return check


def _check_view_chain(b: World, a: World, e: Env) -> None:
    assert a.rig.frame == framing.chain_box(a) and not a.camera.cfg.follow


def _check_focus(b: World, a: World, e: Env) -> None:
    assert (
        a.rig.frame == framing.selection_box(a) and a.camera.cfg.follow
    )  # the ball: still followed


def _check_zoom_in(b: World, a: World, e: Env) -> None:
    assert close(_distance(a), 0.9 * _distance(b), 1e-09)


def _check_zoom_out(b: World, a: World, e: Env) -> None:
    assert close(_distance(a), _distance(b) / 0.9, 1e-09)


def _check_undo(b: World, a: World, e: Env) -> None:
    assert close(a.ball.material.ka, b.ball.material.ka - 0.05, 1e-9)  # the ka_up undone


def _check_redo(b: World, a: World, e: Env) -> None:
    assert close(a.ball.material.ka, b.ball.material.ka + 0.05, 1e-9)  # the ka_up redone


def _check_record_view(b: World, a: World, e: Env) -> None:
    assert isinstance(e.history, History)
    entry = e.history.entries[-1]
    assert entry.label == "camera view" and a.camera == b.camera
    assert set(entry.paths) == {"camera.position", "camera.target", "camera.fov_y"}


def _check_back(b: World, a: World, e: Env) -> None:
    assert a.requests.quit and not b.requests.quit  # nothing was open: it asks to quit


def _check_open(b: World, a: World, e: Env) -> None:
    assert a.ui.prompt is Prompt.OPEN and b.ui.prompt is None


def _check_reload(b: World, a: World, e: Env) -> None:
    assert a.requests.reload and not b.requests.reload


def _prepare_undo(w: World, editor: Editor) -> None:
    editor.perform(w, "ka_up")


def _prepare_redo(w: World, editor: Editor) -> None:
    editor.perform(w, "ka_up")
    editor.perform(w, "undo")


#: Setups that need the editor (an edit in the history to undo or redo).
PREPARE: dict[str, Callable[[World, Editor], None]] = {
    "undo": _prepare_undo,
    "redo": _prepare_redo,
}


def prepare(action: str, world: World, editor: Editor) -> None:
    """Set the world up for `action` (EXPECT's setup, then any that needs the editor)."""
    setup = EXPECT[action][0]
    if setup is not None:
        setup(world)
    if action in PREPARE:
        PREPARE[action](world, editor)


#: action -> (setup or None, check). The default world is the shipped scene with the ball
#: selected and light 0 selected.
EXPECT: dict[str, tuple[Callable[[World], None] | None, Check]] = {
    "help": (None, _toggled("ui.show_help")),
    "panel": (None, _toggled("ui.show_panel")),
    "hud": (None, _check_hud),
    "screenshot": (
        None,
        _check_screenshot,
    ),
    "save": (None, _check_save),
    "quit": (None, _check_quit),
    "back": (None, _check_back),
    "open": (None, _check_open),
    "reload": (None, _check_reload),
    "undo": (None, _check_undo),
    "redo": (None, _check_redo),
    "pause": (None, _toggled("clock.paused")),
    "step": (
        None,
        _check_step,
    ),
    "reset": (None, _check_reset),
    "ball_faster": (None, _check_ball_faster),
    "ball_slower": (None, _check_ball_slower),
    "time_faster": (
        None,
        _check_time_faster,
    ),
    "time_slower": (
        None,
        _check_time_slower,
    ),
    "time_normal": (_setup_time_half, _check_time_normal),
    "select_ball": (_setup_select(FLOOR), _select(BALL)),
    "select_swings": (None, _select(SWINGS)),
    "select_swing": (None, _select(Selection.swing(0))),
    "select_background": (None, _select(BACKGROUND)),
    "select_floor": (None, _select(FLOOR)),
    "select_light": (None, _select(LIGHT)),
    "color_next": (
        None,
        _check_color_next,
    ),
    "color_prev": (
        None,
        _check_color_prev,
    ),
    "hue_up": (None, _hsv(0, 15 / 360)),
    "hue_down": (None, _hsv(0, -15 / 360)),
    "saturation_up": (None, _hsv(1, 0.05)),
    "saturation_down": (None, _hsv(1, -0.05)),
    "value_up": (None, _hsv(2, 0.05)),
    "value_down": (None, _hsv(2, -0.05)),
    "ka_up": (None, _material("ka", 0.05)),
    "ka_down": (None, _material("ka", -0.05)),
    "kd_up": (None, _material("kd", 0.05)),
    "kd_down": (None, _material("kd", -0.05)),
    "ks_up": (None, _material("ks", 0.05)),
    "ks_down": (None, _material("ks", -0.05)),
    "shininess_up": (None, _material("shininess", factor=1.25)),
    "shininess_down": (None, _material("shininess", factor=1 / 1.25)),
    "texture_next": (
        None,
        _check_texture_next,
    ),
    "texture_prev": (
        None,
        _check_texture_prev,
    ),
    "light_add": (None, _check_light_added),
    "light_remove": (None, _check_light_removed),
    "light_next": (_setup_four_lights, _check_light_next),
    "light_prev": (_setup_four_lights, _check_light_prev),
    "light_left": (None, _light_angle(0, -5.0)),
    "light_right": (None, _light_angle(0, 5.0)),
    "light_up": (None, _light_angle(1, 5.0)),
    "light_down": (None, _light_angle(1, -5.0)),
    "light_brighter": (
        None,
        _check_light_brighter,
    ),
    "light_dimmer": (
        None,
        _check_light_dimmer,
    ),
    "light_color": (
        None,
        _check_light_color,
    ),
    "shading": (
        None,
        _check_shading,
    ),
    "shadows": (None, _toggled("render.shadows")),
    "shadow_quality": (
        None,
        _check_shadow_quality,
    ),
    "gizmos": (None, _toggled("render.gizmos")),
    "shadow_debug": (None, _toggled("view.shadow_debug")),
    "physics_debug": (None, _toggled("view.physics_debug")),
    "follow": (None, _toggled("camera.cfg.follow")),
    "view_chain": (None, _check_view_chain),
    "view_front": (None, _check_view_preset((0.0, 0.0))),
    "view_side": (None, _check_view_preset((math.pi / 2, 0.0))),
    "view_top": (None, _check_view_preset((0.0, framing.TOP_PITCH))),
    "focus": (None, _check_focus),
    "swing_add": (_setup_select(Selection.swing(2)), _check_swing_added),
    "swing_remove": (_setup_select(Selection.swing(2)), _check_swing_removed),
    "view_reset": (
        _setup_camera_moved,
        _check_view_reset,
    ),
    "record_view": (_setup_camera_moved, _check_record_view),
    "zoom_in": (None, _check_zoom_in),
    "zoom_out": (None, _check_zoom_out),
}


def snapshot(world: World) -> World:
    """A deep copy to compare against after an action."""
    return copy.deepcopy(world)


@contextmanager
def headless_app(size: tuple[int, int], folder: Path) -> Iterator[App]:
    """The app on the default scene in a headless window, saving and shooting into folder,
    on steady 1/30 s frames (app_drive.SteadyFrames)."""
    gl = open_window(size, headless=True)
    app = App(
        gl,
        build_world(load_scene(DEFAULT_SCENE)),
        load_key_bindings(DEFAULT_KEYS),
        AppOptions(
            save_path=folder / "saved.toml",
            screenshot_dir=folder,
            fixed_dt=1 / 60,
            frame_clock=SteadyFrames(),
        ),
    )
    try:
        yield app
    finally:
        app.release()
        gl.close()
