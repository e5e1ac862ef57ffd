"""The scene example in the README is a scene the loader accepts, as a user would paste it."""

from __future__ import annotations

import re
from pathlib import Path

from game import ROOT
from game.config.loader import load_scene


def test_readme_scene_example_loads(tmp_path: Path) -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```toml\n(.*?)```", readme, flags=re.S)
    assert blocks, "the README shows a TOML scene example"
    scene = tmp_path / "example.toml"
    scene.write_text(blocks[0], encoding="utf-8")
    cfg = load_scene(scene)
    assert cfg.ball is not None and cfg.ball.position == (-1.8, 1.7)
    assert len(cfg.swings) == 1 and len(cfg.lights) == 1
