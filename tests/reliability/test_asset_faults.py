"""Asset faults: bad meshes and images named in a scene, or arriving while the app runs.

A scene's mesh files are parsed at load, so a scene naming a broken mesh is refused there,
in the config's voice (`scene.toml: ball.mesh: horse.ply: problem`), by every command alike.
Its images are only checked at load to exist: building the picture must fail with an
AssetError naming the file and the problem, and the commands exit 2 with that one
paragraph. Images that are merely unusual (1x1, grey, 16-bit, paletted, wider than the GL
texture limit) must render. At run time (a file dropped
on the window, a texture in the cycle that broke) the app shows a HUD message and changes
nothing.
"""

from __future__ import annotations

import io
import struct
import zlib
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from cli_runs import assert_clean_failure, finish, run_in_process, start_cli
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image
from scipy.ndimage import binary_dilation

from game import DEFAULT_KEYS, DEFAULT_SCENE, ROOT
from game.assets import BALL_MESH
from game.config import load_scene
from game.errors import AssetKeyError, ConfigError

# -- bad files ---------------------------------------------------------------------------------

MESH_CORPUS = ROOT / "tests" / "data" / "meshes"


def _truncated_obj(path: Path) -> None:
    text = BALL_MESH.read_text(encoding="utf-8")
    path.write_text(text[: len(text) // 2].rsplit(" ", 1)[0], encoding="utf-8")


def _png_bytes(image: Image.Image, **params) -> bytes:
    out = io.BytesIO()
    image.save(out, format="PNG", **params)
    return out.getvalue()


def _png_header_only(width: int, height: int) -> bytes:
    """A PNG whose header claims `width` x `height` with a few bytes of pixel data."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (
            struct.pack(">I", len(data))
            + kind
            + data
            + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
        )

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", ihdr)
        + chunk(b"IDAT", zlib.compress(b"\0" * 64))
        + chunk(b"IEND", b"")
    )


#: name -> (file name, how to write it, words the error must contain)
BAD_MESHES: dict[str, tuple[str, Callable[[Path], None], str]] = {
    "empty": ("empty.obj", lambda p: p.write_bytes(b""), "empty"),
    "truncated": ("cut.obj", _truncated_obj, "truncated"),
    "not a mesh (PNG bytes)": (
        "picture.obj",
        lambda p: p.write_bytes(_png_bytes(Image.new("RGB", (4, 4)))),
        "mesh",
    ),
    "not a mesh (prose)": (
        "notes.obj",
        lambda p: p.write_text("Dear diary,\ntoday I...\n"),
        "not a mesh",
    ),
    "no faces": ("points.obj", lambda p: p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "no faces"),
    "degenerate triangles": (
        "flat.obj",
        lambda p: p.write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"),
        "its one triangle is degenerate (zero area)",
    ),
    "NaN vertex": (
        "nan.obj",
        lambda p: p.write_text("v 0 0 0\nv nan 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 4\nf 2 3 4\n"),
        "NaN",
    ),
    "over 2M triangles": (
        "huge.obj",
        lambda p: p.write_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\n" + b"f 1 2 3\n" * 2_000_001),
        "more than the 2,000,000",
    ),
    "face past the vertex list (PLY)": (
        "dangling.ply",
        lambda p: p.write_bytes((MESH_CORPUS / "dangling.ply").read_bytes()),
        "a face refers to vertex 9, but the file has 4 vertices",
    ),
    "truncated GLB": (
        "cut.glb",
        lambda p: p.write_bytes((MESH_CORPUS / "two_parts.glb").read_bytes()[:1500]),
        "truncated: the GLB",
    ),
    "random bytes (STL)": (
        "noise.stl",
        lambda p: p.write_bytes(np.random.default_rng(3).bytes(777)),
        "truncated or not an STL file",
    ),
}

#: Valid files of kinds that used to be refused: each must render.
GOOD_MESHES = ["latin1.obj", "bom_crlf.obj", "strips.ply", "zero_count.stl", "two_parts.glb"]

BAD_IMAGES: dict[str, tuple[str, Callable[[Path], None], str]] = {
    "empty": ("empty.png", lambda p: p.write_bytes(b""), "empty"),
    "corrupt": (
        "corrupt.png",
        lambda p: p.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\x00" * 200),
        "image",
    ),
    "truncated": (
        "cut.png",
        lambda p: p.write_bytes(
            _png_bytes(
                Image.fromarray(np.random.default_rng(0).integers(0, 255, (64, 64, 3), np.uint8)),
                compress_level=0,
            )[:3000]
        ),
        "truncated",
    ),
    "not an image": ("text.png", lambda p: p.write_text("hello"), "not an image"),
    "20000 x 20000 header": (
        "bomb.png",
        lambda p: p.write_bytes(_png_header_only(20000, 20000)),
        "too large",
    ),
}

#: Unusual but valid images: each must render (converted to RGBA8, downscaled if too wide).
ODD_IMAGES: dict[str, Callable[[Path], None]] = {
    "1x1": lambda p: Image.new("RGB", (1, 1), (200, 10, 10)).save(p),
    "grey-scale": lambda p: Image.new("L", (16, 8), 128).save(p),
    "16-bit grey": lambda p: Image.fromarray(np.full((8, 16), 40000, np.uint16)).save(p),
    "paletted": lambda p: (
        Image.new("RGB", (16, 16), (10, 200, 30))
        .convert("P", palette=Image.Palette.ADAPTIVE, colors=4)
        .save(p)
    ),
    "wider than GL_MAX_TEXTURE_SIZE (16385 x 2)": lambda p: Image.new(
        "RGB", (16385, 2), (90, 90, 200)
    ).save(p),
}


def _scene_with(tmp_path: Path, key: str, file: Path) -> Path:
    """The shipped scene with the ball's mesh or texture set to `file`."""
    text = DEFAULT_SCENE.read_text(encoding="utf-8")
    if key == "mesh":
        text = text.replace("[ball.material]", f'mesh = "{file.as_posix()}"\n\n[ball.material]')
    else:
        text = text.replace("[ball.material]", f'[ball.material]\ntexture = "{file.as_posix()}"')
    path = tmp_path / "scene.toml"
    path.write_text(text, encoding="utf-8")
    return path


def _render(scene: Path, tmp_path: Path, size: str = "32x24", name: str = "frame.png"):
    return run_in_process(
        ["render", "--config", str(scene), "--size", size, "--out", str(tmp_path / name)]
    )


#: Where the valid assets are looked at: big enough for the ball to cover many pixels.
PICTURE = "96x72"


def _picture(scene: Path, tmp_path: Path, name: str) -> np.ndarray:
    """`scene` rendered at PICTURE (exit 0) as an int array, the PNG kept as `name`."""
    outcome = _render(scene, tmp_path, PICTURE, name)
    assert outcome.code == 0, outcome.stderr
    with Image.open(tmp_path / name) as im:
        assert im.size == tuple(int(v) for v in PICTURE.split("x"))
        return np.asarray(im.convert("RGB"), dtype=int)


def _ball_mask(scene: Path, tmp_path: Path) -> tuple[np.ndarray, np.ndarray]:
    """`scene`'s picture and where its ball is in it: the pixels that change when only the
    ball's colour does (same physics, same camera, same shadows)."""
    import tomllib

    import tomli_w

    data = tomllib.loads(scene.read_text(encoding="utf-8"))
    data["ball"]["material"]["color"] = [0.1, 0.9, 0.9]
    recoloured = tmp_path / "recoloured.toml"
    recoloured.write_text(tomli_w.dumps(data), encoding="utf-8")
    picture = _picture(scene, tmp_path, "picture.png")
    other = _picture(recoloured, tmp_path, "recoloured.png")
    return picture, np.abs(picture - other).max(axis=-1) > 8


@pytest.mark.gl
@pytest.mark.parametrize("name", list(BAD_MESHES))
def test_a_bad_mesh_is_refused_at_load_naming_the_scene_key_and_file(
    tmp_path: Path, name: str
) -> None:
    """`scene.toml: ball.mesh: file: problem`, one line; render and simulate both stop on
    it with exit status 2 and nothing written."""
    file_name, write, words = BAD_MESHES[name]
    mesh = tmp_path / file_name
    write(mesh)
    scene = _scene_with(tmp_path, "mesh", mesh)
    with pytest.raises(AssetKeyError) as refused:
        load_scene(scene)
    assert refused.value.key == "ball.mesh"
    assert str(refused.value).startswith(f"{scene}: ball.mesh: {mesh.resolve()}: ")
    for outcome in (
        _render(scene, tmp_path),
        run_in_process(
            [
                "simulate",
                "--config",
                str(scene),
                "--seconds",
                "0.1",
                "--out",
                str(tmp_path / "s.json"),
            ]
        ),
    ):
        message = assert_clean_failure(outcome, f"{scene}: ball.mesh: {mesh.resolve()}: ", words)
        assert "\n" not in message
    assert not (tmp_path / "frame.png").exists() and not (tmp_path / "s.json").exists()


@pytest.mark.gl
@pytest.mark.parametrize("name", GOOD_MESHES)
def test_a_valid_mesh_of_a_once_refused_kind_renders(tmp_path: Path, name: str) -> None:
    """The mesh shows: the ball made of it covers at least a third as many pixels as the
    shipped ball does (the mesh is fit to the ball's size)."""
    _, ball = _ball_mask(DEFAULT_SCENE, tmp_path)
    assert ball.sum() >= 20
    _, mesh = _ball_mask(_scene_with(tmp_path, "mesh", MESH_CORPUS / name), tmp_path)
    assert mesh.sum() >= ball.sum() / 3


@pytest.mark.gl
@pytest.mark.parametrize("name", list(BAD_IMAGES))
def test_a_bad_texture_loads_as_a_scene_and_fails_to_render_naming_it(
    tmp_path: Path, name: str
) -> None:
    file_name, write, words = BAD_IMAGES[name]
    image = tmp_path / file_name
    write(image)
    scene = _scene_with(tmp_path, "texture", image)
    assert load_scene(scene).ball.material.texture == image.resolve()
    assert_clean_failure(_render(scene, tmp_path), str(image), words)


@pytest.mark.gl
@pytest.mark.parametrize("name", list(ODD_IMAGES))
def test_an_unusual_but_valid_texture_renders(tmp_path: Path, name: str) -> None:
    """The texture shows on the ball: against the untextured ball, most of the ball's pixels
    change (every odd image is far from white) and nothing outside the ball does."""
    image = tmp_path / "odd.png"
    ODD_IMAGES[name](image)
    plain, ball = _ball_mask(DEFAULT_SCENE, tmp_path)
    assert ball.sum() >= 20
    picture = _picture(_scene_with(tmp_path, "texture", image), tmp_path, "frame.png")
    moved = np.abs(picture - plain).max(axis=-1) > 8
    assert moved.sum() >= ball.sum() / 2
    # (one pixel around it allowed: the antialiased edge blends the ball into its ground)
    assert not (moved & ~binary_dilation(ball, np.ones((3, 3), bool))).any()


@pytest.mark.parametrize("key", ["mesh", "texture"])
def test_a_missing_file_is_refused_at_load(tmp_path: Path, key: str) -> None:
    missing = tmp_path / ("gone.obj" if key == "mesh" else "gone.png")
    scene = _scene_with(tmp_path, key, missing)
    with pytest.raises(ConfigError, match=rf"ball\.{'material.' if key != 'mesh' else ''}{key}"):
        load_scene(scene)
    assert_clean_failure(_render(scene, tmp_path), str(scene), str(missing))


@pytest.mark.gl
def test_the_window_command_stops_at_start_on_a_bad_mesh_or_texture(tmp_path: Path) -> None:
    """`play --headless` as a subprocess: exit 2, the file and problem, no traceback."""
    mesh, image = tmp_path / "m" / "nan.obj", tmp_path / "t" / "corrupt.png"
    mesh.parent.mkdir()
    image.parent.mkdir()
    BAD_MESHES["NaN vertex"][1](mesh)
    BAD_IMAGES["corrupt"][1](image)
    procs = [
        (
            start_cli(
                [
                    "play",
                    "--headless",
                    "--frames",
                    "2",
                    "--size",
                    "48x32",
                    "--config",
                    str(_scene_with(file.parent, key, file)),
                ],
                tmp_path,
            ),
            file,
            words,
        )
        for key, file, words in (("mesh", mesh, "NaN"), ("texture", image, "image"))
    ]
    for proc, file, words in procs:
        message = assert_clean_failure(finish(proc), str(file), words)
        if file == mesh:
            assert f"ball.mesh: {file}: " in message  # the config's voice


@pytest.mark.slow
def test_a_million_triangles_load_and_decimate_for_shadows(tmp_path: Path) -> None:
    """1M triangles is under the 2M limit: it loads (in seconds, not minutes) and its
    shadow caster is decimated."""
    import time

    from game.assets.mesh import CASTER_MAX_TRIANGLES, load_mesh

    n = 708  # an n x n grid of vertices: 2 (n - 1)^2 = 999,698 triangles
    i = np.arange(n * n).reshape(n, n) + 1
    a, b, c, d = i[:-1, :-1].ravel(), i[:-1, 1:].ravel(), i[1:, :-1].ravel(), i[1:, 1:].ravel()
    faces = np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, c], 1)])
    ys, xs = np.divmod(np.arange(n * n), n)
    verts = np.stack([xs / n, ys / n, 0.05 * np.sin(xs * 0.1)], 1)
    path = tmp_path / "million.obj"
    with path.open("w") as fh:
        np.savetxt(fh, verts, fmt="v %.5f %.5f %.5f")
        np.savetxt(fh, faces, fmt="f %d %d %d")
    start = time.perf_counter()
    mesh = load_mesh(path, (1.0, 1.0, 0.1))
    seconds = time.perf_counter() - start
    assert mesh.triangle_count == len(faces) == 999_698
    assert seconds < 60.0, seconds  # a hang guard, not a benchmark
    caster = load_mesh(path, (1.0, 1.0, 0.1), lod="caster")
    assert caster.triangle_count <= CASTER_MAX_TRIANGLES
    assert np.allclose(caster.bounds[0], mesh.bounds[0], atol=1e-6)


