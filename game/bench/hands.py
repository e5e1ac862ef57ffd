"""What the hands-on features cost, measured side by side in one process (rounds rotated).

- physics: microseconds a fixed step of the default scene, plain (plots held, so the
  sampler only counts down), with the plots' sampler writing every 4th step, and with the
  ball held on the mouse spring;
- edits: `state.snapshot` of the default scene, and the part of it the chain adds (the
  swings' layout keys and the "swings" table), plus a whole `perform("move", ...)`;
- panel (with --panel): building and drawing the panel (GL finished) with the Plots section
  open against closed, in a headless 1280x1400 window where it is all on screen, a minute
  in the plots' buffers (each line at its MAX_POINTS), llvmpipe here.

Prints one table; nothing is asserted (docs/benchmarks.md lists it).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass

from game import DEFAULT_SCENE
from game.bench import report
from game.bench.report import column
from game.config.loader import load_scene
from game.systems.physics import PhysicsSystem
from game.world import state
from game.world.build import build_world
from game.world.edits import Editor
from game.world.grab import Grab, Held
from game.world.world import World

STEPS = 2400  # 10 s of simulation a round


def _world() -> tuple[World, PhysicsSystem]:
    world = build_world(load_scene(DEFAULT_SCENE))
    return world, PhysicsSystem(world)


def physics_variants() -> dict[str, Callable[[], float]]:
    """Each variant: a fresh default scene warmed up 1 s, then timed over STEPS steps."""

    def run(setup: Callable[[World], None]) -> float:
        world, physics = _world()
        physics.advance(world, 240)
        setup(world)
        start = time.perf_counter()
        physics.advance(world, STEPS)
        return (time.perf_counter() - start) / STEPS * 1e6

    def plain(world: World) -> None:
        assert world.plots is not None
        world.plots.view.paused = True

    def sampled(world: World) -> None:
        pass

    def held(world: World) -> None:
        assert world.plots is not None
        world.plots.view.paused = True
        b = world.ball.transform.pose if world.ball else None
        assert b is not None
        Editor().perform(world, "grab", Grab(Held.BALL, 0, (0.0, 0.0), (b.x, b.y + 1.0)))

    return {
        "physics step, plots held": lambda: run(plain),
        "physics step, plots sampled": lambda: run(sampled),
        "physics step, ball held (plots held)": lambda: run(held),
    }


def edit_variants() -> dict[str, Callable[[], float]]:
    world, _ = _world()
    editor = Editor()
    n = 2000

    def timed(fn: Callable[[], object]) -> float:
        start = time.perf_counter()
        for _ in range(n):
            fn()
        return (time.perf_counter() - start) / n * 1e6

    def chain_part() -> None:
        out: dict[str, object] = {}
        for i, entity in enumerate(world.swings):
            swing = entity.swing
            assert swing is not None
            out.update((f"swing[{i}].{k}", getattr(swing.cfg, k)) for k in state.SWING_KEYS)
        state.swing_chain(world)  # the "swings" rows

    mount = world.swings[2].swing.cfg.mount if world.swings[2].swing else (0.0, 0.0)
    flip = [0.0]

    def move() -> None:
        flip[0] = 0.01 - flip[0]
        editor.perform(world, "move", (2, (mount[0] + flip[0], mount[1])))

    return {
        "state.snapshot (default scene)": lambda: timed(lambda: state.snapshot(world)),
        "  of which the chain's keys and table": lambda: timed(chain_part),
        "perform('move', ...)": lambda: timed(move),
    }


def panel_variants() -> dict[str, Callable[[], float]]:
    import pyglet

    pyglet.options["headless"] = True
    from game import DEFAULT_KEYS
    from game.app.loop import App, AppOptions
    from game.app.window import open_window
    from game.config.keys import load_key_bindings

    size = (1280, 1400)  # tall enough that the open Plots section is all on screen
    gl = open_window(size, headless=True)
    world = build_world(load_scene(DEFAULT_SCENE))
    world.ui.show_panel = True
    app = App(gl, world, load_key_bindings(DEFAULT_KEYS), AppOptions(fixed_dt=1 / 60))
    dispatch = pyglet.event.EventDispatcher.dispatch_event
    app.physics.advance(world, 240 * 60)  # a full minute in the plots' buffers
    for _ in range(3):
        app.frame()

    def toggle() -> None:
        """Click the Plots header, as a user would (a frame between events)."""
        assert app.panel is not None
        x0, y0, x1, y1 = app.panel.rects["plots:header"]
        x, y = (x0 + x1) / 2, size[1] - (y0 + y1) / 2
        for event, args in (
            ("on_mouse_motion", (x, y, 0, 0)),
            ("on_mouse_press", (x, y, 1, 0)),
            ("on_mouse_release", (x, y, 1, 0)),
        ):
            dispatch(app.window, event, *args)
            app.frame()
        for _ in range(2):
            app.frame()

    def panel(open_plots: bool) -> float:
        """Median ms of building and drawing the panel (GL finished), 30 times."""
        assert app.panel is not None
        if open_plots != ("plots:window" in app.panel.rects):
            toggle()
        assert open_plots == ("plots:window" in app.panel.rects)
        times = []
        for _ in range(30):
            app.frame()
            app.ctx.finish()
            start = time.perf_counter()
            app.panel.frame(world, 1 / 60, size, size)
            app.panel.draw(size)
            app.ctx.finish()
            times.append(time.perf_counter() - start)
        return statistics.median(times) * 1e3

    return {
        "panel build + draw ms, Plots closed": lambda: panel(False),
        "panel build + draw ms, Plots open": lambda: panel(True),
    }


def rotate(variants: dict[str, Callable[[], float]], rounds: int) -> dict[str, float]:
    best = {name: float("inf") for name in variants}
    for _ in range(rounds):
        for name, fn in variants.items():
            best[name] = min(best[name], fn())
    return best


@dataclass(frozen=True)
class Row:
    """One variant's best time, and for the physics steps its ratio to the plain step."""

    what: str = column("what")
    value: float = column("us (ms for frames)", ".2f")
    ratio: float | None = column("ratio", ".3f", suffix="x", missing="")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--panel", action="store_true", help="also time the panel (needs GL)")
    args = parser.parse_args(argv)
    rows: list[Row] = []
    phys = rotate(physics_variants(), args.rounds)
    base = phys["physics step, plots held"]
    for name, value in phys.items():
        rows.append(Row(name, value, value / base))
    for name, value in rotate(edit_variants(), args.rounds).items():
        rows.append(Row(name, value, None))
    if args.panel:
        for name, value in rotate(panel_variants(), args.rounds).items():
            rows.append(Row(name, value, None))
    print(f"best of {args.rounds} rotated rounds")
    print("\n".join(report.markdown_table(Row, rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
