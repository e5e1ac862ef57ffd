"""Light gizmos: one arrow per light, pointing the way its light travels, in its colour."""

from __future__ import annotations

import moderngl
import numpy as np

from game.assets import ARROW_MESH
from game.systems.render.camera import gl_bytes, normalize
from game.systems.render.programs import set_uniform
from game.systems.render.scene import SceneDrawer, View
from game.world.components import DirectionalLight
from game.world.gizmo_row import ARROW_LENGTH, DISTANCE, HEIGHT, spacing_and_size


def arrow_rotation(direction: np.ndarray) -> np.ndarray:
    """A rotation taking the arrow mesh's -z axis onto `direction`."""
    f = normalize(np.asarray(direction, dtype=np.float64))
    helper = np.array([0.0, 1.0, 0.0]) if abs(f[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = normalize(np.cross(helper, f))
    y = np.cross(f, x)
    return np.column_stack([x, y, -f])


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
