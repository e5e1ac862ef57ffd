"""The app's bindings: the shipped `config/keys.toml`, optionally overlaid by a user file."""

from __future__ import annotations

from pathlib import Path

from game import DEFAULT_KEYS
from game.config.actions import (
    CLICK_ACTIONS,
    DRAG_ACTIONS,
    KEY_ACTION_NAMES,
    MOUSE_ACTION_NAMES,
    WHEEL_ACTIONS,
    WHERE,
)
from game.config.keys import Bindings, check_complete, load_bindings


def load_key_bindings(
    user: Path | str | None = None, default: Path | str = DEFAULT_KEYS
) -> Bindings:
    """The default bindings (every action bound), with `user`'s laid over them if given."""

    def load(path: Path | str, base: Bindings | None) -> Bindings:
        return load_bindings(
            path,
            KEY_ACTION_NAMES,
            MOUSE_ACTION_NAMES,
            drag=DRAG_ACTIONS,
            click=CLICK_ACTIONS,
            wheel=WHEEL_ACTIONS,
            places={name: where.value for name, where in WHERE.items()},
            base=base,
        )

    base = load(default, None)
    check_complete(base, Path(default))
    if user is None or Path(user).resolve() == Path(default).resolve():
        return base
    return load(user, base)
