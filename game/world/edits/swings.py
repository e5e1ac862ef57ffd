"""The chain of swings and the hands on it: add and remove a swing, grab, move a mount."""

from __future__ import annotations

from game.world import chain, hands
from game.world.edits.registry import handles

handles("swing_add")(lambda world, action, value, env: chain.add_swing(world))
handles("swing_remove")(lambda world, action, value, env: chain.remove_swing(world))
handles("grab")(lambda world, action, value, env: hands.grab(world, value))
handles("move")(lambda world, action, value, env: hands.move(world, value))
