"""A user's mesh on a swing is drawn at the board's length and ridden as drawn.

The truth is derived here, not by the mesh loader or the collider: each corpus file's
vertices and faces are read from its text, centred on their bounding box and scaled so the
longest side is the board's length (`fit = "length"`, the default for a user's file on a
swing), then turned and moved by the board's pose. The drawn surface is the union of those
triangles seen along z (what the camera sees from the front), and the ball's gap to it is
the distance from its centre to the nearest triangle edge, less its radius.

The column's flat top, the dish's dome and the ellipsoid are convex, so the default
collider, the hull of the silhouette, is the drawn top profile: a ball on it touches what is
drawn. (A concave top, such as the corpus teapot's from its lid to its spout, is bridged by
the hull; `collider = "outline"` keeps it.) Tolerance 1 mm:
the space's collision slop (under 0.3 mm for a 5 cm ball) plus the hull's simplification
(1e-5 of the size).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from game import ROOT
from game.config import load_scene
from game.config.schema import BoardCollider
from game.errors import ConfigError
from game.systems.physics import PhysicsSystem
from game.world import World, build_world

CORPUS = ROOT / "tests" / "data" / "meshes"
SHAPES = ("tall_column.obj", "flat_dish.obj", "long_cigar.obj")
LENGTH = 1.2
R = 0.05
TOL = 1e-3
#: Steps after landing before the ride is measured.
SETTLE = 12


def read_obj(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (n, 3), triangles (t, 3)) of a bare OBJ (v and triangle f records)."""
    verts, faces = [], []
    for line in path.read_text(encoding="ascii").splitlines():
        words = line.split()
        if words and words[0] == "v":
            verts.append([float(w) for w in words[1:4]])
        elif words and words[0] == "f":
            faces.append([int(w.split("/")[0]) - 1 for w in words[1:4]])
    return np.asarray(verts), np.asarray(faces)


def drawn_at_length(path: Path, length: float) -> tuple[np.ndarray, np.ndarray]:
    """The file's triangles centred on their box, the longest side `length`."""
    v, f = read_obj(path)
    lo, hi = v.min(axis=0), v.max(axis=0)
    return (v - (lo + hi) / 2) * (length / (hi - lo).max()), f


def _edges(v: np.ndarray, f: np.ndarray, x: float, y: float, angle: float) -> np.ndarray:
    """(e, 2, 2) segments: every triangle edge seen along z, posed at (x, y, angle)."""
    c, s = math.cos(angle), math.sin(angle)
    xy = v[:, :2] @ np.array([[c, s], [-s, c]]) + (x, y)
    tri = xy[f]
    edges = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    return edges[np.ptp(edges, axis=1).max(axis=1) > 0]  # points (at a lathe's axis) left out


def gap(edges: np.ndarray, p: np.ndarray) -> float:
    """Distance from p to the nearest edge, less the ball's radius."""
    a, b = edges[:, 0], edges[:, 1]
    d = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, d) / np.einsum("ij,ij->i", d, d), 0.0, 1.0)
    return float(np.hypot(*(a + d * t[:, None] - p).T).min()) - R


def top_at(edges: np.ndarray, x: float) -> float:
    """The highest drawn point above x: the top of the silhouette there."""
    a, b = edges[:, 0], edges[:, 1]
    dx = b[:, 0] - a[:, 0]
    ok = (np.minimum(a[:, 0], b[:, 0]) <= x) & (x <= np.maximum(a[:, 0], b[:, 0])) & (dx != 0)
    t = (x - a[ok, 0]) / dx[ok]
    return float((a[ok, 1] + t * (b[ok, 1] - a[ok, 1])).max())


def _world(tmp_path: Path, name: str, swing: str, ball_y: float) -> World:
    text = f"""
[simulation]
stall_seconds = 1000
[ball]
radius = {R}
friction = 0.9
elasticity = 0.0
position = [0.0, {ball_y}]
[[swing]]
{swing}
board = [{LENGTH}, 0.06, 0.4]
elasticity = 0.0
mesh = '{(CORPUS / name).as_posix()}'
"""
    path = tmp_path / "scene.toml"
    path.write_text(text, encoding="utf-8")
    return build_world(load_scene(path))


@pytest.mark.parametrize("name", SHAPES)
def test_a_ball_rests_on_the_drawn_top_of_a_fixed_mesh_board(tmp_path, name) -> None:
    """Dropped over the middle of a level board (each top is level there), the ball comes
    to rest with its lowest point on the drawn top, within 1 mm."""
    v, f = drawn_at_length(CORPUS / name, LENGTH)
    top = top_at(_edges(v, f, 0.0, 1.0, 0.0), 0.0)
    world = _world(tmp_path, name, 'kind = "fixed"\ncenter = [0.0, 1.0]', top + R + 0.02)
    swing = world.swings[0].swing
    assert swing is not None and swing.cfg.collider is BoardCollider.HULL
    assert world.swings[0].mesh.size == (LENGTH, 0.06, 0.4)
    PhysicsSystem(world).advance(world, 240 * 2)
    ball = world.ball
    assert ball is not None and ball.ball is not None
    x, y = ball.transform.pose.x, ball.transform.pose.y
    edges = _edges(v, f, 0.0, 1.0, 0.0)
    assert ball.ball.speed < 1e-3
    assert y - R - top_at(edges, x) == pytest.approx(0.0, abs=TOL)


