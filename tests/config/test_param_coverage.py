"""Every declared scene parameter reaches the loader, the save and the generated docs.

For each key `param(...)` declares, a scene that sets it to a value other than its default
loads that value; the world built from it, saved by the app's path (`world_to_config`, then
`scene_to_toml`), writes it back so that the saved file loads it again; and the generated
docs/scene-format.md has its row. A field added to the schema but dropped by any of them
fails here. (The panel's side is `tests/app/test_panel_coverage.py`.)
"""

from __future__ import annotations

import math
from dataclasses import replace
from enum import Enum
from pathlib import Path
from typing import Any

import pytest

from game.config.loader import load_scene
from game.config.params import Kind, Param
from game.config.schema import SECTIONS, SceneConfig, section_params
from game.config.writer import scene_to_toml
from game.world.build import build_world, world_to_config
from scene_docs import TABLES, scene_format

#: The tables a key's line goes under in a minimal scene, with what the key needs beside it.
HEADER = {
    "swing": "[[swing]]",
    "light": "[[light]]",
    "material": "[ball]\n[ball.material]",
    "mesh": "[ball]\n[ball.mesh]",
}
#: Keys that are only valid with another key beside them.
NEEDS = {
    "ball.collider": 'mesh = "ball"',
    "swing.collider": 'mesh = "board"',
    "swing.center": 'kind = "fixed"',
}

DECLARED = [p for section in SECTIONS for p in section_params(section)]


def _other(p: Param) -> Any:
    """A valid value that is not the default (nor the default a file's context implies)."""
    d = p.default
    if p.kind is Kind.BOOL:
        return not d
    if p.kind is Kind.CHOICE:
        assert p.enum is not None
        return [m for m in p.enum if m != d][-1]
    if p.kind is Kind.ASSET:
        return "wood" if p.asset == "texture" else "board"
    if p.kind is Kind.DIRECTION:
        return (0.6, -0.8, 0.0)
    if p.choices:
        return next(c for c in p.choices if c != d)
    if isinstance(d, tuple):
        return tuple(_toward_an_end(p, v) for v in d)
    return _toward_an_end(p, d)


def _toward_an_end(p: Param, value: float) -> float:
    """Halfway from the default to the lower end (the upper one where there is none below or
    the default sits on it), at the key's written precision."""
    end = p.lo if p.lo is not None and p.lo != value else p.hi
    assert end is not None, p.path
    mid = (value + end) / 2
    if p.kind is Kind.INTEGER:
        return int(mid)
    return p.written(mid)


def _toml(value: Any) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, Enum):
        return f'"{value.value}"'
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, tuple):
        return "[" + ", ".join(repr(v) for v in value) + "]"
    return repr(value)


def _scene_text(p: Param, value: Any) -> str:
    lines = [HEADER.get(p.section, f"[{p.section}]")]
    if p.path in NEEDS:
        lines.append(NEEDS[p.path])
    elif p.section == "mesh" and p.key != "file":
        lines.append('file = "ball"')
    lines.append(f"{p.key} = {_toml(value)}")
    return "\n".join(lines) + "\n"


def _value(cfg: SceneConfig, p: Param) -> Any:
    holder: Any = {
        "swing": cfg.swings[0] if cfg.swings else None,
        "light": cfg.lights[0] if cfg.lights else None,
        "material": cfg.ball.material if cfg.ball else None,
        "mesh": cfg.ball.mesh if cfg.ball else None,
        "ball": cfg.ball,
        "floor": cfg.floor,
    }.get(p.section, getattr(cfg, p.section, None))
    assert holder is not None, f"{p.path}: its table did not load"
    return getattr(holder, p.key)


def _same(p: Param, got: Any, want: Any) -> bool:
    if p.kind is Kind.ASSET:
        return isinstance(got, Path) and got.stem == want
    if isinstance(want, tuple):
        return len(got) == len(want) and all(
            math.isclose(g, w) for g, w in zip(got, want, strict=True)
        )
    if isinstance(want, float):
        return math.isclose(got, want)
    return bool(got == want)


def test_every_declared_key_is_covered_here() -> None:
    """The values chosen below differ from the defaults, so a dropped key cannot pass."""
    assert len(DECLARED) > 60
    for p in DECLARED:
        assert not _same(p, p.default, _other(p)), p.path


@pytest.mark.parametrize("p", DECLARED, ids=lambda p: p.path)
def test_a_declared_key_loads_and_is_saved_back(p: Param, tmp_path: Path) -> None:
    want = _other(p)
    path = tmp_path / "scene.toml"
    path.write_text(_scene_text(p, want), encoding="utf-8")
    cfg = load_scene(path)
    assert _same(p, _value(cfg, p), want), f"the loader dropped {p.path}: {_value(cfg, p)!r}"

    saved_cfg = replace(world_to_config(build_world(cfg)), source=None)
    saved = tmp_path / "saved.toml"
    saved.write_text(scene_to_toml(saved_cfg, tmp_path), encoding="utf-8")
    back = _value(load_scene(saved), p)
    assert _same(p, back, want), f"saving dropped {p.path}: {back!r}"


@pytest.mark.parametrize("p", DECLARED, ids=lambda p: p.path)
def test_a_declared_key_has_its_row_in_the_generated_docs(p: Param) -> None:
    page = scene_format()
    start = page.index(f"## {TABLES[p.section][0]}\n")
    rows = page[start:].split("\n## ", 1)[0]
    assert f"\n| `{p.key}" in rows, p.path
