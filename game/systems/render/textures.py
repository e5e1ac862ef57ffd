"""GPU textures from image files: mipmapped, anisotropic where available, cached by path.

Untextured materials bind a 1x1 white texture, so one shader multiplies colour by texture.
Images are sRGB-encoded colour, so textures use an sRGB format: sampling returns linear.
Textures no entity used for a while are freed, so swapping textures at run time cannot leak.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import moderngl
import numpy as np

from game.assets.image import ImageData, load_image
from game.errors import AssetError
from game.systems.render.colour import srgb_to_linear
from game.systems.render.resources import Resources

#: Anisotropic filtering is asked for up to this ratio (16x: where drivers' limits end).
MAX_ANISOTROPY = 16.0
#: GL_SRGB8_ALPHA8: images hold sRGB-encoded colour; the GPU decodes texels to linear
#: before filtering (and builds mipmaps in linear), so lighting sees linear albedo.
SRGB8_ALPHA8 = 0x8C43
#: path -> the image, `rgba` an (H, W, 4) uint8 array with row 0 at the bottom (raises
#: AssetError for a file that cannot be used).
ImageLoader = Callable[[Path], ImageData]


def default_loader(path: Path) -> ImageData:
    return load_image(path)


class TextureCache:
    def __init__(
        self,
        resources: Resources,
        anisotropy: float = 1.0,
        loader: ImageLoader = default_loader,
        keep_frames: int = 120,
        srgb: bool = True,
    ) -> None:
        self._res = resources
        self._loader = loader
        self._anisotropy = max(1.0, min(anisotropy, MAX_ANISOTROPY))
        self._keep = keep_frames
        #: sRGB textures (sampling decodes to linear); False keeps display values.
        self._format = SRGB8_ALPHA8 if srgb else None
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
                rgba = np.asarray(self._loader(key).rgba, dtype=np.uint8)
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
        """An sRGB RGBA8 texture with a full mip chain, trilinear + anisotropic filtering."""
        h, w = rgba.shape[:2]
        tex = self._res.texture(
            (w, h), 4, np.ascontiguousarray(rgba).tobytes(), internal_format=self._format
        )
        tex.build_mipmaps()
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        tex.anisotropy = self._anisotropy
        return tex

    def end_frame(self) -> None:
        self._frame += 1
        stale = [p for p, (_, used) in self._textures.items() if self._frame - used > self._keep]
        for path in stale:
            self._res.release(self._textures.pop(path)[0])
            self.means.pop(path, None)
