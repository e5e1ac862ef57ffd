"""`swingball sweep`: run a scene over a grid of parameters, headless, and map where the
physics holds.

Every combination of the `--vary` values is one run of `--seconds` (no GL: the physics
alone); each reports whether the ball crossed and when, energy drift (in a scene that
conserves energy), the deepest sink into a board, tunnelling events, its error against
the same run at 4x the step rate, and its wall time (game/sweep/run.py). Runs go to a
process pool over every core, or to a Dask cluster with --scheduler; rows stream into
DIR/sweep.csv as runs finish, so an interrupted sweep keeps them and --resume completes it.
At the end: DIR/sweep.md (summary) and DIR/sweep.png (the --measure over the grid).
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import importlib.util
import os
import sys
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

from game.commands import add_options, float_option, number, value
from game.commands.progress import Progress
from game.config import load_scene
from game.config.writer import atomic_write
from game.errors import UserError
from game.sweep import execute, grid, results
from game.sweep.run import Point, Task

#: Longest run accepted (simulated seconds): an hour.
MAX_SECONDS = 3600.0
#: Runs past which a sweep needs --yes (unless --max-runs says otherwise).
MAX_RUNS = 1000
STEP_KEY = "simulation.step_hz"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_options(
        parser,
        vary=value(
            "KEY=SPEC",
            "a scene key and its values: LO:HI:N, LO:HI:N:log or a,b,c "
            "(e.g. simulation.step_hz=60:960:5:log, swing[2].rod_length=0.8:1.6:9); repeat "
            "for more keys: every combination runs",
            action="append",
            required=True,
        ),
        seconds=value("S", "simulated seconds per run", type=float, required=True),
        out=value("DIR", "folder for the results", required=True),
        workers=value("N", "processes to run in (default: every core; 1: this process)", type=int),
        scheduler=value("ADDRESS", "hand the runs to a Dask scheduler (tcp://host:8786)"),
        resume="complete the interrupted sweep in --out",
        yes="run a grid of more than --max-runs runs",
        max_runs=value(
            "N", f"runs past which --yes is needed (default {MAX_RUNS})", type=int, default=MAX_RUNS
        ),
        measure={
            "choices": results.PLOTTABLE,
            "default": "ref_rms_error_mm",
            "help": "what the picture and the summary's grid show (default ref_rms_error_mm)",
        },
        no_reference="skip the run at 4x the step rate (each run then costs a fifth as much)",
        sink_limit=float_option(
            1.0,
            "MM",
            "a run whose ball sinks deeper into a board in a lasting contact is broken "
            "(default 1 mm)",
        ),
        energy_limit=float_option(
            0.01,
            "F",
            "a conservative scene whose energy drifts by more than this fraction is "
            "broken (default 0.01)",
        ),
        no_picture="write no sweep.png",
    )


def plan(args: argparse.Namespace) -> tuple[list[grid.Axis], list[Task], dict[str, Any]]:
    """Everything checked before anything starts: the axes, the tasks, the manifest."""
    seconds = number("--seconds", args.seconds, high=MAX_SECONDS)
    sink_limit = number("--sink-limit", args.sink_limit) * 1e-3
    energy_limit = number("--energy-limit", args.energy_limit)
    if args.workers is not None:
        number("--workers", args.workers, 1, above=False)
    number("--max-runs", args.max_runs, 1, above=False)
    if not args.no_picture and importlib.util.find_spec("matplotlib") is None:
        raise UserError(
            "the picture needs matplotlib: pip install 'swingball[plot]', or give --no-picture"
        )
    source = Path(args.config).expanduser().resolve()
    scene = load_scene(source)
    most = None if args.yes else args.max_runs
    axes = [grid.parse_vary(v, scene, most) for v in args.vary]
    grid.check_axes(axes)
    n = grid.count(axes)
    if n > args.max_runs and not args.yes:
        raise UserError(
            f"--vary: the grid is {n} runs, more than --max-runs {args.max_runs}; "
            "add --yes to run them all"
        )
    reference = not args.no_reference
    groups: dict[tuple[float, ...], list[Point]] = defaultdict(list)
    keys = [a.key for a in axes]
    grid.check_points(scene, axes, source)
    for index, values in enumerate(grid.points(axes)):
        others = tuple(v for k, v in zip(keys, values, strict=True) if k != STEP_KEY)
        groups[others].append(Point(index, grid.apply(scene, axes, values)))
    tasks = [Task(tuple(g), seconds, reference, sink_limit, energy_limit) for g in groups.values()]
    identity = {
        "scene": str(source),
        "scene_sha256": hashlib.sha256(source.read_bytes()).hexdigest(),
        "vary": [{"key": a.key, "values": list(a.values)} for a in axes],
        "seconds": seconds,
        "reference": reference,
        "limits": {"sink_mm": float(args.sink_limit), "energy": energy_limit},
    }
    return axes, tasks, identity


def run(args: argparse.Namespace) -> int:
    axes, tasks, identity = plan(args)
    client = execute.connect(args.scheduler) if args.scheduler else None
    out = Path(args.out)
    results.prepare_folder(out, identity, bool(args.resume))
    with results.hold(out):
        keys = [a.key for a in axes]
        header = ["run", *keys, *results.MEASURES]
        values = grid.points(axes)
        done = results.read_done(out, header) if args.resume else {}
        todo = [
            dataclasses.replace(task, points=missing)
            for task in tasks
            if (missing := tuple(p for p in task.points if p.index not in done))
        ]
        total = len(values)
        workers = args.workers or os.cpu_count() or 1
        load_before = _load()
        started = time.perf_counter()
        cost_of = {t.points[0].index: execute.cost(t) for t in todo}
        stream = results.Stream(out / results.CSV_NAME, header)
        progress = Progress(total, "runs", sum(cost_of.values()), len(done))
        progress.show()

        def finished(rows: list[dict[str, Any]]) -> None:
            for row in rows:
                index = int(row["run"])
                cells = [str(index), *(repr(float(v)) for v in values[index])]
                cells += [results.cell(row.get(m)) for m in results.MEASURES]
                stream.write(cells)
                done[index] = cells
            progress.add(len(rows), cost_of[int(rows[0]["run"])])

        try:
            if client is not None:
                execute.run_dask(todo, client, finished)
            else:
                execute.run_pool(todo, workers, finished)
        except KeyboardInterrupt:
            progress.finish()
            print(
                f"swingball: interrupted: {len(done)} of {total} runs kept in "
                f"{out / results.CSV_NAME}; run again with --resume to complete it",
                file=sys.stderr,
            )
            return 130
        finally:
            stream.close()
        took = time.perf_counter() - started
        results.write_rows(out / results.CSV_NAME, header, [done[i] for i in sorted(done)])
        table = results.read_table(out, keys)
        used = max(1, min(workers, len(todo)))
        where = (
            f"Dask scheduler {args.scheduler}"
            if args.scheduler
            else ("1 process" if used == 1 else f"{used} processes")
        )
        varied = "; ".join(f"{a.key} = " + ", ".join(f"{v:g}" for v in a.values) for a in axes)
        scene = Path(args.config).name
        note = (
            f"Scene {scene}, {args.seconds:g} s simulated per run; varied: {varied}. "
            f"{sum(len(t.points) for t in todo)} runs made now in {took:.1f} s wall "
            f"on {where} (load average {load_before} before, {_load()} after)"
            + (
                "; no reference runs"
                if args.no_reference
                else "; each against the same run at 4x its step rate"
            )
            + f". Broken: NaN, tunnelling, sink over {args.sink_limit:g} mm in a "
            f"lasting contact, or energy drift over {args.energy_limit:g}."
        )
        atomic_write(out / results.SUMMARY_NAME, results.summary(table, args.measure, note))
        if not args.no_picture:
            path = out / results.PICTURE_NAME
            results.picture(table, args.measure, path, f"{scene}: {args.measure}")
        print(f"sweep: {total} runs in {out}; {took:.1f} s wall", file=sys.stderr)
        return 0


def _load() -> str:
    try:
        return " ".join(f"{v:.2f}" for v in os.getloadavg())
    except OSError:
        return "unknown"