# -- at run time, in the app --------------------------------------------------------------------


@pytest.fixture(scope="module")
def app(tmp_path_factory):
    from game.app.loop import App, AppOptions
    from game.app.window import open_window
    from game.config.keys import load_key_bindings
    from game.world.build import build_world

    folder = tmp_path_factory.mktemp("app")
    gl = open_window((96, 64), headless=True)
    app = App(
        gl,
        build_world(load_scene(DEFAULT_SCENE)),
        load_key_bindings(DEFAULT_KEYS),
        AppOptions(
            save_path=folder / "saved.toml", screenshot_dir=folder, fixed_dt=1 / 60, panel=False
        ),
    )
    yield app
    app.release()
    gl.close()


@pytest.fixture
def fresh_app(app):
    from game.world.build import build_world

    app.set_world(build_world(load_scene(DEFAULT_SCENE)))
    app.frame()
    return app


def _state(app):
    from game.world.build import world_to_config

    return replace(world_to_config(app.world), source=None)


def _drop(app, path: Path) -> None:
    import pyglet

    pyglet.event.EventDispatcher.dispatch_event(app.window, "on_file_drop", 5, 5, [str(path)])


RUNTIME_BAD = {
    **{f"image {k}": v for k, v in BAD_IMAGES.items()},
    "a mesh file": ("ball.obj", lambda p: p.write_bytes(BALL_MESH.read_bytes()), "ball.obj"),
}


