"""GPU copies of meshes from game.assets, cached by (path, size, level of detail, layout,
placement).

A mesh keeps its CPU arrays (the shadow-caster batch transforms them each frame) and one
vertex array per program it has been drawn with. A mesh whose file gives its parts their own
materials (MTL, glTF) keeps one `PartLook` per part, with the part's texture uploaded beside
it. Meshes no entity used for a while are freed, their part textures with them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import moderngl
import numpy as np

from game.assets.materials import display_rgb
from game.assets.mesh import DEFAULT_PLACEMENT, MeshData, MeshPart, Size, load_mesh, rounded_board
from game.assets.placement import Placement
from game.errors import AssetError
from game.systems.render.camera import box_corners, floats3
from game.systems.render.colour import Rgb
from game.systems.render.edges import EdgeTable
from game.systems.render.items import DrawItem
from game.systems.render.modes import MeshDetail
from game.systems.render.resources import Resources
from game.systems.render.textures import KEEP_FRAMES

#: An RGBA8 image (rows bottom first) -> a texture made like `TextureCache.upload` makes one.
TextureUpload = Callable[[np.ndarray], moderngl.Texture]
#: The interleaved vertices' format and attributes (`MeshData.interleaved`).
LAYOUT = ("3f 3f 2f", "in_position", "in_normal", "in_uv")
#: A cached mesh: path, size, level of detail, whether the top face comes first, placement,
#: and a generated board's corner radius (None for a mesh file).
CacheKey = tuple[Path, Size, MeshDetail, bool, Placement, float | None]


@dataclass(frozen=True)
class PartLook:
    """Triangles first..first+count of a mesh and the look its file gives them: `own` parts
    draw with `color` (display RGB) times `texture` (None: untextured); the others take the
    draw item's material."""

    first: int
    count: int
    own: bool
    color: Rgb = (1.0, 1.0, 1.0)
    texture: moderngl.Texture | None = None


@dataclass
class GpuMesh:
    """One mesh on the GPU: interleaved vertices (pos, normal, uv) and triangle indices."""

    positions: np.ndarray
    indices: np.ndarray
    closed: bool
    vbo: moderngl.Buffer
    ibo: moderngl.Buffer
    vaos: dict[int, moderngl.VertexArray] = field(default_factory=dict)
    last_used: int = 0
    #: Meshes from `MeshCache.floor`: how many leading triangles form the top face (+y,
    #: highest y), and whether all the others lie in the faces of the mesh's bounding box.
    top_triangles: int = 0
    sides_on_box: bool = False
    #: One per part when any part has a material of its own; else empty.
    looks: tuple[PartLook, ...] = ()
    _edges: dict[tuple[float, float, float], float] = field(default_factory=dict)

    @cached_property
    def corners(self) -> np.ndarray:
        """The 8 corners of the mesh's bounding box (model space)."""
        return box_corners(self.positions.min(axis=0), self.positions.max(axis=0))

    def typical_edge(self, scale: tuple[float, float, float]) -> float:
        """The median over triangles of the shortest edge, after scaling by `scale` (a
        model matrix's column norms: rotations keep lengths, so it is cached by scale)."""
        hit = self._edges.get(scale)
        if hit is None:
            tri = self.positions[self.indices] * np.asarray(scale)
            edges = np.linalg.norm(tri[:, [1, 2, 0]] - tri, axis=2).min(axis=1)
            hit = self._edges[scale] = float(np.median(edges)) if len(edges) else 0.0
        return hit

    @cached_property
    def edges(self) -> EdgeTable:
        """The mesh's edge table (GPAA draws the visible ones)."""
        return EdgeTable.of(self.positions, self.indices)

    @property
    def triangles(self) -> int:
        return int(self.indices.shape[0])

    def vao(self, res: Resources, prog: moderngl.Program) -> moderngl.VertexArray:
        """The vertex array for `prog` (attributes the compiler removed are skipped)."""
        vao = self.vaos.get(prog.glo)
        if vao is None:
            vao = self.vaos[prog.glo] = res.vertex_array(prog, [(self.vbo, *LAYOUT)], self.ibo)
        return vao


def top_face_first(positions: np.ndarray, indices: np.ndarray) -> tuple[np.ndarray, int]:
    """Triangles reordered so those facing +y at the mesh's highest y come first, and
    their count: the floor's top face, which the floor light map shades."""
    tri = positions[indices]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(normal, axis=1)
    extent = float(np.ptp(positions[:, 1])) + float(np.ptp(positions[:, [0, 2]]))
    top = (normal[:, 1] > 0.9999 * np.maximum(length, 1e-30)) & (
        tri[:, :, 1].min(axis=1) >= positions[:, 1].max() - 1e-6 * max(extent, 1.0)
    )
    order = np.argsort(~top, kind="stable")
    return np.ascontiguousarray(indices[order], dtype="u4"), int(top.sum())


