"""A user's mesh in a scene, as the picture shows it: placed as the scene's `mesh` keys say
(fit, up, rotate) and drawn in the file's own materials unless the scene's material takes
over. Scenes are TOML files loaded by the real loader; the truths are computed here from the
files' bytes and the camera's matrices, not by the mesh loader.

With no lights, ambient 1 and ka = 1, a pixel is exactly its albedo (shaders/lighting.glsl:
I = ambient ka albedo + sum over lights; with tone map "none" at exposure 0 the output's
sRGB encode undoes the albedo's decode), so a colour from the file can be read back.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from helpers_render import free_target

from game import ROOT
from game.assets.mesh import load_mesh
from game.config.loader import load_scene
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.camera import look_at, perspective
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.items import build_items
from game.systems.render.scene import FAR, NEAR
from game.world.build import build_world

CORPUS = ROOT / "tests" / "data" / "meshes"
SIZE = (240, 240)
#: 8-bit output of an exact albedo: rounding, plus one level for float32 interpolation.
TOL = 2
#: Where the ball sits and the camera that looks at it (far and narrow: nearly parallel).
BALL = (0.0, 1.0)
EYE = (0.0, 1.0, 12.0)
FOV = 8.0


def _scene(tmp_path: Path, mesh: str, material: str = "", radius: float = 0.5) -> Path:
    text = f"""
[ball]
radius = {radius}
position = [{BALL[0]}, {BALL[1]}]
mesh = {mesh}

[ball.material]
ka = 1.0
kd = 0.0
ks = 0.0
{material}

[camera]
position = [{EYE[0]}, {EYE[1]}, {EYE[2]}]
target = [{BALL[0]}, {BALL[1]}, 0.0]
fov_y = {FOV}

[scene]
background = [0.0, 0.0, 0.0]
ambient = 1.0

[render]
tone_map = "none"
exposure = 0.0
sky = "solid"
antialias = "off"
"""
    path = tmp_path / "scene.toml"
    path.write_text(text, encoding="utf-8")
    return path


def _render(ctx, scene: Path) -> np.ndarray:
    """The scene's first frame, (H, W, 3) int, row 0 at the top."""
    world = build_world(load_scene(scene))
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        return read_pixels(fbo, (0, 0, *SIZE)).astype(np.int32)
    finally:
        rs.release()
        free_target(ctx, fbo)


def _to_pixels(points: np.ndarray) -> np.ndarray:
    """World points -> (column, row) pixel coordinates, row 0 at the top."""
    m = perspective(FOV, SIZE[0] / SIZE[1], NEAR, FAR) @ look_at(EYE, (*BALL, 0.0))
    h = np.c_[points, np.ones(len(points))] @ m.T
    ndc = h[:, :2] / h[:, 3:]
    return np.c_[(ndc[:, 0] + 1) / 2 * SIZE[0], (1 - ndc[:, 1]) / 2 * SIZE[1]]


def _silhouette_box(img: np.ndarray) -> tuple[int, int, int, int]:
    """(first column, last column, first row, last row) of the pixels that are not
    background."""
    cols = np.flatnonzero(img.sum(axis=2).max(axis=0) > 0)
    rows = np.flatnonzero(img.sum(axis=2).max(axis=1) > 0)
    return int(cols[0]), int(cols[-1]), int(rows[0]), int(rows[-1])


# -- placement -------------------------------------------------------------------------------


def _stl_vertices(path: Path) -> np.ndarray:
    """Every corner of a binary STL, read here from its bytes (header, count, records)."""
    data = path.read_bytes()
    (count,) = struct.unpack_from("<I", data, 80)
    records = np.frombuffer(
        data,
        dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", 9), ("a", "<u2")]),
        count=count,
        offset=84,
    )
    return records["v"].reshape(-1, 3).astype(np.float64)


def _turn(axis: int, degrees: float) -> np.ndarray:
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


#: (the scene's mesh value, the turn it means, whether it stretches)
PLACEMENTS = {
    "default (uniform, z up for STL)": ("{ file = 'TOWER' }", _turn(0, -90.0), False),
    "up = y: lies on its side": ("{ file = 'TOWER', up = 'y' }", np.eye(3), False),
    "up = z, rotate 90 about z": (
        "{ file = 'TOWER', up = 'z', rotate = [0, 0, 90] }",
        _turn(2, 90.0) @ _turn(0, -90.0),
        False,
    ),
    "stretch": ("{ file = 'TOWER', fit = 'stretch' }", _turn(0, -90.0), True),
}


