"""What each bound chord does, as rows: the help overlay, `--list-keys` and the README.

One function makes the rows from the action catalogue and the bindings, so the window's
help, the command line and the README's key table (checked by a test) say the same.
"""

from __future__ import annotations

from game.config.actions import KEY_ACTIONS, MOUSE_ACTIONS
from game.config.keys import Bindings, Chord


def _chords(chords: tuple[Chord, ...], quote: str = "") -> str:
    return ", ".join(f"{quote}{c.pretty()}{quote}" for c in chords) or "(unbound)"


def help_rows(bindings: Bindings) -> list[tuple[str, str]]:
    """(chords, what it does) for every action, in catalogue order, keys then mouse."""
    rows = [(_chords(bindings.keys.get(a.name, ())), a.help) for a in KEY_ACTIONS]
    rows += [(_chords(bindings.mouse.get(a.name, ())), a.help) for a in MOUSE_ACTIONS]
    return rows


def markdown_table(bindings: Bindings) -> str:
    """The key and mouse table as Markdown (chords in backticks, pipes escaped)."""
    lines = ["| keys | action |", "|---|---|"]
    for table, actions in ((bindings.keys, KEY_ACTIONS), (bindings.mouse, MOUSE_ACTIONS)):
        for a in actions:
            keys = _chords(table.get(a.name, ()), "`")
            lines.append(f"| {_cell(keys)} | {_cell(a.help)} |")
    return "\n".join(lines) + "\n"


def _cell(text: str) -> str:
    return text.replace("|", "\\|")
