"""Every GL object the renderer creates goes through here, so it can be counted and freed.

`count()` is what `RenderSystem.gl_object_count()` reports; leak tests watch it stay flat.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from typing import Any, Generic, TypeVar

import moderngl
import numpy as np

T = TypeVar("T")
#: The unit square's corners as a triangle strip: every screen-space pass's geometry.
UNIT_QUAD = np.array([0, 0, 1, 0, 0, 1, 1, 1], dtype="f4")


class Resources:
    """Creates moderngl objects on one context and remembers them until released."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._live: dict[int, Any] = {}
        self._quad = StreamBuffer(self, ("2f", "in_position"))

    def track(self, obj: T) -> T:
        self._live[id(obj)] = obj
        return obj

    def release(self, *objs: Any) -> None:
        """Free objects, in order (None, or one already freed, is skipped)."""
        for obj in objs:
            if obj is not None and self._live.pop(id(obj), None) is not None:
                obj.release()

    def owns(self, obj: Any) -> bool:
        return id(obj) in self._live

    def count(self) -> int:
        return len(self._live)

    def kinds(self) -> dict[str, int]:
        """Live objects by moderngl type name ("Buffer", "Program", ...), for leak checks."""
        return dict(Counter(type(obj).__name__ for obj in self._live.values()))

    def release_all(self) -> None:
        # Vertex arrays first: they reference buffers and programs.
        items = sorted(self._live.values(), key=lambda o: not isinstance(o, moderngl.VertexArray))
        self._live.clear()
        self._quad.release()  # its objects are among those freed below: it forgets them
        for obj in items:
            obj.release()

    def unit_quad(self, program: moderngl.Program) -> moderngl.VertexArray:
        """`program` drawing the unit square (UNIT_QUAD, its `in_position`) as a triangle
        strip: one buffer for every screen-space pass, one vertex array a program, kept
        until `release_all` (callers do not release it)."""
        if self._quad.buffer is None:
            self._quad.write(UNIT_QUAD.tobytes())
        return self._quad.vao(program)

    # Thin creators -------------------------------------------------------------------
    def buffer(
        self, data: bytes | None = None, reserve: int = 0, dynamic: bool = False
    ) -> moderngl.Buffer:
        return self.track(self.ctx.buffer(data, reserve=reserve, dynamic=dynamic))

    def vertex_array(
        self,
        program: moderngl.Program,
        content: list[tuple[Any, ...]],
        index_buffer: moderngl.Buffer | None = None,
    ) -> moderngl.VertexArray:
        """`ctx.vertex_array` with 32-bit indices; attributes of `content` that `program`
        lacks (the compiler removed them) are skipped, their bytes kept in the stride."""
        return self.track(
            self.ctx.vertex_array(
                program, content, index_buffer, index_element_size=4, skip_errors=True
            )
        )

    def texture(
        self, size: tuple[int, int], components: int, data: bytes | None = None, **kw: Any
    ) -> moderngl.Texture:
        """`ctx.texture`, its keywords (dtype, internal_format, ...) passed on."""
        return self.track(self.ctx.texture(size, components, data, **kw))

    def target_texture(
        self, size: tuple[int, int], filtering: int = moderngl.LINEAR
    ) -> moderngl.Texture:
        """An RGBA8 texture to draw into and sample: `filtering` both ways, edges clamped."""
        tex = self.texture(size, 4)
        tex.filter = (filtering, filtering)
        tex.repeat_x = tex.repeat_y = False
        return tex

    def depth_texture(self, size: tuple[int, int]) -> moderngl.Texture:
        return self.track(self.ctx.depth_texture(size))

    def depth_renderbuffer(self, size: tuple[int, int], samples: int = 0) -> moderngl.Renderbuffer:
        return self.track(self.ctx.depth_renderbuffer(size, samples=samples))

    def framebuffer(
        self,
        color_attachments: list[moderngl.Texture | moderngl.Renderbuffer] | None = None,
        depth_attachment: moderngl.Texture | moderngl.Renderbuffer | None = None,
    ) -> moderngl.Framebuffer:
        return self.track(
            self.ctx.framebuffer(
                color_attachments=color_attachments or [], depth_attachment=depth_attachment
            )
        )


class TargetSet(Generic[T]):
    """Same-size render targets (one per light or light group), grown and shrunk to a count.

    `make(size)` builds one target and returns it with the GL objects to free, in order.
    A new size frees them all first, so every target always has `size`.
    """

    def __init__(self, res: Resources, make: Callable[[int], tuple[T, tuple[Any, ...]]]) -> None:
        self._res = res
        self._make = make
        self.size = 0
        self.items: list[T] = []
        self._objects: list[tuple[Any, ...]] = []
        #: What each target was last drawn from (`stale`), None before its first.
        self._drawn: list[object] = []

    def ensure(self, count: int, size: int) -> None:
        if size != self.size:
            self.resize(0)
            self.size = size
        self.resize(count)

    def resize(self, count: int) -> None:
        while len(self.items) > count:
            self.items.pop()
            self._drawn.pop()
            self._res.release(*self._objects.pop())
        while len(self.items) < count:
            item, objects = self._make(self.size)
            self.items.append(item)
            self._objects.append(objects)
            self._drawn.append(None)

    def release(self) -> None:
        self.resize(0)

    def stale(self, keys: list[object]) -> list[int]:
        """The targets whose key (what they are drawn from, one a target) differs from the
        one they were last drawn with; all are then taken as drawn with their keys."""
        todo = [i for i, key in enumerate(keys) if self._drawn[i] != key]
        self._drawn[:] = keys
        return todo


class StreamBuffer:
    """A dynamic buffer rewritten each frame, made anew (twice what is written, at least
    `minimum` bytes) when a write outgrows it, with its vertex array per program
    (`content`: the format and attribute names; the arrays go with the buffer, and with the
    index buffer they were made with when another is given)."""

    def __init__(self, res: Resources, content: tuple[str, ...] = (), minimum: int = 4096) -> None:
        self._res = res
        self._content = content
        self._minimum = minimum
        self.buffer: moderngl.Buffer | None = None
        self._cap = 0
        self._vaos: dict[int, moderngl.VertexArray] = {}
        #: The index buffer the vertex arrays name (another one, e.g. a grown StreamBuffer's
        #: new buffer, makes them anew).
        self._index: moderngl.Buffer | None = None

    def write(self, data: bytes) -> bool:
        """Write `data` from the start; returns whether the buffer was made anew."""
        grew = self.buffer is None or len(data) > self._cap
        if grew:
            self.release()
            self._cap = max(len(data) * 2, self._minimum)
            self.buffer = self._res.buffer(reserve=self._cap, dynamic=True)
        assert self.buffer is not None
        if data:
            self.buffer.write(data)
        return grew

    def vao(
        self, prog: moderngl.Program, index: moderngl.Buffer | None = None
    ) -> moderngl.VertexArray:
        """The vertex array of `prog` over the buffer (and `index`), made on first use."""
        if index is not self._index:
            self._drop_vaos()
            self._index = index
        vao = self._vaos.get(prog.glo)
        if vao is None:
            content = [(self.buffer, *self._content)]
            vao = self._vaos[prog.glo] = self._res.vertex_array(prog, content, index)
        return vao

    def _drop_vaos(self) -> None:
        self._res.release(*self._vaos.values())
        self._vaos.clear()

    def release(self) -> None:
        self._drop_vaos()
        self._res.release(self.buffer)
        self.buffer = None
        self._cap = 0
