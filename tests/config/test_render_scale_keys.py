"""The render scale's keys: defaults, ranges, the auto mode's enum, and files from before it
was one (`auto_scale = true/false`) loading as on/off and saving in the new form."""

from __future__ import annotations

import pytest

from game.config import load_scene
from game.config.schema import ScaleMode, Upscale
from game.config.writer import scene_to_toml
from game.errors import ConfigError


def test_defaults(write_scene) -> None:
    r = load_scene(write_scene("")).render
    assert (r.render_scale, r.auto_scale, r.min_scale, r.target_fps, r.upscale) == (
        1.0,
        ScaleMode.AUTO,
        0.5,
        60.0,
        Upscale.AUTO,
    )


@pytest.mark.parametrize(("old", "mode"), [("true", ScaleMode.ON), ("false", ScaleMode.OFF)])
def test_a_boolean_auto_scale_from_an_older_file_loads_and_saves_as_the_mode(
    write_scene, tmp_path, old, mode
) -> None:
    cfg = load_scene(write_scene(f"[render]\nauto_scale = {old}\n"))
    assert cfg.render.auto_scale is mode
    text = scene_to_toml(cfg, tmp_path)
    assert f'auto_scale = "{mode.value}"' in text
    assert load_scene(write_scene(text, "again.toml")).render.auto_scale is mode


def test_every_mode_and_filter_loads(write_scene) -> None:
    for mode in ScaleMode:
        for up in Upscale:
            text = f'[render]\nauto_scale = "{mode.value}"\nupscale = "{up.value}"\n'
            r = load_scene(write_scene(text)).render
            assert (r.auto_scale, r.upscale) == (mode, up)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('auto_scale = "yes"', r'render\.auto_scale: .*"auto", "on", "off"'),
        ("auto_scale = 1", r"render\.auto_scale: "),
        ('upscale = "fsr"', r'render\.upscale: .*"bilinear", "easu"'),
        ("render_scale = 0.2", r"render\.render_scale: .*0\.25"),
        ("min_scale = 1.5", r"render\.min_scale: "),
        ("target_fps = 0", r"render\.target_fps: "),
    ],
)
def test_bad_values_name_the_key_and_the_expected_form(write_scene, text, message) -> None:
    with pytest.raises(ConfigError, match=message):
        load_scene(write_scene(f"[render]\n{text}\n"))
