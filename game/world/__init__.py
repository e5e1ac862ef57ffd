"""The world of entities: plain data that the systems read and write."""

from game.world.build import build_world, world_to_config
from game.world.world import World

__all__ = ["World", "build_world", "world_to_config"]
