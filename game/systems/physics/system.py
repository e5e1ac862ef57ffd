"""PhysicsSystem: steps the pymunk space at a fixed rate and mirrors its state into the world.

The world is the only interface: the system reads settings, requests and the user's speed
multiplier from it and writes poses, velocities, the clock, run statistics and (when the
physics debug overlay is on) contact points back. It never imports GL or windowing code.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import pymunk

from game.config.schema import (
    BALL_MATERIAL,
    PARAMS,
    SWING_MATERIAL,
    BoardCollider,
    SimulationConfig,
)
from game.systems.physics.ball import pass_through_speed
from game.systems.physics.grab import pull_ball, push_swing
from game.systems.physics.runs import RunTracker, chain_bounds
from game.systems.physics.sampler import PlotSampler
from game.systems.physics.space import (
    BALL_TYPE,
    BOARD_TYPE,
    SWING_TYPE,
    PhysicsScene,
    build_space,
    configure_space,
    holds_contacts,
)
from game.world.components import Pose, RunStats
from game.world.grab import Held
from game.world.world import World

BOX = BoardCollider.BOX
#: The ball's pose (None: no ball) and the swings' angles before the last step of an update
#: (the renderer interpolates from them); None for none (or no interpolation).
_Poses = tuple[Pose | None, list[float] | None]
#: The time scale as declared (game/config/schema.py): the range the loader, edits and panel use.
_TIME_SCALE = PARAMS["simulation.time_scale"]
#: Slack so that an accumulator holding exactly k steps (up to rounding) yields k.
_EPSILON = 1e-9


@dataclass
class StepReport:
    """What one `update` did."""

    steps: int = 0
    #: Simulated seconds dropped by the substep cap during this update.
    dropped_time: float = 0.0


def take_steps(
    owed: float, elapsed: float, dt: float, max_substeps: int
) -> tuple[int, float, float]:
    """The fixed-step accumulator: add `elapsed` simulated seconds to the `owed` ones; return
    (steps to run now, seconds dropped, seconds still owed: less than one step).

    A frame hitch never becomes one long step (which could tunnel the ball through a board);
    beyond `max_substeps` per frame the remaining time is dropped and counted.
    """
    if not math.isfinite(elapsed) or elapsed < 0.0:
        elapsed = 0.0
    owed += elapsed
    steps = int(owed / dt + _EPSILON)
    dropped = 0.0
    if steps > max_substeps:
        dropped = (steps - max_substeps) * dt
        steps = max_substeps
    return steps, dropped, max(0.0, owed - steps * dt - dropped)


def physical_signature(world: World) -> tuple[object, ...]:
    """Everything about the entities that shapes the space: each body less its motion and
    its table's material (it only draws it), a swing's table less its mesh and start angle
    too, its collider key standing for the collider made by it."""
    parts: list[tuple[object, ...]] = []
    for e in world.entities:
        if e.ball is not None:
            table = replace(e.ball.cfg, material=BALL_MATERIAL)
            parts.append((e.id, replace(e.ball, cfg=table, velocity=(0.0, 0.0), omega=0.0)))
        if e.swing is not None:
            cfg = replace(e.swing.cfg, angle=0.0, mesh=None, material=SWING_MATERIAL, collider=BOX)
            parts.append((e.id, cfg, e.swing.collider))
    return tuple(parts)


def _settings(world: World) -> SimulationConfig:
    """The simulation settings the space is configured by (those read live left out)."""
    return replace(world.simulation, max_substeps=1, time_scale=1.0, ball_speed=1.0)


def _scale_motion(body: pymunk.Body, factor: float) -> None:
    """The body's velocity and spin times `factor`."""
    vx, vy = body.velocity
    body.velocity = (vx * factor, vy * factor)
    body.angular_velocity = body.angular_velocity * factor


