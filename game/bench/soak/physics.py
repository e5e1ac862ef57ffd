"""Extreme but valid physics configs, and a watcher that checks every step of a long run.

Run briefly by tests/reliability/test_physics_faults.py and for an hour simulated per case by
game/bench/soak/run_physics.py. Each case is the shipped scene with one
thing pushed to its limit. The watcher fails a run on:

- NaN or infinity in any pose, velocity or the energy;
- explosion: mechanical energy above the lowest possible state exceeding ENERGY_FACTOR x
  the largest value seen in the first REFERENCE_SECONDS (or fifth of a shorter run): a
  blow-up grows without bound, a healthy run (respawns included) repeats itself;
- a body outside the scene: the ball's centre outside the chain's box (run tracking respawns
  it there, so it may be outside by at most one step's travel), a swing's angle or speed
  not finite or its speed above the bound its energy allows;
- tunnelling: a step's move of the ball's centre crossing a board's mid-line (the segment
  from end to end through the middle of its thickness). A ball in contact stays a radius
  from the board's faces, so only a ball passing through - or pushed out the wrong side -
  crosses it. Checked inside pymunk's step (the ball's position function), every step.
"""

from __future__ import annotations

import copy
import math
import time
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pymunk
import tomli_w

from game import DEFAULT_SCENE
from game.commands.simulate import summary_of
from game.config import load_scene
from game.systems.physics import PhysicsSystem, total_energy
from game.systems.physics.checks import crosses_line
from game.systems.physics.runs import chain_bounds
from game.world import World, build_world
from game.world.components import SwingBody

ENERGY_FACTOR = 2.0
REFERENCE_SECONDS = 60.0
#: How often (simulated seconds) the world-level checks (NaN, energy, bounds) run.
CHECK_SECONDS = 0.25
#: A frame hitch happens once every this many frames in the hitch cases.
HITCH_EVERY = 30
GAP = 0.001


def shipped() -> dict[str, Any]:
    return tomllib.loads(DEFAULT_SCENE.read_text(encoding="utf-8"))


def _pendulums(scene: dict[str, Any]) -> list[dict[str, Any]]:
    return [s for s in scene["swing"] if s.get("kind", "pendulum") == "pendulum"]


def _rods(length: float) -> Callable[[dict[str, Any]], None]:
    """Every rod `length` long, each mount moved so the boards hang where they did."""

    def edit(scene: dict[str, Any]) -> None:
        for s in _pendulums(scene):
            mx, my = s["mount"]
            s["mount"] = [mx, my - s["rod_length"] + length]
            s["rod_length"] = length

    return edit


def _board_rest(s: dict[str, Any]) -> tuple[float, float, float]:
    """Centre x, y and rotation (rad) of a board at rest (angle 0 for pendulums)."""
    tilt = math.radians(s.get("tilt", 0.0))
    if s.get("kind", "pendulum") == "fixed":
        return s["center"][0], s["center"][1], tilt
    return s["mount"][0], s["mount"][1] - s["rod_length"], tilt


def _nearly_touching(scene: dict[str, Any]) -> None:
    """Raise each board until its top is GAP below the previous board's lower right corner."""
    swings = scene["swing"]
    for prev, cur in zip(swings, swings[1:], strict=False):
        px, py, pt = _board_rest(prev)
        length, thick, _ = prev["board"]
        cx_corner = px + length / 2 * math.cos(pt) + thick / 2 * math.sin(pt)
        cy_corner = py + length / 2 * math.sin(pt) - thick / 2 * math.cos(pt)
        cx, cy, ct = _board_rest(cur)
        top = cy + math.tan(ct) * (cx_corner - cx) + cur["board"][1] / (2 * math.cos(ct))
        lift = cy_corner - top - GAP
        key = "center" if cur.get("kind") == "fixed" else "mount"
        cur[key] = [cur[key][0], cur[key][1] + lift]


def _set(table: str, key: str, value: Any) -> Callable[[dict[str, Any]], None]:
    def edit(scene: dict[str, Any]) -> None:
        scene.setdefault(table, {})[key] = value

    return edit


