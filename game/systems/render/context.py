"""GL context creation and the capability check the renderer needs at start.

Everything the renderer uses is core GL 3.3 except anisotropic filtering, which is used only
where present. A context that lacks something gives one `RenderError` naming it.
"""

from __future__ import annotations

import moderngl

from game.errors import UserError

#: Texture units the renderer needs at 16 lights: albedo, 16 shadow maps, 4 floor masks.
MIN_TEXTURE_UNITS = 21
MIN_TEXTURE_SIZE = 4096
#: Varying components at 16 lights: 16 light-space positions, 16 Gouraud terms, the rest.
MIN_VARYINGS = 96


class RenderError(UserError):
    """The GL context cannot run this renderer (names the missing capability)."""


def check_capabilities(ctx: moderngl.Context) -> None:
    """Raise RenderError naming the first missing feature; return quietly when all is there."""
    if ctx.version_code < 330:
        raise RenderError(
            f"OpenGL 3.3 core is required, this context offers {ctx.version_code // 100}."
            f"{ctx.version_code // 10 % 10} ({ctx.info.get('GL_RENDERER', 'unknown renderer')})")
    checks = [
        ("GL_MAX_TEXTURE_IMAGE_UNITS", MIN_TEXTURE_UNITS, "fragment texture units"),
        ("GL_MAX_TEXTURE_SIZE", MIN_TEXTURE_SIZE, "texture size"),
        ("GL_MAX_FRAGMENT_INPUT_COMPONENTS", MIN_VARYINGS, "fragment input components"),
    ]
    for key, need, what in checks:
        have = ctx.info.get(key)
        if have is not None and int(have) < need:
            raise RenderError(f"the GL context has {have} {what} ({key}); the renderer needs "
                              f"{need} ({ctx.info.get('GL_RENDERER', '?')})")


def max_anisotropy(ctx: moderngl.Context) -> float:
    """The largest anisotropy the context allows (1.0 when the extension is missing)."""
    names = ctx.extensions
    if not ({"GL_EXT_texture_filter_anisotropic", "GL_ARB_texture_filter_anisotropic"} & names):
        return 1.0
    return float(getattr(ctx, "max_anisotropy", 1.0) or 1.0)


def create_headless(size: tuple[int, int], samples: int = 0
                    ) -> tuple[moderngl.Context, moderngl.Framebuffer]:
    """A standalone EGL context (no display needed) and an RGBA8 + depth framebuffer."""
    try:
        ctx = moderngl.create_standalone_context(backend="egl", require=330)
    except Exception as exc:  # moderngl raises bare Exception subclasses per backend
        raise RenderError(f"cannot create a headless OpenGL 3.3 context through EGL: {exc}"
                          ) from None
    check_capabilities(ctx)
    return ctx, offscreen_framebuffer(ctx, size, samples)


def offscreen_framebuffer(ctx: moderngl.Context, size: tuple[int, int],
                          samples: int = 0) -> moderngl.Framebuffer:
    """An RGBA8 colour + 24-bit depth framebuffer of `size` (width, height)."""
    w, h = int(size[0]), int(size[1])
    if w < 1 or h < 1:
        raise RenderError(f"framebuffer size {w}x{h} must be at least 1x1")
    color = ctx.renderbuffer((w, h), 4, samples=samples)
    depth = ctx.depth_renderbuffer((w, h), samples=samples)
    return ctx.framebuffer(color_attachments=[color], depth_attachment=depth)
