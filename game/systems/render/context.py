"""GL context creation and the capability check the renderer needs at start.

Everything the renderer uses is core GL 3.3 except anisotropic filtering, which is used only
where present. A context that lacks something gives one `RenderError` naming it; the limits
it is checked against (texture units, sizes, varyings) are read through limits.read_limits.
Extra requirements (a GL version such as "4.6", or extension names) can be asked for in the
SWINGBALL_GL_REQUIRE environment variable, comma-separated: to check a driver before relying
on it, and to test that a missing feature stops the app at start with its name.
"""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Sequence
from typing import Any

import moderngl

from game import native
from game.config.schema import MAX_LIGHTS
from game.errors import UserError
from game.systems.render.limits import (
    MIN_TEXTURE_UNITS,
    GlLimits,
    combined_units_needed,
    limit_fields,
    read_limits,
)

MIN_TEXTURE_SIZE = 4096
#: Varying components at MAX_LIGHTS lights: a light-space position (3) and Gouraud terms (2)
#: per light, plus the world position, normal and uv.
MIN_VARYINGS = MAX_LIGHTS * (3 + 2) + 3 + 3 + 2
#: Environment variable naming extra required features, comma-separated.
REQUIRE_ENV = "SWINGBALL_GL_REQUIRE"


class RenderError(UserError):
    """The GL context cannot run this renderer (names the missing capability)."""


def check_capabilities(
    ctx: moderngl.Context, required: Sequence[str] | None = None, limits: GlLimits | None = None
) -> GlLimits:
    """Raise RenderError naming the first missing feature; when all is there, return the
    limits checked.

    `required` adds GL versions or extension names (default: SWINGBALL_GL_REQUIRE,
    comma-separated: "4.6,GL_ARB_bindless_texture"); `limits` replaces the context's own
    (default: `read_limits(ctx)`)."""
    have = f"{ctx.version_code // 100}.{ctx.version_code // 10 % 10}"
    renderer = ctx.info.get("GL_RENDERER", "unknown renderer")
    if ctx.version_code < 330:
        raise RenderError(f"OpenGL 3.3 core is required, this context offers {have} ({renderer})")
    checked = read_limits(ctx) if limits is None else limits
    check_limits(checked)
    if required is None:
        required = [f.strip() for f in os.environ.get(REQUIRE_ENV, "").split(",") if f.strip()]
    for feature in required:
        version = re.fullmatch(r"(\d+)\.(\d)", feature)
        if version is not None:
            if ctx.version_code < int(version[1]) * 100 + int(version[2]) * 10:
                raise RenderError(
                    f"OpenGL {feature} is required ({REQUIRE_ENV}), this context "
                    f"offers {have} ({renderer})"
                )
        elif feature not in ctx.extensions:
            raise RenderError(
                f"the OpenGL extension {feature} is required ({REQUIRE_ENV}); "
                f"this OpenGL {have} context ({renderer}) does not offer it"
            )
    return checked


def check_limits(limits: GlLimits) -> None:
    """RenderError naming the first limit below what the renderer needs."""
    needs = {
        "texture_units": MIN_TEXTURE_UNITS,
        "combined_texture_units": combined_units_needed(limits),
        "max_texture_size": MIN_TEXTURE_SIZE,
        "fragment_inputs": MIN_VARYINGS,
    }
    for f in limit_fields():
        have, need = getattr(limits, f.name), needs[f.name]
        if have < need:
            raise RenderError(
                f"the GL context has {have} {f.metadata['what']} ({f.metadata['key']}); the "
                f"renderer needs {need} ({limits.renderer})"
            )


#: GL_RENDERER substrings of CPU rasterizers.
SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "swiftshader")


def is_software(renderer: str) -> bool:
    """Whether a GL_RENDERER string names a CPU rasterizer."""
    name = renderer.lower()
    return any(s in name for s in SOFTWARE_RENDERERS)


def cpu_rasterizer(ctx: moderngl.Context) -> bool:
    """Whether the context renders on a CPU rasterizer (its GL_RENDERER names one)."""
    return is_software(str(ctx.info.get("GL_RENDERER", "")))


def texture_anisotropy(ctx: moderngl.Context) -> float:
    """The anisotropy albedo textures are filtered with: the context's most on a GPU, where
    it is nearly free (1 without the anisotropy extension); 1 (trilinear) on a CPU
    rasterizer, where llvmpipe's anisotropic path
    cost 35 ms of an 83 ms frame (the default scene at 1280x720, 2 lights: the floor seen
    to the distance) for detail far from the ball."""
    names = {"GL_EXT_texture_filter_anisotropic", "GL_ARB_texture_filter_anisotropic"}
    if cpu_rasterizer(ctx) or not names & ctx.extensions:
        return 1.0
    return float(getattr(ctx, "max_anisotropy", 1.0) or 1.0)


def create_headless(size: tuple[int, int]) -> tuple[moderngl.Context, moderngl.Framebuffer]:
    """A standalone context (no display needed) and an RGBA8 + depth framebuffer.

    EGL on Linux (no X server needed); elsewhere moderngl's default (CGL on macOS, a hidden
    WGL window on Windows). A missing EGL/GL library is named with its package."""
    linux = sys.platform.startswith("linux")
    try:
        settings: dict[str, Any] = {"backend": "egl"} if linux else {}
        ctx = moderngl.create_standalone_context(require=330, **settings)
    except Exception as exc:  # moderngl raises bare Exception subclasses per backend
        raise RenderError(
            native.missing(native.HEADLESS)
            or f"cannot create a headless OpenGL 3.3 context{' through EGL' if linux else ''}: "
            f"{exc}"
        ) from None
    check_capabilities(ctx)
    return ctx, offscreen_framebuffer(ctx, size)


def offscreen_framebuffer(ctx: moderngl.Context, size: tuple[int, int]) -> moderngl.Framebuffer:
    """An RGBA8 colour + 24-bit depth framebuffer of `size` (width, height)."""
    w, h = int(size[0]), int(size[1])
    if w < 1 or h < 1:
        raise RenderError(f"framebuffer size {w}x{h} must be at least 1x1")
    color = ctx.renderbuffer((w, h), 4)
    depth = ctx.depth_renderbuffer((w, h))
    return ctx.framebuffer(color_attachments=[color], depth_attachment=depth)
