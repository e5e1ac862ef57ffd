"""SwingBall: a ball rolling across a chain of swinging boards, simulated and rendered live."""

from pathlib import Path

__version__ = "0.1.0"

#: The project's root folder: shaders/, assets/ and config/ live here.
ROOT = Path(__file__).resolve().parent.parent
SHADERS_DIR = ROOT / "shaders"
ASSETS_DIR = ROOT / "assets"
CONFIG_DIR = ROOT / "config"
DEFAULT_SCENE = CONFIG_DIR / "scene.toml"
DEFAULT_KEYS = CONFIG_DIR / "keys.toml"
