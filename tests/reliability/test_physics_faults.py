"""Physics faults: extreme but valid configs run without NaN, explosion or tunnelling, and
configs past the limits are refused at load with a reason.

CI runs each case for CI_SECONDS[case] simulated seconds (every step checked, see
game/bench/soak/physics.py); `python -m game.bench.soak.run_physics` runs the same cases for an
hour simulated each.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from game.bench.soak.physics import BY_NAME, CASES, Case, run_case, shipped, write_case
from game.config import load_scene
from game.errors import ConfigError

#: Simulated seconds per case in CI: two minutes, except where a second of simulation costs
#: more wall time (4000 Hz: 17x the steps; time scale 0.01: 100 frames per step), and the
#: 200 kg ball, run past t = 124.7 s where at the configured 10 solver iterations it sank
#: through swing 2 (the physics now raises the iterations for such a ball).
CI_SECONDS = {name: 120.0 for name in BY_NAME} | {
    "step rate 4000 Hz": 20.0,
    "time scale 0.01": 20.0,
    "ball 100x its board (200 kg)": 160.0,
}


@pytest.mark.slow
@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_extreme_config_runs_clean(case: Case, tmp_path: Path) -> None:
    result = run_case(case, CI_SECONDS[case.name], tmp_path)
    assert result.ok, result.failures
    assert result.summary["time"] >= CI_SECONDS[case.name] - 1e-9
    assert result.summary["runs_started"] >= 1 and result.energy_max > 0.0
    if case.hitch:
        # Each hitch frame runs at most max_substeps steps; the rest is dropped and counted.
        assert result.summary["dropped_time"] > 0.0


def test_a_heavy_ball_gets_more_solver_iterations(tmp_path: Path) -> None:
    from game.systems.physics.space import solver_iterations
    from game.world import build_world

    for name, expected in (
        ("shipped scene", 10),
        ("ball 100x heavier (25 kg)", 10),
        ("ball 100x its board (200 kg)", 20),
    ):
        world = build_world(load_scene(write_case(BY_NAME[name], tmp_path)))
        assert solver_iterations(world) == expected, name


def test_a_hitch_is_never_one_long_step(tmp_path: Path) -> None:
    from game.systems.physics import PhysicsSystem
    from game.world import build_world

    world = build_world(load_scene(write_case(BY_NAME["shipped scene"], tmp_path)))
    physics = PhysicsSystem(world)
    for hitch in (0.5, 5.0, 3600.0):
        report = physics.update(world, hitch)
        assert report.steps == world.simulation.max_substeps
        assert math.isclose(
            report.dropped_time,
            hitch - report.steps * world.simulation.dt,
            rel_tol=1e-9,
            abs_tol=world.simulation.dt,
        )


def _falling_ball(scene: dict) -> None:
    """A ball thrown down from 30 m onto the ramp at 30 Hz; 29.95 m puts its 8th step
    (3.3 m long unclamped) past the ramp's mid-line."""
    ramp = scene["swing"][0]
    scene["ball"]["position"] = [ramp["center"][0], 29.95]
    scene["ball"]["velocity"] = [0.0, -100.0]
    scene["simulation"]["step_hz"] = 30


def test_the_watcher_catches_a_real_tunnel(tmp_path: Path) -> None:
    """With the speed clamp taken off, a 100 m/s ball goes through the ramp: the check that
    guards every case above can fail."""

    def unclamp(world, physics) -> None:
        physics.speed_limit = math.inf
        physics.scene.ball.velocity = (0.0, -100.0)

    case = Case("unclamped falling ball", _falling_ball)
    result = run_case(case, 2.0, tmp_path, prepare=unclamp)
    assert result.tunnels >= 1, result
    assert any(
        "through swing 0 from (-2.200, 6.388) to (-2.200, 2.978)" in f for f in result.failures
    ), result.failures
    clamped = run_case(case, 2.0, tmp_path)
    assert clamped.ok, clamped.failures


REFUSED = {
    "step rate 20 Hz": ("simulation", "step_hz", 20, "simulation.step_hz"),
    "step rate 5000 Hz": ("simulation", "step_hz", 5000, "simulation.step_hz"),
    "time scale 0.001": ("simulation", "time_scale", 0.001, "simulation.time_scale"),
    "time scale 20": ("simulation", "time_scale", 20.0, "simulation.time_scale"),
    "ball 1e5 kg": ("ball", "mass", 1e5, "ball.mass"),
    "ball radius 0.1 mm": ("ball", "radius", 1e-4, "ball.radius"),
    "ball at 100 km": ("ball", "position", [1e5, 0.0], "ball.position"),
    "ball at 1000 m/s": ("ball", "velocity", [1000.0, 0.0], "ball.velocity"),
    "rod 0.1 mm": ("swing", "rod_length", 1e-4, "swing[1].rod_length"),
    "rod 200 m": ("swing", "rod_length", 200.0, "swing[1].rod_length"),
    "board 0.1 mm thick": ("swing", "board", [1.2, 1e-4, 0.4], "swing[1].board"),
    "swing 1 mg": ("swing", "mass", 1e-6, "swing[1].mass"),
}


@pytest.mark.parametrize("name", list(REFUSED))
def test_configs_past_the_limits_are_refused_with_a_reason(tmp_path: Path, name: str) -> None:
    from scene_mutations import to_toml

    table, key, value, key_path = REFUSED[name]
    scene = shipped()
    target = scene["swing"][1] if table == "swing" else scene[table]
    target[key] = value
    if key == "board":
        target["corner_radius"] = 0.0
    path = tmp_path / "scene.toml"
    path.write_text(to_toml(scene), encoding="utf-8")
    with pytest.raises(ConfigError) as caught:
        load_scene(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: {key_path}: found ") and "expected" in message, message