@pytest.mark.gl
@pytest.mark.parametrize("name", list(RUNTIME_BAD))
def test_a_bad_dropped_file_is_a_hud_message_and_changes_nothing(
    fresh_app, tmp_path: Path, name: str
) -> None:
    file_name, write, _ = RUNTIME_BAD[name]
    path = tmp_path / file_name
    write(path)
    before = _state(fresh_app)
    _drop(fresh_app, path)
    fresh_app.frame()
    texts = [m.text for m in fresh_app.world.ui.messages]
    assert any(t.startswith(f"cannot use {path.name} as a texture") for t in texts), texts
    assert _state(fresh_app) == before
    assert fresh_app.ctx.error == "GL_NO_ERROR" and not fresh_app.closing


@pytest.mark.gl
def test_dropping_a_missing_file_or_a_folder_changes_nothing(fresh_app, tmp_path: Path) -> None:
    before = _state(fresh_app)
    for path in (tmp_path / "missing.png", tmp_path):
        _drop(fresh_app, path)
        fresh_app.frame()
        assert any(
            m.text.startswith(f"cannot use {path.name}") for m in fresh_app.world.ui.messages
        )
    assert _state(fresh_app) == before


@pytest.mark.gl
@pytest.mark.parametrize("name", list(ODD_IMAGES))
def test_an_unusual_dropped_image_is_applied_and_drawn(
    fresh_app, tmp_path: Path, name: str
) -> None:
    path = tmp_path / "odd.png"
    ODD_IMAGES[name](path)
    _drop(fresh_app, path)
    fresh_app.frame()
    assert fresh_app.world.ball.material.texture == path.resolve()
    assert fresh_app.ctx.error == "GL_NO_ERROR"


