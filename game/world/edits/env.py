"""What actions need from outside the world: files, an image check, the undo history."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from game.world.world import World


def _no_check(path: Path) -> object:
    return None


def _default_screenshot() -> Path:
    return Path("screenshot.png")


class HistoryHooks(Protocol):
    """What the undo, redo and record_view actions ask of the undo history
    (`game.world.history.History`); each returns the HUD message or raises Refused."""

    def undo(self, world: World, count: int) -> str: ...

    def redo(self, world: World, count: int) -> str: ...

    def record_view(self, world: World) -> str: ...

    def seal(self) -> None:
        """The gesture ended: the next edit starts a new entry."""


@dataclass
class Env:
    """What actions need from outside the world: shipped textures, an image check, file names,
    and the undo history (None: undo and redo are refused).

    `check_image` raises `game.errors.AssetError` for a file that cannot be used as a texture.
    """

    textures: Sequence[Path] = ()
    check_image: Callable[[Path], object] = _no_check
    screenshot_path: Callable[[], Path] = _default_screenshot
    save_path: Path = Path("saved_scene.toml")
    history: HistoryHooks | None = None
