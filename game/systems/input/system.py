"""The input system: window events in, world edits out, through the bindings table.

It never imports physics or render: it edits world data and sets `world.requests`. The app
feeds it events (after the editing panel has had the chance to capture them) and calls
`update` once a frame to drop expired HUD messages.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from game.config.keys import Bindings, Chord
from game.systems.input.keymap import key_table, modifier_names, symbol_of
from game.systems.input.picking import pick
from game.world import edits as actions
from game.world import view as camera
from game.world.components import Message
from game.world.edits import Env
from game.world.selection import Refused, describe
from game.world.world import World

MESSAGE_SECONDS = 3.0
MAX_MESSAGES = 5
#: A press that moves less than this (pixels) before release is a click, not a drag.
CLICK_SLOP = 4.0
#: Mouse-wheel material steps per wheel click.
WHEEL_STEPS = 1.0
BUTTONS = {1: "LEFT", 2: "MIDDLE", 4: "RIGHT"}  # pyglet.window.mouse bits
#: Held keys of these actions repeat: after REPEAT_DELAY seconds, REPEAT_RATE times a second.
REPEATING = frozenset(
    {
        "light_left",
        "light_right",
        "light_up",
        "light_down",
        "light_brighter",
        "light_dimmer",
        "ka_up",
        "ka_down",
        "kd_up",
        "kd_down",
        "ks_up",
        "ks_down",
        "shininess_up",
        "shininess_down",
        "hue_up",
        "hue_down",
        "saturation_up",
        "saturation_down",
        "value_up",
        "value_down",
        "ball_faster",
        "ball_slower",
        "zoom_in",
        "zoom_out",
        "step",
    }
)
REPEAT_DELAY = 0.4
REPEAT_RATE = 15.0


@dataclass
class _Press:
    button: str
    x: float
    y: float
    modifiers: frozenset[str]
    travelled: float = 0.0


class InputSystem:
    """Turns key presses, drags, clicks, wheel turns and file drops into world changes."""

    def __init__(
        self,
        bindings: Bindings,
        env: Env | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.bindings = bindings
        self.env = env or Env()
        self.clock = clock
        self._keys = key_table(bindings)
        self._mouse = bindings.mouse_chords()
        self._press: _Press | None = None
        self._held: set[str] = set()
        #: symbol -> (action, time of the next repeat) for held repeating keys.
        self._repeat: dict[int, tuple[str, float]] = {}
        self._modifier_symbols = {
            symbol_of(n): m
            for n, m in (
                ("LSHIFT", "SHIFT"),
                ("RSHIFT", "SHIFT"),
                ("LCTRL", "CTRL"),
                ("RCTRL", "CTRL"),
                ("LALT", "ALT"),
                ("RALT", "ALT"),
            )
        }

    # -- messages ------------------------------------------------------------------------
    def say(self, world: World, text: str) -> None:
        """Show `text` in the HUD for a few seconds."""
        if not text:
            return
        world.ui.messages.append(Message(text, self.clock() + MESSAGE_SECONDS))
        del world.ui.messages[:-MAX_MESSAGES]

    def update(self, world: World) -> None:
        """Once a frame: repeat held keys, drop expired messages."""
        now = self.clock()
        for symbol, (action, due) in list(self._repeat.items()):
            if now >= due:
                count = min(int((now - due) * REPEAT_RATE) + 1, 10)
                for _ in range(count):
                    self.fire(world, action)
                self._repeat[symbol] = (action, due + count / REPEAT_RATE)
        world.ui.messages[:] = [m for m in world.ui.messages if m.until > now]

    # -- actions -------------------------------------------------------------------------
    def fire(self, world: World, action: str) -> bool:
        """Run one key action; a refusal becomes a HUD message. True if it changed the world."""
        try:
            self.say(world, actions.perform(world, action, self.env))
        except Refused as refusal:
            self.say(world, refusal.message)
            return False
        return True

    def on_key_press(self, world: World, symbol: int, modifiers: int) -> bool:
        """Fire the action bound to this chord; True if one was bound."""
        if symbol in self._modifier_symbols:
            self._held.add(self._modifier_symbols[symbol])
        action = self._keys.get((symbol, modifier_names(modifiers)))
        if action is None:
            return False
        self.fire(world, action)
        if action in REPEATING:
            self._repeat[symbol] = (action, self.clock() + REPEAT_DELAY)
        return True

    def on_key_release(self, world: World, symbol: int, modifiers: int) -> None:
        self._repeat.pop(symbol, None)
        if symbol in self._modifier_symbols:
            self._held.discard(self._modifier_symbols[symbol])
            self._repeat.clear()  # the chord changed: stop repeating it

    # -- mouse ---------------------------------------------------------------------------
    def on_mouse_press(self, world: World, x: float, y: float, button: int, modifiers: int) -> None:
        name = BUTTONS.get(button)
        if name is not None:
            self._press = _Press(name, x, y, modifier_names(modifiers))

    def on_mouse_drag(
        self,
        world: World,
        x: float,
        y: float,
        dx: float,
        dy: float,
        buttons: int,
        modifiers: int,
        viewport: tuple[int, int],
    ) -> None:
        press = self._press
        if press is None:
            return
        press.travelled += abs(dx) + abs(dy)
        action = self._mouse.get(Chord(f"{press.button}_DRAG", press.modifiers))
        if action == "orbit":
            camera.orbit(world.camera, dx, dy)
        elif action == "pan":
            camera.pan(world.camera, dx, dy, viewport[1])
        elif action == "turn_light":
            try:
                actions.turn_light(
                    world, dx * camera.ORBIT_RADIANS_PER_PIXEL, dy * camera.ORBIT_RADIANS_PER_PIXEL
                )
            except Refused as refusal:
                if press.travelled <= abs(dx) + abs(dy):  # say it once per drag
                    self.say(world, refusal.message)

    def on_mouse_release(
        self,
        world: World,
        x: float,
        y: float,
        button: int,
        modifiers: int,
        viewport: tuple[int, int],
    ) -> None:
        press, self._press = self._press, None
        if press is None or press.travelled > CLICK_SLOP:
            return
        action = self._mouse.get(Chord(f"{press.button}_CLICK", press.modifiers))
        if action == "pick":
            self.pick(world, x, y, viewport)

    def pick(self, world: World, x: float, y: float, viewport: tuple[int, int]) -> str:
        """Select what is under window point (x, y) of a window of size `viewport`."""
        origin, direction = camera.ray(world.camera, x, y, *viewport)
        world.ui.selected = pick(world, origin, direction)
        self.say(world, f"editing {describe(world)}")
        return world.ui.selected

    def on_mouse_scroll(
        self, world: World, x: float, y: float, scroll_x: float, scroll_y: float
    ) -> None:
        action = self._mouse.get(Chord("WHEEL", frozenset(self._held)))
        if action is None or scroll_y == 0:
            return
        if action == "zoom":
            camera.zoom(world.camera, scroll_y)
            return
        try:
            self.say(world, actions.material_step(world, action, scroll_y * WHEEL_STEPS))
        except Refused as refusal:
            self.say(world, refusal.message)

    def release_all(self) -> None:
        """Forget held keys and buttons (the window lost focus)."""
        self._repeat.clear()
        self._held.clear()
        self._press = None

    def set_modifiers(self, modifiers: int) -> None:
        """Take the held modifiers from an event that reports them (for the wheel)."""
        self._held = set(modifier_names(modifiers))

    # -- files ---------------------------------------------------------------------------
    def on_file_drop(self, world: World, paths: Sequence[str | Path]) -> bool:
        """Apply the first dropped file as the selection's texture, if it is a usable image."""
        if not paths:
            return False
        try:
            self.say(world, actions.apply_texture(world, Path(paths[0]), self.env))
        except Refused as refusal:
            self.say(world, refusal.message)
            return False
        return True
