"""Which handler does each action."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from game.world.edits.env import Env
from game.world.world import World

Handler = Callable[[World, Any, Env], str]


#: Each action's handler by name (filled by `game.world.edits.table`).
HANDLERS: dict[str, Handler] = {}
