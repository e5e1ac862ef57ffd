"""GPU textures from image files: mipmapped, anisotropic where available, cached by path.

Untextured materials bind a 1x1 white texture, so one shader multiplies colour by texture.
Images are sRGB-encoded colour, so textures use an sRGB format: sampling returns linear. Or
(`linear_mips`, for a CPU rasterizer, which filters plain 8-bit textures on a faster path)
they hold the display values with a mip chain averaged in linear light, as an sRGB
texture's would be, and the shader decodes after filtering. A CPU rasterizer also filters
within the nearer mip level only (`trilinear` off): half the texel reads, 11 % of the
floor's shading at 1280x720, for a picture within 0.1 of a level on average.
Textures no entity used for a while are freed, so swapping textures at run time cannot leak.
"""

from __future__ import annotations

from pathlib import Path

import moderngl
import numpy as np
from PIL import Image

from game.assets.image import load_image
from game.errors import AssetError
from game.systems.render.colour import linear_to_srgb, srgb_to_linear
from game.systems.render.resources import Resources

#: Anisotropic filtering is asked for up to this ratio (16x: where drivers' limits end).
MAX_ANISOTROPY = 16.0
#: Textures (and meshes.py's meshes) no entity used for this many frames are freed.
KEEP_FRAMES = 120
#: GL_SRGB8_ALPHA8: images hold sRGB-encoded colour; the GPU decodes texels to linear
#: before filtering (and builds mipmaps in linear), so lighting sees linear albedo.
SRGB8_ALPHA8 = 0x8C43


class TextureCache:
    def __init__(
        self,
        resources: Resources,
        anisotropy: float = 1.0,
        srgb: bool = True,
        linear_mips: bool = False,
        trilinear: bool = True,
    ) -> None:
        self._res = resources
        self._anisotropy = max(1.0, min(anisotropy, MAX_ANISOTROPY))
        #: sRGB textures (sampling decodes to linear); False keeps display values.
        self._format = SRGB8_ALPHA8 if srgb else None
        #: Display values whose mip levels are averaged in linear light (module docstring).
        self._linear_mips = linear_mips and not srgb
        #: Blend the two nearest mip levels (else bilinear within the nearer one).
        self._mip_filter = (
            moderngl.LINEAR_MIPMAP_LINEAR if trilinear else moderngl.LINEAR_MIPMAP_NEAREST
        )
        #: Each loaded image's mean colour in linear light (rgb).
        self.means: dict[Path, np.ndarray] = {}
        self._textures: dict[Path, tuple[moderngl.Texture, int]] = {}
        self._frame = 0
        #: Files that could not be used: path -> the AssetError's message (drawn white).
        self.failed: dict[Path, str] = {}
        self.white = resources.texture(
            (1, 1), 4, bytes([255, 255, 255, 255]), internal_format=self._format
        )

    def get(self, path: Path | None) -> moderngl.Texture:
        """The texture for `path` (loading it on first use), or white for None."""
        if path is None:
            return self.white
        key = path if isinstance(path, Path) else Path(path)
        hit = self._textures.get(key)
        if hit is None:
            if key in self.failed:
                return self.white
            try:
                rgba = np.asarray(load_image(key).rgba, dtype=np.uint8)
                tex = self.upload(rgba)
            except AssetError as exc:
                # A bad file picked at run time must not stop the frame: draw the colour.
                self.failed[key] = str(exc)
                return self.white
            self.means[key] = srgb_to_linear(rgba[..., :3] / 255.0).mean(axis=(0, 1))
        else:
            tex = hit[0]
        self._textures[key] = (tex, self._frame)
        return tex

    def upload(self, rgba: np.ndarray) -> moderngl.Texture:
        """An RGBA8 texture with a full mip chain, mipmapped + anisotropic filtering."""
        h, w = rgba.shape[:2]
        tex = self._res.texture(
            (w, h), 4, np.ascontiguousarray(rgba).tobytes(), internal_format=self._format
        )
        tex.build_mipmaps()
        if self._linear_mips:
            for level, image in enumerate(linear_mip_chain(rgba), start=1):
                tex.write(image.tobytes(), level=level)
        tex.filter = (self._mip_filter, moderngl.LINEAR)
        tex.anisotropy = self._anisotropy
        return tex

    def end_frame(self) -> None:
        self._frame += 1
        stale = [p for p, (_, used) in self._textures.items() if self._frame - used > KEEP_FRAMES]
        for path in stale:
            self._res.release(self._textures.pop(path)[0])
            self.means.pop(path, None)


def linear_mip_chain(rgba: np.ndarray) -> list[np.ndarray]:
    """Mip levels 1, 2, ... of an (H, W, 4) uint8 sRGB image down to 1x1, each the area
    average in linear light of the one before (as an sRGB texture's generated levels),
    encoded back to uint8 display values."""
    level = np.concatenate(
        [srgb_to_linear(rgba[..., :3] / 255.0), rgba[..., 3:] / 255.0], axis=-1
    ).astype(np.float32)
    h, w = rgba.shape[:2]
    chain = []
    while w > 1 or h > 1:
        w, h = max(w // 2, 1), max(h // 2, 1)
        level = np.stack(
            [
                np.asarray(Image.fromarray(level[..., k]).resize((w, h), Image.Resampling.BOX))
                for k in range(4)
            ],
            axis=-1,
        )
        colour = linear_to_srgb(np.clip(level[..., :3], 0.0, 1.0))
        encoded = np.concatenate([colour, np.clip(level[..., 3:], 0.0, 1.0)], axis=-1)
        chain.append(np.round(encoded * 255.0).astype(np.uint8))
    return chain
