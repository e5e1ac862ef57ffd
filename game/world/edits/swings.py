"""The chain of swings and the hands on it: add and remove a swing, grab, move a mount."""

from __future__ import annotations

from game.world import chain, hands
from game.world.edits.registry import handles, key

key("swing_add")(lambda world, action: chain.add_swing(world))
key("swing_remove")(lambda world, action: chain.remove_swing(world))
handles("grab")(lambda world, value, env: hands.grab(world, value))
handles("move")(lambda world, value, env: hands.move(world, value))