class PhysicsSystem:
    """Fixed-step pymunk simulation of the world's ball and swings."""

    #: Simulated seconds owed to the simulation, less than one step after an update.
    _owed: float

    def __init__(self, world: World) -> None:
        self._time_origin, self._steps_origin, self._time_dt = 0.0, 0, 0.0
        #: Called after every step, before the speed cap and run tracking: a checking
        #: tool's look at the bodies (game.sweep); None in the app.
        self.probe: Callable[[], None] | None = None
        self._start(world)

    # ----------------------------------------------------------------- public operations

    def update(self, world: World, frame_dt: float, steps: int | None = None) -> StepReport:
        """Advance by a frame's wall time (x time_scale), serving requests first; given
        `steps`, by exactly that many instead (a replayed update's, its requested single
        steps included), paused or not."""
        self._sync(world)
        if world.requests.reset:
            world.requests.reset = False
            self.reset(world)
        requested = max(0, int(world.requests.steps))
        world.requests.steps = 0
        taken, dropped = 0, 0.0
        if steps is None and not world.clock.paused:
            scale = _TIME_SCALE.clamp(world.simulation.time_scale)
            # The cap is per frame at real time; fast-forward gets proportionally more, so
            # time scale 10 means 10x (a hitch still costs at most cap x scale steps).
            cap = world.simulation.max_substeps * max(1, math.ceil(scale))
            taken, dropped, self._owed = take_steps(self._owed, frame_dt * scale, self._dt, cap)
            world.clock.dropped_time += dropped
        steps = (requested if steps is None else steps) + taken
        self._run(world, steps)
        world.clock.alpha = min(1.0, self._owed / self._dt)  # the leftover fraction of a step
        return StepReport(steps, dropped)

    def advance(self, world: World, steps: int) -> None:
        """Exactly `steps` fixed steps, paused or not (offline runs: simulate, tests)."""
        self._sync(world)
        self._run(world, steps)

    def reset(self, world: World) -> None:
        """Put every entity back in the scene's initial state and start a fresh run."""
        for entity in world.swings:
            s = entity.swing
            assert s is not None
            s.angle, s.omega = s.initial_angle, 0.0
            entity.transform.teleport(s.board_pose())
        ball = world.ball
        if ball is not None and ball.ball is not None:
            ball.transform.teleport(Pose(*ball.ball.cfg.position, 0.0))
            ball.ball.omega = 0.0
        clock, stats = world.clock, world.stats
        clock.time, clock.steps, clock.alpha, clock.dropped_time = 0.0, 0, 1.0, 0.0
        vars(stats).update(vars(RunStats(last_event="reset")))  # every count from zero
        world.contacts = []
        self._sampler.buffer.clear()
        self._start(world)

    @property
    def respawn_reasons(self) -> dict[str, int]:
        """How many runs ended for each reason ("fell", "left", "stalled", ...)."""
        return dict(self._tracker.reasons)

    @property
    def run_finished(self) -> bool:
        """Whether the current run has reached the last board."""
        return self._tracker.finished

    # ------------------------------------------------------------------------- building

    def _build(self, world: World) -> None:
        #: The pymunk space and the handles to its bodies, for checking tools (game.sweep,
        #: game.bench.soak): read them, or hook a body's position function; the system owns
        #: every change.
        self.scene: PhysicsScene = build_space(world)
        self._revision = world.revision
        self._signature = physical_signature(world)
        self._configure(world, _settings(world))
        self._index_of: dict[pymunk.Shape, int] = {
            shape: i for i, m in enumerate(self.scene.swings) for shape in m.shapes
        }
        self._world = world
        space = self.scene.space
        space.on_collision(BALL_TYPE, BOARD_TYPE, begin=self._on_begin)
        hold = self.scene.hold.post_solve if holds_contacts(world) else None
        space.on_collision(BALL_TYPE, SWING_TYPE, begin=self._on_begin, post_solve=hold)

    def _start(self, world: World) -> None:
        """A space from the world's current state and a fresh run from the spawn point, at
        the world's ball-speed multiplier, no time owed."""
        self._owed = 0.0
        self._ball_speed = world.simulation.ball_speed
        self._build(world)
        self._tracker = RunTracker(chain_bounds(world), len(self.scene.swings) - 1)
        if self.scene.ball is not None:
            self._launch(world)
            self._tracker.start(world.stats)
        self._write_world(world)

    def _rebuild(self, world: World) -> None:
        """New space for changed entities, from their current state; the run goes on."""
        self._build(world)
        tracker = self._tracker
        tracker.bounds, tracker.last_swing = chain_bounds(world), len(self.scene.swings) - 1
        world.stats.failed_runs, world.stats.failed_at = 0, -1  # a new chain: count afresh
        if self.scene.ball is not None and world.ball is not None:
            self._clamp_ball()
            self._write_world(world)

    def _configure(self, world: World, settings: SimulationConfig) -> None:
        """What the simulation settings (`_settings` of the world) set: the step, the ball's
        speed cap, the sampler."""
        self._settings = settings
        self._sampler = PlotSampler(world, self.scene)
        s = world.simulation
        self._dt = 1.0 / s.step_hz
        ball = world.ball
        #: The ball's speed cap (m/s): speed_safety x the pass-through speed.
        self.speed_limit = math.inf
        if ball is not None and ball.ball is not None:
            self.speed_limit = s.speed_safety * pass_through_speed(
                ball.ball.half_width, self.scene.collider_thickness, self._dt
            )

    def _sync(self, world: World) -> None:
        """Notice live changes: entities, settings, the user's ball-speed multiplier."""
        if world.revision != self._revision:
            self._revision = world.revision
            if physical_signature(world) != self._signature:
                self._rebuild(world)
        settings = _settings(world)
        if settings != self._settings:
            configure_space(self.scene, world)
            self._configure(world, settings)
            self._clamp_ball()
        if world.simulation.ball_speed != self._ball_speed:
            self._apply_ball_speed(world)

    # ------------------------------------------------------------------------ the ball

    def _apply_ball_speed(self, world: World) -> None:
        """Scale the ball's motion by new/old multiplier, then hold it under the cap."""
        new, old = world.simulation.ball_speed, self._ball_speed
        self._ball_speed = new
        ball = self.scene.ball
        if ball is None:  # the multipliers are in their declared range, above 0
            return
        _scale_motion(ball, new / old)
        self._clamp_ball()
        self._write_ball(world)

    def _clamp_ball(self) -> float:
        """Hold the ball under the speed cap, spin scaled alike; its speed before (m/s)."""
        ball = self.scene.ball
        if ball is None:
            return 0.0
        vx, vy = ball.velocity
        speed = math.sqrt(vx * vx + vy * vy)
        limit = self.speed_limit
        if speed > limit:
            _scale_motion(ball, limit / speed)
        return speed

    def _launch(self, world: World) -> None:
        """Put the ball at its spawn point with the spawn velocity x the user multiplier."""
        ball = self.scene.ball
        entity = world.ball
        assert ball is not None and entity is not None and entity.ball is not None
        spec = entity.ball
        speed = world.simulation.ball_speed
        ball.position = spec.cfg.position
        ball.angle = 0.0
        ball.velocity = (spec.cfg.velocity[0] * speed, spec.cfg.velocity[1] * speed)
        ball.angular_velocity = 0.0
        self._clamp_ball()
        self.scene.space.reindex_shapes_for_body(ball)

    def _on_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        index = self._index_of.get(arbiter.shapes[1])
        if index is not None:
            self._tracker.touched(index, self._world.stats)

    # ----------------------------------------------------------------------- stepping

    def _run(self, world: World, steps: int) -> None:
        """Run `steps` fixed steps and write the result into the world."""
        if steps <= 0:
            return
        self._world = world
        scene = self.scene
        space, ball, dt = scene.space, scene.ball, self._dt
        tracker, stats, clock = self._tracker, world.stats, world.clock
        before: _Poses = (None, None)
        if clock.steps == 0 or dt != self._time_dt:
            self._time_origin, self._steps_origin, self._time_dt = clock.time, clock.steps, dt
        grab, gravity, sampler = world.grab, world.simulation.gravity, self._sampler
        probe = self.probe
        held = ball if grab is not None and grab.held is Held.BALL else None
        pushed = None
        if grab is not None and grab.held is Held.SWING and 0 <= grab.index < len(scene.swings):
            pushed = scene.swings[grab.index]
        done = clock.steps - self._steps_origin
        for i in range(steps):
            if i == steps - 1:
                before = self._poses()
            if grab is not None:
                if held is not None:
                    pull_ball(held, grab, dt, gravity)
                elif pushed is not None:
                    push_swing(pushed, grab, dt)
            space.step(dt)
            if probe is not None:
                probe()
            if pushed is not None and pushed.params is not None:
                pushed.params.push_torque = 0.0
            if ball is not None:
                speed = self._clamp_ball()
                if speed > stats.max_ball_speed:
                    stats.max_ball_speed = speed
                x, y = ball.position
                if held is not None:  # where the hand takes it: no run ends (but NaN)
                    tracker.hold()
                    reason = None if math.isfinite(x) and math.isfinite(y) else "invalid"
                else:
                    reason = tracker.check(x, y, speed, dt, world.simulation)
                if reason is not None:
                    tracker.end(reason, stats)
                    self._launch(world)
                    tracker.start(stats)
                    if i == steps - 1:
                        before = (None, before[1])  # no interpolation across the jump
            if sampler.due():
                sampler.sample(self._time_origin + (done + i + 1) * dt)
        clock.steps += steps
        # Time from a step count, not a running sum, so t = n dt exactly while dt holds.
        clock.time = self._time_origin + (clock.steps - self._steps_origin) * dt
        self._write_world(world, before)

    # ------------------------------------------------------------------ world mirroring

    def _poses(self) -> _Poses:
        ball = self.scene.ball
        pose = None if ball is None else Pose(ball.position.x, ball.position.y, ball.angle)
        return pose, [m.body.angle for m in self.scene.swings]

    def _write_ball(self, world: World) -> None:
        ball, entity = self.scene.ball, world.ball
        if ball is None or entity is None or entity.ball is None:
            return
        entity.transform.pose = Pose(ball.position.x, ball.position.y, ball.angle)
        entity.ball.velocity = (ball.velocity.x, ball.velocity.y)
        entity.ball.omega = ball.angular_velocity

    def _write_world(self, world: World, before: _Poses = (None, None)) -> None:
        """Poses after the last step (previous = `before` it), velocities, contacts."""
        self._write_ball(world)
        pose, angles = before
        entity = world.ball
        if entity is not None:
            entity.transform.previous = pose if pose is not None else entity.transform.pose.copy()
        for index, (entity, model) in enumerate(zip(world.swings, self.scene.swings, strict=True)):
            s = entity.swing
            assert s is not None
            if not s.is_pendulum:
                continue
            s.angle, s.omega = model.body.angle, model.body.angular_velocity
            entity.transform.pose = s.board_pose()
            entity.transform.previous = s.board_pose(None if angles is None else angles[index])
        world.contacts = self._contacts() if world.view.physics_debug else []

    def _contacts(self) -> list[tuple[float, float, float, float]]:
        ball = self.scene.ball
        found: list[tuple[float, float, float, float]] = []

        def collect(arbiter: pymunk.Arbiter) -> None:
            points = arbiter.contact_point_set
            for p in points.points:
                found.append((p.point_a.x, p.point_a.y, points.normal.x, points.normal.y))

        if ball is not None:
            ball.each_arbiter(collect)
        return found
