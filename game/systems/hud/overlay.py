"""Draw the HUD text and the help overlay with pyglet labels over the finished 3D frame.

Labels are re-laid-out only when their text changes. `draw` expects the default framebuffer
bound with depth test and culling off (the app does that, per the stack notes).
"""

from __future__ import annotations

import pyglet

from game.config.keyhelp import help_rows
from game.config.keys import Bindings
from game.systems.hud.marker import SelectionMarker
from game.systems.hud.text import (
    FrameTimes,
    light_lines,
    message_lines,
    state_lines,
    timing_line,
)
from game.world.world import World

FONT_SIZE = 10
LINE = 15
TEXT = (235, 235, 235, 255)
MESSAGE = (255, 220, 120, 255)
HELP_KEY = (140, 200, 255, 255)
#: The timing line changes every frame; re-laying it out costs ~1 ms, so 4 times a second.
TIMING_PERIOD = 0.25


class Hud:
    """The status text (top left), the light list under it, messages, and the help overlay."""

    def __init__(self, bindings: Bindings) -> None:
        self.bindings = bindings
        self.status = self._label(TEXT)
        self.lights = self._label(TEXT)
        self.messages = self._label(MESSAGE)
        self.help_back = pyglet.shapes.Rectangle(0, 0, 1, 1, color=(10, 12, 18, 215))
        rows = help_rows(bindings)
        half = (len(rows) + 1) // 2
        self.help_labels: list[tuple[pyglet.text.Label, pyglet.text.Label]] = []
        for part in (rows[:half], rows[half:]):
            keys, text = self._label(HELP_KEY), self._label(TEXT)
            keys.text = "\n".join(k for k, _ in part)
            text.text = "\n".join(t for _, t in part)
            self.help_labels.append((keys, text))
        self.marker = SelectionMarker()
        self.texts: dict[str, str] = {}
        self._back: tuple[int, int, int, int] | None = None
        self._timing = ""
        self._timed_at = 0.0

    @staticmethod
    def _label(color: tuple[int, int, int, int]) -> pyglet.text.Label:
        return pyglet.text.Label(
            "", font_size=FONT_SIZE, color=color, multiline=True, width=2000, anchor_y="top"
        )

    def _set(self, label: pyglet.text.Label, name: str, text: str) -> None:
        if self.texts.get(name) != text:
            self.texts[name] = text
            label.text = text

    @staticmethod
    def _place(label: pyglet.text.Label, x: float, y: float) -> None:
        """Move a label only when it moves: setting `position` re-translates every glyph."""
        if (label.x, label.y) != (x, y):
            label.position = (x, y, 0)

    def update(self, world: World, times: FrameTimes, now: float, size: tuple[int, int]) -> None:
        """Refresh label texts and positions for a window of `size` (window units)."""
        w, h = size
        if now - self._timed_at >= TIMING_PERIOD or not self._timing:
            self._timed_at, self._timing = now, timing_line(world, times)
        status = [self._timing, *state_lines(world)]
        self._set(self.status, "status", "\n".join(status))
        self._set(self.lights, "lights", "\n".join(light_lines(world)))
        self._set(self.messages, "messages", "\n".join(message_lines(world, now)))
        self._place(self.status, 8, h - 6)
        self._place(self.lights, 8, h - 6 - LINE * len(status) - 6)
        count = len(self.texts["messages"].splitlines())
        self._place(self.messages, 8, 8 + LINE * count)
        if world.ui.show_hud:
            self.marker.update(world, size)
        if not world.ui.show_help:
            return
        keys_w = max(k.content_width for k, _ in self.help_labels)
        text_w = max(t.content_width for _, t in self.help_labels)
        height = max(k.content_height for k, _ in self.help_labels)
        top = min(h - 10, (h + height) // 2)
        back = (10, max(top - height - 10, 0), max(w - 20, 1), min(height + 20, h))
        if self._back != back:
            self._back = back
            self.help_back.position = back[:2]
            self.help_back.width, self.help_back.height = back[2:]
        column_w = max(keys_w + text_w + 40, w // 2)
        for column, (keys, text) in enumerate(self.help_labels):
            x = 20 + column * column_w
            self._place(keys, x, top)
            self._place(text, x + keys_w + 16, top)

    def draw(self, world: World) -> None:
        if world.ui.show_help:
            self.help_back.draw()
            for keys, text in self.help_labels:
                keys.draw()
                text.draw()
            self.messages.draw()
            return
        if world.ui.show_hud:
            self.marker.draw()
            self.status.draw()
            self.lights.draw()
        self.messages.draw()

    def help_text_full(self) -> str:
        """Everything the help overlay lists, one 'keys  what' per line (for tests)."""
        return "\n".join(f"{k}  {t}" for k, t in help_rows(self.bindings))

    def release(self) -> None:
        for label in (
            self.status,
            self.lights,
            self.messages,
            *(lb for pair in self.help_labels for lb in pair),
        ):
            label.delete()
        self.help_back.delete()
        self.marker.release()
