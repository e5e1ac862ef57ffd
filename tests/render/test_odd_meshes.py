"""Meshes of odd proportions (the corpus' tall column, flat dish and long ellipsoid) as a
swing and as the ball, as a person dropping in their own model sees them: on screen, lit,
at the size the fit promises, and with the ball resting on what is drawn.

The scene is loaded by the real loader and run by the real physics until the ball rests,
then drawn. The truths come from the files' own vertices (read here) and the camera's
matrices: the promised size is the longest side at the board's length (`fit = "length"`,
a swing's default) or at the ball's diameter (`fit = "uniform"`, the ball's). Colours tell
the parts apart: the swing green, the ball red, on black.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers_render import free_target

from game import ROOT
from game.config.loader import load_scene
from game.systems.physics import PhysicsSystem
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.camera import look_at, perspective
from game.systems.render.context import offscreen_framebuffer
from game.systems.render.scene import FAR, NEAR
from game.world.build import build_world

CORPUS = ROOT / "tests" / "data" / "meshes"
SHAPES = ("tall_column.obj", "flat_dish.obj", "long_cigar.obj")
SIZE = (320, 320)
TARGET = (0.0, 1.2, 0.0)
EYE = (0.0, 1.2, 14.0)
FOV = 8.0
LENGTH = 1.2
RADIUS = 0.05
BALL_MESH_RADIUS = 0.3
#: Pixels of the silhouette's box: edges through pixel centres, and the perspective of a
#: part 0.2 m nearer than the centre (1.5 % of 1.2 m, 2.5 px here).
BOX_TOL = 3


def _vertices(path: Path) -> np.ndarray:
    rows = [line.split()[1:4] for line in path.read_text().splitlines() if line.startswith("v ")]
    return np.asarray(rows, dtype=np.float64)


def _fitted(path: Path, longest: float) -> np.ndarray:
    v = _vertices(path)
    lo, hi = v.min(axis=0), v.max(axis=0)
    return (v - (lo + hi) / 2) * (longest / (hi - lo).max())


def _to_pixels(points: np.ndarray) -> np.ndarray:
    m = perspective(FOV, SIZE[0] / SIZE[1], NEAR, FAR) @ look_at(EYE, TARGET)
    h = np.c_[points, np.ones(len(points))] @ m.T
    ndc = h[:, :2] / h[:, 3:]
    return np.c_[(ndc[:, 0] + 1) / 2 * SIZE[0], (1 - ndc[:, 1]) / 2 * SIZE[1]]


def _scene(tmp_path: Path, ball: str, swing: str, light: bool = True) -> Path:
    lights = "[[light]]\ndirection = [-0.3, -1.0, -0.8]\npower = 1.0\n" if light else ""
    text = f"""
[simulation]
stall_seconds = 1000
[ball]
friction = 0.9
elasticity = 0.0
{ball}
[ball.material]
color = [0.9, 0.05, 0.05]
ka = 0.3
kd = 0.7
ks = 0.0
[[swing]]
kind = "fixed"
center = [0.0, 1.0]
board = [{LENGTH}, 0.06, 0.4]
elasticity = 0.0
{swing}
[swing.material]
color = [0.05, 0.9, 0.05]
ka = 0.3
kd = 0.7
ks = 0.0
{lights}
[camera]
position = {list(EYE)}
target = {list(TARGET)}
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


def _rested_picture(ctx, scene: Path) -> tuple[np.ndarray, tuple[float, float]]:
    """The picture after 2 simulated seconds (the ball at rest), (H, W, 3) int, row 0 at the
    top; and the ball's centre."""
    world = build_world(load_scene(scene))
    PhysicsSystem(world).advance(world, 240 * 2)
    ball = world.ball
    assert ball is not None and ball.ball is not None and ball.ball.speed < 1e-3
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        img = read_pixels(fbo, (0, 0, *SIZE)).astype(np.int32)
    finally:
        rs.release()
        free_target(ctx, fbo)
    return img, (ball.transform.pose.x, ball.transform.pose.y)