@pytest.mark.gl
def test_a_broken_texture_in_the_cycle_is_a_message_and_the_cycle_goes_on(
    fresh_app, tmp_path: Path
) -> None:
    broken, good = tmp_path / "broken.png", tmp_path / "good.png"
    BAD_IMAGES["corrupt"][1](broken)
    Image.new("RGB", (4, 4), (1, 2, 3)).save(good)
    env = fresh_app.input.editor.env
    saved = env.textures
    env.textures = [broken, good]
    try:
        before = _state(fresh_app)
        fresh_app.input.fire(fresh_app.world, "texture_next")  # a refusal becomes a message
        fresh_app.frame()
        assert _state(fresh_app) == before
        assert any("cannot use broken.png" in m.text for m in fresh_app.world.ui.messages)
    finally:
        env.textures = saved


@settings(max_examples=80, deadline=None, derandomize=True)
@given(
    values=st.lists(st.integers(-4, 4) | st.integers(-(2**62), 2**62), max_size=40),
    flags=st.tuples(st.booleans(), st.booleans(), st.booleans()),
)
def test_the_loaders_sort_based_unique_matches_numpy(values: list[int], flags) -> None:
    """meshops.unique1d replaces np.unique in the mesh loader (numpy 2.3+'s hash-based
    unique made a 1M-triangle load 2x slower); its results must be np.unique's exactly."""
    from game.assets.meshops import unique1d

    a = np.asarray(values, dtype=np.int64)
    kwargs = dict(zip(("return_index", "return_inverse", "return_counts"), flags, strict=True))
    ours, theirs = unique1d(a, **kwargs), np.unique(a, **kwargs)
    if not isinstance(theirs, tuple):
        ours, theirs = (ours,), (theirs,)
    assert len(ours) == len(theirs)
    for x, y in zip(ours, theirs, strict=True):
        assert np.array_equal(np.asarray(x).reshape(-1), np.asarray(y).reshape(-1))


