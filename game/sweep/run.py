"""One sweep task: the runs of one grid point (or of the points that differ only in step
rate), headless, each with what it measured, and each against the same run at 4x its step
rate.

A run is `PhysicsSystem.advance` over the whole time with a probe called after every step
(`PhysicsSystem.probe`), which records the ball's position and the swings' angles and checks
the step against every board within reach of the ball: how deep the ball overlaps it (the
signed distance from the ball's centre to the rounded box, or the collision test's contact
points for other shapes: `checks.depth_into`), and whether the ball's move crossed the
board's mid-line (tunnelling, as `crosses_line` tests it). It also notes the step at
which the ball first touched the last board (crossed) and, in a scene that conserves energy
(no ball, every pendulum undamped and undriven), the worst departure of the total energy
from its start. The live plots' sampling is switched off: nothing reads it here.

The reference of a run at r Hz is the same scene at 4r Hz; its every 4th step is at one of
the run's step times, so the two compare sample for sample with no interpolation. They are
compared while both balls are on their first run (a respawn starts the trip afresh, at
another phase of the swings): the worst distance between the balls, the worst difference of
any swing's angle, and when each first touched the last board. So the reference runs only
that long - until its first run ends, or the run's did - and costs 4x the run's steps over
the first run, not over the whole time. In a task whose points differ only in step rate, a
run needed twice (60 Hz's reference is the 240 Hz point) is run once, in full.
"""

from __future__ import annotations

import math
import time
from array import array
from dataclasses import dataclass, replace
from typing import Any

import pymunk

from game.assets.meshgen import board_radius
from game.config.schema import SceneConfig
from game.systems.physics import PhysicsSystem
from game.systems.physics.checks import crosses_line, depth_into
from game.systems.physics.energy import one_swing_energy, resting_energy
from game.world import build_world
from game.world.components import SwingBody

#: The reference's step rate, as a multiple of the run's.
REFERENCE_FACTOR = 4
#: A contact's first steps are its impact: the ball is found as deep as one step's travel
#: and pushed out; after them it rests or rolls, held within the collision slop.
IMPACT_STEPS = 2


@dataclass(frozen=True)
class Point:
    """One grid point: its index in the grid and its scene (checked by the loader)."""

    index: int
    scene: SceneConfig


@dataclass(frozen=True)
class Task:
    """Points that differ only in step rate, run in one process so runs are shared."""

    points: tuple[Point, ...]
    seconds: float
    reference: bool = True
    #: A run is broken past these: sink in a lasting contact (m), energy drift (fraction).
    sink_limit: float = 1e-3
    energy_limit: float = 0.01


@dataclass
class Trace:
    """What one run recorded and measured."""

    step_hz: float
    steps: int
    #: Ball position after every `stride`th step (empty without a ball).
    xs: array[float]
    ys: array[float]
    #: Each pendulum's angle (rad) after each step.
    angles: list[array[float]]
    stride: int = 1
    #: Step after which the ball had first touched the last board (None: never).
    crossed_at: int | None = None
    #: First step whose state belongs to the second run (after the first respawn).
    first_end: int | None = None
    first_reason: str = ""
    runs_started: int = 0
    runs_finished: int = 0
    #: Deepest overlap (m) in a lasting contact, and at any step (impacts included).
    sink: float = 0.0
    impact: float = 0.0
    tunnels: int = 0
    #: Worst |E - E0| / (E0 - E_rest); None where the scene does not conserve energy.
    energy_drift: float | None = None
    invalid: bool = False
    #: The ball's highest speed before the speed cap, and the cap (m/s); None: no ball.
    top_speed: float | None = None
    speed_cap: float | None = None
    wall: float = 0.0


def conserves_energy(scene: SceneConfig) -> bool:
    """No ball (its contacts are inelastic and frictional, its speed capped) and every
    pendulum undamped and undriven."""
    return scene.ball is None and all(s.damping == 0.0 and s.drive == 0.0 for s in scene.swings)


