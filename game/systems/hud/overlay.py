"""Draw the HUD over the finished 3D view: text blocks on translucent backdrops, laid out
so that none covers another (`game.systems.hud.layout`).

Blocks: the status (top left; short by default, long with the next press of the HUD key,
then off), the light column under it (long HUD; a few lights around the selected one),
a number under each light gizmo, messages (bottom left), the permanent key hint (bottom
right) and the help overlay in the band between them and the top. Each block's backdrop
is near-black at BACKDROP_ALPHA: its text keeps a WCAG contrast of at least 4.5:1 over
any background colour (tests/app/test_hud.py measures it on the pixels drawn). Draw order:
selection frame, backdrops, text, so the 3D view's gizmo arrows (drawn before the HUD) pass
under a backdrop, never over text.

Labels are re-laid-out only when their text or place changes. `draw` expects the default
framebuffer bound with depth test and culling off (the app does that).
"""

from __future__ import annotations

import itertools
import math

import pyglet

from game.config.keys import Bindings, help_rows
from game.systems.hud import layout
from game.systems.hud.layout import HudLayout, Rect
from game.systems.hud.marker import SelectionMarker, move
from game.systems.hud.text import (
    FrameTimes,
    light_lines,
    message_lines,
    short_lines,
    state_lines,
    timing_line,
)
from game.world.components import HudMode
from game.world.gizmo_row import arrow_spots
from game.world.world import World

FONT_SIZE = 10
HINT_FONT_SIZE = 9
TEXT = (235, 235, 235, 255)
MESSAGE = (255, 220, 120, 255)
HELP_KEY = (140, 200, 255, 255)
#: The backdrop: near-black, this opaque (light text on it reaches 8:1 even over white).
BACKDROP = (12, 14, 20)
BACKDROP_ALPHA = 0.8
#: The status text changes every frame; re-laying it out costs ~1 ms, so 4 times a second.
TIMING_PERIOD = 0.25
#: Lights listed in the long HUD at once (the panel lists them all).
LIGHT_ROWS = 4
#: Help overlay layouts tried in order, (font size, columns): the first that fits the view.
HELP_LAYOUTS = ((10, 2), (9, 2), (8, 2), (9, 3), (8, 3), (8, 4))
HELP_COLUMN_GAP = 24
HELP_KEY_GAP = 12


def _label(
    color: tuple[int, int, int, int], size: int = FONT_SIZE, text: str = ""
) -> pyglet.text.Label:
    return pyglet.text.Label(
        text, font_size=size, color=color, multiline=True, width=2000, anchor_y="top"
    )


def _backdrop(alpha: float) -> pyglet.shapes.Rectangle:
    return pyglet.shapes.Rectangle(0, 0, 1, 1, color=(*BACKDROP, round(alpha * 255)))


def _fit(probe: pyglet.text.Label, line: str, width: float, middle: bool = True) -> str:
    """`line`, or as much of it as fits `width` with an ellipsis: in the middle (a path keeps
    its start and its file name) or at the end."""
    probe.text = line
    if probe.content_width <= width:
        return line

    def cut(kept: int) -> str:  # `kept` characters at the start (and as many at the end)
        return line[:kept] + "…" + (line[len(line) - kept :] if middle else "")

    lo, hi = 0, len(line) // 2 if middle else len(line)
    while lo < hi:
        mid = (lo + hi + 1) // 2
        probe.text = cut(mid)
        lo, hi = (mid, hi) if probe.content_width <= width else (lo, mid - 1)
    return cut(lo)


class _Block:
    """One text label on its backdrop rectangle."""

    def __init__(self, color: tuple[int, int, int, int], size: int = FONT_SIZE) -> None:
        self.label = _label(color, size)
        self.back = _backdrop(BACKDROP_ALPHA)
        self.text = ""
        self.rect: Rect | None = None
        self._fitted: tuple[tuple[str, ...], int] | None = None

    def set_text(self, text: str) -> None:
        if text != self.text:
            self.text = text
            self.label.text = text

    def set_lines(self, lines: list[str], width: float) -> None:
        """Show `lines`, each cut in the middle with an ellipsis where it is wider than
        `width` (window units): a long path keeps its start and its file name."""
        key = (tuple(lines), int(width))
        if key == self._fitted:
            return
        self._fitted = key
        self.set_text("\n".join(lines))
        if self.label.content_width <= width:
            return
        probe = _label(self.label.color, int(self.label.font_size))
        out = [_fit(probe, line, width) for line in lines]
        probe.delete()
        self.set_text("\n".join(out))

    @property
    def size(self) -> tuple[float, float]:
        if not self.text:
            return 0.0, 0.0
        return float(self.label.content_width), float(self.label.content_height)

    def show_at(self, rect: Rect | None) -> None:
        """Put the backdrop at `rect` and the text inside it (None: not shown)."""
        self.rect = rect
        if rect is None:
            return
        x, y, _, h = rect
        pos = (x + layout.PAD, y + h - layout.PAD)
        if (self.label.x, self.label.y) != pos:
            self.label.position = (*pos, 0)
        move(self.back, rect)

    def draw_back(self) -> None:
        if self.rect is not None:
            self.back.draw()

    def draw_text(self) -> None:
        if self.rect is not None:
            self.label.draw()

    def delete(self) -> None:
        self.label.delete()
        self.back.delete()


