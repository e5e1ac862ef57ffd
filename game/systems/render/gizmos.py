"""Light gizmos: one arrow per light, pointing the way its light travels, in its colour."""

from __future__ import annotations

import moderngl
import numpy as np

from game.systems.render.camera import gl_bytes, normalize
from game.systems.render.meshes import MeshCache
from game.systems.render.programs import Programs
from game.world.components import DirectionalLight

ARROW_LENGTH = 0.45
ARROW_WIDTH = 0.11
SPACING = 0.55


def arrow_rotation(direction: np.ndarray) -> np.ndarray:
    """A rotation taking the arrow mesh's -z axis onto `direction`."""
    f = normalize(np.asarray(direction, dtype=np.float64))
    helper = np.array([0.0, 1.0, 0.0]) if abs(f[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = normalize(np.cross(helper, f))
    y = np.cross(f, x)
    return np.column_stack([x, y, -f])


def arrow_models(lights: list[DirectionalLight], anchor: np.ndarray) -> list[np.ndarray]:
    """Model matrices of a row of arrows centred on `anchor`, one per light."""
    out = []
    n = len(lights)
    for i, light in enumerate(lights):
        m = np.eye(4)
        m[:3, :3] = arrow_rotation(np.asarray(light.direction)) @ np.diag(
            [ARROW_WIDTH, ARROW_WIDTH, ARROW_LENGTH])
        m[:3, 3] = anchor + np.array([(i - (n - 1) / 2) * SPACING, 0.0, 0.0])
        out.append(m)
    return out


def draw_gizmos(ctx: moderngl.Context, programs: Programs, meshes: MeshCache,
                lights: list[DirectionalLight], anchor: np.ndarray, view_proj: np.ndarray,
                view_dir: np.ndarray) -> int:
    """Draw the arrows (depth-tested, so they sit in the scene); returns the draw count."""
    from game.assets import ARROW_MESH

    if not lights:
        return 0
    prog = programs.get("unlit")
    mesh = meshes.get(ARROW_MESH, (0.25, 0.25, 1.0))
    vao = mesh.vao(meshes._res, prog)  # noqa: SLF001 - same resources owner
    prog["u_view_proj"].write(gl_bytes(view_proj))
    prog["u_view_dir"].value = tuple(float(v) for v in view_dir)
    ctx.disable(moderngl.CULL_FACE)
    for light, model in zip(lights, arrow_models(lights, anchor), strict=True):
        prog["u_model"].write(gl_bytes(model))
        prog["u_color"].value = tuple(float(c) for c in light.color)
        vao.render(moderngl.TRIANGLES)
    return len(lights)
