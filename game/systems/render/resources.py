"""Every GL object the renderer creates goes through here, so it can be counted and freed.

`count()` is what `RenderSystem.gl_object_count()` reports; leak tests watch it stay flat.
"""

from __future__ import annotations

from typing import Any, TypeVar

import moderngl

T = TypeVar("T")


class Resources:
    """Creates moderngl objects on one context and remembers them until released."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._live: dict[int, Any] = {}

    def track(self, obj: T) -> T:
        self._live[id(obj)] = obj
        return obj

    def release(self, obj: Any) -> None:
        """Free one object (a no-op for None or something already freed)."""
        if obj is None:
            return
        if self._live.pop(id(obj), None) is not None:
            obj.release()

    def owns(self, obj: Any) -> bool:
        return id(obj) in self._live

    def count(self) -> int:
        return len(self._live)

    def release_all(self) -> None:
        # Vertex arrays first: they reference buffers and programs.
        items = sorted(self._live.values(), key=lambda o: not isinstance(o, moderngl.VertexArray))
        self._live.clear()
        for obj in items:
            obj.release()

    # Thin creators -------------------------------------------------------------------
    def buffer(self, data: bytes | None = None, reserve: int = 0, dynamic: bool = False
               ) -> moderngl.Buffer:
        return self.track(self.ctx.buffer(data, reserve=reserve, dynamic=dynamic))

    def program(self, vertex_shader: str, fragment_shader: str) -> moderngl.Program:
        return self.track(self.ctx.program(vertex_shader=vertex_shader,
                                           fragment_shader=fragment_shader))

    def vertex_array(self, program: moderngl.Program, content: list,
                     index_buffer: moderngl.Buffer | None = None) -> moderngl.VertexArray:
        return self.track(self.ctx.vertex_array(program, content, index_buffer,
                                                index_element_size=4))

    def texture(self, size: tuple[int, int], components: int, data: bytes | None = None,
                dtype: str = "f1") -> moderngl.Texture:
        return self.track(self.ctx.texture(size, components, data, dtype=dtype))

    def depth_texture(self, size: tuple[int, int]) -> moderngl.Texture:
        return self.track(self.ctx.depth_texture(size))

    def renderbuffer(self, size: tuple[int, int], components: int = 4, samples: int = 0
                     ) -> moderngl.Renderbuffer:
        return self.track(self.ctx.renderbuffer(size, components, samples=samples))

    def depth_renderbuffer(self, size: tuple[int, int]) -> moderngl.Renderbuffer:
        return self.track(self.ctx.depth_renderbuffer(size))

    def framebuffer(self, color_attachments: list | None = None,
                    depth_attachment: Any = None) -> moderngl.Framebuffer:
        return self.track(self.ctx.framebuffer(color_attachments=color_attachments or [],
                                               depth_attachment=depth_attachment))