@pytest.mark.parametrize("name", list(PLACEMENTS))
def test_the_picture_shows_the_mesh_placed_as_the_scene_says(ctx, tmp_path, name) -> None:
    """The silhouette of a z-up STL tower (2.2 tall, 1 wide) is where its own vertices,
    turned, centred and fitted as the keys say, project: within a pixel."""
    mesh, turn, stretch = PLACEMENTS[name]
    tower = CORPUS / "tower.stl"
    radius = 0.5
    img = _render(ctx, _scene(tmp_path, mesh.replace("TOWER", tower.as_posix()), radius=radius))
    v = _stl_vertices(tower) @ turn.T
    lo, hi = v.min(axis=0), v.max(axis=0)
    size = 2 * radius
    scale = size / (hi - lo) if stretch else size / (hi - lo).max()
    world = (v - (lo + hi) / 2) * scale + np.array([*BALL, 0.0])
    px = _to_pixels(world)
    want = (px[:, 0].min(), px[:, 0].max(), px[:, 1].min(), px[:, 1].max())
    got = _silhouette_box(img)
    # A pixel is covered when its centre is inside: the box runs from round(lo) to
    # round(hi) - 1, give or take one pixel for edges that pass near a centre.
    assert abs(got[0] - round(want[0])) <= 1 and abs(got[1] + 1 - round(want[1])) <= 1, (got, want)
    assert abs(got[2] - round(want[2])) <= 1 and abs(got[3] + 1 - round(want[3])) <= 1, (got, want)
    width, height = got[1] - got[0] + 1, got[3] - got[2] + 1
    if name.startswith("default"):
        assert height / width == pytest.approx(2.2, rel=0.03)  # it stands up, proportions kept
    if name.startswith("stretch"):
        assert height / width == pytest.approx(1.0, abs=0.02)  # what every mesh used to get


def test_the_renderer_loads_the_mesh_with_the_scene_placement(tmp_path) -> None:
    """The draw item carries the placement and the mesh the default loader gives for it is
    the placed one (tower's largest extent along y for z-up)."""
    tower = (CORPUS / "tower.stl").as_posix()
    world = build_world(load_scene(_scene(tmp_path, f"'{tower}'")))
    items, _ = build_items(world)
    (item,) = items
    assert item.placement.z_up(".stl")
    lo, hi = load_mesh(item.mesh, item.size, placement=item.placement).bounds
    extent = hi - lo
    assert extent[1] == pytest.approx(1.0, rel=1e-6)
    assert extent[0] == pytest.approx(1.0 / 2.2, rel=1e-3)


# -- the file's own look --------------------------------------------------------------------
#: quadrants.png's 16 x 16 blocks: UV (0.25, 0.25) red, (0.75, 0.25) green, (0.25, 0.75)
#: blue, (0.75, 0.75) white (row 0 of the image is its top; UV (0, 0) its bottom-left).
QUADRANTS = {(0.25, 0.25): (1, 0, 0), (0.75, 0.25): (0, 1, 0), (0.25, 0.75): (0, 0, 1)}
QUADRANTS[(0.75, 0.75)] = (1, 1, 1)


def _part(mesh, material: str | None):
    """The part whose file material is named `material` (None: the part without one)."""
    for p in mesh.parts:
        if (p.material.name if p.material is not None else None) == material:
            return p
    raise AssertionError(f"no part with material {material!r}")


def _uv_point(mesh, material: str, uv: tuple[float, float]) -> np.ndarray:
    """The model-space point of a part whose UV is `uv` (barycentric weights in UV)."""
    part = _part(mesh, material)
    for tri in mesh.indices[part.first : part.first + part.count]:
        a, b, c = mesh.uvs[tri].astype(np.float64)
        w1, w2 = np.linalg.solve(np.array([b - a, c - a]).T, np.asarray(uv) - a)
        if w1 >= 0 and w2 >= 0 and w1 + w2 <= 1:
            return mesh.positions[tri].astype(np.float64).T @ np.array([1 - w1 - w2, w1, w2])
    raise AssertionError(f"no triangle of {material} covers uv {uv}")


def _front_point(mesh, material: str | None) -> np.ndarray:
    """The centre of the part's triangle nearest the camera (largest z)."""
    part = _part(mesh, material)
    tris = mesh.positions[mesh.indices[part.first : part.first + part.count]].astype(np.float64)
    centres = tris.mean(axis=1)
    return centres[int(np.argmax(centres[:, 2]))]


def _sample(img: np.ndarray, model_point: np.ndarray) -> np.ndarray:
    ((col, row),) = _to_pixels(model_point[None] + np.array([*BALL, 0.0]))
    return img[int(row), int(col)]


