"""Resources: adding/removing lights and swapping textures 1,000 times leaves the number of
live GL objects and the process memory flat, with no GL error."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from helpers_render import (
    ball_entity,
    board_entity,
    floor_entity,
    free_target,
    make_world,
    oblique_camera,
)
from PIL import Image

from game.config.schema import MAX_LIGHTS, ScaleMode, Upscale
from game.errors import UserError
from game.systems.render import RenderSystem, read_pixels
from game.systems.render.context import offscreen_framebuffer
from game.world.components import DirectionalLight

SIZE = (64, 48)


def _rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


@pytest.mark.slow
def test_lights_and_textures_churn_leaves_objects_and_memory_flat(ctx, tmp_path):
    textures = []
    for k, colour in enumerate([(200, 30, 30), (30, 200, 30), (30, 30, 200)]):
        path = tmp_path / f"t{k}.png"
        Image.fromarray(np.full((32, 32, 3), colour, dtype=np.uint8)).save(path)
        textures.append(path)
    world = make_world(
        [floor_entity(1), board_entity(2), ball_entity(3)],
        [DirectionalLight((0.2, -1.0, -0.3), 0.8, (1.0, 1.0, 1.0))],
        oblique_camera(),
        shadow_map_size=256,
    )
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    counts, rss = [], []
    try:
        for i in range(1000):
            wanted = 1 + abs(i % 8 - 4)  # 5, 4, 3, 2, 1, 2, 3, 4, 5, ... lights
            while len(world.lights) < wanted:
                world.lights.append(
                    DirectionalLight((0.1 * (i % 7), -1.0, 0.2), 0.3, (1.0, 0.5, 0.2))
                )
            while len(world.lights) > wanted:
                world.lights.pop(0)
            ball, board = world.entities[2], world.entities[1]
            ball.material = replace(ball.material, texture=textures[i % 3])
            board.material = replace(
                board.material, texture=textures[(i + 1) % 3] if i % 5 else None
            )
            rs.update(world, fbo, (0, 0, *SIZE))
            if i in (200, 992):  # same phase of the add/remove cycle
                ctx.finish()
                counts.append(rs.gl_object_count())
                rss.append(_rss_bytes())
        assert ctx.error == "GL_NO_ERROR"
    finally:
        rs.release()
        free_target(ctx, fbo)
    assert counts[1] <= counts[0], f"GL objects grew from {counts[0]} to {counts[1]}"
    # Memory: allow allocator noise, not growth per iteration (a leaked 256^2 depth map
    # per light added would be 200 MB here).
    assert rss[1] - rss[0] < 16 * 2**20, f"RSS grew by {(rss[1] - rss[0]) / 2**20:.1f} MB"
    assert rs.gl_object_count() == 0


def test_render_scale_changes_leave_objects_flat(ctx):
    """The automatic scale moves the scale and the filter at any frame: after one round of
    every scale and filter, further rounds create no GL object."""
    world = make_world(
        [floor_entity(1), ball_entity(2)],
        [DirectionalLight((0.0, -1.0, 0.0), 1.0, (1.0, 1.0, 1.0))],
        oblique_camera(),
        auto_scale=ScaleMode.OFF,
    )
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    counts = []
    try:
        for _ in range(3):
            for scale in (1.0, 0.5, 0.8, 0.25, 1.0, 0.65):
                for method in Upscale:
                    world.render = replace(world.render, render_scale=scale)
                    world.render = replace(world.render, upscale=method)
                    rs.update(world, fbo, (0, 0, *SIZE))
            counts.append(rs.gl_object_count())
        assert ctx.error == "GL_NO_ERROR"
    finally:
        rs.release()
        free_target(ctx, fbo)
    assert counts[1] == counts[2] <= counts[0], counts


def test_release_frees_everything(ctx):
    world = make_world(
        [floor_entity(1), ball_entity(2)],
        [DirectionalLight((0.0, -1.0, 0.0), 1.0, (1.0, 1.0, 1.0))],
        oblique_camera(),
        gizmos=True,
        shadow_debug=True,
        physics_debug=True,
        render_scale=0.5,
    )
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    rs.update(world, fbo, (0, 0, *SIZE))
    assert rs.gl_object_count() > 10
    rs.release()
    assert rs.gl_object_count() == 0
    free_target(ctx, fbo)


def test_bad_files_stop_the_first_frame(ctx, tmp_path):
    world = make_world([floor_entity(1), ball_entity(2)], [], oblique_camera())
    world.entities[1].mesh.path = tmp_path / "missing.obj"
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    try:
        with pytest.raises(UserError, match="missing.obj"):
            rs.update(world, fbo, (0, 0, *SIZE))
    finally:
        rs.release()
        free_target(ctx, fbo)


def test_unusable_texture_or_mesh_at_run_time_is_reported_not_fatal(ctx, tmp_path):
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"not a png")
    world = make_world(
        [floor_entity(1), board_entity(2), ball_entity(3)],
        [DirectionalLight((0.0, -1.0, 0.0), 1.0, (1.0, 1.0, 1.0))],
        oblique_camera(),
    )
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    try:
        rs.update(world, fbo, (0, 0, *SIZE))
        world.entities[1].material = replace(world.entities[1].material, texture=bad)
        world.entities[2].mesh.path = tmp_path / "missing.obj"
        stats = rs.update(world, fbo, (0, 0, *SIZE))
        problems = rs.problems()
    finally:
        rs.release()
        free_target(ctx, fbo)
    assert stats.draws == 2  # the floor and the board (drawn in its colour), not the ball
    assert any("broken.png" in p for p in problems)
    assert any("missing.obj" in p for p in problems)


def test_max_lights_from_every_side_render_cleanly(ctx):
    """MAX_LIGHTS + 1 lights, some from below or grazing: the first MAX_LIGHTS are drawn."""
    dirs = [(0, 1, 0), (1, 0, 0), (0, -1, 0), (0.3, -0.01, 0.2)] + [
        (np.cos(k), -0.5 - 0.04 * k, np.sin(k)) for k in range(MAX_LIGHTS + 1 - 4)
    ]
    world = make_world(
        [floor_entity(1), board_entity(2), ball_entity(3)],
        [DirectionalLight(d, 0.1, (1.0, 1.0, 1.0)) for d in dirs],
        oblique_camera(),
    )
    fbo = offscreen_framebuffer(ctx, SIZE)
    rs = RenderSystem(ctx)
    try:
        stats = rs.update(world, fbo, (0, 0, *SIZE))
        img = read_pixels(fbo)
    finally:
        rs.release()
        free_target(ctx, fbo)
    assert stats.lights == stats.shadow_maps == MAX_LIGHTS  # the first MAX_LIGHTS are used
    assert np.isfinite(img).all() and img.max() > 0


def test_a_stream_buffers_vertex_arrays_follow_the_index_buffer_they_name(ctx):
    """An index StreamBuffer that outgrows its buffer makes a new one: the vertex arrays
    over it are made anew with it, and the old ones are freed (none leaks, none names a
    freed buffer)."""
    from game.systems.render.resources import Resources, StreamBuffer

    res = Resources(ctx)
    prog = res.track(
        ctx.program(
            vertex_shader="#version 330\nin vec2 in_p;\n"
            "void main() { gl_Position = vec4(in_p, 0, 1); }",
            fragment_shader="#version 330\nout vec4 f;\nvoid main() { f = vec4(1.0); }",
        )
    )
    vertices, indices = StreamBuffer(res, ("2f", "in_p")), StreamBuffer(res, minimum=16)
    vertices.write(np.zeros((3, 2), "f4").tobytes())
    indices.write(np.arange(3, dtype="u4").tobytes())
    first = vertices.vao(prog, indices.buffer)
    assert vertices.vao(prog, indices.buffer) is first
    old = indices.buffer
    assert indices.write(np.arange(30, dtype="u4").tobytes())  # outgrown: a new buffer
    assert indices.buffer is not old
    again = vertices.vao(prog, indices.buffer)
    assert again is not first and again.index_buffer is indices.buffer
    assert res.kinds()["VertexArray"] == 1
    res.release_all()
