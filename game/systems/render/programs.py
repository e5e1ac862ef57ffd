"""Shader programs loaded from shaders/ by name, specialised with prepended #defines.

The main pass is compiled per light count, shading mode, shadow path and PCF taps so the
per-light code is unrolled with constant indices (sampler arrays need them) and no fragment
pays for lights that are not there. Programs are cached by their key. Every program also
gets the constants Python and GLSL share (`shared_defines`): MAX_LIGHTS, LIGHTS_PER_MASK,
PCF_REACH_TEXELS and the ShadowPath and ToneMap numbers, so no shader writes them out.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import moderngl

from game import SHADERS_DIR
from game.config.schema import MAX_LIGHTS, ShadingMode, ToneMap
from game.systems.render.context import RenderError
from game.systems.render.limits import LIGHTS_PER_MASK, PCF_REACH_TEXELS, mask_groups
from game.systems.render.modes import ShadowPath, enum_defines, mode_define
from game.systems.render.resources import Resources

#: The uniform-block binding point of the lights' block (shaders/lights.glsl, scene.LightBlock),
#: and the block's name in the shaders.
LIGHTS_BINDING = 1
LIGHTS_BLOCK = "Lights"
INCLUDE = re.compile(r'^\s*#include\s+"([^"/\\]+)"\s*$')


def shared_defines() -> dict[str, str]:
    """The constants every shader is compiled with."""
    return {
        "MAX_LIGHTS": str(MAX_LIGHTS),
        "LIGHTS_PER_MASK": str(LIGHTS_PER_MASK),
        "PCF_REACH_TEXELS": repr(PCF_REACH_TEXELS),
        **enum_defines("SHADOW_PATH", ShadowPath),
        **enum_defines("TONE_MAP", ToneMap),
        "ALBEDO_DISPLAY": "0",
    }


def for_each(count: int) -> str:
    """`X(0) X(1) ... X(count - 1)`: a macro body that unrolls a loop with constant indices."""
    return " ".join(f"X({i})" for i in range(count))


@dataclass(frozen=True)
class SceneKey:
    """Everything that changes the main-pass shader's source."""

    lights: int
    shading: ShadingMode
    shadow_path: ShadowPath
    pcf: int
    #: The material has ks = 0: the specular term is skipped (exactly zero anyway).
    no_specular: bool = False
    #: Depth maps sharing one texture as tiles (1: a texture per light; limits.py).
    maps_per_texture: int = 1
    #: The display transform's tone map (shaders/output.glsl).
    tone_map: ToneMap = ToneMap.NONE
    #: The floor light map was prefiltered for the taps this frame: the floor reads one.
    floor_prefiltered: bool = False


def scene_defines(key: SceneKey) -> dict[str, str]:
    path = key.shadow_path if key.lights > 0 else ShadowPath.NONE
    per = max(key.maps_per_texture, 1)
    return {
        "NUM_LIGHTS": str(key.lights),
        mode_define("SHADING", ShadingMode(key.shading)): "1",
        "SHADOW_PATH": mode_define("SHADOW_PATH", path),
        "NO_SPECULAR": "1" if key.no_specular else "0",
        "PCF_TAPS": str(key.pcf),
        "MAPS_PER_TEXTURE": str(per),
        "SHADOW_TEXTURES": str(-(-key.lights // per)),
        "FOR_EACH_LIGHT(X)": for_each(key.lights),
        "FOR_EACH_GROUP(X)": for_each(mask_groups(key.lights)),
        "TONE_MAP": mode_define("TONE_MAP", ToneMap(key.tone_map)),
        "FLOOR_PREFILTERED": "1" if key.floor_prefiltered else "0",
    }


def source(name: str, defines: Mapping[str, str] | None = None, folder: Path = SHADERS_DIR) -> str:
    """A shader file's text with `#version 330 core` and the defines in front, and each
    `#include "file"` line replaced by that file (GLSL has none): from the including file's
    folder if it is there, else from `folder` (so shaders/baseline/ shares shaders/'s)."""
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
        beside = path.parent / match.group(1)
        included = beside if beside.is_file() else folder / match.group(1)
        # The #line after it keeps compiler messages on this file's lines.
        out += ["#line 1", _expand(included, folder, (*seen, path)), f"#line {number + 1}"]
    return "\n".join(out) + "\n"


class Programs:
    """Compiles and caches programs: `get(name, defines)` uses name.vert + name.frag."""

    def __init__(self, resources: Resources, defines: Mapping[str, str] | None = None) -> None:
        self._res = resources
        #: Where the shader files are read (the overhead bench points it at edited copies).
        self._folder = SHADERS_DIR
        #: Defines every program of this cache gets after the shared ones (the context's).
        self._defines = dict(defines or {})
        self._cache: dict[tuple[str, str, tuple[tuple[str, str], ...]], moderngl.Program] = {}
        #: SceneKey -> program, so the per-item lookup skips building and sorting defines.
        self._scenes: dict[SceneKey, moderngl.Program] = {}

    def get(
        self, name: str, defines: Mapping[str, str] | None = None, vertex: str | None = None
    ) -> moderngl.Program:
        """The program of `name`.frag and `vertex`.vert (default `name`.vert), compiled
        with `defines` after the shared ones (`shared_defines`, then the cache's own)."""
        vertex = vertex or name
        key = (vertex, name, tuple(sorted((defines or {}).items())))
        prog = self._cache.get(key)
        if prog is None:
            full = {**shared_defines(), **self._defines, **(defines or {})}
            vs = source(f"{vertex}.vert", full, self._folder)
            fs = source(f"{name}.frag", full, self._folder)
            try:
                prog = self._res.track(self._res.ctx.program(vertex_shader=vs, fragment_shader=fs))
            except moderngl.Error as exc:
                raise RenderError(
                    f"shader {name} failed to compile with {dict(defines or {})}: {exc}"
                ) from None
            # Programs that kept the lights' block read it from LIGHTS_BINDING.
            block = prog.get(LIGHTS_BLOCK, None)
            if isinstance(block, moderngl.UniformBlock):
                block.binding = LIGHTS_BINDING
            self._cache[key] = prog
        return prog

    def scene(self, key: SceneKey) -> moderngl.Program:
        """The main pass's program for `key` (shaders/scene.*)."""
        prog = self._scenes.get(key)
        if prog is None:
            prog = self._scenes[key] = self.get("scene", scene_defines(key))
        return prog

    def compiled(self) -> list[moderngl.Program]:
        """Every program compiled so far."""
        return list(self._cache.values())


def kept_uniform(prog: moderngl.Program, name: str) -> moderngl.Uniform | None:
    """The uniform `name` of `prog`, None where the compiler optimised it away (unused)."""
    member = prog.get(name, None)
    return member if isinstance(member, moderngl.Uniform) else None


def uniform_bytes(
    prog: moderngl.Program, data: Mapping[str, bytes]
) -> list[tuple[moderngl.Uniform, bytes]]:
    """The uniforms of `data` (name: its bytes) that the compiler kept in `prog`, paired
    with their bytes (to be written with `Uniform.write`)."""
    kept = ((kept_uniform(prog, name), value) for name, value in data.items())
    return [(member, value) for member, value in kept if member is not None]


def set_uniform(prog: moderngl.Program, name: str, value: object) -> None:
    """Set a uniform if the compiler kept it (unused uniforms are optimised away)."""
    member = kept_uniform(prog, name)
    if member is None:
        return
    if isinstance(value, bytes):
        member.write(value)
    else:
        member.value = value
