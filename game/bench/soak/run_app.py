"""App soak: the scripted headless run of game/bench/soak/app.py for 20,000 frames
(lights added and removed every 50 frames, textures swapped, resizes, camera moves).

    python -m game.bench.soak.run_app [--frames 20000]

Prints the figures: frames, live GL objects at the end of the first and last cycles (by
kind), resident memory then, median frame time of the first and last 1,000 frames, and the
GL errors seen; exits 1 if any GL error was raised or any count grew.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pyglet

REAL = os.environ.get("SWINGBALL_SOAK_REAL") == "1"
pyglet.options["headless"] = not REAL

from game.bench.soak.app import CYCLE, WINDOW, Checkpoint, run_soak  # noqa: E402


def _kinds(c: Checkpoint) -> str:
    return ", ".join(f"{k} {v}" for k, v in sorted(c.by_kind.items()))


def _trend(points: list[Checkpoint]) -> float:
    """Least-squares slope of resident memory, MiB per 10,000 frames."""
    frames = [c.frame for c in points]
    rss = [c.rss_mb for c in points]
    mean_f, mean_r = sum(frames) / len(frames), sum(rss) / len(rss)
    var = sum((f - mean_f) ** 2 for f in frames) or 1.0
    return 10_000 * sum((f - mean_f) * (m - mean_r) for f, m in zip(frames, rss, strict=True)) / var


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=20_000)
    parser.add_argument(
        "--xvfb", action="store_true", help="run in a real window on a private Xvfb, really resized"
    )
    args = parser.parse_args(argv)
    if args.xvfb:
        return _under_xvfb(argv or sys.argv[1:])

    def progress(c: Checkpoint) -> None:
        if c.frame % (10 * CYCLE) == 0:
            print(f"  frame {c.frame}: {c.gl_objects} GL objects, {c.rss_mb:.1f} MiB", flush=True)

    with tempfile.TemporaryDirectory() as folder:
        r = run_soak(args.frames, Path(folder), progress, real_window=REAL)
    first, last = r.checkpoints[0], r.checkpoints[-1]
    window = min(1000, r.frames // 2)
    grew = {
        k: (first.by_kind.get(k, 0), v)
        for k, v in last.by_kind.items()
        if k != "VertexArray" and v != first.by_kind.get(k, 0)
    }
    vao_ok = all(c.by_kind.get("VertexArray", 0) <= c.vao_bound for c in r.checkpoints)
    rss = [c.rss_mb for c in r.checkpoints]
    kind = "in a real window on Xvfb" if REAL else "headless"
    print(
        f"frames: {r.frames} at {WINDOW[0]}x{WINDOW[1]} {kind} in {r.wall:.0f} s "
        f"(cycle {CYCLE} frames, up to {r.max_lights} lights)"
    )
    print(
        f"live GL objects after the first cycle (frame {first.frame}): {first.gl_objects} "
        f"({_kinds(first)})"
    )
    print(
        f"live GL objects after the last cycle (frame {last.frame}): {last.gl_objects} "
        f"({_kinds(last)}; vertex-array bound {last.vao_bound})"
    )
    half = r.checkpoints[len(r.checkpoints) // 2 :]
    print(
        f"resident memory: {first.rss_mb:.1f} MiB after the first cycle, {last.rss_mb:.1f} "
        f"MiB after the last (min {min(rss):.1f}, max {max(rss):.1f} over {len(rss)} cycle "
        f"ends); least-squares trend per 10,000 frames: {_trend(r.checkpoints):+.2f} MiB "
        f"over the run, {_trend(half):+.2f} MiB over its second half"
    )
    tail = r.frames - window
    print(
        f"median frame time (wall / CPU): first {window} frames "
        f"{r.median_ms(0, window):.2f} / {r.median_ms(0, window, cpu=True):.2f} ms, last "
        f"{window} frames {r.median_ms(tail, r.frames):.2f} / "
        f"{r.median_ms(tail, r.frames, cpu=True):.2f} ms"
    )
    sizes = ", ".join(f"{w}x{h}" for w, h in sorted(r.sizes))
    print(f"drawn at framebuffer sizes: {sizes}")
    print(f"GL errors: {len(r.gl_errors)}" + (f" (first: {r.gl_errors[0]})" if r.gl_errors else ""))
    ok = not r.gl_errors and not grew and vao_ok
    if grew:
        print(f"grew: {grew}")
    return 0 if ok else 1


def _under_xvfb(argv: list[str]) -> int:
    """Start a private Xvfb, rerun this script on it with a real window, stop the server."""
    number = next(n for n in range(150, 200) if not Path(f"/tmp/.X{n}-lock").exists())
    server = subprocess.Popen(
        ["Xvfb", f":{number}", "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 10
        while not Path(f"/tmp/.X11-unix/X{number}").exists():
            if server.poll() is not None or time.monotonic() > deadline:
                print("soak_app: Xvfb did not start", file=sys.stderr)
                return 1
            time.sleep(0.05)
        env = dict(os.environ, DISPLAY=f":{number}", SWINGBALL_SOAK_REAL="1")
        rest = [a for a in argv if a != "--xvfb"]
        return subprocess.call([sys.executable, "-m", __spec__.name, *rest], env=env)
    finally:
        server.terminate()
        server.wait(timeout=10)


if __name__ == "__main__":
    raise SystemExit(main())