@pytest.mark.gl
def test_a_texture_that_breaks_after_it_was_applied_is_a_message_not_a_crash(
    fresh_app, tmp_path: Path
) -> None:
    """The image is checked when applied, but loaded by the renderer at the next frame; if it
    was overwritten in between (or deleted, or changed after the texture cache evicted it),
    the frame goes on and the HUD names the file and the problem."""
    path = tmp_path / "soon-broken.png"
    Image.new("RGB", (4, 4), (1, 2, 3)).save(path)
    _drop(fresh_app, path)
    path.write_bytes(b"garbage")
    fresh_app.frame()
    fresh_app.frame()
    texts = [m.text for m in fresh_app.world.ui.messages]
    assert any("soon-broken.png" in t and "not an image" in t for t in texts), texts
    assert fresh_app.ctx.error == "GL_NO_ERROR" and not fresh_app.closing


def test_every_command_refuses_a_broken_swing_mesh_with_the_same_line(tmp_path: Path) -> None:
    """play --headless, render and simulate print the one line the loader makes, naming the
    scene, the key (`swing[2].mesh`), the mesh file and the problem, and exit 2."""
    horse = tmp_path / "horse.ply"
    horse.write_bytes((MESH_CORPUS / "dangling.ply").read_bytes())
    text = DEFAULT_SCENE.read_text(encoding="utf-8")
    head, sep, rest = text.partition("[[swing]]")
    swings = rest.split("[[swing]]")
    swings[2] = f'\nmesh = "{horse.as_posix()}"' + swings[2]  # a key of [[swing]] itself
    scene = tmp_path / "scene.toml"
    scene.write_text(head + sep + "[[swing]]".join(swings), encoding="utf-8")
    with pytest.raises(AssetKeyError) as refused:
        load_scene(scene)
    line = f"swingball: {refused.value}"
    assert line.startswith(f"swingball: {scene}: swing[2].mesh: {horse}: a face refers")
    play = start_cli(
        ["play", "--headless", "--frames", "2", "--size", "48x32", "--config", str(scene)],
        tmp_path,
    )
    outcomes = [
        run_in_process(["simulate", "--config", str(scene), "--seconds", "1"]),
        _render(scene, tmp_path),
        finish(play),
    ]
    for outcome in outcomes:
        assert_clean_failure(outcome)
        assert outcome.stderr.strip() == line
