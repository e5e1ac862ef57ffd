"""App soak: the scripted headless run of tests/reliability/app_soak.py for 20,000 frames
(lights added and removed every 50 frames, textures swapped, resizes, camera moves).

    python tools/soak_app.py [--frames 20000]

Prints the figures: frames, live GL objects at the end of the first and last cycles (by
kind), resident memory then, median frame time of the first and last 1,000 frames, and the
GL errors seen; exits 1 if any GL error was raised or any count grew.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "reliability"))

import pyglet  # noqa: E402

pyglet.options["headless"] = True

import tempfile  # noqa: E402

from app_soak import CYCLE, WINDOW, Checkpoint, run_soak  # noqa: E402


def _kinds(c: Checkpoint) -> str:
    return ", ".join(f"{k} {v}" for k, v in sorted(c.by_kind.items()))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=20_000)
    args = parser.parse_args(argv)

    def progress(c: Checkpoint) -> None:
        if c.frame % (10 * CYCLE) == 0:
            print(f"  frame {c.frame}: {c.gl_objects} GL objects, {c.rss_mb:.1f} MiB",
                  flush=True)

    with tempfile.TemporaryDirectory() as folder:
        r = run_soak(args.frames, Path(folder), progress)
    first, last = r.checkpoints[0], r.checkpoints[-1]
    window = min(1000, r.frames // 2)
    grew = {k: (first.by_kind.get(k, 0), v) for k, v in last.by_kind.items()
            if k != "VertexArray" and v != first.by_kind.get(k, 0)}
    vao_ok = all(c.by_kind.get("VertexArray", 0) <= c.vao_bound for c in r.checkpoints)
    rss = [c.rss_mb for c in r.checkpoints]
    print(f"frames: {r.frames} at {WINDOW[0]}x{WINDOW[1]} headless in {r.wall:.0f} s "
          f"(cycle {CYCLE} frames, up to {r.max_lights} lights)")
    print(f"live GL objects after the first cycle (frame {first.frame}): {first.gl_objects} "
          f"({_kinds(first)})")
    print(f"live GL objects after the last cycle (frame {last.frame}): {last.gl_objects} "
          f"({_kinds(last)}; vertex-array bound {last.vao_bound})")
    print(f"resident memory: {first.rss_mb:.1f} MiB after the first cycle, {last.rss_mb:.1f} "
          f"MiB after the last (min {min(rss):.1f}, max {max(rss):.1f})")
    tail = r.frames - window
    print(f"median frame time (wall / CPU): first {window} frames "
          f"{r.median_ms(0, window):.2f} / {r.median_ms(0, window, cpu=True):.2f} ms, last "
          f"{window} frames {r.median_ms(tail, r.frames):.2f} / "
          f"{r.median_ms(tail, r.frames, cpu=True):.2f} ms")
    print(f"GL errors: {len(r.gl_errors)}" + (f" (first: {r.gl_errors[0]})" if r.gl_errors
                                                else ""))
    ok = not r.gl_errors and not grew and vao_ok
    if grew:
        print(f"grew: {grew}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
