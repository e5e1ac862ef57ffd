"""Load and validate a key-binding TOML file: `[keys]` action = chords, `[mouse]` = gestures.

A chord is `"KEY"` or `"MOD+...+KEY"` with MOD one of SHIFT, CTRL, ALT; modifiers must match
exactly when the key is pressed. Mouse gestures are `LEFT_DRAG`, `RIGHT_DRAG`,
`MIDDLE_DRAG`, `LEFT_CLICK`, `RIGHT_CLICK`, `MIDDLE_CLICK` or `WHEEL`, with the same
modifiers. A user file given with `--keys` is laid over the defaults: the actions it names
take its chords, and a chord it uses is taken away from any default action that had it.
Mouse actions that need the press in different places (`places`: a light's handle, an
object, anywhere) may share a chord; within one place a chord fires one action.
Errors are `ConfigError`s naming the file, the key path, what was found and what was expected.

This module knows nothing of pyglet: key names are checked against `KEY_NAMES`, and the input
system turns them into pyglet symbols.

What each bound chord does is said by one function, `help_rows`, from the action catalogue
and the bindings, so the window's help, `--list-keys` and the README's key table (checked by
a test) say the same.
"""

from __future__ import annotations

import string
from collections.abc import Collection
from dataclasses import dataclass
from pathlib import Path

from game import DEFAULT_KEYS
from game.config.actions import ACTIONS, KEY_ACTION_NAMES, MOUSE_ACTION_NAMES, Gesture
from game.config.loader import read_toml
from game.config.reader import Table, did_you_mean
from game.errors import ConfigError

MODIFIERS: tuple[str, ...] = ("SHIFT", "CTRL", "ALT")
#: The keys with a name, in the order errors list them, and how the help overlay writes each.
_NAMED = {
    "ESCAPE": "Esc",
    "SPACE": "Space",
    "TAB": "Tab",
    "RETURN": "Enter",
    "ENTER": "ENTER",
    "BACKSPACE": "Backspace",
    "DELETE": "Del",
    "INSERT": "Ins",
    "HOME": "Home",
    "END": "End",
    "PAGEUP": "PgUp",
    "PAGEDOWN": "PgDn",
    "LEFT": "Left",
    "RIGHT": "Right",
    "UP": "Up",
    "DOWN": "Down",
    "MINUS": "-",
    "EQUAL": "=",
    "PLUS": "+",
    "BRACKETLEFT": "[",
    "BRACKETRIGHT": "]",
    "COMMA": ",",
    "PERIOD": ".",
    "SLASH": "/",
    "BACKSLASH": "\\",
    "SEMICOLON": ";",
    "APOSTROPHE": "'",
    "GRAVE": "`",
    "NUM_ADD": "Num+",
    "NUM_SUBTRACT": "Num-",
    "NUM_MULTIPLY": "Num*",
    "NUM_DIVIDE": "Num/",
    "NUM_DECIMAL": "Num.",
    "NUM_ENTER": "NumEnter",
}
#: Key names a chord may end with (pyglet's names; digits are written without underscore).
KEY_NAMES: tuple[str, ...] = (
    tuple(string.ascii_uppercase)
    + tuple(string.digits)
    + tuple(f"F{i}" for i in range(1, 13))
    + tuple(f"NUM_{i}" for i in range(10))
    + tuple(_NAMED)
)
GESTURES: tuple[str, ...] = (
    *(f"{button}_{kind}" for kind in ("DRAG", "CLICK") for button in ("LEFT", "RIGHT", "MIDDLE")),
    "WHEEL",
)
_PRETTY = _NAMED | {f"NUM_{i}": f"Num{i}" for i in range(10)}
_PRETTY |= {g: g.lower().replace("_", " ") for g in GESTURES}
#: What a binding file's chords must look like, for its errors.
_KEY_EXPECTED = (
    'a chord or list of chords like "P" or "CTRL+S" (modifiers SHIFT, CTRL, ALT; keys '
    "A-Z, 0-9, F1-F12, NUM_0-NUM_9, " + ", ".join(list(_NAMED)[:12]) + ", ...)"
)
_GESTURE_EXPECTED = (
    'a gesture or list of gestures like "LEFT_DRAG" or "CTRL+WHEEL" (one of '
    + ", ".join(GESTURES)
    + "; modifiers SHIFT, CTRL, ALT)"
)


@dataclass(frozen=True)
class Chord:
    """A key (or mouse gesture) and the exact set of modifiers held with it."""

    key: str
    modifiers: frozenset[str] = frozenset()

    def __str__(self) -> str:
        return "+".join([*(m for m in MODIFIERS if m in self.modifiers), self.key])

    def pretty(self) -> str:
        """How the help overlay writes it: "Ctrl+S", "]", "Shift+left drag"."""
        mods = [m.capitalize() for m in MODIFIERS if m in self.modifiers]
        return "+".join([*mods, _PRETTY.get(self.key, self.key)])


@dataclass(frozen=True)
class Bindings:
    """Which chords fire which action; `keys` and `mouse` keep the catalogue's order."""

    keys: dict[str, tuple[Chord, ...]]
    mouse: dict[str, tuple[Chord, ...]]

    def mouse_places(self) -> dict[Chord, dict[str, str]]:
        """Chord -> {place: action}: each mouse action under the place its press must land."""
        out: dict[Chord, dict[str, str]] = {}
        for action, chords in self.mouse.items():
            for chord in chords:
                out.setdefault(chord, {})[_place(action)] = action
        return out


