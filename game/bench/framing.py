"""What the follow camera and the HUD's backdrops cost, and what the new framing costs the
renderer: figures measured side by side, in rotation, in one process.

    python -m game.bench.framing [--frames N]

1. The camera rig (`game.world.rig.update`) over a minute of the default scene at 60 frames
   a second: median and 99th percentile microseconds a frame.
2. The HUD (update + draw, then `ctx.finish()` so llvmpipe's rasterising counts) in a
   headless 1280x720 window, with the backdrops drawn and without, short and long HUD.
3. The 3D frame (`RenderSystem.update` + `ctx.finish()`) 1.5 s in: the default scene seen
   by its follow camera, the same seen by the old fixed camera (the whole chain small in
   the frame), and the scene as it was (that camera, a 10 x 3 m floor, the old lights).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from dataclasses import replace

import pyglet

pyglet.options["headless"] = True

from game import DEFAULT_KEYS, DEFAULT_SCENE  # noqa: E402
from game.config.loader import load_scene  # noqa: E402
from game.config.schema import CameraConfig  # noqa: E402
from game.systems.physics import PhysicsSystem  # noqa: E402
from game.world import rig  # noqa: E402
from game.world.build import build_world  # noqa: E402
from game.world.components import Camera, HudMode  # noqa: E402

SIZE = (1280, 720)
#: The camera the default scene had before the follow camera: the whole chain, small.
OLD_CAMERA = Camera.placed(CameraConfig((-0.5, 2.2, 7.2), (-0.5, 1.6, 0.0), 45.0))
#: ... and its floor (10 x 3 m at y = 0) and light directions.
OLD_FLOOR_Y, OLD_FLOOR_SIZE = 0.0, (10.0, 3.0)
OLD_LIGHTS = ((-0.35, -1.0, -0.2), (0.5, -0.8, -0.4))


def _ms(samples: list[float]) -> str:
    return f"{statistics.median(samples):6.2f}"


def bench_rig() -> None:
    world = build_world(load_scene(DEFAULT_SCENE))
    physics = PhysicsSystem(world)
    costs = []
    for _ in range(3600):
        physics.update(world, 1 / 60)
        start = time.perf_counter()
        rig.update(world, 1 / 60, SIZE[0] / SIZE[1])
        costs.append((time.perf_counter() - start) * 1e6)
    costs.sort()
    print(
        f"camera rig: median {statistics.median(costs):.1f} us, 99th percentile "
        f"{costs[int(0.99 * len(costs))]:.1f} us a frame (3600 frames)"
    )


def _nothing(self: object) -> None:
    """A backdrop that is not drawn."""


def bench_hud(frames: int) -> None:
    from game.app.loop import App, AppOptions
    from game.app.window import open_window
    from game.config.keys import load_key_bindings
    from game.systems.hud import overlay

    app = App(
        open_window(SIZE, headless=True),
        build_world(load_scene(DEFAULT_SCENE)),
        load_key_bindings(DEFAULT_KEYS),
        AppOptions(fixed_dt=1 / 60, panel=False, messages=["F1, H: help", "a message"]),
    )
    app.start()
    app.world.clock.paused = True
    hud, ctx, world = app.hud, app.ctx, app.world
    draw_back = overlay._Block.draw_back
    results: dict[str, list[float]] = {}
    for _ in range(frames):
        for mode in (HudMode.SHORT, HudMode.LONG):
            for backdrops in (True, False):
                world.ui.hud = mode
                swap = draw_back if backdrops else _nothing
                overlay._Block.draw_back = swap  # type: ignore[method-assign]
                app.frame()  # a whole frame, then the HUD alone again, timed
                ctx.finish()
                start = time.perf_counter()
                hud.update(world, app.times, app.clock(), app.view_rect())
                hud.draw(world)
                ctx.finish()
                name = f"{mode.value} HUD, backdrops {'on' if backdrops else 'off'}"
                results.setdefault(name, []).append((time.perf_counter() - start) * 1e3)
    overlay._Block.draw_back = draw_back  # type: ignore[method-assign]
    for name, samples in results.items():
        print(f"{name:28s}: {_ms(samples)} ms (median of {len(samples)})")
    app.release()
    app.gl.close()


def bench_render(frames: int) -> None:
    from game.commands.render import Director
    from game.systems.render import RenderSystem, create_headless

    ctx, fbo = create_headless(SIZE)
    renderer = RenderSystem(ctx)
    scene = load_scene(DEFAULT_SCENE)
    assert scene.floor is not None
    before = replace(
        scene,
        floor=replace(scene.floor, y=OLD_FLOOR_Y, size=OLD_FLOOR_SIZE),
        lights=tuple(
            replace(lt, direction=d) for lt, d in zip(scene.lights, OLD_LIGHTS, strict=True)
        ),
    )
    worlds = {}
    for name, cfg, camera in (
        ("follow camera", scene, None),
        ("old fixed camera", scene, OLD_CAMERA),
        ("scene as it was", before, OLD_CAMERA),
    ):
        world = build_world(cfg)
        Director(world, SIZE[0] / SIZE[1]).advance(1.5)
        if camera is not None:
            world.camera = replace(camera)
        worlds[name] = world
    results: dict[str, list[float]] = {name: [] for name in worlds}
    for _ in range(frames):
        for name, world in worlds.items():
            ctx.finish()
            start = time.perf_counter()
            renderer.update(world, fbo, (0, 0, *SIZE))
            ctx.finish()
            results[name].append((time.perf_counter() - start) * 1e3)
    medians = {name: statistics.median(v) for name, v in results.items()}
    for name, samples in results.items():
        print(f"3D frame, {name:17s}: {_ms(samples)} ms (median of {len(samples)})")
    base = medians["scene as it was"]
    print(
        "ratio to the scene as it was: "
        + ", ".join(f"{name} {m / base:.2f}" for name, m in medians.items())
    )
    renderer.release()
    fbo.release()
    ctx.release()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=40, help="samples per variant")
    args = parser.parse_args(argv)
    print(f"load average {os.getloadavg()[0]:.1f} (2 cores)")
    bench_render(args.frames)
    bench_rig()
    bench_hud(args.frames)  # last: pyglet's GL objects go with its own context at exit
    return 0


if __name__ == "__main__":
    sys.exit(main())
