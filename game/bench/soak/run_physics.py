"""Physics soak: every extreme-config case of game/bench/soak/physics.py for an hour
simulated (every step checked for tunnelling; NaN, energy and bounds every 0.25 s).

    python -m game.bench.soak.run_physics [--seconds 3600] [--case NAME ...]

Prints one Markdown table row per case as it finishes; exits 1 if any case failed.
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path

from game.bench.soak.physics import BY_NAME, CASES, Result, run_case  # noqa: E402

HEADER = (
    "| case | simulated s | steps | wall s | runs finished / started | max ball speed "
    "(limit) m/s | energy J: first minute max / run max | dropped s | tunnels | "
    "outcome |\n|---|---|---|---|---|---|---|---|---|---|"
)


def row(r: Result) -> str:
    outcome = "ok" if r.ok else "FAIL: " + "; ".join(r.failures[:2])
    s = r.summary
    limit = math.inf if s["speed_limit"] is None else s["speed_limit"]
    return (
        f"| {r.case} | {s['time']:.0f} | {s['steps']:,} | {r.wall:.0f} | "
        f"{s['runs_finished']} / {s['runs_started']} | {s['max_ball_speed']:.2f} "
        f"({limit:.1f}) | {r.energy_reference:.2f} / {r.energy_max:.2f} | "
        f"{s['dropped_time']:.0f} | {r.tunnels} | {outcome} |"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--seconds",
        type=float,
        default=3600.0,
        help="simulated seconds per case (default: an hour)",
    )
    parser.add_argument(
        "--case",
        action="append",
        choices=sorted(BY_NAME),
        default=None,
        help="run only this case (repeatable)",
    )
    args = parser.parse_args(argv)
    cases = [BY_NAME[n] for n in args.case] if args.case else CASES
    print(HEADER, flush=True)
    failed = 0
    with tempfile.TemporaryDirectory() as folder:
        for case in cases:
            result = run_case(case, args.seconds, Path(folder))
            failed += not result.ok
            print(row(result), flush=True)
    print(
        f"{len(cases) - failed} of {len(cases)} cases ran {args.seconds:g} s simulated "
        "without NaN, explosion, leaving the scene or tunnelling"
    )
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