def on_box_faces(positions: np.ndarray, indices: np.ndarray) -> bool:
    """Whether every triangle lies in one face plane of the positions' bounding box."""
    lo, hi = positions.min(axis=0), positions.max(axis=0)
    tol = 1e-6 * max(float(np.ptp(positions, axis=0).max()), 1.0)
    tri = positions[indices]
    flat = np.zeros(len(tri), dtype=bool)
    for axis in range(3):
        for bound in (lo[axis], hi[axis]):
            flat |= (np.abs(tri[:, :, axis] - bound) <= tol).all(axis=1)
    return bool(flat.all())


class MeshCache:
    """Loads meshes on first use and keeps them while they are in use (`upload_texture`
    makes the textures of parts with their own material; None: parts draw untextured)."""

    def __init__(self, resources: Resources, upload_texture: TextureUpload | None = None) -> None:
        self._res = resources
        self._upload_texture = upload_texture
        self._meshes: dict[CacheKey, GpuMesh] = {}
        self._frame = 0
        #: Meshes that could not be loaded: path -> the AssetError's message (not drawn).
        self.failed: dict[Path, str] = {}

    def get(
        self,
        path: Path,
        size: Size,
        detail: MeshDetail = MeshDetail.FULL,
        placement: Placement = DEFAULT_PLACEMENT,
        rounding: float | None = None,
        top_first: bool = False,
    ) -> GpuMesh:
        """The mesh on the GPU; raises AssetError (remembered in `failed`) for a bad file.
        With `rounding`, a board generated at this size and corner radius instead
        (`game.assets.mesh.rounded_board`: its front view is the physics collider's). With
        `top_first`, its top face's triangles first (`top_face_first`) and `top_triangles`
        / `sides_on_box` set (see `floor`)."""
        # Items carry Path objects and float tuples already; rebuilding them (Path() parses
        # its text) cost more than the rest of a frame's cache lookups together.
        path = path if isinstance(path, Path) else Path(path)
        sized = size if type(size) is tuple else floats3(size)
        key = (path, sized, detail, top_first, placement, rounding)
        mesh = self._meshes.get(key)
        if mesh is None:
            sized = floats3(size)
            try:
                if rounding is None:  # game.assets.mesh caches parsed files itself
                    data = load_mesh(path, sized, lod=detail.value, placement=placement)
                else:
                    data = rounded_board(sized, rounding, detail.value)
            except AssetError as exc:
                self.failed[path] = str(exc)
                raise
            mesh = self._meshes[key] = self._upload(data, top_first)
        mesh.last_used = self._frame
        return mesh

    def of(self, item: DrawItem, detail: MeshDetail = MeshDetail.FULL) -> GpuMesh:
        """The mesh a draw item is drawn with at `detail`: the file it names at its size and
        placement, or its generated board."""
        return self.get(item.mesh, item.size, detail, item.placement, item.rounding)

    def _looks(self, parts: tuple[MeshPart, ...]) -> tuple[PartLook, ...]:
        """Each part's own look, or () when no part has a material of its own."""
        if all(p.material is None for p in parts):
            return ()
        uploaded: dict[int, moderngl.Texture] = {}
        out = []
        for p in parts:
            m = p.material
            if m is None:
                out.append(PartLook(p.first, p.count, False))
                continue
            texture = None
            if m.texture is not None and self._upload_texture is not None:
                texture = uploaded.get(id(m.texture))
                if texture is None:
                    texture = uploaded[id(m.texture)] = self._upload_texture(m.texture.rgba)
            out.append(PartLook(p.first, p.count, True, display_rgb(m), texture))
        return tuple(out)

    def _upload(self, data: MeshData, top_first: bool) -> GpuMesh:
        idx = np.ascontiguousarray(data.indices, dtype="u4")
        positions = np.asarray(data.positions, dtype=np.float64)
        top, boxed = 0, False
        if top_first:
            idx, top = top_face_first(positions, idx)
            boxed = on_box_faces(positions, idx[top:])
        return GpuMesh(
            positions,
            idx,
            bool(data.closed),
            self._res.buffer(data.interleaved().tobytes()),
            self._res.buffer(idx.tobytes()),
            top_triangles=top,
            sides_on_box=boxed,
            looks=() if top_first else self._looks(data.parts),
        )

    def end_frame(self) -> None:
        """Free meshes unused for KEEP_FRAMES frames (their VAOs with them)."""
        self._frame += 1
        stale = [k for k, m in self._meshes.items() if self._frame - m.last_used > KEEP_FRAMES]
        for key in stale:
            self._free(self._meshes.pop(key))

    def _free(self, mesh: GpuMesh) -> None:
        self._res.release(*mesh.vaos.values(), mesh.vbo, mesh.ibo)
        self._res.release(*{id(lk.texture): lk.texture for lk in mesh.looks if lk.texture}.values())

    def __len__(self) -> int:
        return len(self._meshes)
