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
from pathlib import Path

from game import DEFAULT_KEYS, DEFAULT_SCENE
from game.app.loop import App, AppOptions
from game.app.window import open_window
from game.config.loader import load_scene
from game.systems.input.bindings import load_key_bindings
from game.world import view as cam
from game.world.build import build_world
from game.world.components import Camera
from game.world.edits import (
    LIGHT_PRESETS,
    PRESETS,
    SHADOW_QUALITY,
    Env,
    light_angles,
)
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


def _select(sel: str) -> Check:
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
    w.simulation.time_scale = 0.5


def _setup_camera_moved(w: World) -> None:
    w.camera = Camera((3.0, 4.0, 2.0), (1.0, 0.0, 0.0), 60.0)


def _setup_select(sel: str) -> Callable[[World], None]:
    def setup(w: World) -> None:
        w.ui.selected = sel

    return setup


#: action -> (setup or None, check). The default world is the shipped scene with the ball
#: selected and light 0 selected.
EXPECT: dict[str, tuple[Callable[[World], None] | None, Check]] = {
    "help": (None, _toggled("ui.show_help")),
    "panel": (None, _toggled("ui.show_panel")),
    "hud": (None, _toggled("ui.show_hud")),
    "screenshot": (
        None,
        lambda b, a, e: _assert(
            a.requests.screenshot is not None and a.requests.screenshot.suffix == ".png"
        ),
    ),
    "save": (None, lambda b, a, e: _assert(a.requests.save == e.save_path)),
    "quit": (None, lambda b, a, e: _assert(a.requests.quit and not b.requests.quit)),
    "pause": (None, _toggled("clock.paused")),
    "step": (
        None,
        lambda b, a, e: _assert(a.clock.paused and a.requests.steps == b.requests.steps + 1),
    ),
    "reset": (None, lambda b, a, e: _assert(a.requests.reset and not b.requests.reset)),
    "ball_faster": (None, lambda b, a, e: _assert(close(a.ball_speed, b.ball_speed * 1.25))),
    "ball_slower": (None, lambda b, a, e: _assert(close(a.ball_speed, b.ball_speed / 1.25))),
    "time_faster": (
        None,
        lambda b, a, e: _assert(close(a.simulation.time_scale, 2 * b.simulation.time_scale)),
    ),
    "time_slower": (
        None,
        lambda b, a, e: _assert(close(a.simulation.time_scale, b.simulation.time_scale / 2)),
    ),
    "time_normal": (_setup_time_half, lambda b, a, e: _assert(a.simulation.time_scale == 1.0)),
    "select_ball": (_setup_select("floor"), _select("ball")),
    "select_swings": (None, _select("swings")),
    "select_swing": (None, _select("swing:0")),
    "select_background": (None, _select("background")),
    "select_floor": (None, _select("floor")),
    "select_light": (None, _select("light")),
    "color_next": (
        None,
        lambda b, a, e: _assert(
            a.ball.material.color != b.ball.material.color
            and a.ball.material.color in [c for _, c in PRESETS]
        ),
    ),
    "color_prev": (
        None,
        lambda b, a, e: _assert(
            a.ball.material.color != b.ball.material.color
            and a.ball.material.color in [c for _, c in PRESETS]
        ),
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
        lambda b, a, e: _assert(
            b.ball.material.texture is None and a.ball.material.texture == Path(e.textures[0])
        ),
    ),
    "texture_prev": (
        None,
        lambda b, a, e: _assert(
            b.ball.material.texture is None and a.ball.material.texture == Path(e.textures[-1])
        ),
    ),
    "light_add": (None, _check_light_added),
    "light_remove": (None, _check_light_removed),
    "light_next": (None, lambda b, a, e: _assert(a.ui.light_index == 1)),
    "light_prev": (None, lambda b, a, e: _assert(a.ui.light_index == len(a.lights) - 1)),
    "light_left": (None, _light_angle(0, -5.0)),
    "light_right": (None, _light_angle(0, 5.0)),
    "light_up": (None, _light_angle(1, 5.0)),
    "light_down": (None, _light_angle(1, -5.0)),
    "light_brighter": (
        None,
        lambda b, a, e: _assert(close(a.lights[0].power, b.lights[0].power + 0.1)),
    ),
    "light_dimmer": (
        None,
        lambda b, a, e: _assert(close(a.lights[0].power, b.lights[0].power - 0.1)),
    ),
    "light_color": (
        None,
        lambda b, a, e: _assert(
            a.lights[0].color != b.lights[0].color
            and a.lights[0].color in [c for _, c in LIGHT_PRESETS]
        ),
    ),
    "shading": (
        None,
        lambda b, a, e: _assert(b.render.shading == "phong" and a.render.shading == "flat"),
    ),
    "shadows": (None, _toggled("render.shadows")),
    "shadow_quality": (
        None,
        lambda b, a, e: _assert(
            (a.render.shadow_map_size, a.render.pcf) in SHADOW_QUALITY
            and (a.render.shadow_map_size, a.render.pcf) != (b.render.shadow_map_size, b.render.pcf)
        ),
    ),
    "gizmos": (None, _toggled("render.gizmos")),
    "shadow_debug": (None, _toggled("render.shadow_debug")),
    "physics_debug": (None, _toggled("render.physics_debug")),
    "view_reset": (
        _setup_camera_moved,
        lambda b, a, e: _assert(
            a.camera.position == a.config.camera.position
            and a.camera.target == a.config.camera.target
        ),
    ),
    "zoom_in": (None, lambda b, a, e: _assert(close(_distance(a), 0.9 * _distance(b), 1e-9))),
    "zoom_out": (None, lambda b, a, e: _assert(close(_distance(a), _distance(b) / 0.9, 1e-9))),
}


def _assert(condition: bool) -> None:
    assert condition


def snapshot(world: World) -> World:
    """A deep copy to compare against after an action."""
    return copy.deepcopy(world)


@contextmanager
def headless_app(size: tuple[int, int], folder: Path) -> Iterator[App]:
    """The app on the default scene in a headless window, saving and shooting into folder."""
    gl = open_window(size, headless=True)
    app = App(
        gl,
        build_world(load_scene(DEFAULT_SCENE)),
        load_key_bindings(DEFAULT_KEYS),
        AppOptions(save_path=folder / "saved.toml", screenshot_dir=folder, fixed_dt=1 / 60),
    )
    try:
        yield app
    finally:
        app.release()
        gl.close()