@pytest.mark.parametrize("name", SHAPES)
def test_a_ball_on_a_swinging_mesh_board_never_floats_above_it(tmp_path, name) -> None:
    """On a driven pendulum board the ball, dropped 3 mm onto it, from 0.05 s after it
    lands (the landing's overlap is pushed out over a few steps) until it leaves the drawn
    board's ends, stays within 1 mm of the drawn surface: never above it, never in it."""
    v, f = drawn_at_length(CORPUS / name, LENGTH)
    rest = _edges(v, f, 0.0, 1.2, 0.0)
    world = _world(
        tmp_path,
        name,
        'kind = "pendulum"\nmount = [0.0, 2.0]\nrod_length = 0.8\nangle = 4\ndrive = 4\n'
        "damping = 0.5",
        top_at(rest, 0.0) + R + 0.003,
    )
    physics = PhysicsSystem(world)
    swing, ball = world.swings[0].swing, world.ball
    assert swing is not None and ball is not None
    landed, gaps = None, []
    for step in range(240 * 2):
        physics.advance(world, 1)
        pose = swing.board_pose()
        edges = _edges(v, f, pose.x, pose.y, pose.angle)
        p = np.array([ball.transform.pose.x, ball.transform.pose.y])
        if not edges[:, :, 0].min() < p[0] < edges[:, :, 0].max():
            break  # rolled off an end
        g = gap(edges, p)
        landed = landed if landed is not None else (step if g < 0 else None)
        if landed is not None and step >= landed + SETTLE:
            gaps.append(g)
    assert len(gaps) > 60, "the ball never rode the board"
    assert max(gaps) < TOL and min(gaps) > -TOL, (min(gaps), max(gaps))


def test_a_mesh_nothing_of_which_faces_up_is_refused_naming_the_swing(tmp_path) -> None:
    """A sheet in the y-z plane is a vertical line seen from the front: the ball cannot
    ride it. The default collider says so, naming the swing and the way out."""
    sheet = tmp_path / "sheet.obj"
    sheet.write_text("v 0 0 0\nv 0 1 0\nv 0 1 1\nv 0 0 1\nf 1 2 3 4\n", encoding="ascii")
    path = tmp_path / "scene.toml"
    path.write_text(
        "[[swing]]\nkind = 'fixed'\n[[swing]]\nkind = 'fixed'\ncenter = [2.0, 1.0]\n"
        f"mesh = {{ file = '{sheet.as_posix()}', up = 'y' }}\n",
        encoding="utf-8",
    )
    with pytest.raises(ConfigError) as refused:
        load_scene(path)
    message = str(refused.value)
    assert refused.value.key == "swing[1].collider", message
    assert "nothing of this one faces up" in message and "the default" in message
    assert 'collider = "box"' in message and "\n" not in message


def test_a_flat_sheet_is_ridden_on_its_drawn_plane(tmp_path) -> None:
    """A plane modelled without thickness, lying flat (a quad in x-z), is a line seen from
    the front: the ball rides it on a thin slab whose top is the drawn plane, and comes to
    rest with its lowest point on it. The sheet is 2 x 1: drawn as long as the 1 m board."""
    sheet = tmp_path / "plane.obj"
    quad = "v -1 0 -0.5\nv 1 0 -0.5\nv 1 0 0.5\nv -1 0 0.5\nf 1 4 3 2\n"
    sheet.write_text(quad, encoding="ascii")
    path = tmp_path / "scene.toml"
    path.write_text(
        f"[simulation]\nstall_seconds = 1000\n[ball]\nradius = {R}\nelasticity = 0.0\n"
        f"position = [0.3, {1.0 + R + 0.003}]\n"
        "[[swing]]\nkind = 'fixed'\ncenter = [0.0, 1.0]\nelasticity = 0.0\n"
        f"mesh = '{sheet.as_posix()}'\n",
        encoding="utf-8",
    )
    world = build_world(load_scene(path))
    swing = world.swings[0].swing
    assert swing is not None and swing.collider is not None
    (piece,) = swing.collider.pieces
    xs, ys = [p[0] for p in piece], [p[1] for p in piece]
    assert (min(xs), max(xs), max(ys)) == pytest.approx((-0.5, 0.5, 0.0), abs=1e-9)
    PhysicsSystem(world).advance(world, 240 * 2)
    ball = world.ball
    assert ball is not None and ball.ball is not None and ball.ball.speed < 1e-3
    assert ball.transform.pose.y - R == pytest.approx(1.0, abs=TOL)


def test_a_concave_top_is_ridden_as_drawn_on_its_outline(tmp_path) -> None:
    """The corpus teapot's top is concave: its lid sits in a hollow between the handle and
    the spout rising past it. The default hull bridges that hollow, so a ball dropped 3 mm
    over the drawn lid is pushed up onto the bridge, centimetres above the drawing; with
    `collider = "outline"` (the exact silhouette, as convex pieces) it comes to rest in the
    hollow touching the drawn surface, within 1 mm."""
    name = "teapot.obj"
    v, f = drawn_at_length(CORPUS / name, LENGTH)
    edges = _edges(v, f, 0.0, 1.0, 0.0)
    drop = top_at(edges, 0.0) + R + 0.003

    def ride(collider: str) -> list[float]:
        world = _world(tmp_path, name, f'kind = "fixed"\ncenter = [0.0, 1.0]\n{collider}', drop)
        physics, ball = PhysicsSystem(world), world.ball
        assert ball is not None and ball.ball is not None
        gaps = []
        for _ in range(240 * 2):
            physics.advance(world, 1)
            gaps.append(gap(edges, np.array([ball.transform.pose.x, ball.transform.pose.y])))
        return gaps

    assert max(ride("")[:24]) > 0.05  # on the hull: floating over the lid
    gaps = ride('collider = "outline"')
    assert abs(gaps[-1]) < TOL and max(gaps) < 0.003 + TOL, (gaps[-1], max(gaps))
