"""Scene and key-binding configuration: TOML in, typed dataclasses out."""

from game.config.loader import load_scene
from game.config.schema import SceneConfig

__all__ = ["SceneConfig", "load_scene"]
