"""SwingBall: a ball rolling across a chain of swinging boards, simulated and rendered live.

The shipped data (shaders, meshes and textures, the default scene and key bindings) lives in
the top-level `shaders/`, `assets/` and `config/` folders of a source checkout. A wheel carries
the same folders inside the package as `game/data/` (see `[tool.setuptools]` in
pyproject.toml). The names below are real filesystem paths in both cases, found through
`importlib.resources`, so callers may use any `pathlib.Path` operation on them.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

# numpy's BLAS works on 3x3 and 4x4 matrices here, where a thread pool only costs: its idle
# threads spin between calls, taking a core from the software rasterizer's threads (1.4 %
# of the app's CPU samples on 2 cores). Set before numpy is first imported; a user's own
# setting wins.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

__version__ = "0.1.0"


def _data_root() -> Path:
    """The folder holding shaders/, assets/ and config/: `game/data` in an installed wheel,
    the checkout's root folder when the package is imported from a source tree."""
    installed = resources.files(__name__) / "data"
    if installed.is_dir():
        if not isinstance(installed, Path):
            raise ImportError(
                f"swingball's data folder {installed} is inside an archive; install the "
                "package as files (pip install swingball) so shaders and assets can be read"
            )
        return installed
    return Path(__file__).resolve().parent.parent


#: The folder that holds shaders/, assets/ and config/ (the repository root in a checkout).
ROOT = _data_root()
SHADERS_DIR = ROOT / "shaders"
ASSETS_DIR = ROOT / "assets"
CONFIG_DIR = ROOT / "config"
DEFAULT_SCENE = CONFIG_DIR / "scene.toml"
DEFAULT_KEYS = CONFIG_DIR / "keys.toml"
