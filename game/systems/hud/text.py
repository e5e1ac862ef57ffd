"""What the HUD says: plain strings built from the world and the frame timings (no pyglet).

Values are written with their parameter's name and format (`game.config.schema.PARAMS`), the
same ones the edits' messages and the panel use.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from game.config.schema import MATERIAL_TERMS, MAX_LIGHTS, PARAMS
from game.world import state
from game.world.components import BLOCKED_AFTER, Target
from game.world.edits import light_angles
from game.world.selection import Refused, describe, selected_materials
from game.world.world import World

_TIME = PARAMS["simulation.time_scale"]
_BALL_SPEED = PARAMS["simulation.ball_speed"]
#: The render switches the status line names when they are on.
_SWITCHES = tuple(PARAMS[f"render.{k}"] for k in ("gizmos", "physics_debug", "shadow_debug"))
_POWER = PARAMS["light.power"]
#: The parts of a frame `FrameTimes` averages.
_PARTS = ("frame", "physics", "render", "hud", "panel")


@dataclass
class FrameTimes:
    """The app's frame timings in seconds: smoothed (exponential moving averages) for the
    HUD and, with `history` set, every drawn frame's parts as measured (`play`'s medians)."""

    frame: float = 0.0
    physics: float = 0.0
    render: float = 0.0
    hud: float = 0.0
    panel: float = 0.0
    smoothing: float = 0.1
    #: The render scale of the last frame, and whether auto scaling chose it.
    scale: float = 1.0
    auto_scale: bool = False
    #: Each drawn frame's (frame, physics, render, hud, panel build, panel draw) times.
    history: list[tuple[float, ...]] | None = None

    def add(self, frame: float, stamps: Sequence[float], drawn: bool = True) -> None:
        """One frame: its wall time and the clock when its physics, world update, render,
        HUD, panel build and panel draw began and ended (t0..t5; a frame not drawn repeats
        t1). The first frame is taken as it is, later ones are averaged in."""
        t0, t1, t2, t3, t4, t5 = stamps
        k = self.smoothing if self.frame > 0 else 1.0
        for name, t in zip(_PARTS, (frame, t1 - t0, t2 - t1, t3 - t2, t5 - t3), strict=True):
            setattr(self, name, getattr(self, name) + k * (t - getattr(self, name)))
        if drawn and self.history is not None:
            self.history.append((frame, t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4))

    @property
    def fps(self) -> float:
        return 1.0 / self.frame if self.frame > 0 else 0.0


def _rgb(c: Sequence[float]) -> str:
    return "(" + ", ".join(f"{v:.2f}" for v in c) + ")"


def _ball_speed(world: World) -> float:
    ball = world.ball
    return ball.ball.speed if ball is not None and ball.ball is not None else 0.0


def short_lines(world: World, times: FrameTimes) -> list[str]:
    """The default HUD: fps, simulated time, the ball's speed; the selection, and what is
    not as the scene started (paused, slow motion, ball speed, follow off)."""
    c = world.clock
    notes = ["PAUSED"] if c.paused else []
    for p in (_TIME, _BALL_SPEED):
        if (value := getattr(world.simulation, p.key)) != p.default:
            notes.append(f"{p.name} {p.format(value)}")
    if world.config.camera.follow and not world.camera.cfg.follow:
        notes.append("follow off")
    return [
        f"{times.fps:4.0f} fps   t {c.time:6.1f} s   ball {_ball_speed(world):4.2f} m/s",
        "   ".join([f"editing {describe(world)}", *notes]),
    ]


def timing_line(world: World, times: FrameTimes) -> str:
    """fps, the frame's time split into physics / render (and the render scale) / HUD+panel,
    and simulated time."""
    ms = 1000.0
    scale = f" at {times.scale:.2f}{' auto' if times.auto_scale else ''}"
    return (
        f"{times.fps:5.1f} fps   frame {times.frame * ms:5.1f} ms   physics "
        f"{times.physics * ms:4.1f}   render {times.render * ms:5.1f}{scale}   hud "
        f"{(times.hud + times.panel) * ms:4.1f} ms   t {world.clock.time:6.1f} s   ball "
        f"{_ball_speed(world):4.2f} m/s"
    )


def state_lines(world: World) -> list[str]:
    """Simulation state, render settings, the selection and its material."""
    c, r = world.clock, world.render
    switches = "".join(f"   {p.name}" for p in _SWITCHES if state.get(world, p.path))
    cam = world.camera
    return [
        f"{'PAUSED' if c.paused else 'running'}   time "
        f"{_TIME.format(world.simulation.time_scale)}   {_BALL_SPEED.name} "
        f"{_BALL_SPEED.format(world.simulation.ball_speed)}   runs "
        f"{world.stats.runs_started}  finished {world.stats.runs_finished}  respawns "
        f"{world.stats.respawns}",
        f"{r.shading}   shadows "
        + (f"{r.shadow_map_size}px {r.pcf} taps" if r.shadows else "off")
        + switches,
        f"camera {'follows the ball' if cam.cfg.follow else 'still'}   fov {cam.cfg.fov_y:g}",
        f"editing {describe(world)}: " + _selection_values(world),
    ]


def _selection_values(world: World) -> str:
    target = world.ui.selected.target
    if target is Target.BACKGROUND:
        return f"colour {_rgb(world.scene.background)}"
    if target is Target.LIGHT:
        if not world.lights:
            return "no lights"
        light = world.lights[min(world.ui.light_index, len(world.lights) - 1)]
        return f"colour {_rgb(light.color)}  {_POWER.name} {_POWER.format(light.power)}"
    try:
        m = selected_materials(world)[0]
    except Refused as refusal:
        return refusal.message
    texture = m.texture.name if m.texture is not None else "none"
    values = "  ".join(f"{p.key} {p.format(getattr(m, p.key))}" for p in MATERIAL_TERMS)
    return f"{values}  colour {_rgb(m.color)}  texture {texture}"


def light_lines(world: World, rows: int = 4) -> list[str]:
    """The light list as a column of at most `rows` lights that scrolls with the selected one
    (so it never runs down over the scene): direction (as a vector and azimuth/elevation),
    power, colour; '>' marks the selected light. The panel lists them all."""
    count = len(world.lights)
    selected = min(max(world.ui.light_index, 0), max(count - 1, 0))
    first = min(max(selected - rows // 2, 0), max(count - rows, 0))
    last = min(first + rows, count)
    shown = f", {first}-{last - 1} shown" if count > rows else ""
    lines = [f"lights {count}/{MAX_LIGHTS}{shown}"]
    for i in range(first, last):
        light = world.lights[i]
        az, el = light_angles(light.direction)
        mark = ">" if i == world.ui.light_index else " "
        d = light.direction
        lines.append(
            f"{mark} {i:2d}  dir ({d[0]:+.2f}, {d[1]:+.2f}, {d[2]:+.2f}) "
            f"az {math.degrees(az):4.0f} el {math.degrees(el):3.0f}  "
            f"{_POWER.name} {_POWER.format(light.power)}  colour {_rgb(light.color)}"
        )
    return lines


def message_lines(world: World, now: float) -> list[str]:
    """The messages still shown; first, after BLOCKED_AFTER unfinished runs in a row that
    ended after the same board, which board the ball cannot get past."""
    lines = [m.text for m in world.ui.messages if m.until > now]
    stats = world.stats
    if stats.failed_runs < BLOCKED_AFTER:
        return lines
    where = f"the ball cannot get past swing {stats.failed_at}"
    if stats.failed_at < 0:
        where = "the ball cannot reach the first board"
    return [f"{where} ({stats.failed_runs} runs in a row): the chain is not passable there", *lines]