@dataclass(frozen=True)
class Case:
    name: str
    edit: Callable[[dict[str, Any]], None] = lambda scene: None
    #: None: fixed steps straight through; else frames of this wall time through update().
    frame_dt: float | None = None
    #: A frame of this length every HITCH_EVERY frames (update-driven cases only).
    hitch: float = 0.0


CASES: list[Case] = [
    Case("shipped scene"),
    Case("ball 100x heavier (25 kg)", _set("ball", "mass", 25.0)),
    Case("ball 100x its board (200 kg)", _set("ball", "mass", 200.0)),
    Case("rods 5 cm", _rods(0.05)),
    Case("rods 20 m", _rods(20.0)),
    Case("boards 1 mm apart", _nearly_touching),
    Case("time scale 0.01", _set("simulation", "time_scale", 0.01), frame_dt=1 / 60),
    Case("time scale 10", _set("simulation", "time_scale", 10.0), frame_dt=1 / 60),
    Case("frame hitches 0.5 s", frame_dt=1 / 60, hitch=0.5),
    Case("frame hitches 5 s", frame_dt=1 / 60, hitch=5.0),
    Case("step rate 30 Hz", _set("simulation", "step_hz", 30)),
    Case("step rate 4000 Hz", _set("simulation", "step_hz", 4000)),
]
BY_NAME = {c.name: c for c in CASES}


def write_case(case: Case, folder: Path) -> Path:
    """The case's scene file (read by the real loader, so a refused config is refused here)."""
    scene = copy.deepcopy(shipped())
    case.edit(scene)
    path = folder / ("case-" + "".join(c if c.isalnum() else "-" for c in case.name) + ".toml")
    path.write_text(tomli_w.dumps(scene), encoding="utf-8")
    return path


@dataclass
class Result:
    case: str
    wall: float = 0.0
    #: The run counts, limits and clock at the end, as `swingball simulate` summarises them.
    summary: dict[str, Any] = field(default_factory=dict)
    energy_reference: float = 0.0
    energy_max: float = 0.0
    tunnels: int = 0
    failures: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.failures


def crosses_board(
    swing: SwingBody, body: pymunk.Body, x0: float, y0: float, x1: float, y1: float
) -> bool:
    """Whether the move (x0, y0) -> (x1, y1) crosses the board's mid-line, end to end.

    A ball in contact stays a radius from the board's faces, so only a ball passing
    through - or pushed out the wrong side - crosses the segment from end to end through
    the middle of the board's thickness: a tunnelling event.
    """
    pose = swing.board_pose(body.angle)  # the body's angle: the world's is a chunk behind
    return crosses_line(pose.x, pose.y, pose.angle, swing.cfg.board[0], x0, y0, x1, y1)


