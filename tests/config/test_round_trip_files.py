"""Saving against files written by hand: every_key.toml sets every key a scene file can hold
(each away from its default); saving what it loads must write every_key.expected.toml's
values. A key that both the loader and the writer dropped would pass a load-save-load round
trip, not this. Values are compared once parsed (numbers to 1e-9), never as bytes, so the
writer's number formatting is free."""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path
from typing import Any

import pytest

from game.config.loader import load_scene
from game.config.schema import SECTIONS, section_params
from game.config.writer import save_scene

DATA = Path(__file__).parent / "data"
EVERY_KEY = DATA / "every_key.toml"
EXPECTED = DATA / "every_key.expected.toml"


def _parsed(path: Path) -> dict[str, Any]:
    return tomllib.loads(path.read_text(encoding="utf-8"))


def _differences(a: Any, b: Any, where: str = "") -> list[str]:
    """Where two parsed TOML values differ (numbers within 1e-9)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = [f"{where}.{k}: only in {'saved' if k in a else 'expected'}" for k in a.keys() ^ b]
        for k in a.keys() & b.keys():
            out += _differences(a[k], b[k], f"{where}.{k}" if where else k)
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{where}: {len(a)} items saved, {len(b)} expected"]
        return [
            d
            for i, (x, y) in enumerate(zip(a, b, strict=True))
            for d in _differences(x, y, f"{where}[{i}]")
        ]
    numbers = (int, float)
    if isinstance(a, numbers) and isinstance(b, numbers) and not isinstance(a, bool):
        return [] if math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9) else [f"{where}: {a} != {b}"]
    return [] if a == b else [f"{where}: {a!r} != {b!r}"]


def _keys(value: Any, section: str, found: dict[str, set[str]]) -> None:
    """Every key of every table in a parsed scene, by the schema section it belongs to."""
    if isinstance(value, list):
        for item in value:
            _keys(item, section, found)
        return
    if not isinstance(value, dict):
        return
    for key, sub in value.items():
        found.setdefault(section, set()).add(key)
        if key in SECTIONS or key in ("swing", "light"):
            _keys(sub, "material" if key == "material" else "mesh" if key == "mesh" else key, found)


def test_the_hand_written_file_holds_every_declared_key() -> None:
    found: dict[str, set[str]] = {}
    for name, table in _parsed(EVERY_KEY).items():
        _keys(table, name, found)
    for section in SECTIONS:
        declared = {p.key for p in section_params(section)}
        assert declared <= found.get(section, set()), (
            f"[{section}] lacks {declared - found.get(section, set())}"
        )


@pytest.mark.parametrize("section", ["simulation", "camera", "scene", "render"])
def test_the_hand_written_file_sets_each_key_away_from_its_default(section: str) -> None:
    """(The tables with defaults of their own; a saved value equal to its default could
    come from a writer that wrote nothing and a loader that filled the default in.)"""
    loaded = getattr(load_scene(EVERY_KEY), section)
    defaults = SECTIONS[section]()
    same = [
        p.key for p in section_params(section) if getattr(loaded, p.key) == getattr(defaults, p.key)
    ]
    assert same == [], f"[{section}] keys at their default: {same}"


def test_saving_writes_every_key_the_hand_written_file_expects(tmp_path: Path) -> None:
    saved = save_scene(load_scene(EVERY_KEY), tmp_path / "saved.toml")
    problems = _differences(_parsed(saved), _parsed(EXPECTED))
    assert problems == [], "\n".join(problems)


def test_the_expected_file_is_the_same_scene(tmp_path: Path) -> None:
    a, b = load_scene(EVERY_KEY), load_scene(EXPECTED)
    assert dataclasses.replace(a, source=None) == dataclasses.replace(b, source=None)