class _Probe:
    """The per-step recorder and checks (see the module docstring)."""

    def __init__(
        self,
        physics: PhysicsSystem,
        world: Any,
        conservative: bool,
        stride: int = 1,
        checks: bool = True,
    ) -> None:
        scene = physics.scene
        self.stats = world.stats
        self.ball = scene.ball
        self.ball_shapes = scene.ball_shapes
        #: A bounding radius of the ball (its mesh's pieces may reach past `radius`).
        self.ball_reach = max(
            (math.hypot(*v) for s in self.ball_shapes for v in _extent(s)), default=0.0
        )
        self.boards: list[_Board] = []
        self.pendulums: list[tuple[SwingBody, pymunk.Body]] = []
        for e, model in zip(world.swings, scene.swings, strict=True):
            s = e.swing
            assert s is not None
            self.boards.append(_Board(s, list(model.shapes)))
            if s.is_pendulum:
                self.pendulums.append((s, model.body))
        #: `checks`: test sink and tunnelling (a reference needs neither).
        self.checks = checks
        #: A round ball centred on its body: its radius (the fast sink test), else None.
        self.round: float | None = None
        one = self.ball_shapes[0] if len(self.ball_shapes) == 1 else None
        if isinstance(one, pymunk.Circle) and one.offset == (0.0, 0.0):
            self.round = one.radius
        #: Steps in a row each board has overlapped the ball; the deepest overlap at an
        #: impact (any step), and in a lasting contact (after IMPACT_STEPS steps).
        self.touching = [0] * len(self.boards)
        #: What the run records (every `stride`th step: a reference is compared at the
        #: run's steps only) and measures; `run_scene` adds the totals.
        angles = [array("d") for _ in self.pendulums]
        self.trace = Trace(world.simulation.step_hz, 0, array("d"), array("d"), angles, stride)
        self.step = self.respawns = 0
        self.previous = None if self.ball is None else (self.ball.position.x, self.ball.position.y)
        self.conservative = conservative
        self.gravity = world.simulation.gravity
        self.e0 = self.energy() if conservative else 0.0
        rest = sum(resting_energy(s, self.gravity) for s, _ in self.pendulums)
        self.scale = self.e0 - rest
        self.worst = 0.0

    def energy(self) -> float:
        """The pendulums' energy (a conservative scene has no ball)."""
        g = self.gravity
        return sum(one_swing_energy(s, g, b.angle, b.angular_velocity) for s, b in self.pendulums)

    def __call__(self) -> None:
        self.step += 1
        step, stats, t = self.step, self.stats, self.trace
        if stats.respawns != self.respawns:
            # The ball was put back at its spawn point after the last step: no move to check.
            self.respawns = stats.respawns
            if t.first_end is None:
                t.first_end, t.first_reason = step, stats.last_event
            self.previous = None
            self.touching = [0] * len(self.boards)
        if t.crossed_at is None and stats.runs_finished:
            t.crossed_at = step
        record = step % t.stride == 0
        ball = self.ball
        if record or (self.checks and ball is not None):
            angles = [body.angle for _, body in self.pendulums]
            if record:
                for recorded, a in zip(t.angles, angles, strict=True):
                    recorded.append(a)
            if ball is not None:
                x, y = ball.position
                if record:
                    t.xs.append(x)
                    t.ys.append(y)
                if self.checks:
                    self._check_ball(x, y, angles)
        if self.conservative:
            self.worst = max(self.worst, abs(self.energy() - self.e0))  # NaN: kept out

    def _check_ball(self, x: float, y: float, angles: list[float]) -> None:
        """Sink and tunnelling against every board within reach of the ball."""
        previous = self.previous
        move = 0.0 if previous is None else math.hypot(x - previous[0], y - previous[1])
        sin, cos = math.sin, math.cos
        k, r, t = 0, self.round, self.trace
        for index, b in enumerate(self.boards):
            if b.pendulum:
                a = angles[k]
                k += 1
                cx, cy = b.x + b.rod * sin(a), b.y - b.rod * cos(a)
                turn = a + b.tilt
            else:
                cx, cy, turn = b.x, b.y, b.tilt
            reach = b.radius + self.ball_reach + move
            dx, dy = x - cx, y - cy
            if dx * dx + dy * dy > reach * reach:
                self.touching[index] = 0
                continue
            c, s = cos(turn), sin(turn)
            lx, ly = dx * c + dy * s, -dx * s + dy * c  # the ball's centre, board frame
            if r is not None and b.box:
                # Signed distance to the rounded box: its core box grown by the corner radius.
                ex, ey = abs(lx) - b.hx, abs(ly) - b.hy
                if ex <= 0.0 and ey <= 0.0:
                    distance = max(ex, ey) - b.rc
                else:
                    distance = math.hypot(max(ex, 0.0), max(ey, 0.0)) - b.rc
                depth = r - distance
            else:
                depth = depth_into(self.ball_shapes, b.shapes)
            if depth > 0.0:
                self.touching[index] += 1
                if depth > t.impact:
                    t.impact = depth
                if self.touching[index] > IMPACT_STEPS and depth > t.sink:
                    t.sink = depth
            else:
                self.touching[index] = 0
            if previous is not None and crosses_line(cx, cy, turn, b.length, *previous, x, y):
                t.tunnels += 1
        self.previous = (x, y)


