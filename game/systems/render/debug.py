"""Overlays drawn over the picture: the light gizmos (one arrow per light, pointing the way
its light travels, in its colour) and the debug views: one light's shadow map (and its floor
mask) on screen, and the physics overlay (collision outlines and contact points)."""

from __future__ import annotations

import math

import moderngl
import numpy as np

from game.assets import ARROW_MESH
from game.systems.render.camera import gl_bytes, normalize
from game.systems.render.floor_light import FloorLight
from game.systems.render.frame import draw_screen
from game.systems.render.limits import LIGHTS_PER_MASK
from game.systems.render.programs import Programs, set_uniform
from game.systems.render.resources import Resources, StreamBuffer
from game.systems.render.scene import SceneDrawer, View
from game.systems.render.shadows import FloorMasks, ShadowMaps
from game.world.components import BallBody, Color, DirectionalLight, EntityKind
from game.world.gizmo_row import ARROW_LENGTH, DISTANCE, HEIGHT, spacing_and_size
from game.world.world import World

#: Height of each debug panel as a fraction of the viewport height.
PANEL = 0.3
BALL_COLOR = (1.0, 0.9, 0.2)
BOARD_COLOR = (0.2, 1.0, 0.4)
CONTACT_COLOR = (1.0, 0.2, 0.9)


def draw_shadow_debug(
    scene: SceneDrawer,
    shadows: ShadowMaps,
    masks: FloorMasks,
    floor_light: FloorLight,
    index: int,
    viewport: tuple[int, int, int, int],
) -> None:
    """Light `index`'s depth map (bottom right) and beside it its floor mask channel, or
    the floor light map (all lights' shadowed floor irradiance) when that is in use: each
    a rectangle of shaders/screen.*, one channel as grey (`u_channel`) or the colour."""
    if not shadows.lights:
        return
    res, prog = scene.res, scene.programs.get("screen")
    index = max(0, min(index, len(shadows.lights) - 1))
    ph = 2 * PANEL
    pw = ph * viewport[3] / max(viewport[2], 1)
    texture, col, row = shadows.layout.tile(index)
    cols, rows = shadows.layout.cols, shadows.layout.rows
    tex = shadows.items[texture].texture
    tex.compare_func = ""  # read raw depth, not comparisons
    uv_rect = (col / cols, row / rows, 1.0 / cols, 1.0 / rows)
    panel = (1.0 - pw, -1.0, pw, ph)
    draw_screen(res, prog, tex, {"u_rect": panel, "u_uv_rect": uv_rect, "u_channel": 0})
    tex.compare_func = "<="
    group, channel = divmod(index, LIGHTS_PER_MASK)
    beside = (1.0 - 2 * pw - 0.01, -1.0, pw, ph)
    if group < len(masks.groups):
        mask = masks.groups[group].texture
        draw_screen(res, prog, mask, {"u_rect": beside, "u_channel": channel})
    elif floor_light.texture is not None:
        # The part in use, its aspect kept within the panel (white: all light arrives).
        (cw, ch), (uw, uh) = floor_light.capacity, floor_light.used
        fx, fz = uw / max(uw, uh, 1), uh / max(uw, uh, 1)
        rect = (beside[0] + pw * (1 - fx), -1.0, pw * fx, ph * fz)
        uniforms = {"u_rect": rect, "u_uv_rect": (0.0, 0.0, uw / cw, uh / ch), "u_channel": -1}
        draw_screen(res, prog, floor_light.texture, uniforms)


def rounded_rect(
    length: float, thickness: float, radius: float, x: float, y: float, angle: float, n: int = 6
) -> list[tuple[float, float]]:
    """Outline of a rounded rectangle centred at (x, y) turned by `angle` (radians)."""
    r = max(0.0, min(radius, length / 2, thickness / 2))
    hx, hy = length / 2 - r, thickness / 2 - r
    pts = []
    for cx, cy, start in ((hx, hy, 0.0), (-hx, hy, 90.0), (-hx, -hy, 180.0), (hx, -hy, 270.0)):
        for k in range(n + 1):
            a = math.radians(start + 90.0 * k / n)
            pts.append((cx + r * math.cos(a), cy + r * math.sin(a)))
    c, s = math.cos(angle), math.sin(angle)
    return [(x + c * px - s * py, y + s * px + c * py) for px, py in pts]