class _Help:
    """The help overlay's columns of (keys, what) labels for one font size and column count."""

    def __init__(
        self, rows: list[tuple[str, str]], font: int, columns: int, fit: int, width: float | None
    ) -> None:
        """`fit` rows a column at most; with `width`, the columns share that width and rows
        too wide for their column are cut at the end."""
        per = math.ceil(len(rows) / columns)
        self.key = (font, columns, fit, width)
        self.columns: list[tuple[pyglet.text.Label, pyglet.text.Label]] = []
        probe = _label(TEXT, font)
        for c in range(columns):
            part = rows[c * per : (c + 1) * per][:fit]
            if len(rows[c * per : (c + 1) * per]) > fit and part:
                part[-1] = ("…", "(the window is too small for the rest)")
            if width is not None:
                column_w = (width - HELP_COLUMN_GAP * (columns - 1)) / columns
                part = [(_fit(probe, k, 0.4 * column_w, False), t) for k, t in part]
                probe.text = "\n".join(k for k, _ in part)
                text_w = column_w - probe.content_width - HELP_KEY_GAP
                part = [(k, _fit(probe, t, text_w, False)) for k, t in part]
            keys = _label(HELP_KEY, font, "\n".join(k for k, _ in part))
            self.columns.append((keys, _label(TEXT, font, "\n".join(t for _, t in part))))
        probe.delete()

    @property
    def size(self) -> tuple[float, float]:
        widths = [k.content_width + HELP_KEY_GAP + t.content_width for k, t in self.columns]
        height = max(max(k.content_height, t.content_height) for k, t in self.columns)
        return sum(widths) + HELP_COLUMN_GAP * (len(widths) - 1), float(height)

    def place(self, x: float, top: float) -> None:
        for keys, text in self.columns:
            for label, lx in ((keys, x), (text, x + keys.content_width + HELP_KEY_GAP)):
                if (label.x, label.y) != (lx, top):
                    label.position = (lx, top, 0)
            x += keys.content_width + HELP_KEY_GAP + text.content_width + HELP_COLUMN_GAP

    def draw(self) -> None:
        for label in itertools.chain(*self.columns):
            label.draw()

    def delete(self) -> None:
        for label in itertools.chain(*self.columns):
            label.delete()


def _line_height(font: int) -> float:
    probe = _label(TEXT, font, "Ag\nAg")
    height = probe.content_height / 2
    probe.delete()
    return float(height)


