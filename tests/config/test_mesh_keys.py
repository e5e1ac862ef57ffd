"""The scene's mesh keys: `mesh = "file"` or `mesh = { file, fit, up, rotate }`, a
material's `look`, the writer's round trip, refusals in the config's voice, and meshes
parsed once whatever the command does with them."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from game import ROOT, assets
from game.assets import meshfiles
from game.assets.placement import Fit, Up
from game.config import load_scene
from game.config.reader import MESH_SUFFIXES
from game.config.schema import Look, MeshConfig, default_fit
from game.config.writer import save_scene, scene_to_toml
from game.errors import AssetKeyError, ConfigError
from game.world import build_world, world_to_config
from game.world.edits import Editor, Env

CORPUS = ROOT / "tests" / "data" / "meshes"
TOWER = (CORPUS / "tower.stl").as_posix()
PAINTED = (CORPUS / "painted.obj").as_posix()

SWING = """
[[swing]]
kind = "fixed"
center = [0.0, 0.5]
board = [1.0, 0.05, 0.3]
"""


def _ball(mesh: str, material: str = "") -> str:
    return f"[ball]\nmesh = {mesh}\n[ball.material]\n{material}\n"


def test_a_plain_file_fits_uniformly_and_a_shipped_mesh_stretches(write_scene) -> None:
    cfg = load_scene(write_scene(_ball(f"'{TOWER}'")))
    assert cfg.ball is not None
    assert cfg.ball.mesh == MeshConfig(Path(TOWER), Fit.UNIFORM, Up.AUTO, (0.0, 0.0, 0.0))
    cfg = load_scene(write_scene(_ball('"board"')))
    assert cfg.ball is not None and cfg.ball.mesh is not None
    assert cfg.ball.mesh.file == assets.BOARD_MESH and cfg.ball.mesh.fit is Fit.STRETCH


def test_the_inline_table_and_the_sub_table_say_the_same(write_scene) -> None:
    inline = load_scene(
        write_scene(
            _ball(f"{{ file = '{TOWER}', fit = 'stretch', up = 'y', rotate = [0, 90, 0] }}")
        )
    )
    sub_table = f"[ball.mesh]\nfile = '{TOWER}'\nfit = 'stretch'\nup = 'y'\nrotate = [0, 90, 0]"
    table = load_scene(write_scene(f"[ball]\n{sub_table}\n"))
    assert replace(inline, source=None) == replace(table, source=None)
    assert inline.ball is not None
    assert inline.ball.mesh == MeshConfig(Path(TOWER), Fit.STRETCH, Up.Y, (0.0, 90.0, 0.0))


@pytest.mark.parametrize(
    ("mesh", "key", "words"),
    [
        ("{ file = 'TOWER', fit = 'squash' }", "ball.mesh.fit", 'one of "stretch", "uniform"'),
        ("{ file = 'TOWER', up = 'x' }", "ball.mesh.up", 'one of "y", "z", "auto"'),
        ("{ file = 'TOWER', rotate = [0, 400, 0] }", "ball.mesh.rotate", "-360..360"),
        ("{ file = 'TOWER', rotate = [0, 90] }", "ball.mesh.rotate", "a list of 3"),
        ("{ fit = 'uniform' }", "ball.mesh.file", "this required key"),
        ("{ file = 'TOWER', fitt = 'uniform' }", "ball.mesh.fitt", "did you mean 'fit'?"),
        ("{ file = 'nope.obj' }", "ball.mesh.file", "file not found"),
        ("'horse.xyz'", "ball.mesh", ".3mf"),
        ("42", "ball.mesh", "a table { file ="),
    ],
)
def test_each_mesh_key_is_checked_by_name(write_scene, mesh: str, key: str, words: str) -> None:
    with pytest.raises(ConfigError) as refused:
        load_scene(write_scene(_ball(mesh.replace("TOWER", TOWER))))
    assert refused.value.key == key, str(refused.value)
    assert words in str(refused.value) and "\n" not in str(refused.value)


def test_scenes_accept_every_suffix_the_mesh_loader_reads(write_scene) -> None:
    assert MESH_SUFFIXES == meshfiles.SUFFIXES and ".3mf" in MESH_SUFFIXES
    cfg = load_scene(write_scene(_ball(f"'{(CORPUS / 'tower.3mf').as_posix()}'")))
    assert cfg.ball is not None and cfg.ball.mesh is not None
    assert cfg.ball.mesh.file.suffix == ".3mf"


MESHES = {
    "a file as it is": MeshConfig(Path(TOWER), Fit.UNIFORM, Up.AUTO),
    "stretched": MeshConfig(Path(TOWER), Fit.STRETCH, Up.AUTO),
    "z up, turned": MeshConfig(Path(TOWER), Fit.UNIFORM, Up.Z, (10.5, -90.0, 360.0)),
    "a shipped mesh, uniform": MeshConfig(assets.BALL_MESH, Fit.UNIFORM, Up.Y),
    "a shipped mesh as it is": MeshConfig(assets.BOARD_MESH, Fit.STRETCH, Up.AUTO),
}


@pytest.mark.parametrize("name", list(MESHES))
def test_mesh_keys_round_trip_through_the_writer(write_scene, tmp_path: Path, name: str) -> None:
    mesh = MESHES[name]
    base = load_scene(write_scene(f"[ball]\n{SWING}{SWING}"))
    assert base.ball is not None
    # A file's own default fit on a swing is its length: "as it is" there means that.
    on_swing = replace(mesh, fit=default_fit(mesh.file, on_swing=True)) if "as it" in name else mesh
    cfg = replace(
        base,
        ball=replace(base.ball, mesh=mesh),
        swings=(base.swings[0], replace(base.swings[1], mesh=on_swing)),
    )
    text = scene_to_toml(cfg, tmp_path)
    back = load_scene(save_scene(cfg, tmp_path / "saved.toml"))
    assert replace(back, source=None) == replace(cfg, source=None), text
    assert world_to_config(build_world(back)) == back
    if name.endswith("as it is"):  # the file's defaults: a plain string
        assert text.count('mesh = "') == 2, text
    else:
        assert text.count("mesh = { file = ") == 2, text


def test_a_material_takes_the_scene_look_when_it_sets_a_colour_or_texture(write_scene) -> None:
    def look(material: str) -> Look:
        cfg = load_scene(write_scene(_ball(f"'{PAINTED}'", material)))
        assert cfg.ball is not None
        return cfg.ball.material.look

    assert look("") is Look.MESH
    assert look("ka = 0.5") is Look.MESH
    assert look("color = [1.0, 0.0, 0.0]") is Look.SCENE
    assert look('texture = "wood"') is Look.SCENE
    assert look('color = [1.0, 0.0, 0.0]\nlook = "mesh"') is Look.MESH
    assert look('look = "scene"') is Look.SCENE
    cfg = load_scene(write_scene(f"[ball]\nmesh = '{PAINTED}'\n"))  # no material table at all
    assert cfg.ball is not None and cfg.ball.material.look is Look.MESH


def test_the_mesh_look_round_trips(write_scene, tmp_path: Path) -> None:
    cfg = load_scene(write_scene(_ball(f"'{PAINTED}'", "ka = 0.4") + SWING))
    text = scene_to_toml(cfg, tmp_path)
    assert text.count('look = "mesh"') == 2  # the ball's and the swing's (no table either)
    assert replace(load_scene(save_scene(cfg, tmp_path / "s.toml")), source=None) == replace(
        cfg, source=None
    )


def test_a_colour_edit_takes_the_scene_look_and_undo_gives_it_back(write_scene) -> None:
    world = build_world(load_scene(write_scene(_ball(f"'{PAINTED}'", "ka = 0.4"))))
    ball = world.ball
    assert ball is not None and ball.material.look is Look.MESH
    outcome = Editor(Env()).perform(world, "color_next")
    assert ball.material.look is Look.SCENE
    paths = {c.path for c in outcome.changes}
    assert {"ball.material.color", "ball.material.look"} <= paths
    from game.world import state

    for change in reversed(outcome.changes):
        state.put(world, change.path, change.old)
    assert ball.material.look is Look.MESH


# -- refusals in the config's voice -------------------------------------------------------------


def test_a_broken_mesh_is_named_by_its_key_in_a_swing_and_in_a_table(write_scene, tmp_path) -> None:
    bad = tmp_path / "horse.ply"
    bad.write_bytes((CORPUS / "dangling.ply").read_bytes())
    scene = write_scene(f"{SWING}{SWING}mesh = '{bad.as_posix()}'\n")
    with pytest.raises(AssetKeyError) as refused:
        load_scene(scene)
    assert str(refused.value) == (
        f"{scene}: swing[1].mesh: {bad}: a face refers to vertex 9, but the file has 4 "
        "vertices (vertices are numbered from 0)"
    )
    scene = write_scene(_ball(f"{{ file = '{bad.as_posix()}', up = 'z' }}"))
    with pytest.raises(AssetKeyError) as refused:
        load_scene(scene)
    assert str(refused.value).startswith(f"{scene}: ball.mesh.file: {bad}: a face refers")


def test_a_scene_mesh_is_parsed_once_and_shipped_meshes_not_at_all(
    write_scene, monkeypatch
) -> None:
    """Loading validates a user's mesh by parsing it; building the world and drawing reuse
    that parse (the loader's cache), and the shipped meshes are trusted at load."""
    from game.assets import mesh as mesh_module

    mesh_module.clear_cache()
    calls: list[Path] = []
    real = mesh_module.read_mesh

    def counting(file: Path, limit: int):
        calls.append(file)
        return real(file, limit)

    monkeypatch.setattr(mesh_module, "read_mesh", counting)
    load_scene(write_scene('[ball]\nmesh = "ball"\n' + SWING + 'mesh = "board"\n'))
    assert calls == []
    cfg = load_scene(write_scene(_ball(f"'{TOWER}'") + SWING + f"mesh = '{TOWER}'\n"))
    assert [c.name for c in calls] == ["tower.stl"]
    world = build_world(cfg)
    for entity in (world.ball, *world.swings):
        assert entity is not None and entity.mesh is not None
        m = entity.mesh
        mesh_module.load_mesh(m.path, m.size, placement=m.placement)
        mesh_module.load_mesh(m.path, m.size, lod="caster", placement=m.placement)
    assert [c.name for c in calls] == ["tower.stl"]


def test_undo_through_the_editor_keeps_the_mesh_look(write_scene) -> None:
    """Undo is an edit too: putting the colour back with its look must not switch the look
    to the scene's again."""
    from game.world.history import History

    world = build_world(load_scene(write_scene(_ball(f"'{PAINTED}'", "ka = 0.4"))))
    history = History()
    history.clear(world)
    editor = Editor(Env(history=history))
    editor.listeners.append(history.record)
    editor.perform(world, "color_next")
    assert world.ball is not None and world.ball.material.look is Look.SCENE
    editor.perform(world, "undo", 1)
    assert world.ball.material.look is Look.MESH
    editor.perform(world, "redo", 1)
    assert world.ball.material.look is Look.SCENE
