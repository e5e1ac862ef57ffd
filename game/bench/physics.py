"""`swingball bench physics`: cost against error over step rates and solver iterations.

For each (step_hz, iterations) it measures, in one run, side by side:
- cost: wall seconds per simulated second of the scene (--config, default scene), with the
  ball's speed cap at that rate and the top speed it reached;
- rolling: relative error of a ball's acceleration down a 10 deg fixed board vs 5/7 g sin;
- period / amplitude / energy: a free swing released at 170 deg, over 600 s (60 s with
  --quick), against the exact elliptic-integral period; energy relative to the swing's
  energy above its lowest point: the error at the end (symplectic Euler's O(dt) wobble, at
  whatever phase the run stops) and the drift of its mean over the first vs last 5 periods;
- arrival: when the scene's ball first touches the last board, vs a 3840 Hz reference.
And for each step rate and each coupled case (a ball rolling on a swinging board, released
at rest; game/bench/reference.py), against that reference over the time the ball
stays on the board's flat top:
- cost: wall seconds per simulated second of the case (best of COST_REPEATS);
- position along the board and swing angle: worst error, beside the same errors of a
  positions-first stepper with exact contact (`reference.first_order`), and the errors
  against the reference half a step earlier (what is left past the stepper's lag);
- energy: worst drift over the first second, as a share of the release energy, with each
  step's rates averaged with the previous step's (removing symplectic Euler's O(dt) wobble);
- sink: how deep the ball went into the board, against the slop.
It prints the tables and writes physics.csv, physics_coupled.csv and physics.md into
--out-dir. No asserts.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any, TypedDict

from game.bench import report
from game.bench.reference import (
    COUPLED_CASES,
    CoupledCase,
    State,
    exact_period,
    first_order,
    integrate,
)
from game.bench.report import column
from game.config import SceneConfig, load_scene
from game.config.schema import BallConfig, SimulationConfig, SwingConfig, SwingKind
from game.errors import UserError
from game.systems.physics import PhysicsSystem
from game.systems.physics.energy import pendulum_energy
from game.systems.physics.space import scene_slop
from game.world import World, build_world

RATES = (60, 120, 240, 480, 960)
ITERATIONS = (5, 10, 20)
DEFAULT = (240, 10)
REFERENCE_HZ = 3840
RELEASE_DEG = 170.0
ROLL_DEG = 10.0
COST_REPEATS = 3


@dataclass
class Row:
    step_hz: int = column("step_hz", "d")
    iterations: int = column("iterations", "d")
    #: Whether this is the shipped scene's rate and iterations.
    default: bool = column("default")
    cost: float = column("wall_s_per_sim_s", ".4f")
    speed_cap: float = column("speed_cap_m_s", ".2f")
    max_ball_speed: float = column("max_ball_speed_m_s", ".2f")
    rolling_error: float = column("rolling_accel_rel_err", ".1e")
    period_error: float = column("period_rel_err", ".1e")
    amplitude_error_deg: float = column("amplitude_err_deg", ".1e")
    energy_error: float = column("energy_rel_err_end", ".1e")
    energy_drift: float = column("energy_drift_rel", ".1e")
    arrival: float | None = column("arrival_s", ".4f")
    arrival_error: float | None = column("arrival_err_s", ".4f")


def with_rate(cfg: SceneConfig, step_hz: float, iterations: int) -> SceneConfig:
    sim = replace(cfg.simulation, step_hz=float(step_hz), iterations=iterations)
    return replace(cfg, simulation=sim)


def measure_cost(cfg: SceneConfig, seconds: float) -> tuple[float, float, float]:
    """(wall seconds per simulated second, the ball's speed cap, its top speed) for the scene.

    Times the stepping alone (the app mirrors the world into entities once per frame); the
    best of COST_REPEATS runs, since this host's speed drifts by tens of percent.
    """
    best = math.inf
    for _ in range(COST_REPEATS):
        world = build_world(cfg)
        physics = PhysicsSystem(world)
        start = time.perf_counter()
        physics.advance(world, round(seconds * world.simulation.step_hz))
        best = min(best, (time.perf_counter() - start) / seconds)
    return best, physics.speed_limit, world.stats.max_ball_speed


def rolling_scene(step_hz: float, iterations: int) -> SceneConfig:
    """A ball touching a long 10 deg board thick enough that the speed clamp never acts."""
    th, r, t = math.radians(ROLL_DEG), 0.05, 0.25
    lift = r + t / 2
    ball = BallConfig(
        radius=r,
        mass=0.2,
        friction=0.9,
        elasticity=0.0,
        position=(
            -1.5 * math.cos(th) + lift * math.sin(th),
            1.0 + 1.5 * math.sin(th) + lift * math.cos(th),
        ),
    )
    board = SwingConfig(
        kind=SwingKind.FIXED,
        center=(0.0, 1.0),
        board=(4.0, t, 0.3),
        corner_radius=0.0,
        tilt=-ROLL_DEG,
        friction=0.9,
        elasticity=0.0,
    )
    sim = SimulationConfig(step_hz=float(step_hz), iterations=iterations, stall_seconds=3600.0)
    return SceneConfig(simulation=sim, ball=ball, swings=(board,), floor=None)


def measure_rolling(step_hz: float, iterations: int) -> float:
    """Relative error of the measured acceleration (second difference over 2 x 0.25 s)."""
    world = build_world(rolling_scene(step_hz, iterations))
    physics = PhysicsSystem(world)
    th = math.radians(ROLL_DEG)

    def along() -> float:
        p = world.ball.transform.pose  # type: ignore[union-attr]
        return p.x * math.cos(th) - (p.y - 1.0) * math.sin(th)

    physics.advance(world, round(step_hz / 2))
    n = round(step_hz / 4)
    s1 = along()
    physics.advance(world, n)
    s2 = along()
    physics.advance(world, n)
    s3 = along()
    a = (s3 - 2 * s2 + s1) / (n / step_hz) ** 2
    exact = 5 / 7 * world.simulation.gravity * math.sin(th)
    return abs(a / exact - 1)


def swing_scene(step_hz: float) -> SceneConfig:
    swing = SwingConfig(
        kind=SwingKind.PENDULUM,
        mount=(0.0, 3.0),
        rod_length=1.0,
        angle=RELEASE_DEG,
        board=(1.0, 0.05, 0.3),
        tilt=0.0,
        mass=2.0,
    )
    return SceneConfig(
        simulation=SimulationConfig(step_hz=float(step_hz)), swings=(swing,), floor=None
    )


def measure_swing(step_hz: float, seconds: float) -> tuple[float, float, float, float]:
    """Relative period error, worst amplitude error (deg), relative energy error at the end,
    and relative drift of the energy averaged over the first vs the last five periods."""
    world = build_world(swing_scene(step_hz))
    physics = PhysicsSystem(world)
    swing = world.swings[0].swing
    assert swing is not None
    dt, g = 1.0 / step_hz, world.simulation.gravity

    angles, energies = [], []
    for _ in range(round(seconds * step_hz)):
        physics.advance(world, 1)
        angles.append(swing.angle)
        energies.append(pendulum_energy(swing, g, swing.angle, swing.omega))
    ups = [
        k
        for k, (a0, a1) in enumerate(zip(angles, angles[1:], strict=False), start=1)
        if a0 < 0.0 <= a1
    ]
    crossings = [(k + angles[k - 1] / (angles[k - 1] - angles[k])) * dt for k in ups]
    period = (crossings[-1] - crossings[0]) / (len(crossings) - 1)
    exact = exact_period(swing, g, math.radians(RELEASE_DEG))
    tops = []
    for y0, y1, y2 in zip(angles, angles[1:], angles[2:], strict=False):
        if y1 >= y0 and y1 > y2:
            tops.append(y1 - (y0 - y2) ** 2 / (8 * (y0 - 2 * y1 + y2)))
    amplitude_error = max(abs(math.degrees(t) - RELEASE_DEG) for t in tops)
    start = pendulum_energy(swing, g, math.radians(RELEASE_DEG), 0.0)
    energy_error = abs(energies[-1] / start - 1)
    first, last = energies[ups[0] : ups[5]], energies[ups[-6] : ups[-1]]
    drift = abs((sum(last) / len(last)) / (sum(first) / len(first)) - 1)
    return abs(period / exact - 1), amplitude_error, energy_error, drift


def measure_arrival(cfg: SceneConfig, limit: float = 60.0) -> float | None:
    """Simulated time at which the ball first touches the last board (None: not in `limit`)."""
    world: World = build_world(cfg)
    if world.ball is None or not world.swings:
        return None
    physics = PhysicsSystem(world)
    for _ in range(round(limit * world.simulation.step_hz)):
        physics.advance(world, 1)
        if world.stats.runs_finished:
            return world.clock.time
    return None


@dataclass
class CoupledRow:
    case: str = column("case")
    step_hz: int = column("step_hz", "d")
    cost: float = column("wall_s_per_sim_s", ".4f")
    #: Simulated seconds compared: while the ball's contact is on the board's flat top.
    window: float = column("window_s", ".2f")
    position_mm: float = column("position_err_mm", ".3f")
    stepper_position_mm: float = column("exact_contact_stepper_position_err_mm", ".3f")
    lagless_position_mm: float = column("lagless_position_err_mm", ".4f")
    angle_deg: float = column("angle_err_deg", ".4f")
    stepper_angle_deg: float = column("exact_contact_stepper_angle_err_deg", ".4f")
    lagless_angle_deg: float = column("lagless_angle_err_deg", ".5f")
    energy_drift: float = column("energy_drift_1s_pct", ".4f", scale=100)
    sink_um: float = column("sink_um", ".2f")
    slop_um: float = column("slop_um", ".2f")

    @property
    def is_default(self) -> bool:
        return self.step_hz == DEFAULT[0]


def _summary_of(name: str, how: str = "worst") -> Any:
    """The summary's column of CoupledRow's field `name`: its header marked with `how`."""
    c = dict(report.columns(CoupledRow))[name]
    return field(metadata={report.KEY: replace(c, header=f"{c.header} ({how})")})


@dataclass
class SummaryRow:
    """The coupled cases at one step rate: the mean cost and the worst of each error."""

    step_hz: int = column("step_hz", "d")
    cost: float = _summary_of("cost", "mean")
    position_mm: float = _summary_of("position_mm")
    to_stepper: float = column("position_err / exact-contact stepper's (worst)", ".2f")
    lagless_position_mm: float = _summary_of("lagless_position_mm")
    angle_deg: float = _summary_of("angle_deg")
    lagless_angle_deg: float = _summary_of("lagless_angle_deg")
    energy_drift: float = _summary_of("energy_drift")
    sink_um: float = _summary_of("sink_um")

    @classmethod
    def of(cls, rows: list[CoupledRow], step_hz: int) -> SummaryRow:
        at = [r for r in rows if r.step_hz == step_hz]
        worst = {
            f.name: max(getattr(r, f.name) for r in at)
            for f in fields(cls)
            if f.name not in ("step_hz", "cost", "to_stepper")
        }
        return cls(
            step_hz=step_hz,
            cost=sum(r.cost for r in at) / len(at),
            to_stepper=max(r.position_mm / r.stepper_position_mm for r in at),
            **worst,
        )


#: The coupled cases' mount; the board hangs a rod length below it.
MOUNT_HEIGHT = 1.0


class _Contact(TypedDict):
    friction: float
    elasticity: float


#: The coupled cases' contact, on the ball and on the board: friction 1, elasticity 0.
STICKY = _Contact(friction=1.0, elasticity=0.0)
#: The swing's fields a coupled case names as the scene does.
SAME_NAMED = ("rod_length", "board", "corner_radius", "tilt")


def coupled_scene(case: CoupledCase, step_hz: float, depth: float) -> SceneConfig:
    """The case as a scene: undamped, undriven, elasticity 0, friction 1, the ball `depth`
    into the board (the contact holds it at half the slop)."""
    model = case.model()
    phi, s, _, _ = case.initial()
    x, y = model.ball_centre(phi, s)
    th = phi + model.tilt
    mount = (0.0, case.rod_length + MOUNT_HEIGHT)
    position = (mount[0] + x + depth * math.sin(th), mount[1] + y - depth * math.cos(th))
    ball = BallConfig(radius=case.ball_radius, mass=case.ball_mass, position=position, **STICKY)
    swing = SwingConfig(
        kind=SwingKind.PENDULUM,
        mount=mount,
        angle=case.release,
        mass=case.board_mass,
        **{name: getattr(case, name) for name in SAME_NAMED},
        **STICKY,
    )
    sim = SimulationConfig(
        gravity=case.gravity, step_hz=float(step_hz), stall_speed=0.0, stall_seconds=3600.0
    )
    return SceneConfig(simulation=sim, ball=ball, swings=(swing,), floor=None)


def coupled_world(case: CoupledCase, step_hz: float) -> World:
    slop = scene_slop(build_world(coupled_scene(case, step_hz, 0.0)))
    return build_world(coupled_scene(case, step_hz, slop / 2))


def coupled_reference(case: CoupledCase, finest_hz: int) -> list[State]:
    """The reference every half step of `finest_hz` (every rate here divides it)."""
    n = round(case.seconds * finest_hz)
    grid = [k / (2 * finest_hz) for k in range(2 * n + 1)]
    return integrate(case.model(), case.initial(), grid)


def measure_coupled(
    case: CoupledCase, step_hz: int, reference: list[State], finest_hz: int
) -> CoupledRow:
    """One case at one rate against the reference (sampled on `finest_hz`'s half steps)."""
    model = case.model()
    n = round(case.seconds * step_hz)
    stride = finest_hz // step_hz

    def truth(half_steps: int) -> State:
        return reference[half_steps * stride]

    best = math.inf
    for _ in range(COST_REPEATS):
        world = coupled_world(case, step_hz)
        physics = PhysicsSystem(world)
        start = time.perf_counter()
        physics.advance(world, n)
        best = min(best, (time.perf_counter() - start) / case.seconds)
    world = coupled_world(case, step_hz)
    physics = PhysicsSystem(world)
    slop = scene_slop(world)
    ball, swing = world.ball, world.swings[0].swing
    assert ball is not None and ball.ball is not None and swing is not None
    mx, my = swing.cfg.mount

    #: (ball x, y relative to the mount, vx, vy, omega), swing angle, swing angular rate.
    Bodies = tuple[tuple[float, float, float, float, float], float, float]

    def bodies() -> Bodies:
        p, b = ball.transform.pose, ball.ball
        assert b is not None and swing is not None
        return (p.x - mx, p.y - my, b.velocity[0], b.velocity[1], b.omega), swing.angle, swing.omega

    def energy(before: Bodies, after: Bodies) -> float:
        (x, y, *_), phi, _ = after
        vx, vy, w = ((before[0][i] + after[0][i]) / 2 for i in (2, 3, 4))
        omega = (before[2] + after[2]) / 2
        return model.body_energy((x, y, vx, vy, w), phi, omega)

    stepper = first_order(model, case.initial(), 1.0 / step_hz, n)
    previous = bodies()
    e0 = model.body_energy(previous[0], previous[1], previous[2])
    release = model.release_energy(math.radians(case.release), case.start)
    pos = step_pos = lag_pos = ang = step_ang = lag_ang = drift = sink = 0.0
    window = n
    for k in range(1, n + 1):
        if abs(truth(2 * k)[1]) >= case.flat:
            window = k - 1
            break
        physics.advance(world, 1)
        now = bodies()
        (x, y, *_), phi, _ = now
        s, height = model.on_board(phi, x, y)
        exact, half = truth(2 * k), truth(2 * k - 1)
        pos = max(pos, abs(s - exact[1]))
        ang = max(ang, abs(phi - exact[0]))
        lag_pos = max(lag_pos, abs(s - half[1]))
        lag_ang = max(lag_ang, abs(phi - half[0]))
        step_pos = max(step_pos, abs(stepper[k - 1][1] - exact[1]))
        step_ang = max(step_ang, abs(stepper[k - 1][0] - exact[0]))
        sink = max(sink, model.lift - height)
        if k <= step_hz:
            drift = max(drift, abs(energy(previous, now) - e0) / release)
        previous = now
    return CoupledRow(
        case=case.name,
        step_hz=step_hz,
        cost=best,
        window=window / step_hz,
        position_mm=pos * 1e3,
        stepper_position_mm=step_pos * 1e3,
        lagless_position_mm=lag_pos * 1e3,
        angle_deg=math.degrees(ang),
        stepper_angle_deg=math.degrees(step_ang),
        lagless_angle_deg=math.degrees(lag_ang),
        energy_drift=drift,
        sink_um=sink * 1e6,
        slop_um=slop * 1e6,
    )


def run_coupled(quick: bool) -> list[CoupledRow]:
    cases = [replace(c, seconds=min(c.seconds, 1.0)) if quick else c for c in COUPLED_CASES]
    finest = math.lcm(*RATES)
    rows = []
    for case in cases:
        reference = coupled_reference(case, finest)
        rows += [measure_coupled(case, hz, reference, finest) for hz in RATES]
    return rows


def run_bench(cfg: SceneConfig, quick: bool) -> list[Row]:
    cost_seconds = 10.0 if quick else 60.0
    swing_seconds = 60.0 if quick else 600.0
    reference = measure_arrival(with_rate(cfg, REFERENCE_HZ, 20))
    swings = {hz: measure_swing(hz, swing_seconds) for hz in RATES}  # no contacts: iteration-free
    rows = []
    for hz in RATES:
        for it in ITERATIONS:
            scene = with_rate(cfg, hz, it)
            arrival = measure_arrival(scene)
            period, amplitude, energy, drift = swings[hz]
            cost, cap, top = measure_cost(scene, cost_seconds)
            rows.append(
                Row(
                    step_hz=hz,
                    iterations=it,
                    default=(hz, it) == DEFAULT,
                    cost=cost,
                    speed_cap=cap,
                    max_ball_speed=top,
                    rolling_error=measure_rolling(hz, it),
                    period_error=period,
                    amplitude_error_deg=amplitude,
                    energy_error=energy,
                    energy_drift=drift,
                    arrival=arrival,
                    arrival_error=(
                        abs(arrival - reference)
                        if arrival is not None and reference is not None
                        else None
                    ),
                )
            )
    return rows


def markdown(
    rows: list[Row], note: str, coupled: list[CoupledRow] | None = None, coupled_note: str = ""
) -> str:
    lines = [note, ""]
    lines += report.markdown_table(Row, rows, bold=lambda r: r.default)
    if coupled:
        rates = sorted({r.step_hz for r in coupled})
        lines += ["", coupled_note, ""]
        summary = [SummaryRow.of(coupled, hz) for hz in rates]
        lines += report.markdown_table(SummaryRow, summary, bold=lambda r: r.step_hz == DEFAULT[0])
        lines += [""]
        lines += report.markdown_table(CoupledRow, coupled, bold=lambda r: r.is_default)
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    out_dir = Path(args.out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"--out-dir: cannot create {out_dir} ({exc.strerror})") from None
    cfg = load_scene(args.config)
    started = time.perf_counter()
    rows = run_bench(cfg, bool(args.quick))
    coupled_started = time.perf_counter()
    coupled = run_coupled(bool(args.quick))
    coupled_took = time.perf_counter() - coupled_started
    swing_s = 60 if args.quick else 600
    note = (
        f"Physics bench{' (quick)' if args.quick else ''}: scene {Path(args.config).name}; "
        f"cost = wall s per simulated s of that scene (best of {COST_REPEATS}); rolling at "
        f"{ROLL_DEG:g} deg; free swing released at {RELEASE_DEG:g} deg for {swing_s} s "
        f"(iteration-free: no contacts); arrival at the last board vs {REFERENCE_HZ} Hz / "
        f"20 it reference. "
        f"Took {time.perf_counter() - started:.0f} s."
    )
    coupled_note = (
        f"Coupled cases{' (quick: 1 s each)' if args.quick else ''}: a ball released at rest "
        "on a pendulum board released at rest (undamped, undriven, elasticity 0), against the "
        "Lagrangian reference over the time its contact stays on the board's flat top; the "
        "positions-first stepper has exact contact; lagless = against the reference half a "
        "step earlier; energy drift over the first second as % of the release energy; cost "
        f"best of {COST_REPEATS}. Took {coupled_took:.0f} s."
    )
    report.write_csv(out_dir / "physics.csv", Row, rows)
    report.write_csv(out_dir / "physics_coupled.csv", CoupledRow, coupled)
    table = markdown(rows, note, coupled, coupled_note)
    (out_dir / "physics.md").write_text(table, encoding="utf-8")
    print(table, end="")
    return 0
