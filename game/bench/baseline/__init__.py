"""Benchmark baselines: other renderers measured against the product's, kept out of it.

`OriginalRenderer` is the original course design's shadow method (`swingball bench lights`).
Baselines compose the renderer's shared scene drawing (game/systems/render/scene.py) and
have their own shaders in shaders/baseline/; the product's shaders carry nothing of theirs.
"""

from game.bench.baseline.original import OriginalRenderer

__all__ = ["OriginalRenderer"]
