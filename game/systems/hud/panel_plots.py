"""The panel's Plots section: live ImPlot plots of the physics' ring buffers.

Ball speed; the energy of the ball, of each swing and the total; the swings' angles; over
the last 10-60 s, held still with "hold" (the physics then leaves the buffers alone). Under
them, the selected swing's period measured from its angle's zero crossings beside the exact
period of a pendulum swinging as far as it does now. The data are `World.plots`
(`game.world.plots.PlotBuffer`), which the physics fills; nothing is simulated here. At most
`MAX_POINTS` points a line are drawn (every n-th sample of a long window), about one a
pixel of the plot's width. With "frame profile" ticked, the app profiles its frames and the
last ones are drawn under the plots, stacked by section (passes, physics, HUD, panel;
`game.systems.render.profile`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui, implot

from game.systems.hud.widgets import Widgets
from game.world import plots
from game.world.components import Target
from game.world.world import World

if TYPE_CHECKING:
    from game.systems.render.profile import FrameProfile

#: The plots are about 250 px wide: more points than that a line draw nothing more (and
#: each costs vertices: 600 a line made the open section 20,700 vertices, 14 ms on llvmpipe).
MAX_POINTS = 250
#: Pixels of a plot, and more for a legend (one or two rows of names under it).
PLOT_HEIGHT = 120
LEGEND_HEIGHT = 36
#: The frame profile stacks its largest sections (the rest summed), a legend row each.
PROFILE_STACKED = 6
PROFILE_LEGEND_ROW = 18


def period_text(world: World) -> str:
    """The selected swing's measured and exact period, or what to do to see them."""
    buffer = world.plots
    sel = world.ui.selected
    swings = world.swing_bodies
    if buffer is None or sel.target is not Target.SWING or not sel.index < len(swings):
        return "select a swing (3, or click it) to measure its period"
    s = swings[sel.index]
    if not s.is_pendulum:
        return f"swing {sel.index} is a fixed board"
    times, index = buffer.window_slice(buffer.view.window)
    angles = buffer.angle[sel.index, index]
    measured = plots.period(times, angles)
    if measured is None:
        return f"swing {sel.index}: fewer than two upward zero crossings in the window"
    amplitude = plots.amplitude(times, angles, measured)
    gravity = world.simulation.gravity
    exact = plots.exact_period(s.pivot_moment, s.cfg.mass * gravity * s.cfg.rod_length, amplitude)
    exact_text = "-" if exact is None else f"{exact:.4f} s"
    return (
        f"swing {sel.index} period {measured:.4f} s, exact {exact_text} "
        f"at {math.degrees(amplitude):.1f} deg"
    )


