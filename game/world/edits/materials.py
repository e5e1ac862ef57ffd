"""Edits of the selection's material: ka, kd, ks, shininess, texture."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from game.config.actions import Action
from game.config.schema import PARAMS
from game.errors import AssetError, UserError
from game.world import state
from game.world.edits.env import Env
from game.world.edits.registry import handles, steps
from game.world.edits.values import step_paths
from game.world.selection import (
    Refused,
    describe,
    material_paths,
)
from game.world.world import World


@steps("material.ka", "material.kd", "material.ks", "material.shininess")
def _material_step(world: World, action: Action, steps: float) -> str:
    """Move ka/kd/ks or shininess of the selection by `steps` of the parameter's step."""
    assert action.param is not None
    param = PARAMS[action.param]
    key = param.path.removeprefix("material.")
    value = step_paths(world, param, material_paths(world, key), steps)
    return f"{describe(world)}: {key} {param.format(value)}"


@handles("texture")
def apply_texture(world: World, value: Any, env: Env) -> str:
    """Set the selection's texture after checking the image loads; Refused otherwise."""
    paths = material_paths(world, "texture")
    path = None if value is None else Path(value).expanduser().resolve()
    if path is not None:
        try:
            if not path.is_file():
                raise AssetError(path, "no such file")
            env.check_image(path)
        except UserError as exc:
            raise Refused(f"cannot use {path.name} as a texture: {_short(exc)}") from None
        except Exception as exc:  # noqa: BLE001 - a broken file must never crash the app
            raise Refused(f"cannot use {path.name} as a texture: {exc}") from None
    for each in paths:
        state.put(world, each, path)
    return f"{describe(world)}: texture {path.name if path else 'none'}"


@handles("texture_next")
def _texture_next(world: World, value: Any, env: Env) -> str:
    return _cycle_texture(world, 1, env)


@handles("texture_prev")
def _texture_prev(world: World, value: Any, env: Env) -> str:
    return _cycle_texture(world, -1, env)


def _cycle_texture(world: World, step: int, env: Env) -> str:
    paths = material_paths(world, "texture")
    options: list[Path | None] = [None, *[Path(p).resolve() for p in env.textures]]
    current = state.get(world, paths[0])
    index = options.index(current) if current in options else 0
    return apply_texture(world, options[(index + step) % len(options)], env)


def _short(exc: Exception) -> str:
    problem = getattr(exc, "problem", None)
    return str(problem if problem else exc)[:80]