class _Board:
    """What the checks need of a board, as plain numbers: where it hangs or stands, its
    size, and (a rounded box) its core box and corner radius."""

    def __init__(self, s: SwingBody, shapes: list[pymunk.Shape]) -> None:
        length, thickness, _ = s.cfg.board
        rc = board_radius(s.cfg.board, s.cfg.corner_radius)
        self.shapes, self.pendulum = shapes, s.is_pendulum
        #: The mount (pendulum) or the centre (fixed board), m.
        self.x, self.y = s.cfg.mount if s.is_pendulum else s.cfg.center
        self.rod, self.tilt, self.length = s.cfg.rod_length, s.tilt, length
        #: Bounding radius about the board's centre.
        self.radius = math.hypot(length, thickness) / 2
        #: A rounded box (no mesh collider): its core box's half sides and corner radius.
        self.box, self.rc = s.collider is None, rc
        self.hx, self.hy = length / 2 - rc, thickness / 2 - rc


def _extent(shape: pymunk.Shape) -> list[tuple[float, float]]:
    """Points (body coordinates) that bound a ball shape: a circle's reach, a poly's
    vertices grown by its radius."""
    if isinstance(shape, pymunk.Circle):
        return [(abs(shape.offset.x) + shape.radius, abs(shape.offset.y))]
    assert isinstance(shape, pymunk.Poly)
    r = shape.radius
    return [(abs(v.x) + r, abs(v.y) + r) for v in shape.get_vertices()]


#: A run that may stop early checks whether to every this many simulated seconds.
STOP_CHECK_SECONDS = 0.25


def run_scene(
    scene: SceneConfig,
    seconds: float,
    stride: int = 1,
    checks: bool = True,
    window: int | None = None,
) -> Trace:
    """One run of `seconds` simulated, recorded every `stride`th step and (`checks`) checked
    every step. With `window` (a reference) it stops once it has `window` steps, or once
    its first run has ended: a reference is compared over no more."""
    world = build_world(scene)
    physics = PhysicsSystem(world)
    if world.plots is not None:
        world.plots.view.paused = True  # the live plots' sampling: nothing reads it here
    probe = _Probe(physics, world, checks and conserves_energy(scene), stride, checks)
    physics.probe = probe
    steps = round(seconds * world.simulation.step_hz)
    start = time.perf_counter()
    if window is None:
        physics.advance(world, steps)
    else:
        steps = min(steps, window)
        chunk = max(1, round(STOP_CHECK_SECONDS * world.simulation.step_hz))
        done = 0
        while done < steps and probe.trace.first_end is None:
            n = min(chunk, steps - done)
            physics.advance(world, n)
            done += n
        steps = done
    trace, stats = probe.trace, world.stats
    trace.steps, trace.wall = steps, time.perf_counter() - start
    trace.runs_started, trace.runs_finished = stats.runs_started, stats.runs_finished
    trace.invalid = "invalid" in physics.respawn_reasons
    if world.ball is not None:
        trace.top_speed, trace.speed_cap = stats.max_ball_speed, physics.speed_limit
    if probe.conservative and probe.scale > 0.0:
        trace.energy_drift = probe.worst / probe.scale
    return trace


@dataclass(frozen=True)
class Comparison:
    """A run against its reference, over the time both are still on their first run."""

    #: The run's steps compared, and the time they span (s).
    steps: int
    window: float
    #: Worst distance between the two balls (m), and when (s); None without a ball.
    position: float | None
    position_at: float | None
    #: Root mean square of that distance over the window (m).
    position_rms: float | None
    #: Worst difference of any pendulum's angle (rad); None without pendulums.
    angle: float | None