class PlotsSection:
    """Draws the Plots section; owns the ImPlot context (made with the panel's ImGui one)."""

    def __init__(self) -> None:
        self.context = implot.create_context()
        #: Drawn this frame: the number of points of each line (for tests).
        self.lines: dict[str, int] = {}
        #: The frame profile was shown this frame (the app profiles while it is), and the
        #: points of each of its stacked sections (for tests).
        self.profile_shown = False
        self.profile_lines: dict[str, int] = {}
        #: Whether the user asked for the frame profile ("frame profile" under the plots).
        self.show_profile = False
        #: The app's frame profile, given each frame (None: not shown).
        self.profile: FrameProfile | None = None

    def release(self) -> None:
        implot.destroy_context(self.context)

    def draw(self, ui: Widgets) -> None:
        world = ui.world
        self.lines.clear()
        self.profile_lines.clear()
        self.profile_shown = False
        buffer = world.plots
        if buffer is None or not ui.header("Plots", "plots:header"):
            return
        implot.set_current_context(self.context)
        view = buffer.view
        current = plots.WINDOWS.index(view.window) if view.window in plots.WINDOWS else 0
        imgui.set_next_item_width(80)
        changed, choice = imgui.combo("window", current, [f"{w:g} s" for w in plots.WINDOWS])
        ui.rect("plots:window")
        if changed:
            view.window = plots.WINDOWS[choice]
        imgui.same_line()
        _, view.paused = imgui.checkbox("hold", view.paused)
        ui.rect("plots:hold")
        if self.profile is not None:
            imgui.same_line()
            _, self.show_profile = imgui.checkbox("frame profile", self.show_profile)
            ui.rect("plots:profile_toggle")
        times, index = buffer.window_slice(view.window)
        t1 = float(times[-1]) if len(times) else 0.0  # the latest sample's
        step = max(1, math.ceil(len(index) / MAX_POINTS))
        index = index[::step]
        times = times[::step]
        t0 = t1 - view.window
        pendulums = [i for i, s in enumerate(world.swing_bodies) if s.is_pendulum]
        self._plot("ball speed (m/s) / t (s)", t0, t1, times, [("ball", buffer.speed[index])])
        energy = [("ball", buffer.ball_energy[index])]
        # Swings are "s1", "s2", ... in the legends: one row of them fits the panel's width.
        energy += [(f"s{i}", buffer.swing_energy[i, index]) for i in pendulums]
        energy.append(("total", buffer.total_energy[index]))
        self._plot("energy (J)", t0, t1, times, energy)
        angles = [(f"s{i}", np.degrees(buffer.angle[i, index])) for i in pendulums]
        self._plot("swing angle (deg)", t0, t1, times, angles)
        imgui.text_wrapped(period_text(world))
        ui.rect("plots:period")
        if self.profile is not None and self.show_profile:
            self._profile(self.profile)
            ui.rect("plots:profile")

    def _profile(self, profile: FrameProfile) -> None:
        """The last frames' sections stacked (ms against frames ago), with the frame's line:
        the `PROFILE_STACKED` largest sections by median, the others summed as "rest"."""
        self.profile_shown = True
        frames, frame_ms, values = profile.ring.rows()
        names = profile.ring.names
        title = "frame profile (ms)"
        if not len(frames):
            imgui.text_wrapped(f"{title}: starting")
            return
        medians = profile.ring.medians()
        step = max(1, math.ceil(len(frames) / MAX_POINTS))
        xs = (frames[::step] - frames[-1]).astype(np.float64)
        stack = np.nan_to_num(values[::step], nan=0.0)
        ranked = sorted(names, key=lambda n: -np.nan_to_num(medians[n]))
        shown = [n for n in names if n in ranked[:PROFILE_STACKED]]
        layers = [(n, stack[:, names.index(n)]) for n in shown]
        rest = [names.index(n) for n in names if n not in shown]
        if rest:
            layers.append(("rest", stack[:, rest].sum(axis=1)))
        height = PLOT_HEIGHT + PROFILE_LEGEND_ROW * (len(layers) + 1)
        x0, x1 = float(xs[0]), max(float(xs[-1]), float(xs[0]) + 1.0)
        if not _begin_plot(f"{title}##profile", height, x0, x1, 0, implot.LegendFlags_.outside):
            return
        lower = np.zeros(len(xs))
        for name, layer in layers:
            upper = lower + layer
            implot.plot_shaded(name, xs, np.ascontiguousarray(lower), np.ascontiguousarray(upper))
            self.profile_lines[name] = len(xs)
            lower = upper
        implot.plot_line("frame", xs, np.ascontiguousarray(frame_ms[::step], dtype=np.float64))
        self.profile_lines["frame"] = len(xs)
        implot.end_plot()
        parts = ", ".join(f"{n} {medians[n]:.1f}" for n in names if math.isfinite(medians[n]))
        imgui.text_wrapped(
            f"median ms: frame {medians['frame']:.1f} = {parts} (timed: {profile.timing.value})"
        )

    def _plot(
        self,
        title: str,
        t0: float,
        t1: float,
        times: np.ndarray,
        lines: list[tuple[str, np.ndarray]],
    ) -> None:
        flags = implot.Flags_.no_legend if len(lines) < 2 else 0
        height = PLOT_HEIGHT + (LEGEND_HEIGHT if len(lines) > 1 else 0)
        legend = implot.LegendFlags_.outside | implot.LegendFlags_.horizontal
        # The time axis is the window's (seconds of simulated time).
        if not _begin_plot(f"{title}##plot", height, t0, max(t1, t0 + 1e-6), flags, legend):
            return
        for label, values in lines:
            ys = np.ascontiguousarray(values, dtype=np.float64)
            implot.plot_line(label, np.ascontiguousarray(times), ys)
            self.lines[f"{title}:{label}"] = len(ys)
        implot.end_plot()


def _begin_plot(title: str, height: float, x0: float, x1: float, flags: int, legend: int) -> bool:
    """Begin a plot as wide as the panel over x0..x1, its axes fitted to the data and their
    labels left out (the panel is narrow, and the title says what is plotted), its legend
    under it; False where nothing is to be drawn."""
    if not implot.begin_plot(title, imgui.ImVec2(-1, height), flags):
        return False
    implot.setup_axes("", "", 0, implot.AxisFlags_.auto_fit)
    implot.setup_axis_limits(implot.ImAxis_.x1, x0, x1, implot.Cond_.always)
    implot.setup_legend(implot.Location_.south, legend)
    return True
