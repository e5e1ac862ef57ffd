"""Draw Dear ImGui's draw data with moderngl (imgui-bundle's own backends need PyOpenGL).

One program (shaders/imgui.vert, imgui.frag), one vertex array over two streamed buffers,
and one moderngl texture per ImGui texture (the font atlas; linear filtering and texture
unit 0, moderngl's and GL's defaults), created and updated as ImGui asks (the 1.92
`RendererHasTextures` protocol). Each draw command is one `render` call with its scissor
rectangle.
"""

from __future__ import annotations

import ctypes
from typing import Any

import moderngl
import numpy as np
from imgui_bundle import imgui

from game.systems.render.programs import set_uniform, source


class ImGuiRenderer:
    """Renders `imgui.get_draw_data()` into the currently bound framebuffer."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.program = ctx.program(
            vertex_shader=source("imgui.vert"), fragment_shader=source("imgui.frag")
        )
        self._vbo = ctx.buffer(reserve=1 << 16, dynamic=True)
        self._ibo = ctx.buffer(reserve=1 << 15, dynamic=True)
        self.vao = ctx.vertex_array(
            self.program,
            [(self._vbo, "2f 2f 4f1", "in_pos", "in_uv", "in_color")],
            index_buffer=self._ibo,
            index_element_size=imgui.INDEX_SIZE,
        )
        self.textures: dict[int, moderngl.Texture] = {}
        io = imgui.get_io()
        io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
        size = int(ctx.info.get("GL_MAX_TEXTURE_SIZE", 4096))
        platform = imgui.get_platform_io()
        platform.renderer_texture_max_width = platform.renderer_texture_max_height = size

    # -- textures ------------------------------------------------------------------------
    def _update_textures(self) -> None:
        for tex in imgui.get_platform_io().textures:
            status = tex.status
            if status == imgui.ImTextureStatus.want_create:
                texture = self.ctx.texture(
                    (tex.width, tex.height), 4, bytes(tex.get_pixels_array())
                )
                texture.repeat_x = texture.repeat_y = False
                self.textures[texture.glo] = texture
                tex.set_tex_id(texture.glo)
                tex.status = imgui.ImTextureStatus.ok
            elif status == imgui.ImTextureStatus.want_updates:
                texture = self.textures[tex.tex_id]
                pixels = np.asarray(tex.get_pixels_array()).reshape(tex.height, tex.width, 4)
                for r in tex.updates:
                    block = np.ascontiguousarray(pixels[r.y : r.y + r.h, r.x : r.x + r.w])
                    texture.write(block.tobytes(), viewport=(r.x, r.y, r.w, r.h))
                tex.status = imgui.ImTextureStatus.ok
            elif status == imgui.ImTextureStatus.want_destroy and tex.unused_frames > 0:
                gone = self.textures.pop(tex.tex_id, None)
                if gone is not None:
                    gone.release()
                tex.set_tex_id(0)
                tex.status = imgui.ImTextureStatus.destroyed

    # -- drawing -------------------------------------------------------------------------
    def render(self, draw_data: imgui.ImDrawData, framebuffer_size: tuple[int, int]) -> None:
        self._update_textures()
        fb_w, fb_h = framebuffer_size
        dw, dh = draw_data.display_size.x, draw_data.display_size.y
        if fb_w <= 0 or fb_h <= 0 or dw <= 0 or dh <= 0:
            return
        sx, sy = fb_w / dw, fb_h / dh
        ox, oy = draw_data.display_pos.x, draw_data.display_pos.y
        ctx = self.ctx
        ctx.viewport = (0, 0, fb_w, fb_h)
        ctx.enable_only(moderngl.BLEND)
        # Separate factors for colour (DEFAULT_BLENDING: SRC_ALPHA, ONE_MINUS_SRC_ALPHA) and
        # alpha; moderngl takes four, its type stub knows two (and DEFAULT_BLENDING as an int).
        blending: Any = moderngl.DEFAULT_BLENDING
        ctx.blend_func = (*blending, moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)
        ctx.blend_equation = (moderngl.FUNC_ADD, moderngl.FUNC_ADD)
        # Display units (y down) to clip space, column-major: an orthographic projection.
        projection = np.diag([2 / dw, -2 / dh, -1.0, 1.0]).astype("f4")
        projection[3, :2] = (-1 - 2 * ox / dw, 1 + 2 * oy / dh)
        set_uniform(self.program, "projection", projection.tobytes())
        for commands in draw_data.cmd_lists:
            self._write(self._vbo, commands.vtx_buffer, imgui.VERTEX_SIZE)
            self._write(self._ibo, commands.idx_buffer, imgui.INDEX_SIZE)
            for cmd in commands.cmd_buffer:
                x0, y0, x1, y1 = cmd.clip_rect.x, cmd.clip_rect.y, cmd.clip_rect.z, cmd.clip_rect.w
                cx0, cy0 = max((x0 - ox) * sx, 0), max((y0 - oy) * sy, 0)
                cx1, cy1 = min((x1 - ox) * sx, fb_w), min((y1 - oy) * sy, fb_h)
                if cx1 <= cx0 or cy1 <= cy0:
                    continue
                texture = self.textures.get(cmd.tex_ref.get_tex_id())
                if texture is not None:
                    texture.use(0)
                ctx.scissor = (int(cx0), int(fb_h - cy1), int(cx1 - cx0), int(cy1 - cy0))
                self.vao.render(moderngl.TRIANGLES, vertices=cmd.elem_count, first=cmd.idx_offset)
        ctx.scissor = None

    def _write(self, buffer: moderngl.Buffer, items: Any, item_size: int) -> None:
        """Stream an ImVector of vertices or indices (`item_size` bytes each) into `buffer`."""
        size = items.size() * item_size
        if size > buffer.size:
            buffer.orphan(max(size, buffer.size * 2))
        if size:
            buffer.write(ctypes.string_at(items.data_address(), size))

    def release(self) -> None:
        for texture in self.textures.values():
            texture.release()
        self.textures.clear()
        for tex in imgui.get_platform_io().textures:
            tex.set_tex_id(0)
            tex.status = imgui.ImTextureStatus.destroyed
        io = imgui.get_io()
        io.backend_flags &= ~imgui.BackendFlags_.renderer_has_textures
        for resource in (self.vao, self._vbo, self._ibo, self.program):
            resource.release()
