"""What each bound chord does, as rows: the help overlay, `--list-keys` and the README.

One function makes the rows from the action catalogue and the bindings, so the window's
help, the command line and the README's key table (checked by a test) say the same.
"""

from __future__ import annotations

from game.config.actions import KEY_ACTIONS, MOUSE_ACTIONS
from game.config.keys import Bindings, Chord


def _chords(chords: tuple[Chord, ...], quote: str = "") -> str:
    return ", ".join(f"{quote}{c.pretty()}{quote}" for c in chords) or "(unbound)"


def help_rows(bindings: Bindings, quote: str = "") -> list[tuple[str, str]]:
    """(chords, what it does) for every action, in catalogue order, keys then mouse; each
    chord between `quote`s."""
    tables = ((bindings.keys, KEY_ACTIONS), (bindings.mouse, MOUSE_ACTIONS))
    return [(_chords(t.get(a.name, ()), quote), a.help) for t, actions in tables for a in actions]


def markdown_table(bindings: Bindings) -> str:
    """The key and mouse table as Markdown (chords in backticks, pipes escaped)."""
    lines = ["| keys | action |", "|---|---|"]
    lines += [f"| {_cell(keys)} | {_cell(text)} |" for keys, text in help_rows(bindings, "`")]
    return "\n".join(lines) + "\n"


def _cell(text: str) -> str:
    return text.replace("|", "\\|")
