"""The main pass's per-light uniforms in one buffer (shaders/lights.glsl): written once a
frame (and only when a value changed) and read by every program, instead of each light's
arrays set again on each program. Bound at LIGHTS_BINDING; pyglet's binding 0 is left alone.
"""

from __future__ import annotations

from collections.abc import Sequence

import moderngl
import numpy as np

from game.config.schema import MAX_LIGHTS
from game.systems.render.resources import Resources
from game.systems.render.shadows import NORMAL_OFFSET_TEXELS, LightShadow, light_directions
from game.world.components import DirectionalLight

#: The uniform-block binding point of the light block.
LIGHTS_BINDING = 1
#: The block's name in the shaders.
BLOCK_NAME = "Lights"
#: shaders/lights.glsl under std140: vec4 and mat4 arrays are tightly packed 16-byte rows.
LAYOUT = np.dtype(
    [
        ("to_light", "<f4", (MAX_LIGHTS, 4)),
        ("radiance", "<f4", (MAX_LIGHTS, 4)),
        ("shadow_matrix", "<f4", (MAX_LIGHTS, 4, 4)),
        ("shadow_clamp", "<f4", (MAX_LIGHTS, 4)),
    ]
)


class LightBlock:
    """The light block's buffer; `write` packs the lights, `attach` points a program at it."""

    def __init__(self, res: Resources) -> None:
        self.buffer = res.buffer(reserve=LAYOUT.itemsize, dynamic=True)
        self._data = np.zeros((), dtype=LAYOUT)
        self._written: bytes | None = None
        self._attached: set[int] = set()
        #: Uploads made (a frame whose lights did not change makes none).
        self.uploads = 0

    def write(
        self, lights: Sequence[DirectionalLight], shadows: Sequence[LightShadow] = ()
    ) -> None:
        """Pack the lights (colours in linear light) as the scene shaders take them: unit
        vectors toward them and radiance (colour times power), with their depth maps (one
        each, or none without shadows); upload them if they differ from the last upload.
        Entries beyond the lights are zero."""
        d = self._data
        d[...] = 0
        n = len(lights)
        colours = np.array([lt.color for lt in lights], dtype=np.float64).reshape(-1, 3)
        powers = np.array([lt.power for lt in lights], dtype=np.float64)
        d["to_light"][:n, :3] = -light_directions(lights)
        d["radiance"][:n, :3] = colours * powers[:, None]
        if shadows:
            # Receivers' offset along their normal, in metres.
            d["to_light"][:n, 3] = [ls.texel * NORMAL_OFFSET_TEXELS for ls in shadows]
            d["shadow_matrix"][:n] = np.array([ls.matrix.T for ls in shadows])
            d["shadow_clamp"][:n] = [ls.clamp for ls in shadows]
        raw = d.tobytes()
        if raw != self._written:
            self.buffer.write(raw)
            self._written = raw
            self.uploads += 1

    def attach(self, prog: moderngl.Program) -> None:
        """Point `prog`'s light block (if it kept one) at LIGHTS_BINDING, once per program."""
        if prog.glo in self._attached:
            return
        self._attached.add(prog.glo)
        block = prog.get(BLOCK_NAME, None)
        if isinstance(block, moderngl.UniformBlock):
            block.binding = LIGHTS_BINDING

    def bind(self) -> None:
        """Bind the buffer at LIGHTS_BINDING (before the programs that read it draw)."""
        self.buffer.bind_to_uniform_block(LIGHTS_BINDING)