class Hud:
    """The HUD's blocks; `layout` holds this frame's backdrop rectangles by block name."""

    def __init__(self, bindings: Bindings, panel: bool = True) -> None:
        self.bindings = bindings
        self.status = _Block(TEXT)
        self.lights = _Block(TEXT)
        self.messages = _Block(MESSAGE)
        self.hint = _Block(TEXT, HINT_FONT_SIZE)
        self.help_back = _backdrop(max(BACKDROP_ALPHA, 0.85))
        self._help_rows = help_rows(bindings)
        #: The help overlay's labels for the layout last shown (None: never shown yet).
        self.help: _Help | None = None
        self._lines = {font: _line_height(font) for font, _ in HELP_LAYOUTS}
        self.gizmo_labels: list[_Block] = []
        self.marker = SelectionMarker()
        self.layout = HudLayout((0.0, 0.0, 1.0, 1.0))
        #: Each block's text this frame, by name (for tests): what the HUD says; a small
        #: window shows less of it (`layout`).
        self.texts: dict[str, str] = {}
        self._status_at = -math.inf
        self._status_mode: HudMode | None = None
        self._timing = ""
        hinted = ("help", "panel") if panel else ("help",)  # each action shows its own name
        self.hint.set_text(" · ".join(f"{self._chord(a)} {a}" for a in hinted))

    def _chord(self, action: str) -> str:
        chords = self.bindings.keys.get(action, ())
        return chords[0].pretty() if chords else "(unbound)"

    # -- layout ----------------------------------------------------------------------------
    def update(self, world: World, times: FrameTimes, now: float, view: Rect) -> None:
        """Refresh texts and lay the blocks out in the 3D view's rectangle (window units)."""
        mode = world.ui.hud
        lay = HudLayout(view)
        self.layout = lay
        self.hint.show_at(lay.place_bottom("hint", self.hint.size, right=True))
        said = message_lines(world, now)
        self.messages.set_lines(said, lay.width_left_of("hint"))
        self.messages.show_at(
            lay.place_bottom("messages", self.messages.size) if self.messages.text else None
        )
        helping = world.ui.show_help
        self._update_status(world, times, now)
        self._update_gizmo_labels(world, not helping and mode is not HudMode.OFF)
        if helping:
            self._update_help()
        if mode is not HudMode.OFF and not helping:
            self.marker.update(world, view)
        self.texts.update(messages="\n".join(said), hint=self.hint.text)

    def _update_status(self, world: World, times: FrameTimes, now: float) -> None:
        mode, helping, lay = world.ui.hud, world.ui.show_help, self.layout
        if now - self._status_at >= TIMING_PERIOD or mode != self._status_mode:
            # fps, times and speeds change every frame: re-laid-out 4 times a second
            self._status_at, self._status_mode = now, mode
            self._timing = (
                timing_line(world, times) if mode is HudMode.LONG else short_lines(world, times)[0]
            )
        if mode is HudMode.LONG:
            status, lights = [self._timing, *state_lines(world)], light_lines(world, LIGHT_ROWS)
        elif mode is HudMode.SHORT:
            status, lights = [self._timing, *short_lines(world, times)[1:]], []
        else:
            status, lights = [], []
        self.texts = {"status": "\n".join(status), "lights": "\n".join(lights)}
        if helping or mode is HudMode.OFF:
            status, lights = [], []
        # Above the bottom blocks, at most as wide as the view: long lines are cut, the status
        # loses its last lines and the light list goes if the window is too small for them.
        bottom, top = lay.free_band()
        width = lay.view[2] - 2 * (layout.MARGIN + layout.PAD)
        line = self._lines[FONT_SIZE]
        rows = int((top - bottom - 2 * layout.PAD) // line)
        status = status[: max(rows, 0)]
        left = rows - len(status) - (2 * layout.PAD + layout.GAP) / line  # rows for lights
        lights = lights if left >= len(lights) else []
        self.status.set_lines(status, width)
        self.lights.set_lines(lights, width)
        self.status.show_at(lay.place_top("status", self.status.size) if status else None)
        self.lights.show_at(
            lay.place_top("lights", self.lights.size, below="status") if lights else None
        )

    def _update_gizmo_labels(self, world: World, shown: bool) -> None:
        """The light's number under each gizmo arrow (the selected one's in the message
        colour), where it covers no other block."""
        count = len(world.lights) if shown and world.render.gizmos else 0
        while len(self.gizmo_labels) < count:
            self.gizmo_labels.append(_Block(TEXT, HINT_FONT_SIZE))
        lay = self.layout
        vx, vy, vw, vh = lay.view
        for i, block in enumerate(self.gizmo_labels):
            if i >= count:
                block.show_at(None)
                continue
            block.set_text(str(i))
            color = MESSAGE if i == world.ui.light_index else TEXT  # the selected light's
            if tuple(block.label.color) != color:
                block.label.color = color
            x, y, reach = arrow_spots(count, vw / max(vh, 1.0))[i]
            w, h = block.size
            cx = vx + (x + 1) / 2 * vw
            top = vy + (y - reach + 1) / 2 * vh - layout.GAP
            rect = layout.backdrop(cx - w / 2, top - layout.PAD, w, h)
            block.show_at(rect if lay.place_if_free(f"gizmo {i}", rect) else None)

    def _update_help(self) -> None:
        lay = self.layout
        bottom, top = lay.free_band()
        vx, _, vw, _ = lay.view
        room_w = vw - 2 * layout.MARGIN - 2 * layout.PAD
        room_h = top - bottom - 2 * layout.PAD
        choice = self._choose_help(room_w, room_h)
        w, h = choice.size
        x = vx + max((vw - w) / 2, layout.MARGIN + layout.PAD)
        text_top = min(top - layout.PAD, bottom + layout.PAD + (room_h + h) / 2)
        rect = layout.backdrop(x, text_top, w, h)
        lay.rects["help"] = rect
        choice.place(x, text_top)
        move(self.help_back, rect)

    def _choose_help(self, room_w: float, room_h: float) -> _Help:
        """The first layout whose rows fit whole, else the first with its widest rows cut to
        share the width, else one column of the smallest font, cut to fit."""
        for cut in (None, room_w):
            for font, columns in HELP_LAYOUTS:
                fit = int(room_h // self._lines[font])
                if fit * columns >= len(self._help_rows):
                    candidate = self._help_for(font, columns, fit, cut)
                    if cut is not None or candidate.size[0] <= room_w:
                        return candidate
        font = min(f for f, _ in HELP_LAYOUTS)
        return self._help_for(font, 1, max(int(room_h // self._lines[font]), 1), room_w)

    def _help_for(self, font: int, columns: int, fit: int, width: float | None) -> _Help:
        if self.help is None or self.help.key != (font, columns, fit, width):
            if self.help is not None:
                self.help.delete()
            self.help = _Help(self._help_rows, font, columns, fit, width)
        return self.help

    # -- drawing ---------------------------------------------------------------------------
    def draw(self, world: World) -> None:
        helping = world.ui.show_help
        blocks = [self.status, self.lights, *self.gizmo_labels, self.messages, self.hint]
        if not helping and world.ui.hud is not HudMode.OFF:
            self.marker.draw()
        for block in blocks:
            block.draw_back()
        if helping and self.help is not None:
            self.help_back.draw()
            self.help.draw()
        for block in blocks:
            block.draw_text()

    def release(self) -> None:
        for block in (self.status, self.lights, self.messages, self.hint, *self.gizmo_labels):
            block.delete()
        if self.help is not None:
            self.help.delete()
        self.help_back.delete()
        self.marker.release()
