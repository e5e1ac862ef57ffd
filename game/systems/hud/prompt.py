"""A question in the middle of the window (pyglet label on a dark box): the HUD's prompt.

Used when there is no editing panel to show an ImGui modal: the unsaved-edits question and
the line a scene path is typed into. The app gives the lines; nothing is drawn without any.
"""

from __future__ import annotations

import pyglet

from game.systems.hud.marker import move

FONT_SIZE = 12
PAD = 14
TEXT = (245, 245, 245, 255)
BACK = (20, 24, 34, 235)
EDGE = (255, 210, 110, 255)


class PromptView:
    """Lays out and draws the prompt's lines centred in a window of a given size."""

    def __init__(self) -> None:
        self.label = pyglet.text.Label(
            "",
            font_size=FONT_SIZE,
            color=TEXT,
            multiline=True,
            width=4000,
            anchor_x="center",
            anchor_y="center",
            align="center",
        )
        self.edge = pyglet.shapes.Rectangle(0, 0, 1, 1, color=EDGE)
        self.back = pyglet.shapes.Rectangle(0, 0, 1, 1, color=BACK)
        self.text = ""

    def update(self, lines: list[str], size: tuple[int, int]) -> None:
        text = "\n".join(lines)
        if text != self.text:
            self.text = text
            self.label.text = text
            self.label.width = max(int(self.label.content_width) + 2, 1) if text else 1
        if not text:
            return
        w, h = size
        bw = min(int(self.label.content_width) + 2 * PAD, max(w - 8, 1))
        bh = min(int(self.label.content_height) + 2 * PAD, max(h - 8, 1))
        x, y = (w - bw) // 2, (h - bh) // 2
        move(self.edge, (x - 2, y - 2, bw + 4, bh + 4))
        move(self.back, (x, y, bw, bh))
        if self.label.position[:2] != (w // 2, h // 2):
            self.label.position = (w // 2, h // 2, 0)

    def draw(self) -> None:
        if not self.text:
            return
        self.edge.draw()
        self.back.draw()
        self.label.draw()

    def release(self) -> None:
        self.label.delete()
        self.edge.delete()
        self.back.delete()
