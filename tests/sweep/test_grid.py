"""`--vary` parsing, the grid's points, and bad input refused before anything starts."""

from __future__ import annotations

import math
import time
from pathlib import Path

import pytest
from helpers_sweep import only_message, sweep

from game import DEFAULT_SCENE
from game.config import load_scene
from game.errors import UserError
from game.sweep import grid


@pytest.fixture(scope="module")
def scene():
    return load_scene(DEFAULT_SCENE)


def test_linear_log_and_list_specs(scene) -> None:
    assert grid.parse_vary("simulation.step_hz=60:960:5", scene).values == (
        60.0,
        285.0,
        510.0,
        735.0,
        960.0,
    )
    log = grid.parse_vary("simulation.step_hz=60:960:5:log", scene)
    assert log.values == pytest.approx((60.0, 120.0, 240.0, 480.0, 960.0), rel=1e-12)
    assert log.values[-1] == 960.0
    assert grid.parse_vary("ball.mass=0.1, 0.5,2", scene).values == (0.1, 0.5, 2.0)
    # A whole-number key: the range's values rounded, repeats dropped.
    assert grid.parse_vary("simulation.iterations=5:10:4", scene).values == (5.0, 7.0, 8.0, 10.0)


def test_scene_paths_resolve_to_the_right_swings(scene) -> None:
    one = grid.parse_vary("swing[2].rod_length=0.8:1.6:3", scene)
    assert one.swings == (2,) and one.param.path == "swing.rod_length"
    every = grid.parse_vary("swing[*].rod_length=0.8,1.2", scene)
    assert every.swings == (1, 2, 3, 4)  # swing[0] is fixed: it has no rod
    part = grid.parse_vary("swing[3].mount[0]=1.0,1.1", scene)
    assert part.component == 0
    moved = grid.apply(scene, [one, part], (1.6, 1.1))
    assert moved.swings[2].rod_length == 1.6
    assert moved.swings[3].mount == (1.1, scene.swings[3].mount[1])
    assert moved.swings[1] == scene.swings[1]
    every_moved = grid.apply(scene, [every], (1.2,))
    assert [s.rod_length for s in every_moved.swings[1:]] == [1.2] * 4


def test_points_are_every_combination_last_key_fastest(scene) -> None:
    axes = [
        grid.parse_vary("simulation.step_hz=60,120", scene),
        grid.parse_vary("ball.mass=1,2,3", scene),
    ]
    assert grid.count(axes) == 6
    assert grid.points(axes) == [
        (60.0, 1.0),
        (60.0, 2.0),
        (60.0, 3.0),
        (120.0, 1.0),
        (120.0, 2.0),
        (120.0, 3.0),
    ]


@pytest.mark.parametrize(
    ("vary", "names"),
    [
        ("simulation.warp=1:2:3", ["simulation.warp", "unknown key"]),
        ("swing[9].rod_length=1:2:3", ["swing[9].rod_length", "swing[0] .. swing[4]"]),
        ("swing[0].rod_length=1:2:3", ["swing[0].rod_length", "fixed"]),
        ("simulation.step_hz=10:960:5", ["simulation.step_hz", "10", "30 .. 4000 Hz"]),
        ("ball.mass=0:1:3", ["ball.mass", "0 is outside", "0.001 .. 10000 kg"]),
        ("swing[1].angle=0,200", ["swing[1].angle", "200", "-179 .. 179 degrees"]),
        ("ball.velocity=1:2:3", ["ball.velocity", "ball.velocity[0]"]),
        ("ball.velocity[2]=1:2:3", ["ball.velocity[2]", "0 .. 1"]),
        ("camera.fov_y=30:60:3", ["camera.fov_y", "unknown key"]),
        ("simulation.time_scale=1:2:3", ["simulation.time_scale", "not a physics number"]),
        ("ball.mass=1:2", ["ball.mass", "LO:HI:N"]),
        ("ball.mass=1:2:x", ["ball.mass", "'x'"]),
        ("ball.mass=1:2:1", ["ball.mass", "N = 1"]),
        ("ball.mass", ["ball.mass", "KEY="]),
        ("simulation.iterations=1.5,2", ["simulation.iterations", "whole numbers"]),
    ],
)
def test_bad_vary_is_one_line_exit_2_and_nothing_made(
    tmp_path: Path, vary: str, names: list[str]
) -> None:
    out = tmp_path / "out"
    outcome = sweep("--vary", vary, "--seconds", "1", "--out", str(out))
    assert outcome.code == 2
    only_message(outcome.stderr, *names)
    assert not out.exists()