def _level(rgb) -> np.ndarray:
    return np.round(np.asarray(rgb, dtype=np.float64) * 255)


def _srgb(linear) -> np.ndarray:
    """The sRGB transfer function (IEC 61966-2-1)."""
    c = np.asarray(linear, dtype=np.float64)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def _scene_mesh(scene: Path):
    """The scene's ball mesh as the renderer loads it (its draw item's size and placement)."""
    (item,) = build_items(build_world(load_scene(scene)))[0]
    return load_mesh(item.mesh, item.size, placement=item.placement)


def _close(got, want, tol: int = TOL) -> bool:
    return bool(np.abs(np.asarray(got) - np.asarray(want)).max() <= tol)


PAINTED_OBJ = f"'{(CORPUS / 'painted.obj').as_posix()}'"
PAINTED_GLB = f"'{(CORPUS / 'painted.glb').as_posix()}'"
RED_KD = (0.8, 0.1, 0.1)


def test_mtl_colour_and_texture_show_in_the_picture(ctx, tmp_path) -> None:
    """painted.obj: a square with map_Kd quadrants.png, a triangle of Kd 0.8 0.1 0.1 and a
    triangle with no material, which takes the scene's (here the ball's default) colour."""
    scene = _scene(tmp_path, PAINTED_OBJ)
    img, mesh = _render(ctx, scene), _scene_mesh(scene)
    for uv, texel in QUADRANTS.items():
        got = _sample(img, _uv_point(mesh, "tiles", uv))
        assert _close(got, _level(texel)), (uv, got)
    assert _close(_sample(img, _front_point(mesh, "red")), _level(RED_KD))
    default = load_scene(scene).ball.material.color  # type: ignore[union-attr]
    assert _close(_sample(img, _front_point(mesh, None)), _level(default))


def test_a_colour_the_scene_sets_wins_over_the_file(ctx, tmp_path) -> None:
    """`color` in the material table means the scene's look on every part (untextured, as
    the table has no texture), unless the table also says `look = "mesh"`."""
    blue = (0.1, 0.2, 0.9)
    scene = _scene(tmp_path, PAINTED_OBJ, f"color = {list(blue)}")
    img, mesh = _render(ctx, scene), _scene_mesh(scene)
    for point in (
        _uv_point(mesh, "tiles", (0.25, 0.25)),
        _front_point(mesh, "red"),
        _front_point(mesh, None),
    ):
        assert _close(_sample(img, point), _level(blue))
    img = _render(ctx, _scene(tmp_path, PAINTED_OBJ, f'color = {list(blue)}\nlook = "mesh"'))
    assert _close(_sample(img, _front_point(mesh, "red")), _level(RED_KD))
    assert _close(_sample(img, _uv_point(mesh, "tiles", (0.25, 0.25))), _level((1, 0, 0)))
    assert _close(_sample(img, _front_point(mesh, None)), _level(blue))


def test_a_texture_the_scene_sets_covers_every_part(ctx, tmp_path) -> None:
    """`texture` in the table: every part shows the scene's texture through its own UVs
    (the square's from the file), tinted by the table's colour (default white here)."""
    png = (CORPUS / "quadrants.png").as_posix()
    scene = _scene(tmp_path, PAINTED_GLB, f"color = [1.0, 1.0, 1.0]\ntexture = '{png}'")
    img, mesh = _render(ctx, scene), _scene_mesh(scene)
    for uv, texel in QUADRANTS.items():
        assert _close(_sample(img, _uv_point(mesh, "tiles", uv)), _level(texel))
    box = _sample(img, _front_point(mesh, "blue"))
    assert not _close(box, _level(_srgb((0.2, 0.4, 0.9))), 20), box  # not the file's blue


def test_gltf_base_colour_and_embedded_texture_show_in_the_picture(ctx, tmp_path) -> None:
    """painted.glb: a square textured by an embedded PNG and a box of baseColorFactor
    (0.2, 0.4, 0.9), which glTF defines as linear: the picture shows its sRGB encoding
    (124, 170, 243), as glTF viewers do."""
    scene = _scene(tmp_path, PAINTED_GLB)
    img, mesh = _render(ctx, scene), _scene_mesh(scene)
    for uv, texel in QUADRANTS.items():
        got = _sample(img, _uv_point(mesh, "tiles", uv))
        assert _close(got, _level(texel)), (uv, got)
    got = _sample(img, _front_point(mesh, "blue"))
    # trimesh keeps the factor to 8 bits (0.9 -> 230/255): half a level after encoding.
    assert _close(got, _level(_srgb((0.2, 0.4, 0.9)))), got
