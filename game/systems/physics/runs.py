"""Run tracking: when the ball's trip along the chain ends, and how far it got.

A run starts at the spawn point. It has *finished* once the ball touches the last swing.
It ends (and the ball respawns) when the ball leaves the chain's box, falls to the floor,
stalls (slower than `stall_speed` for `stall_seconds`), or makes no progress - touches no
new board - for PROGRESS_FACTOR x `stall_seconds` (a ball rocking in a trough never stalls).

While the user holds the ball none of that is checked (it goes where the hand takes it), and
the run's clocks start again when it is let go. A run that ends unfinished is counted in
`RunStats.failed_runs` when the one before it ended after the same board, so the HUD can
say the chain cannot be crossed there; a run the hand touched is not counted either way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from game.config.schema import SimulationConfig
from game.world.components import RunStats
from game.world.world import World

#: How far (m) beyond the chain's boards (and the spawn point) the ball may go sideways/up.
SIDE_MARGIN = 1.0
TOP_MARGIN = 3.0
#: Without a floor below the lowest board (ball resting on it), the ball has fallen once
#: this far (m) below that board.
FALL_DEPTH = 1.0
PROGRESS_FACTOR = 5.0


@dataclass(frozen=True)
class ChainBounds:
    """The box the ball's centre must stay in (m)."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def contains(self, x: float, y: float) -> bool:
        return self.x_min <= x <= self.x_max and self.y_min <= y <= self.y_max


def chain_bounds(world: World) -> ChainBounds:
    """The chain's box: boards at rest (a pendulum's reach) and the spawn, plus margins."""
    xs: list[float] = []
    ys: list[float] = []
    for s in world.swing_bodies:
        half = s.cfg.board[0] / 2
        if s.is_pendulum:
            reach = s.cfg.rod_length + half
            xs += [s.cfg.mount[0] - reach, s.cfg.mount[0] + reach]
            ys += [s.cfg.mount[1] - reach, s.cfg.mount[1]]
        else:
            xs += [s.cfg.center[0] - half, s.cfg.center[0] + half]
            ys += [s.cfg.center[1] - half, s.cfg.center[1] + half]
    ball = world.ball
    radius = 0.0
    if ball is not None and ball.ball is not None:
        radius = ball.ball.cfg.radius
        xs.append(ball.ball.cfg.position[0])
        ys.append(ball.ball.cfg.position[1])
    if not xs:
        xs, ys = [0.0], [0.0]
    lowest = min(ys)
    y_min = lowest - FALL_DEPTH
    floor = world.floor
    if floor is not None and floor.mesh is not None:
        top = floor.transform.pose.y + floor.mesh.size[1] / 2  # the floor entity's top face
        if top + radius < lowest:
            y_min = top + radius
    return ChainBounds(min(xs) - SIDE_MARGIN, max(xs) + SIDE_MARGIN, y_min, max(ys) + TOP_MARGIN)


@dataclass
class RunTracker:
    """The current run's progress, and when it must end."""

    bounds: ChainBounds
    last_swing: int
    furthest: int = -1
    finished: bool = False
    stall_time: float = 0.0
    since_progress: float = 0.0
    reasons: dict[str, int] = field(default_factory=dict)
    #: The user's hand held the ball during this run.
    handled: bool = False

    def start(self, stats: RunStats) -> None:
        """A new run begins at the spawn point: the run's fields back to their defaults (the
        box, the last swing and the reasons counted so far stay)."""
        stats.runs_started += 1
        vars(self).update(vars(RunTracker(self.bounds, self.last_swing, reasons=self.reasons)))

    def hold(self) -> None:
        """The hand holds the ball this step: no run ends, and its clocks start again."""
        self.handled = True
        self.stall_time = 0.0
        self.since_progress = 0.0

    def touched(self, index: int, stats: RunStats) -> None:
        """The ball began touching swing `index`."""
        if index > self.furthest:
            self.furthest = index
            self.since_progress = 0.0
        if index == self.last_swing and not self.finished:
            self.finished = True
            stats.runs_finished += 1

    def check(
        self, x: float, y: float, speed: float, dt: float, sim: SimulationConfig
    ) -> str | None:
        """Advance the run's clocks by one step; the reason it must end now, if any (by the
        stall settings of `sim`)."""
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(speed)):
            return "invalid"
        if not self.bounds.contains(x, y):
            return "fell" if y < self.bounds.y_min else "left"
        if speed < sim.stall_speed:
            self.stall_time += dt
            if self.stall_time >= sim.stall_seconds:
                return "stalled"
        else:
            self.stall_time = 0.0
        if not self.finished:
            self.since_progress += dt
            if self.since_progress >= PROGRESS_FACTOR * sim.stall_seconds:
                return "no progress"
        return None

    def end(self, reason: str, stats: RunStats) -> None:
        """Count the end of a run and why."""
        self.reasons[reason] = self.reasons.get(reason, 0) + 1
        stats.respawns += 1
        stats.last_event = reason
        if self.handled:
            return
        if self.finished:
            stats.failed_runs, stats.failed_at = 0, -1
        elif stats.failed_runs and stats.failed_at == self.furthest:
            stats.failed_runs += 1
        else:
            stats.failed_runs, stats.failed_at = 1, self.furthest