def _box(mask: np.ndarray) -> tuple[int, int, int, int]:
    cols, rows = np.flatnonzero(mask.any(axis=0)), np.flatnonzero(mask.any(axis=1))
    assert len(cols) and len(rows), "not on screen"
    return int(cols[0]), int(cols[-1]) + 1, int(rows[0]), int(rows[-1]) + 1


def _assert_box(mask: np.ndarray, points: np.ndarray) -> None:
    px = _to_pixels(points)
    want = (px[:, 0].min(), px[:, 0].max(), px[:, 1].min(), px[:, 1].max())
    got = _box(mask)
    assert np.abs(np.asarray(got) - np.asarray(want)).max() <= BOX_TOL, (got, want)


def _green(img: np.ndarray) -> np.ndarray:
    return (img[..., 1] > 2 * img[..., 0] + 10) & (img[..., 1] > 2 * img[..., 2] + 10)


def _red(img: np.ndarray) -> np.ndarray:
    return (img[..., 0] > 2 * img[..., 1] + 10) & (img[..., 0] > 2 * img[..., 2] + 10)


def _touching(upper: np.ndarray, lower: np.ndarray) -> int:
    """Rows between the upper part's lowest pixel and the lower part's highest pixel in
    the upper part's lowest column (0: they touch)."""
    rows, cols = np.nonzero(upper)
    bottom = int(rows.max())
    column = int(round(cols[rows == bottom].mean()))
    below = np.flatnonzero(lower[:, column])
    below = below[below > bottom - 3]
    assert len(below), "nothing under the upper part"
    return int(below.min()) - bottom - 1


@pytest.mark.parametrize("name", SHAPES)
def test_an_odd_mesh_as_a_swing_is_drawn_as_long_as_the_board_lit_with_the_ball_on_it(
    ctx, tmp_path, name
) -> None:
    mesh = f"mesh = '{(CORPUS / name).as_posix()}'"
    v = _fitted(CORPUS / name, LENGTH)
    top = 1.0 + v[:, 1].max()
    ball = f"radius = {RADIUS}\nposition = [0.0, {top + RADIUS + 0.002}]"
    img, (bx, by) = _rested_picture(ctx, _scene(tmp_path, ball, mesh))
    board = _green(img)
    _assert_box(board, v + (0.0, 1.0, 0.0))  # on screen at the promised size
    # It rests on the drawn top: its centre a radius above it, its pixels on the board's.
    assert by - RADIUS == pytest.approx(top, abs=1e-3) and bx == pytest.approx(0.0, abs=1e-3)
    assert -1 <= _touching(_red(img), board) <= 1
    # Lit: the light adds to the ambient term, the lit top brighter than the shaded front.
    dark, _ = _rested_picture(ctx, _scene(tmp_path, ball, mesh, light=False))
    assert img[board, 1].mean() > dark[board, 1].mean() + 20


@pytest.mark.parametrize("name", SHAPES)
def test_an_odd_mesh_as_the_ball_is_drawn_at_its_diameter_lit_resting_on_the_board(
    ctx, tmp_path, name
) -> None:
    """The ball's mesh fits its diameter (longest side 2 r, proportions kept) and, with
    `collider = "hull"`, rests on the shipped board as drawn."""
    v = _fitted(CORPUS / name, 2 * BALL_MESH_RADIUS)
    rest_y = 1.0 + 0.03 - v[:, 1].min()  # on the board's top, the mesh's lowest point on it
    ball = (
        f"radius = {BALL_MESH_RADIUS}\nposition = [0.0, {rest_y + 0.002}]\n"
        f"collider = 'hull'\nmesh = '{(CORPUS / name).as_posix()}'"
    )
    img, (bx, by) = _rested_picture(ctx, _scene(tmp_path, ball, ""))
    red = _red(img)
    assert by == pytest.approx(rest_y, abs=1e-3) and bx == pytest.approx(0.0, abs=1e-3)
    _assert_box(red, v + (bx, by, 0.0))
    assert -1 <= _touching(red, _green(img)) <= 1
    dark, _ = _rested_picture(ctx, _scene(tmp_path, ball, "", light=False))
    assert img[red, 0].mean() > dark[red, 0].mean() + 20