def test_limits_named_as_declared() -> None:
    from game.config.schema import PARAMS

    assert grid.limits_text(PARAMS["simulation.step_hz"]) == "30 .. 4000 Hz"
    assert grid.limits_text(PARAMS["swing.mount"]) == "-1000 .. 1000 (x, y in m)"


def test_a_point_the_loader_refuses_is_refused(tmp_path: Path) -> None:
    # A corner radius over half the board's thickness (0.06 m) breaks a cross-key rule.
    out = tmp_path / "out"
    outcome = sweep(
        "--vary", "swing[1].corner_radius=0.01,0.05", "--seconds", "1", "--out", str(out)
    )
    assert outcome.code == 2
    only_message(outcome.stderr, "swing[1].corner_radius=0.05", "corner_radius", "half")
    assert not out.exists()


def test_a_combination_of_two_keys_the_loader_refuses_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "out"
    outcome = sweep(
        "--vary", "swing[1].corner_radius=0.01,0.03", "--vary", "swing[1].board[1]=0.04,0.1",
        "--seconds", "1", "--out", str(out),
    )  # fmt: skip
    assert outcome.code == 2
    only_message(outcome.stderr, "swing[1].corner_radius=0.03, swing[1].board[1]=0.04", "0.02 m")
    assert not out.exists()


def test_too_many_runs_need_yes(tmp_path: Path) -> None:
    out = tmp_path / "out"
    args = ("--vary", "ball.mass=0.1:1:10", "--vary", "ball.radius=0.03:0.06:10")
    outcome = sweep(*args, "--seconds", "1", "--out", str(out), "--max-runs", "99")
    assert outcome.code == 2
    only_message(outcome.stderr, "100 runs", "--max-runs 99", "--yes")
    assert not out.exists()


def test_a_range_of_too_many_values_is_refused_before_they_are_made(tmp_path: Path) -> None:
    """One extra zero in N (10**9 values) is the same refusal at once, not minutes of making
    values and gigabytes of memory before it."""
    out = tmp_path / "out"
    start = time.perf_counter()
    outcome = sweep("--vary", "ball.mass=0.1:1:1000000000", "--seconds", "1", "--out", str(out))
    assert time.perf_counter() - start < 10
    assert outcome.code == 2
    assert only_message(outcome.stderr) == (
        "swingball: --vary: ball.mass: found N = 1000000000, more than --max-runs 1000; "
        "add --yes to run them all"
    )
    assert not out.exists()


def test_other_bad_options(tmp_path: Path) -> None:
    out = str(tmp_path / "out")
    for extra, name in [
        (("--seconds", "0"), "--seconds"),
        (("--seconds", "nan"), "--seconds"),
        (("--seconds", "1", "--workers", "0"), "--workers"),
        (("--seconds", "1", "--sink-limit", "-1"), "--sink-limit"),
    ]:
        outcome = sweep("--vary", "ball.mass=1,2", *extra, "--out", out)
        assert outcome.code == 2, extra
        only_message(outcome.stderr, name)
    twice = sweep(
        "--vary",
        "swing[*].damping=0,1",
        "--vary",
        "swing[2].damping=0,1",
        "--seconds",
        "1",
        "--out",
        out,
    )
    assert twice.code == 2
    only_message(twice.stderr, "swing[2].damping", "varied twice")
    assert not (tmp_path / "out").exists()


def test_parse_errors_are_user_errors(scene) -> None:
    with pytest.raises(UserError):
        grid.parse_vary("ball.mass=1:1e400:3", scene)
    assert math.isfinite(grid.parse_vary("ball.mass=1:2:3", scene).values[1])


def test_no_matplotlib_is_refused_before_anything_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "matplotlib" else real(name)
    )
    out = tmp_path / "out"
    outcome = sweep("--vary", "ball.mass=1,2", "--seconds", "1", "--out", str(out))
    assert outcome.code == 2
    only_message(outcome.stderr, "swingball[plot]", "--no-picture")
    assert not out.exists()
