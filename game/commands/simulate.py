"""`swingball simulate`: run the physics alone (no GL) and write a sampled time series.

JSON is one object {"step_hz", "samples": [...], "summary": {...}}; CSV has one flat row per
sample. The run is T simulated seconds at the scene's step rate regardless of time_scale.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
from pathlib import Path
from typing import Any

from game.commands import MAX_SECONDS, add_options, float_option, number, value
from game.config import load_scene
from game.config.writer import atomic_write
from game.errors import UserError
from game.systems.physics import PhysicsSystem, total_energy
from game.world import World, build_world

FORMATS = ("json", "csv")
#: A sample's ball keys, in the JSON's and the CSV's order.
BALL_KEYS = ("x", "y", "angle", "vx", "vy", "omega")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_options(
        parser,
        seconds=value("T", "simulated seconds to run", type=float, required=True),
        sample_hz=float_option(
            60.0, "H", "samples per simulated second (default 60, at most step_hz)"
        ),
        format={
            "choices": FORMATS,
            "help": "output format (default: csv for an --out FILE.csv, else json)",
        },
        out=value("FILE", "output file (default: standard output)", default="-"),
    )


def run(args: argparse.Namespace) -> int:
    seconds = number("--seconds", args.seconds, high=MAX_SECONDS)
    sample_hz = number("--sample-hz", args.sample_hz)
    out = None if args.out == "-" else Path(args.out)
    if out is not None and not out.parent.is_dir():
        raise UserError(f"--out: found {args.out}, expected a file in an existing folder")
    named = None if out is None else out.suffix.lower().lstrip(".")
    form = args.format or ("csv" if named == "csv" else "json")
    if named in FORMATS and named != form:
        raise UserError(
            f"--format {form}: found --out {args.out}, a .{named} name; expected a "
            f".{form} name (or --format {named})"
        )
    world = build_world(load_scene(args.config))
    step_hz = world.simulation.step_hz
    if sample_hz > step_hz:
        raise UserError(
            f"--sample-hz: found {args.sample_hz:g}, expected at most the scene's "
            f"step_hz ({step_hz:g})"
        )
    samples, summary = simulate(world, PhysicsSystem(world), seconds, sample_hz)
    if form == "json":
        run = {"step_hz": step_hz, "samples": samples, "summary": summary}
        text = json.dumps(run, allow_nan=False) + "\n"
    else:
        text = to_csv(samples)
    if out is None:
        sys.stdout.write(text)
    else:
        try:
            atomic_write(out, text)
        except OSError as exc:
            raise UserError(f"--out: cannot write {out} ({exc.strerror})") from None
    return 0


def simulate(
    world: World, physics: PhysicsSystem, seconds: float, sample_hz: float
) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """Step `seconds` of simulated time, sampling at (about) `sample_hz`, from t = 0."""
    step_hz = world.simulation.step_hz
    total = round(seconds * step_hz)
    samples = [sample(world)]
    done, index = 0, 1
    while done < total:
        # The sample instant index / sample_hz, rounded to the nearest step.
        # (Capped before rounding: a tiny --sample-hz makes it too big for an int.)
        target = min(total, max(done + 1, round(min(index * step_hz / sample_hz, total))))
        physics.advance(world, target - done)
        done = target
        index += 1
        samples.append(sample(world))
    return samples, summary_of(world, physics)


def sample(world: World) -> dict[str, Any]:
    """One sample: time, the ball (or None), every swing's angle and omega, energy.

    Angles are degrees (a swing's from hanging straight down, a fixed board's its tilt),
    angular velocities rad/s, lengths m, energy J.
    """
    ball = None
    entity = world.ball
    if entity is not None and entity.ball is not None:
        pose, b = entity.transform.pose, entity.ball
        values = (pose.x, pose.y, math.degrees(pose.angle), *b.velocity, b.omega)
        ball = dict(zip(BALL_KEYS, values, strict=True))
    moving = [(s.angle, s.omega) if s.is_pendulum else (s.tilt, 0.0) for s in world.swing_bodies]
    swings = [{"angle": math.degrees(angle), "omega": omega} for angle, omega in moving]
    return {"t": world.clock.time, "ball": ball, "swings": swings, "energy": total_energy(world)}


def summary_of(world: World, physics: PhysicsSystem) -> dict[str, Any]:
    """Run counts and limits at the end of a simulation."""
    stats = world.stats
    ended = stats.runs_started - (0 if physics.run_finished else 1)
    return {
        "runs_started": stats.runs_started,
        "runs_finished": stats.runs_finished,
        "respawns": stats.respawns,
        "arrival_rate": stats.runs_finished / ended if ended > 0 else None,
        "respawn_reasons": physics.respawn_reasons,
        "max_ball_speed": stats.max_ball_speed,
        "speed_limit": physics.speed_limit if math.isfinite(physics.speed_limit) else None,
        "dropped_time": world.clock.dropped_time,
        "steps": world.clock.steps,
        "time": world.clock.time,
    }


def to_csv(samples: list[dict[str, Any]]) -> str:
    """Flat columns: t, ball_*, swing<i>_angle, swing<i>_omega, energy (empty: no ball)."""
    rows = [_columns(s) for s in samples]
    cells = (["" if v is None else repr(v) for v in row.values()] for row in rows)
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerows([rows[0], *cells])  # the header first
    return buffer.getvalue()


def _columns(sample: dict[str, Any]) -> dict[str, Any]:
    """One sample's cells by column name, in the CSV's order (None where there is no ball)."""
    ball = sample["ball"] or dict.fromkeys(BALL_KEYS)
    cells = {"t": sample["t"], **{f"ball_{k}": v for k, v in ball.items()}}
    for i, swing in enumerate(sample["swings"]):
        cells.update({f"swing{i}_{k}": v for k, v in swing.items()})
    return {**cells, "energy": sample["energy"]}
