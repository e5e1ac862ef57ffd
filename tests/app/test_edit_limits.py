"""One range per parameter: the loader accepts exactly what the edits can reach.

Three claims, each checked against the real loader, writer and editor:
1. the loader accepts a declared number at both ends of its range and refuses the next
   float past either end;
2. every stepping action, fired until nothing changes, lands exactly on its parameter's
   end of the range;
3. with any numeric value of the world at either end of its range, every action (keys, the
   wheel, drags, panel sets beyond the ends) leaves every value inside its declared range,
   and the scene the writer saves then loads back equal.
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest

from game import DEFAULT_SCENE
from game.config.actions import ALL_ACTIONS, Gesture
from game.config.loader import load_scene
from game.config.params import Kind, Param, table_path
from game.config.schema import PARAMS, SECTIONS, SceneConfig, param_at, section_params
from game.config.writer import scene_to_toml
from game.errors import ConfigError
from game.world import state
from game.world import view as cam
from game.world.build import build_world, world_to_config
from game.world.edits import Assign, Editor, Env, Refused, light_angles
from game.world.grab import Grab, Held
from game.world.world import World

#: Where a table's keys go in a minimal scene (a swing needs its own [[swing]] header).
HEADER = {
    "swing": "[[swing]]",
    "light": "[[light]]",
    "material": "[ball]\n[ball.material]",
    "mesh": '[ball]\n[ball.mesh]\nfile = "ball"',
}


def _scene(world: World) -> SceneConfig:
    return replace(world_to_config(world), source=None)


def _round_trip(world: World, folder: Path) -> None:
    """The saved scene loads, and what loads is the world's at the precision each key
    declares: both written from their values alone (no source file's text) say the same."""
    path = folder / "scene.toml"
    path.write_text(scene_to_toml(world_to_config(world), folder), encoding="utf-8")
    back = replace(load_scene(path), source=None)
    assert scene_to_toml(back, folder) == scene_to_toml(_scene(world), folder)


def _ranged() -> list[Param]:
    """Every scene key declared with a numeric range."""
    return [
        p
        for section in SECTIONS
        for p in section_params(section)
        if p.kind in (Kind.NUMBER, Kind.INTEGER, Kind.VECTOR, Kind.COLOR) and not p.choices
    ]


def _toml(p: Param, value: float) -> str:
    text = repr(value) if p.kind is not Kind.INTEGER else str(int(value))
    if p.kind in (Kind.VECTOR, Kind.COLOR):
        text = "[" + ", ".join([text] * (p.size or 3)) + "]"
    header = HEADER.get(p.section, f"[{p.section}]")
    if p.section == "swing":  # the rules across keys: a fixed board's centre; round corners
        header += '\nkind = "fixed"' if p.only == "fixed" else ""
        if p.key == "corner_radius":
            header += "\nboard = [100.0, 100.0, 100.0]"
        elif p.key == "board":
            header += "\ncorner_radius = 0.0"
    return f"{header}\n{p.key} = {text}\n"


def _loaded(path: Path, p: Param) -> Any:
    cfg = load_scene(path)
    holder: Any = {
        "swing": cfg.swings[0] if cfg.swings else None,
        "light": cfg.lights[0] if cfg.lights else None,
        "material": cfg.ball.material if cfg.ball else None,
        "mesh": cfg.ball.mesh if cfg.ball else None,
        "ball": cfg.ball,
        "floor": cfg.floor,
    }.get(p.section, getattr(cfg, p.section, None))
    return getattr(holder, p.key)


@pytest.mark.parametrize("p", _ranged(), ids=lambda p: p.path)
def test_the_loader_accepts_exactly_the_declared_range(p: Param, write_scene) -> None:
    ends = []
    if p.lo is not None:
        ends.append((p.lo, -math.inf))
    elif p.positive:
        ends.append((0.0, math.inf))  # "> 0": zero refused, the next float up accepted
    if p.hi is not None:
        ends.append((p.hi, math.inf))
    assert ends, p.path
    for end, away in ends:
        if p.kind is Kind.INTEGER:
            inside, outside = end, end + (1 if away > 0 else -1)
        elif end == 0.0 and p.positive and p.lo is None:
            inside, outside = math.nextafter(0.0, 1.0), 0.0
        else:
            inside, outside = end, math.nextafter(end, away)
        value = _loaded(write_scene(_toml(p, inside)), p)
        assert (value[0] if isinstance(value, tuple) else value) == inside
        with pytest.raises(ConfigError) as refused:
            load_scene(write_scene(_toml(p, outside)))
        assert refused.value.key.endswith(p.key), str(refused.value)


STEPPING = [
    a
    for a in ALL_ACTIONS
    if a.param is not None and a.steps and PARAMS[a.param].kind is Kind.NUMBER
]


def _edited_path(world: World, param: str) -> str:
    if param.startswith("material."):
        return f"ball.{param}"
    if param.startswith("light."):
        return f"light[{world.ui.light_index}].{param.split('.')[1]}"
    return param


@pytest.mark.parametrize("action", STEPPING, ids=lambda a: a.name)
def test_stepping_actions_reach_the_ends_of_the_range_exactly(action, tmp_path: Path) -> None:
    world = build_world(load_scene(DEFAULT_SCENE))
    editor = Editor()
    assert action.param is not None
    p = PARAMS[action.param]
    path = _edited_path(world, action.param)
    for _ in range(10_000):
        if not editor.perform(world, action.name).changes:
            break
    else:
        raise AssertionError(f"{action.name} never settled")
    assert state.get(world, path) == (p.hi if action.steps > 0 else p.lo)
    _round_trip(world, tmp_path)


def test_light_turns_stop_short_of_the_poles_and_load_back(tmp_path: Path) -> None:
    world = build_world(load_scene(DEFAULT_SCENE))
    editor = Editor()
    for name, elevation in (("light_up", 89.0), ("light_down", -89.0)):
        for _ in range(100):
            editor.perform(world, name)
        assert math.degrees(light_angles(world.lights[0].direction)[1]) == pytest.approx(
            elevation, abs=1e-9
        )
        _round_trip(world, tmp_path)


def test_the_issue_cases_fast_forward_and_slow_motion_keep_the_loaded_limit(
    write_scene,
) -> None:
    """A scene at time_scale 10 stays at 10 on fast forward; at 0.01, slow motion keeps 0.01."""
    for value, action in ((10.0, "time_faster"), (0.01, "time_slower")):
        world = build_world(load_scene(write_scene(f"[simulation]\ntime_scale = {value}\n")))
        Editor().perform(world, action)
        assert world.simulation.time_scale == value


def test_physics_clamps_to_the_declared_ranges() -> None:
    """A time scale beyond its declared range (set directly, not by an edit) runs as the
    range's end: the same simulated time over the same frames."""
    from game.systems.physics.system import PhysicsSystem

    p = PARAMS["simulation.time_scale"]
    assert p.lo is not None and p.hi is not None
    for outside, end in ((p.hi * 4, p.hi), (p.lo / 4, p.lo)):
        times = []
        for scale in (outside, end):
            world = build_world(load_scene(DEFAULT_SCENE))
            world.simulation = replace(world.simulation, time_scale=scale)
            physics = PhysicsSystem(world)
            for _ in range(30):
                physics.update(world, 1 / 60)
            times.append(world.clock.time)
        assert times[0] == times[1] > 0.0


# -- every action at every limit ---------------------------------------------------------------
def _in_range(p: Param, value: Any) -> bool:
    """What the loader's checks accept for a value of `p` (claim 1 pins them to the loader)."""
    if p.kind in (Kind.NUMBER, Kind.INTEGER):
        return (
            math.isfinite(value)
            and (p.lo is None or value >= p.lo)
            and (p.hi is None or value <= p.hi)
            and (not p.positive or value > 0)
            and (not p.choices or value in p.choices)
        )
    if p.kind in (Kind.VECTOR, Kind.COLOR):
        return all(
            math.isfinite(v) and (p.lo is None or v >= p.lo) and (p.hi is None or v <= p.hi)
            for v in value
        )
    if p.kind is Kind.DIRECTION:
        return math.hypot(*value) > 0.5
    return True


def _check_ranges(world: World, after: str) -> None:
    for path, value in state.snapshot(world).items():
        param = PARAMS.get(table_path(path))
        if param is not None:
            assert _in_range(param, value), f"{path} = {value!r} after {after}"


def _numeric_paths() -> list[str]:
    """One concrete path per declared numeric value the default world holds."""
    world = build_world(load_scene(DEFAULT_SCENE))
    seen: set[str] = set()
    out = []
    for path in list(state.snapshot(world)):
        param = PARAMS.get(table_path(path))
        if param is None or param.kind is not Kind.NUMBER or table_path(path) in seen:
            continue
        if param.only is not None and param.only != _swing_kind(world, path):
            continue  # a key of the other kind of swing: that swing has no such value
        seen.add(table_path(path))
        out.append(path)
    return out


def _swing_kind(world: World, path: str) -> str | None:
    if not path.startswith("swing["):
        return None
    swing = world.swings[int(path[len("swing[") : path.index("]")])].swing
    assert swing is not None
    return swing.cfg.kind.value


def _put_limit(world: World, path: str, limit: float) -> None:
    """Put a value at its limit, with what the loader's cross-key rules need beside it (a
    corner radius needs a board at least twice as thick)."""
    if path.endswith(".corner_radius"):
        board_path = path.replace(".corner_radius", ".board")
        length, thickness, depth = state.get(world, board_path)
        state.put(world, board_path, (length, max(thickness, 2 * limit), depth))
    state.put(world, path, limit)


def _values(world: World) -> list[tuple[str, Any]]:
    """Every action with a value that exercises it (drags, wheel, panel sets past the ends)."""
    out: list[tuple[str, Any]] = []
    for a in ALL_ACTIONS:
        if a.gesture is Gesture.KEY:
            out.append((a.name, None))
        elif a.gesture is Gesture.WHEEL:
            out += [(a.name, 1.0), (a.name, -1.0)]
        elif a.gesture is Gesture.DRAG:
            out += [(a.name, (400.0, -300.0, 240)), (a.name, (-400.0, 300.0, 240))]
    for path in list(state.snapshot(world)):
        p = PARAMS.get(table_path(path))
        if p is not None and p.kind is Kind.NUMBER and p.widget.value != "none":
            lo, hi = p.bounds
            out += [("set", Assign((path,), lo - 1.0)), ("set", Assign((path,), hi * 2 + 1))]
    far = 3 * PARAMS["swing.mount"].bounds[1]
    out += [  # the scene drags' own values: past the plane's ends, and letting go
        ("move", (1, (far, -far))),
        ("move", (0, (-far, far))),
        ("aim_light", (0, (0.0, -1.0, 0.0))),
        ("grab", Grab(Held.BALL, 0, (0.0, 0.0), (far, far))),
        ("grab", None),
        ("set", Assign(("swing[1].board",), (1e6, 1e-9, 1e6))),
    ]
    return out


@pytest.mark.parametrize("end", ["lo", "hi"])
@pytest.mark.parametrize("path", _numeric_paths())
def test_every_action_at_every_limit_stays_loadable(path: str, end: str, tmp_path: Path) -> None:
    p = param_at(path)
    world = build_world(load_scene(DEFAULT_SCENE))
    limit = p.lo if end == "lo" else p.hi
    if limit is None:  # "> 0" with no lower bound: the smallest positive float
        limit = math.nextafter(0.0, 1.0)
    editor = Editor(Env(save_path=tmp_path / "saved.toml"))
    for name, value in _values(world):
        _put_limit(world, path, limit)
        if name == "light_remove" and len(world.lights) == 1:
            continue  # keep a light to edit for the actions after this one
        with contextlib.suppress(Refused):
            editor.perform(world, name, value)
        _check_ranges(world, name)
    _put_limit(world, path, limit)
    _round_trip(world, tmp_path)


def test_the_camera_is_held_inside_the_coordinates_scene_files_accept(tmp_path: Path) -> None:
    world = build_world(load_scene(DEFAULT_SCENE))
    hi = PARAMS["camera.position"].bounds[1]
    editor = Editor()
    state.put(world, "camera.position", (hi - 0.5, 1.0, 5.0))
    state.put(world, "camera.target", (hi - 0.5, 1.0, 0.0))
    free = replace(world.camera)
    for _ in range(50):
        editor.perform(world, "pan", (-200.0, 0.0, 240))  # drag left: the view moves right
        editor.perform(world, "zoom", -5.0)
        editor.perform(world, "orbit", (90.0, 0.0))
        cam.pan(free, -200.0, 0.0, 240)
        cam.zoom(free, -5.0)
        cam.orbit(free, 90.0, 0.0)
    assert max(*world.camera.position, *world.camera.target) <= hi
    assert max(*free.position, *free.target) > hi  # the control: unheld, the drags leave
    _round_trip(world, tmp_path)
