"""Where the 3D view and the HUD's blocks go on the window: rectangles, no pyglet, no GL.

Rectangles are (x, y, width, height) in window units, y up from the bottom, as pyglet
and the input events use them. The 3D view gives up the strip the editing panel takes
(`scene_rect`); the HUD's blocks are placed inside the 3D view so that none covers
another (`HudLayout`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

Rect = tuple[float, float, float, float]

#: The editing panel: its width and its margin from the window's edges (window units).
PANEL_WIDTH = 300
PANEL_MARGIN = 6
#: Below this many window units left for it, the 3D view keeps the whole window (the
#: panel then floats over it, as on a very narrow window).
MIN_SCENE_WIDTH = 240
#: Space between the view's edge and a block, between blocks, and inside a block's backdrop.
MARGIN = 8
GAP = 6
PAD = 5


def scene_rect(window: tuple[int, int], panel: bool) -> Rect:
    """The 3D view's rectangle: the whole window, or the part left of the shown panel."""
    w, h = window
    if panel:
        free = w - PANEL_WIDTH - 2 * PANEL_MARGIN
        if free >= MIN_SCENE_WIDTH:
            return (0.0, 0.0, float(free), float(h))
    return (0.0, 0.0, float(w), float(h))


def to_pixels(
    rect: Rect, window: tuple[int, int], framebuffer: tuple[int, int]
) -> tuple[int, int, int, int]:
    """A window-unit rectangle in framebuffer pixels (HiDPI screens have more of them)."""
    sx = framebuffer[0] / max(window[0], 1)
    sy = framebuffer[1] / max(window[1], 1)
    x, y, w, h = rect
    x0, y0 = round(x * sx), round(y * sy)
    return x0, y0, max(round((x + w) * sx) - x0, 1), max(round((y + h) * sy) - y0, 1)


def overlap(a: Rect, b: Rect) -> bool:
    """Whether two rectangles share any area (touching edges do not)."""
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def inside(inner: Rect, outer: Rect) -> bool:
    x, y, w, h = inner
    ox, oy, ow, oh = outer
    return x >= ox and y >= oy and x + w <= ox + ow and y + h <= oy + oh


def backdrop(x: float, top: float, width: float, height: float) -> Rect:
    """The backdrop of a text block whose first line's top is at `top`, left edge at `x`."""
    return (x - PAD, top - height - PAD, width + 2 * PAD, height + 2 * PAD)


@dataclass
class HudLayout:
    """The blocks' backdrop rectangles for one frame, by name ("status", "lights",
    "messages", "hint", "help", "gizmo 3", ...); blocks not shown have none."""

    view: Rect
    rects: dict[str, Rect] = field(default_factory=dict)

    def place_top(self, name: str, size: tuple[float, float], below: str | None = None) -> Rect:
        """A block at the view's top left, under block `below` if it is placed."""
        vx, vy, vw, vh = self.view
        top = vy + vh - MARGIN
        if below in self.rects:
            top = min(top, self.rects[below][1] - GAP)
        return self._put(name, backdrop(vx + MARGIN + PAD, top - PAD, *size))

    def place_bottom(self, name: str, size: tuple[float, float], right: bool = False) -> Rect:
        """A block at the view's bottom left, or bottom right."""
        vx, vy, vw, _ = self.view
        w, h = size
        x = vx + vw - MARGIN - PAD - w if right else vx + MARGIN + PAD
        return self._put(name, backdrop(x, vy + MARGIN + PAD + h, w, h))

    def width_left_of(self, name: str) -> float:
        """Text width a bottom-left block may take without reaching block `name`."""
        vx, _, vw, _ = self.view
        right = self.rects[name][0] - GAP if name in self.rects else vx + vw - MARGIN
        return max(right - (vx + MARGIN) - 2 * PAD, 1.0)

    def free_band(self) -> tuple[float, float]:
        """(bottom, top) of the view between the bottom blocks and the view's top margin."""
        vx, vy, vw, vh = self.view
        below = [self.rects[name] for name in ("messages", "hint") if name in self.rects]
        bottom = max([vy + MARGIN, *(r[1] + r[3] + GAP for r in below)])
        return bottom, vy + vh - MARGIN

    def place_if_free(self, name: str, rect: Rect) -> bool:
        """Place `rect` only where it covers no block so far and lies in the view."""
        if not inside(rect, self.view) or any(overlap(rect, r) for r in self.rects.values()):
            return False
        self._put(name, rect)
        return True

    def _put(self, name: str, rect: Rect) -> Rect:
        self.rects[name] = rect
        return rect