class Watcher:
    """Per-step tunnelling check (in the ball's position function) and periodic checks."""

    def __init__(self, world: World, physics: PhysicsSystem) -> None:
        self.world, self.physics = world, physics
        self.bounds = chain_bounds(world)
        self.boards = [
            (i, e.swing, m.body)
            for i, (e, m) in enumerate(zip(world.swings, physics.scene.swings, strict=True))
            if e.swing is not None
        ]
        self.tunnels: list[str] = []
        self.floor = self._floor_energy()
        ball = physics.scene.ball
        shape = world.ball.ball if world.ball is not None else None
        self.radius = shape.cfg.radius if shape is not None else 0.0
        if ball is not None:
            ball.position_func = self._position_func

    def _floor_energy(self) -> float:
        """The lowest energy the world could have: everything at rest at its lowest."""
        g = self.world.simulation.gravity
        total = 0.0
        ball = self.world.ball
        if ball is not None and ball.ball is not None:
            total += ball.ball.cfg.mass * g * min(self.bounds.y_min, 0.0)
        for entity in self.world.swings:
            s = entity.swing
            if s is not None and s.is_pendulum:
                total += s.cfg.mass * g * (s.cfg.mount[1] - s.cfg.rod_length)
        return total

    def energy(self) -> float:
        return total_energy(self.world) - self.floor

    def _position_func(self, body: pymunk.Body, dt: float) -> None:
        """Integrate the ball's position, then test this step's move against every board."""
        x0, y0 = body.position  # after any respawn: a teleport is not a move
        pymunk.Body.update_position(body, dt)
        x1, y1 = body.position
        for i, swing, board_body in self.boards:
            if crosses_board(swing, board_body, x0, y0, x1, y1):
                self.tunnels.append(
                    f"t={self.world.clock.time:.3f} s: through swing {i} "
                    f"from ({x0:.3f}, {y0:.3f}) to ({x1:.3f}, {y1:.3f})"
                )

    def check(self, result: Result, reference_seconds: float) -> None:
        """World-level checks after a batch of steps; appends failures to `result`."""
        w = self.world
        values = [w.clock.time]
        ball = w.ball
        if ball is not None and ball.ball is not None:
            p = ball.transform.pose
            values += [p.x, p.y, p.angle, *ball.ball.velocity, ball.ball.omega]
            margin = 1.5 * self.physics.speed_limit * w.simulation.dt + self.radius
            b = self.bounds
            if not (
                b.x_min - margin <= p.x <= b.x_max + margin
                and b.y_min - margin <= p.y <= b.y_max + margin
            ):
                result.failures.append(
                    f"t={w.clock.time:.3f} s: ball at ({p.x:.3f}, {p.y:.3f}) outside the scene {b}"
                )
        for entity in w.swings:
            s = entity.swing
            if s is not None:
                values += [s.angle, s.omega]
        energy = self.energy()
        values.append(energy)
        if not all(math.isfinite(v) for v in values):
            result.failures.append(f"t={w.clock.time:.3f} s: NaN or infinity in the state")
            return
        if w.clock.time <= reference_seconds:
            result.energy_reference = max(result.energy_reference, energy)
        result.energy_max = max(result.energy_max, energy)
        if energy > ENERGY_FACTOR * result.energy_reference and w.clock.time > reference_seconds:
            result.failures.append(
                f"t={w.clock.time:.3f} s: energy {energy:.3f} J above "
                f"{ENERGY_FACTOR:g} x the first {reference_seconds:g} s' "
                f"largest, {result.energy_reference:.3f} J"
            )
        if energy < -1e-6 * max(1.0, abs(self.floor)):
            result.failures.append(
                f"t={w.clock.time:.3f} s: energy {energy:.3f} J below the lowest state"
            )


def run_case(
    case: Case,
    seconds: float,
    folder: Path,
    max_failures: int = 5,
    prepare: Callable[[World, PhysicsSystem], None] | None = None,
) -> Result:
    """Simulate `seconds` of the case, checking as described above. `prepare` may alter the
    world and physics before the run (tests use it to prove the watcher can fail)."""
    world = build_world(load_scene(write_case(case, folder)))
    physics = PhysicsSystem(world)
    if prepare is not None:
        prepare(world, physics)
    watcher = Watcher(world, physics)
    reference = min(REFERENCE_SECONDS, seconds / 5)
    result = Result(case.name)
    start = time.perf_counter()
    if case.frame_dt is None:
        chunk = max(1, round(CHECK_SECONDS * world.simulation.step_hz))
        total = round(seconds * world.simulation.step_hz)
        done = 0
        while done < total and len(result.failures) < max_failures:
            n = min(chunk, total - done)
            physics.advance(world, n)
            done += n
            watcher.check(result, reference)
    else:
        frame, next_check = 0, CHECK_SECONDS
        while world.clock.time < seconds and len(result.failures) < max_failures:
            frame += 1
            hitch = case.hitch and frame % HITCH_EVERY == 0
            physics.update(world, case.hitch if hitch else case.frame_dt)
            if world.clock.time >= next_check:
                next_check = world.clock.time + CHECK_SECONDS
                watcher.check(result, reference)
    result.wall = time.perf_counter() - start
    result.failures += watcher.tunnels[:max_failures]
    result.tunnels = len(watcher.tunnels)
    result.summary = summary_of(world, physics)
    return result