def parse_chord(text: str, names: Collection[str]) -> Chord | None:
    """`"CTRL+S"` -> Chord("S", {"CTRL"}); None when the text is not a valid chord."""
    parts = [p.strip().upper() for p in text.split("+")]
    if len(parts) > 1 and parts[-1] == "" and parts[-2] == "":
        parts = [*parts[:-2], "PLUS"]  # "CTRL++" means CTRL+PLUS
    *mods, key = parts
    if key not in names or len(set(mods)) != len(mods) or any(m not in MODIFIERS for m in mods):
        return None
    return Chord(key, frozenset(mods))


def load_key_bindings(
    user: Path | str | None = None, default: Path | str = DEFAULT_KEYS
) -> Bindings:
    """The default bindings (every action of `game.config.actions` bound), with `user`'s laid
    over them if given: the actions it names take its chords, and a chord it uses is taken
    away from any default action that had it."""
    base = load_bindings(default)
    check_complete(base, Path(default))
    if user is None or Path(user).resolve() == Path(default).resolve():
        return base
    return load_bindings(user, base)


def load_bindings(path: Path | str, base: Bindings | None = None) -> Bindings:
    """Read one binding file; with `base`, lay it over those bindings."""
    path = Path(path).expanduser().resolve()
    root = Table(read_toml(path), path)
    keys = _section(root.table("keys"), KEY_ACTION_NAMES, KEY_NAMES, _KEY_EXPECTED)
    mouse = _section(root.table("mouse"), MOUSE_ACTION_NAMES, GESTURES, _GESTURE_EXPECTED)
    root.finish()
    if base is None:  # every action unbound, in the catalogue's order
        base = Bindings(dict.fromkeys(KEY_ACTION_NAMES, ()), dict.fromkeys(MOUSE_ACTION_NAMES, ()))
    return Bindings(_overlay(base.keys, keys), _overlay(base.mouse, mouse))


#: What the chord of a mouse action of each gesture must end with.
_GESTURE_ENDS = {Gesture.DRAG: "_DRAG", Gesture.CLICK: "_CLICK", Gesture.WHEEL: "WHEEL"}


def _place(action: str) -> str:
    """Where the action's press must land (`Action.where`): within a place, a chord fires
    one action; actions of different places may share it."""
    return ACTIONS[action].where.value


def _section(
    t: Table | None, actions: tuple[str, ...], names: Collection[str], expected: str
) -> dict[str, tuple[Chord, ...]]:
    if t is None:
        return {}
    out: dict[str, tuple[Chord, ...]] = {}
    owner: dict[tuple[Chord, str], str] = {}
    for name in t.data:
        if name not in actions:
            hint = did_you_mean(name, actions)
            raise t.error(name, "an unknown action", f"one of: {', '.join(actions)}{hint}")
    for action in filter(t.has, actions):
        value = t.data[action]
        items = [value] if isinstance(value, str) else value
        if not isinstance(items, list) or not all(isinstance(i, str) for i in items):
            raise t.error(action, value, expected)
        chords = []
        for item in items:
            chord = parse_chord(item, names)
            if chord is None:
                raise t.error(action, value, expected)
            need = _GESTURE_ENDS.get(ACTIONS[action].gesture)
            if need and not chord.key.endswith(need):
                raise t.error(action, value, f"a gesture ending in {need} for '{action}'")
            other = owner.setdefault((chord, _place(action)), action)
            if other != action:
                bound = f"{chord} is bound to '{other}' in this file"
                raise t.error(action, value, f"a chord not already bound ({bound})")
            chords.append(chord)
        out[action] = tuple(dict.fromkeys(chords))
    return out


def _overlay(
    base: dict[str, tuple[Chord, ...]], user: dict[str, tuple[Chord, ...]]
) -> dict[str, tuple[Chord, ...]]:
    taken = {(chord, _place(a)) for a, chords in user.items() for chord in chords}
    return {
        action: user[action]
        if action in user
        else tuple(c for c in chords if (c, _place(action)) not in taken)
        for action, chords in base.items()
    }


def check_complete(bindings: Bindings, file: Path) -> None:
    """Reject a default binding file that leaves an action with no way to fire it."""
    for section, table in (("keys", bindings.keys), ("mouse", bindings.mouse)):
        for action, chords in table.items():
            if not chords:
                raise ConfigError(
                    file,
                    f"{section}.{action}",
                    "nothing (the action is unbound)",
                    "at least one chord for every action in the default bindings",
                )


def _chords(chords: tuple[Chord, ...], quote: str = "") -> str:
    return ", ".join(f"{quote}{c.pretty()}{quote}" for c in chords) or "(unbound)"


def help_rows(bindings: Bindings, quote: str = "") -> list[tuple[str, str]]:
    """(chords, what it does) for every action, in catalogue order, keys then mouse; each
    chord between `quote`s."""
    tables = ((bindings.keys, KEY_ACTION_NAMES), (bindings.mouse, MOUSE_ACTION_NAMES))
    return [(_chords(t.get(a, ()), quote), ACTIONS[a].help) for t, names in tables for a in names]


def markdown_table(bindings: Bindings) -> str:
    """The key and mouse table as Markdown (chords in backticks, pipes escaped)."""
    lines = ["| keys | action |", "|---|---|"]
    lines += [f"| {_cell(keys)} | {_cell(text)} |" for keys, text in help_rows(bindings, "`")]
    return "\n".join(lines) + "\n"


def _cell(text: str) -> str:
    return text.replace("|", "\\|")