def compare(run: Trace, ref: Trace, factor: int = REFERENCE_FACTOR) -> Comparison:
    """Sample k of the run (its step k) against sample factor k of the reference."""
    n = min(run.steps, ref.steps // factor)
    if run.first_end is not None:
        n = min(n, run.first_end - 1)
    if ref.first_end is not None:
        n = min(n, (ref.first_end - 1) // factor)
    position, at, rms = None, None, None
    if run.xs:
        worst, squares = 0.0, 0.0
        for k in range(n):
            j = factor * (k + 1) // ref.stride - 1
            dx, dy = run.xs[k] - ref.xs[j], run.ys[k] - ref.ys[j]
            squares += dx * dx + dy * dy
            d = math.sqrt(dx * dx + dy * dy)
            if not d <= worst:  # NaN counts as worst
                worst, at = d, (k + 1) / run.step_hz
        position = worst
        rms = math.sqrt(squares / n) if n else 0.0
    angle = None
    if run.angles:
        worst = 0.0
        for mine, theirs in zip(run.angles, ref.angles, strict=True):
            for k in range(n):
                d = abs(mine[k] - theirs[factor * (k + 1) // ref.stride - 1])
                if not d <= worst:
                    worst = d
        angle = worst
    return Comparison(n, n / run.step_hz, position, at, rms, angle)


def run_task(task: Task) -> list[dict[str, Any]]:
    """Every point of the task, as result rows (see `COLUMNS` in game.sweep.results)."""
    traces: dict[float, Trace] = {}
    grid_rates = {p.scene.simulation.step_hz for p in task.points}

    def trace_at(scene: SceneConfig, step_hz: float, of: Trace | None = None) -> Trace:
        if step_hz not in traces:
            scene = replace(scene, simulation=replace(scene.simulation, step_hz=step_hz))
            if step_hz in grid_rates:
                traces[step_hz] = run_scene(scene, task.seconds)
            else:  # only a reference (of `of`): its every 4th step, over the compared time
                assert of is not None
                first = of.steps if of.first_end is None else of.first_end
                traces[step_hz] = run_scene(
                    scene,
                    task.seconds,
                    stride=REFERENCE_FACTOR,
                    checks=False,
                    window=REFERENCE_FACTOR * first,
                )
        return traces[step_hz]

    rows = []
    for point in task.points:
        hz = point.scene.simulation.step_hz
        run = trace_at(point.scene, hz)
        row = measures(run, task.seconds) | {"run": point.index, "broken": broken(run, task)}
        if task.reference:
            ref = trace_at(point.scene, REFERENCE_FACTOR * hz, of=run)
            row.update(reference_measures(run, ref))
        rows.append(row)
    return rows


def broken(run: Trace, task: Task) -> bool:
    """Where the physics does not hold: a state gone NaN, a tunnelling event, the ball
    sunk past the limit in a lasting contact, or the energy of a conservative scene off by
    more than its limit."""
    drift = run.energy_drift
    return (
        run.invalid
        or run.tunnels > 0
        or run.sink > task.sink_limit
        or (drift is not None and not drift <= task.energy_limit)
    )


def _time(trace: Trace, step: int | None) -> float | None:
    return None if step is None else step / trace.step_hz


def measures(run: Trace, seconds: float) -> dict[str, Any]:
    return {
        "step_hz": run.step_hz,
        "seconds": seconds,
        "crossed": run.crossed_at is not None,
        "cross_time_s": _time(run, run.crossed_at),
        "first_run_end": run.first_reason,
        "runs_started": run.runs_started,
        "runs_finished": run.runs_finished,
        "energy_drift": run.energy_drift,
        "sink_um": run.sink * 1e6,
        "impact_mm": run.impact * 1e3,
        "tunnels": run.tunnels,
        "top_speed_m_s": run.top_speed,
        "speed_cap_m_s": run.speed_cap,
        "invalid": run.invalid,
        "wall_s": run.wall,
    }


def _within(step: int | None, last: int) -> int | None:
    return step if step is not None and step <= last else None


def reference_measures(run: Trace, ref: Trace) -> dict[str, Any]:
    """The comparison, and the crossings of both within the compared time (a reference run
    for longer would add none: it is compared only while both are on their first trip)."""
    cmp = compare(run, ref)
    mine = _within(run.crossed_at, cmp.steps)
    theirs = _within(ref.crossed_at, REFERENCE_FACTOR * cmp.steps)
    t, t_ref = _time(run, mine), _time(ref, theirs)
    return {
        "ref_hz": ref.step_hz,
        "ref_crossed": theirs is not None,
        "arrival_error_s": abs(t - t_ref) if t is not None and t_ref is not None else None,
        "ref_window_s": cmp.window,
        "ref_error_mm": None if cmp.position is None else cmp.position * 1e3,
        "ref_error_at_s": cmp.position_at,
        "ref_rms_error_mm": None if cmp.position_rms is None else cmp.position_rms * 1e3,
        "ref_angle_error_deg": None if cmp.angle is None else math.degrees(cmp.angle),
    }
