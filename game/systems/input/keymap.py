"""Bindings -> pyglet key symbols and modifier bits (pyglet is imported only when called)."""

from __future__ import annotations

from game.config.keys import Bindings

#: pyglet's modifier bits (pyglet.window.key.MOD_*), fixed by its API.
MOD_BITS = {"SHIFT": 1, "CTRL": 2, "ALT": 4}


def modifier_names(modifiers: int) -> frozenset[str]:
    """The SHIFT/CTRL/ALT names in a pyglet modifier mask (lock keys ignored)."""
    return frozenset(name for name, bit in MOD_BITS.items() if modifiers & bit)


def symbol_of(name: str) -> int:
    """pyglet's symbol for a key name of `game.config.keys.KEY_NAMES`."""
    from pyglet.window import key

    return int(getattr(key, f"_{name}" if name.isdigit() else name))


def key_table(bindings: Bindings) -> dict[tuple[int, frozenset[str]], str]:
    """(symbol, modifier names) -> action, for every key chord."""
    return {
        (symbol_of(chord.key), chord.modifiers): action
        for action, chords in bindings.keys.items()
        for chord in chords
    }
