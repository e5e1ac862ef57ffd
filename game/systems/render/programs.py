"""Shader programs loaded from shaders/ by name, specialised with prepended #defines.

The main pass is compiled per light count, shading mode, shadow setting and PCF taps so
the per-light code is unrolled with constant indices (sampler arrays need them) and no
fragment pays for lights that are not there. Programs are cached by their key.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import moderngl

from game import SHADERS_DIR
from game.systems.render.context import RenderError
from game.systems.render.resources import Resources

INCLUDE = re.compile(r'^\s*#include\s+"([^"/\\]+)"\s*$')
SHADING_DEFINES = {"flat": "SHADING_FLAT", "gouraud": "SHADING_GOURAUD", "phong": "SHADING_PHONG"}


@dataclass(frozen=True)
class SceneKey:
    """Everything that changes the main-pass shader's source."""

    lights: int
    shading: str
    shadows: bool
    pcf: int
    floor_mask: bool = False
    #: The floor's top face, shaded from the floor light map (ks = 0; floor_light.py).
    floor_light: bool = False
    #: The original design's packed-depth shadows (benchmark baseline, original.py).
    original: bool = False
    #: The material has ks = 0: the specular term is skipped (exactly zero anyway).
    no_specular: bool = False


def scene_defines(key: SceneKey) -> dict[str, str]:
    groups = (key.lights + 3) // 4
    return {
        "NUM_LIGHTS": str(key.lights),
        SHADING_DEFINES[key.shading]: "1",
        "SHADOWS": "1" if key.shadows and key.lights > 0 else "0",
        "FLOOR_MASK": "1" if key.floor_mask else "0",
        "FLOOR_LIGHT": "1" if key.floor_light else "0",
        "ORIGINAL": "1" if key.original else "0",
        "NO_SPECULAR": "1" if key.no_specular else "0",
        "PCF_TAPS": str(key.pcf),
        "FOR_EACH_LIGHT(X)": " ".join(f"X({i})" for i in range(key.lights)),
        "FOR_EACH_GROUP(X)": " ".join(f"X({g})" for g in range(groups)),
    }


def source(name: str, defines: dict[str, str] | None = None, folder: Path = SHADERS_DIR) -> str:
    """A shader file's text with `#version 330 core` and the defines in front, and each
    `#include "file"` line replaced by that file from the same folder (GLSL has none)."""
    lines = ["#version 330 core"]
    lines += [f"#define {k} {v}" for k, v in (defines or {}).items()]
    lines.append("#line 1")
    return "\n".join(lines) + "\n" + _expand(folder / name, folder, ())


def _read(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise RenderError(f"{path}: shader file cannot be read ({exc.strerror or exc})") from None


def _expand(path: Path, folder: Path, seen: tuple[Path, ...]) -> str:
    if path in seen:
        raise RenderError(f"{path}: shader files include each other ({seen[0].name})")
    out = []
    for number, line in enumerate(_read(path).splitlines(), start=1):
        match = INCLUDE.match(line)
        if match is None:
            out.append(line)
            continue
        out.append("#line 1")
        out.append(_expand(folder / match.group(1), folder, (*seen, path)))
        out.append(f"#line {number + 1}")  # keep compiler messages on this file's lines
    return "\n".join(out) + "\n"


class Programs:
    """Compiles and caches programs; `get(name, defines)` uses name.vert + name.frag."""

    def __init__(self, resources: Resources, folder: Path = SHADERS_DIR) -> None:
        self._res = resources
        self._folder = folder
        self._cache: dict[tuple, moderngl.Program] = {}
        #: SceneKey -> program, so the per-item lookup skips building and sorting defines.
        self._scenes: dict[SceneKey, moderngl.Program] = {}

    def get(self, name: str, defines: dict[str, str] | None = None) -> moderngl.Program:
        key = (name, tuple(sorted((defines or {}).items())))
        prog = self._cache.get(key)
        if prog is None:
            vs = source(f"{name}.vert", defines, self._folder)
            fs = source(f"{name}.frag", defines, self._folder)
            try:
                prog = self._res.program(vs, fs)
            except moderngl.Error as exc:
                raise RenderError(
                    f"shader {name} failed to compile with {defines}: {exc}"
                ) from None
            self._cache[key] = prog
        return prog

    def scene(self, key: SceneKey) -> moderngl.Program:
        prog = self._scenes.get(key)
        if prog is None:
            prog = self._scenes[key] = self.get("scene", scene_defines(key))
        return prog

    def __len__(self) -> int:
        return len(self._cache)

    def release(self) -> None:
        for prog in self._cache.values():
            self._res.release(prog)
        self._cache.clear()
        self._scenes.clear()


def set_uniform(prog: moderngl.Program, name: str, value: object) -> None:
    """Set a uniform if the compiler kept it (unused uniforms are optimised away)."""
    member = prog.get(name, None)
    if member is None:
        return
    if isinstance(value, bytes):
        member.write(value)
    else:
        member.value = value
