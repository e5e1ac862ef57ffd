"""The input system: window events in, world edits out, through the bindings table.

It never imports physics or render: every change goes through `Editor.attempt`, which edits
world data and sets `world.requests`. The app feeds it events (after the editing panel has
had the chance to capture them) and calls `update` once a frame to repeat held keys and drop
expired HUD messages.

A drag's action depends on where its press landed (`game.config.actions.Where`): on a light's
arrow, on the ball or a swing, or anywhere else, each place may bind the same chord to its
own action. Drags of things in the scene (`drags.SceneDrag`) start once the pointer has
moved past CLICK_SLOP, so a click still selects.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from game.config.actions import REPEATING, Where
from game.config.keys import Bindings, Chord
from game.systems.input.drags import Landing, SceneDrag
from game.systems.input.keymap import MOD_BITS, key_table, modifier_names, symbol_of
from game.systems.input.picking import first_hit, light_handle, pick, plane_point
from game.world import view as camera
from game.world.components import EntityKind, Message, Vec3
from game.world.edits import Editor, Outcome
from game.world.world import World

MESSAGE_SECONDS = 3.0
MAX_MESSAGES = 5
#: A press that moves less than this (pixels) before release is a click, not a drag.
CLICK_SLOP = 4.0
#: Mouse-wheel material steps per wheel click.
WHEEL_STEPS = 1.0
#: The most clicks one wheel event moves: a value crosses its whole range in fewer, and a
#: driver's report of thousands at once would overflow a step's `factor ** clicks`.
MAX_WHEEL_CLICKS = 100.0
BUTTONS = {1: "LEFT", 2: "MIDDLE", 4: "RIGHT"}  # pyglet.window.mouse bits
#: A rectangle of the window (x, y, width, height), window units, y up from the bottom.
Rect = tuple[float, float, float, float]
#: Held keys of the actions declared `repeat` repeat: after REPEAT_DELAY seconds,
#: REPEAT_RATE times a second.
REPEAT_DELAY = 0.4
REPEAT_RATE = 15.0
#: A dropped file with this suffix is opened as a scene.
SCENE_SUFFIX = ".toml"


@dataclass
class _Press:
    button: str
    x: float
    y: float
    modifiers: frozenset[str]
    #: What the press landed on, and its chord's drag action at each place (`Where` value).
    landing: Landing
    places: dict[str, str]
    travelled: float = 0.0
    #: The drag of something in the scene this press became, if any.
    scene: SceneDrag | None = None
    #: The chord's action for a drag anywhere (None once a scene drag took it).
    decided: bool = False
    action: str | None = None


class InputSystem:
    """Turns key presses, drags, clicks, wheel turns and file drops into world changes."""

    def __init__(
        self, bindings: Bindings, editor: Editor | None = None, *, clock: Callable[[], float]
    ) -> None:
        self.editor = editor or Editor()
        self.clock = clock
        self._keys = key_table(bindings)
        #: Mouse chord -> action, for clicks and the wheel (drags look theirs up by place).
        self._mouse = {chord: a for a, chords in bindings.mouse.items() for chord in chords}
        self._places = bindings.mouse_places()
        self._press: _Press | None = None
        self._held: set[str] = set()
        #: symbol -> (action, time of the next repeat) for held repeating keys.
        self._repeat: dict[int, tuple[str, float]] = {}
        #: The left and right keys of each modifier (LSHIFT, RSHIFT, ...) -> its name.
        self._modifier_symbols = {symbol_of(side + m): m for m in MOD_BITS for side in "LR"}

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
    def fire(self, world: World, action: str, value: Any = None) -> bool:
        """Attempt one action and say its message (or its refusal's) in the HUD; True if the
        action was done (not refused)."""
        result = self.editor.attempt(world, action, value)
        self.say(world, result.message)
        return isinstance(result, Outcome)

    def action_for(self, symbol: int, modifiers: int) -> str | None:
        """The key action bound to this chord, if any."""
        return self._keys.get((symbol, modifier_names(modifiers)))

    def on_key_press(self, world: World, symbol: int, modifiers: int) -> bool:
        """Fire the action bound to this chord; True if one was bound."""
        if symbol in self._modifier_symbols:
            self._held.add(self._modifier_symbols[symbol])
        action = self.action_for(symbol, modifiers)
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
    def on_mouse_press(
        self, world: World, x: float, y: float, button: int, modifiers: int, viewport: Rect
    ) -> None:
        """A button went down in the window whose 3D view is `viewport`: what it landed on is
        noted now (a drag in the scene starts from where things were at the press)."""
        name = BUTTONS.get(button)
        if name is None:
            return
        mods = modifier_names(modifiers)
        places = self._places.get(Chord(f"{name}_DRAG", mods), {})
        landing = Landing()  # nothing, outside the 3D view
        if _inside(x, y, viewport):
            origin, direction = _ray(world, x, y, viewport)
            entity = first_hit(world, origin, direction)
            if entity is not None and entity.kind is EntityKind.FLOOR:
                entity = None
            pose = entity.transform.at(world.clock.alpha) if entity is not None else None
            vx, vy, vw, vh = viewport
            handle = light_handle(world, x - vx, y - vy, (vw, vh))
            landing = Landing(handle, entity, pose, plane_point(origin, direction))
        self._press = _Press(name, x, y, mods, landing, places)

    def _start_scene_drag(
        self, world: World, press: _Press, point: tuple[float, float] | None, viewport: Rect
    ) -> tuple[SceneDrag | None, str | None]:
        """The scene drag this press's chord starts where it landed (the pointer now at plane
        point `point`), else the chord's action for anywhere (orbit, pan, ...), else None."""
        places, landing = press.places, press.landing
        object_action = places.get(Where.OBJECT.value) if landing.entity is not None else None
        drag = None
        if places.get(Where.HANDLE.value) == "aim_light" and landing.handle is not None:
            drag = SceneDrag.aim(world, landing.handle, (int(viewport[2]), int(viewport[3])))
        elif object_action == "grab":
            drag = SceneDrag.hold(world, landing, point, self.fire)
        elif object_action == "move":
            drag = SceneDrag.move(world, landing)
            if drag is None:
                self.say(world, "only a swing's mount or a fixed board's centre moves")
        return drag, None if drag is not None else places.get(Where.ANYWHERE.value)

    def on_mouse_drag(
        self, world: World, x: float, y: float, dx: float, dy: float, viewport: Rect
    ) -> None:
        """Orbit, pan, turn a light...; `viewport` is the 3D view's rectangle."""
        press = self._press
        if press is None:
            return
        first = press.travelled == 0.0
        press.travelled += abs(dx) + abs(dy)
        point = plane_point(*_ray(world, x, y, viewport))
        if press.scene is not None:
            press.scene.follow(world, point, (dx, dy), self.fire)
            return
        if not press.decided:
            # A scene drag starts only past CLICK_SLOP (a drag anywhere starts at once).
            waits = any(place != Where.ANYWHERE.value for place in press.places)
            if press.travelled <= CLICK_SLOP and waits:
                return  # it may still be a click
            press.decided = True
            press.scene, press.action = self._start_scene_drag(world, press, point, viewport)
            if press.scene is not None:
                return
            first = True
            dx, dy = x - press.x, y - press.y  # the whole way so far: no pixel of it is lost
        action = press.action
        if action is None:
            return
        value = (dx, dy, viewport[3]) if action == "pan" else (dx, dy)
        result = self.editor.attempt(world, action, value)
        # A refusal is said once per drag; an outcome's message ("follow camera off" when a
        # pan stops following) every time.
        if first or isinstance(result, Outcome):
            self.say(world, result.message)

    def on_mouse_release(self, world: World, x: float, y: float, viewport: Rect) -> None:
        press, self._press = self._press, None
        if press is not None and press.scene is not None:
            press.scene.finish(world, self.fire)
            history = self.editor.env.history
            if history is not None:  # one drag, one entry: the next edit is new
                history.seal()
            return
        if press is None or press.travelled > CLICK_SLOP:
            return
        action = self._mouse.get(Chord(f"{press.button}_CLICK", press.modifiers))
        # A click outside the 3D view (beside the panel) selects nothing.
        if action == "pick" and _inside(x, y, viewport):
            self.fire(world, "pick", pick(world, *_ray(world, x, y, viewport)))

    def on_mouse_scroll(self, world: World, scroll_y: float) -> None:
        action = self._mouse.get(Chord("WHEEL", frozenset(self._held)))
        if action is None or scroll_y == 0 or math.isnan(scroll_y):
            return
        clicks = max(-MAX_WHEEL_CLICKS, min(MAX_WHEEL_CLICKS, scroll_y))
        self.fire(world, action, clicks if action == "zoom" else clicks * WHEEL_STEPS)

    def release_all(self, world: World) -> None:
        """Forget held keys and buttons (the window lost focus); a drag of something in the
        scene stops without its edit (a held body is let go)."""
        press = self._press
        if press is not None and press.scene is not None:
            press.scene.cancel(world, self.fire)
        self._repeat.clear()
        self._held.clear()
        self._press = None

    def set_modifiers(self, modifiers: int) -> None:
        """Take the held modifiers from an event that reports them (for the wheel)."""
        self._held = set(modifier_names(modifiers))

    # -- files ---------------------------------------------------------------------------
    def on_file_drop(self, world: World, paths: Sequence[str | Path]) -> bool:
        """Open the first dropped file if it is a scene (.toml), else apply it as the
        selection's texture if it is a usable image."""
        if not paths:
            return False
        path = Path(paths[0])
        action = "open_file" if path.suffix.lower() == SCENE_SUFFIX else "texture"
        return self.fire(world, action, path)


def _inside(x: float, y: float, viewport: Rect) -> bool:
    """Whether window point (x, y) is in the 3D view's rectangle."""
    vx, vy, vw, vh = viewport
    return vx <= x < vx + vw and vy <= y < vy + vh


def _ray(world: World, x: float, y: float, viewport: Rect) -> tuple[Vec3, Vec3]:
    """The camera's ray (origin, unit direction) through window point (x, y) of the 3D view."""
    vx, vy, vw, vh = viewport
    return camera.ray(world.camera, x - vx, y - vy, vw, vh)
