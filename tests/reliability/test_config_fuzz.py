"""Property-based scene fuzzing: any file either loads or fails with one specific message,
and every command either runs on it or exits with status 2 and one paragraph naming the file.

Generated scenes mix valid keys with wrong types, missing and unknown keys, NaN/inf, zero,
negative and huge values, empty and enormous lists, non-UTF-8 bytes and truncated TOML.
A second generator edits the shipped scene one to three times (scene_mutations.py), so that
most of its scenes load and the commands really run: `simulate` in-process for every
example, and `simulate`, `render` and `play --headless` as subprocesses for a few seeds.
"""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest
from cli_runs import (
    assert_clean_failure,
    assert_ran_or_failed_cleanly,
    finish,
    run_in_process,
    start_cli,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scene_mutations import default_scene, mangle, mutate, to_toml, value_text

from game.config import load_scene
from game.config.schema import SceneConfig
from game.errors import ConfigError

KNOWN_KEYS = {
    "simulation": ["gravity", "step_hz", "max_substeps", "iterations", "time_scale", "ball_speed"],
    "ball": ["radius", "mass", "friction", "elasticity", "position", "velocity", "mesh"],
    "swing": [
        "kind",
        "mount",
        "rod_length",
        "angle",
        "damping",
        "drive",
        "board",
        "corner_radius",
        "tilt",
        "mass",
        "friction",
        "elasticity",
        "center",
    ],
    "light": ["direction", "power", "color"],
    "camera": ["position", "target", "fov_y"],
    "floor": ["y", "size"],
    "scene": ["background", "ambient"],
    "render": ["shading", "shadows", "shadow_map_size", "pcf", "render_scale"],
}

NUMBERS = st.one_of(
    st.sampled_from([0, -1, 1, 0.5, 1e300, -1e300, 1e-300, 240, 4096]),
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.integers(min_value=-(2**63), max_value=2**63 - 1),
)

VALUES = st.one_of(
    NUMBERS,
    st.booleans(),
    st.sampled_from(
        ["pendulum", "fixed", "phong", "flat", "gouraud", "", "x.obj", "nope", "ball", "wood"]
    ),
    st.lists(NUMBERS, min_size=0, max_size=5),
    st.lists(st.booleans(), min_size=2, max_size=3),
    st.just([0.0] * 5000),
)


@st.composite
def scene_text(draw: st.DrawFn) -> bytes:
    lines: list[str] = []
    for table in draw(st.lists(st.sampled_from(sorted(KNOWN_KEYS) + ["bogus"]), max_size=6)):
        array = table in ("swing", "light") and draw(st.booleans())
        lines.append(f"[[{table}]]" if array else f"[{table}]")
        keys = KNOWN_KEYS.get(table, ["whatever"])
        for _ in range(draw(st.integers(0, 6))):
            key = draw(st.one_of(st.sampled_from(keys), st.sampled_from(["radious", "colr"])))
            lines.append(f"{key} = {value_text(draw(VALUES))}")
    data = "\n".join(lines).encode("utf-8")
    mangle = draw(st.sampled_from(["none", "none", "truncate", "bytes"]))
    if mangle == "truncate" and data:
        data = data[: draw(st.integers(0, len(data) - 1))]
    elif mangle == "bytes":
        data += draw(st.binary(min_size=1, max_size=8))
    return data


@pytest.mark.slow
@settings(
    max_examples=300,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(data=scene_text())
def test_any_scene_loads_or_fails_with_a_specific_message(tmp_path: Path, data: bytes) -> None:
    path = tmp_path / "fuzz.toml"
    path.write_bytes(data)
    try:
        cfg = load_scene(path)
    except ConfigError as exc:
        message = str(exc)
        assert message.startswith(str(path) + ": ")
        assert "expected" in message and "\n" not in message
        assert len(message) < 1000
    else:
        assert isinstance(cfg, SceneConfig)


# -- the commands on generated scenes ---------------------------------------------------------

BASE_SCENE = default_scene()


def mutant(choose) -> bytes:
    return mangle(to_toml(mutate(BASE_SCENE, choose)).encode("utf-8"), choose)


@st.composite
def mutated_scene(draw: st.DrawFn) -> bytes:
    return mutant(lambda n: draw(st.integers(0, n - 1)))


def check_simulate(path: Path, out: Path) -> bool:
    """Run `simulate --seconds 0.05` in-process; True when it ran (and wrote finite JSON)."""
    out.unlink(missing_ok=True)
    outcome = run_in_process(
        ["simulate", "--config", str(path), "--seconds", "0.05", "--out", str(out)]
    )
    if outcome.code == 0:
        data = json.loads(out.read_text(encoding="utf-8"))  # allow_nan=False when written
        assert data["samples"] and data["summary"]["steps"] == round(0.05 * data["step_hz"])
        return True
    message = assert_clean_failure(outcome, str(path))
    assert "expected" in message
    return False


@pytest.mark.slow
@settings(
    max_examples=150,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(data=st.one_of(scene_text(), mutated_scene()))
def test_simulate_runs_or_exits_2_naming_the_file(tmp_path: Path, data: bytes) -> None:
    path = tmp_path / "fuzz.toml"
    path.write_bytes(data)
    check_simulate(path, tmp_path / "out.json")


def test_mutants_mostly_load_so_the_commands_really_run(tmp_path: Path) -> None:
    """Guard on the generator itself: a fuzzer whose scenes never load tests nothing."""
    ran = 0
    for seed in range(60):  # about a quarter load (107 of the first 400 seeds)
        rng = random.Random(seed)
        path = tmp_path / f"m{seed}.toml"
        path.write_bytes(mutant(rng.randrange))
        ran += check_simulate(path, tmp_path / "out.json")
    assert 10 <= ran <= 58, ran


#: Seeds of `mutant` for the subprocess spot check: 1 and 5 load (and render and play),
#: 2 fails on a value out of range, 4 on truncated TOML, 0 on bytes that are not UTF-8.
SPOT_SEEDS = (0, 1, 2, 4, 5)
COMMANDS = {
    "simulate": ["simulate", "--seconds", "0.05", "--out", "out.json"],
    "render": ["render", "--size", "48x32", "--out", "frame.png"],
    "play": ["play", "--headless", "--frames", "1", "--size", "48x32"],
}


@pytest.mark.gl
@pytest.mark.slow
@pytest.mark.parametrize("seed", SPOT_SEEDS)
def test_commands_as_subprocesses_run_or_exit_2(tmp_path: Path, seed: int) -> None:
    path = tmp_path / "scene.toml"
    path.write_bytes(mutant(random.Random(seed).randrange))
    procs = {
        name: start_cli([*argv, "--config", str(path)], tmp_path) for name, argv in COMMANDS.items()
    }
    outcomes = {name: finish(proc) for name, proc in procs.items()}
    for outcome in outcomes.values():
        assert_ran_or_failed_cleanly(outcome, str(path))
    if outcomes["simulate"].code == 2:  # the scene is refused at load, alike by every command
        assert {o.stderr for o in outcomes.values()} == {outcomes["simulate"].stderr}
        assert {o.code for o in outcomes.values()} == {2}
    else:
        assert (tmp_path / "out.json").is_file()
        assert outcomes["render"].code != 0 or (tmp_path / "frame.png").is_file()