def overlay_lines(world: World) -> np.ndarray:
    """(N, 6) float32 line-list vertices (xyz, rgb) of collision shapes and contacts."""
    segs: list[tuple[float, ...]] = []

    def line(a: tuple[float, float], b: tuple[float, float], color: Color) -> None:
        segs.extend([(a[0], a[1], 0.0, *color), (b[0], b[1], 0.0, *color)])

    def loop(pts: list[tuple[float, float]], color: Color) -> None:
        for a, b in zip(pts, pts[1:] + pts[:1], strict=True):
            line(a, b, color)

    for e in world.entities:
        ball = e.kind is EntityKind.BALL
        body = e.ball if ball else e.swing if e.kind is EntityKind.SWING else None
        if body is None:
            continue
        pose = e.transform.at(world.clock.alpha)
        x, y, angle = pose.x, pose.y, pose.angle
        c, s = math.cos(angle), math.sin(angle)
        color = BALL_COLOR if ball else BOARD_COLOR
        if body.collider is not None:
            for piece in body.collider.pieces:
                loop([(x + c * px - s * py, y + s * px + c * py) for px, py in piece], color)
        elif isinstance(body, BallBody):
            r = body.cfg.radius
            turns = [2 * math.pi * k / 32 for k in range(32)]  # a 32-gon
            loop([(x + r * math.cos(a), y + r * math.sin(a)) for a in turns], color)
            line((x, y), (x + r * c, y + r * s), color)
        else:
            length, thickness, _ = body.cfg.board
            loop(rounded_rect(length, thickness, body.cfg.corner_radius, x, y, angle), color)
    for x, y, nx, ny in world.contacts:
        d = 0.02
        line((x - d, y - d), (x + d, y + d), CONTACT_COLOR)
        line((x - d, y + d), (x + d, y - d), CONTACT_COLOR)
        line((x, y), (x + nx * 0.08, y + ny * 0.08), CONTACT_COLOR)
    return np.asarray(segs, dtype="f4").reshape(-1, 6)


class PhysicsOverlay:
    """Draws `overlay_lines` without depth test, through a reused dynamic buffer."""

    def __init__(self, res: Resources, programs: Programs) -> None:
        self._res = res
        self._prog = programs.get("lines")
        self._lines = StreamBuffer(res, ("3f 3f", "in_position", "in_color"))

    def draw(self, world: World, view_proj: np.ndarray) -> int:
        lines = overlay_lines(world)
        if not len(lines):
            return 0
        self._lines.write(lines.tobytes())
        set_uniform(self._prog, "u_view_proj", gl_bytes(view_proj))
        self._res.ctx.disable(moderngl.DEPTH_TEST)
        self._lines.vao(self._prog).render(moderngl.LINES, vertices=len(lines))
        return 1


def arrow_rotation(direction: np.ndarray) -> np.ndarray:
    """A rotation taking the arrow mesh's -z axis onto `direction`."""
    f = normalize(np.asarray(direction, dtype=np.float64))
    helper = np.array([0.0, 1.0, 0.0]) if abs(f[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = normalize(np.cross(helper, f))
    return np.column_stack([x, np.cross(f, x), -f])


def arrow_models(
    lights: list[DirectionalLight], inv: np.ndarray, fov_y: float, aspect: float
) -> list[np.ndarray]:
    """Model matrices of a row of arrows across the top of the view, one per light, so
    they stay in sight wherever the camera looks; `inv` is the inverse view (view -> world)."""
    eye, right, up, back = inv[:3, 3], inv[:3, 0], inv[:3, 1], inv[:3, 2]
    height = 2 * DISTANCE * np.tan(np.radians(fov_y) / 2)
    n = len(lights)
    spacing, size = spacing_and_size(n, height, aspect)
    anchor = eye - back * DISTANCE + up * (HEIGHT * height / 2)
    out = []
    for i, light in enumerate(lights):
        m = np.eye(4)
        # The mesh is 0.25 x 0.25 x 1: scale it uniformly.
        m[:3, :3] = arrow_rotation(np.asarray(light.direction)) * (ARROW_LENGTH * height * size)
        m[:3, 3] = anchor + right * ((i - (n - 1) / 2) * spacing)
        out.append(m)
    return out


def draw_gizmos(
    scene: SceneDrawer, lights: list[DirectionalLight], view: View, fov_y: float
) -> int:
    """Draw the arrows over the picture (depth test off); returns the draw count."""
    if not lights:
        return 0
    res = scene.res
    prog = scene.programs.get("unlit")
    vao = scene.meshes.get(ARROW_MESH, (0.25, 0.25, 1.0)).vao(res, prog)
    inv = np.linalg.inv(view.view)
    set_uniform(prog, "u_view_proj", gl_bytes(view.view_proj))
    set_uniform(prog, "u_view_dir", tuple(float(v) for v in inv[:3, 2]))
    res.ctx.disable(moderngl.CULL_FACE | moderngl.DEPTH_TEST)
    for light, model in zip(lights, arrow_models(lights, inv, fov_y, view.aspect), strict=True):
        set_uniform(prog, "u_model", gl_bytes(model))
        set_uniform(prog, "u_color", tuple(float(c) for c in light.color))
        vao.render(moderngl.TRIANGLES)
    return len(lights)
