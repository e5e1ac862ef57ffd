"""The action catalogue and the parameter table: what is derived from them agrees with them.

The help lines state the parameter's own step, the held-key repeat set is the catalogue's,
the README's key table is the generated one, and every declared action has an edit.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from game.config.actions import ACTIONS, KEY_ACTIONS, REPEATING, Gesture
from game.config.keys import help_rows, load_key_bindings, markdown_table
from game.config.params import Kind
from game.config.schema import PARAMS, SECTIONS, section_params
from keys_table import readme_table, replace_readme_table

ROOT = Path(__file__).resolve().parents[2]


def test_readme_key_table_is_generated_from_the_catalogue() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert readme_table(readme) == markdown_table(load_key_bindings())


def test_the_readme_tool_rewrites_only_between_the_markers(tmp_path: Path) -> None:
    text = "intro\n<!-- BEGIN:keys -->\nold table\n<!-- END:keys -->\nrest\n"
    out = replace_readme_table(text, "| a | b |\n")
    assert out == "intro\n<!-- BEGIN:keys -->\n| a | b |\n<!-- END:keys -->\nrest\n"
    with pytest.raises(ValueError, match="BEGIN:keys"):
        replace_readme_table("no markers", "x")
    proc = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "keys_table.py"), "--check"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_help_lines_state_the_parameters_own_steps() -> None:
    help_of = {a.name: a.help for a in ACTIONS.values()}
    assert help_of["ka_up"] == f"ambient ka +{PARAMS['material.ka'].step:g}"
    assert help_of["shininess_down"] == f"shininess /{PARAMS['material.shininess'].factor:g}"
    assert help_of["time_faster"] == "time scale x2 (fast forward)"
    assert help_of["light_left"] == "turn the selected light 5 degrees left"
    assert help_of["light_dimmer"] == "selected light's power -0.1"
    assert help_of["hue_up"] == "hue +15 degrees"
    rows = dict((text, keys) for keys, text in help_rows(load_key_bindings()))
    assert rows["ball speed x1.25"] == "]"


def test_repeating_keys_are_the_catalogues() -> None:
    from game.systems.input import system

    assert {a.name for a in KEY_ACTIONS if a.repeat} == system.REPEATING
    assert {"light_left", "ka_up", "zoom_in", "step"} <= REPEATING
    assert not {"pause", "time_faster", "light_add", "shading"} & REPEATING


def test_stepping_actions_name_declared_parameters() -> None:
    for a in ACTIONS.values():
        if a.param is not None:
            assert a.param in PARAMS, a.name
        if a.gesture is Gesture.VALUE:
            assert a.value, f"{a.name} says what value it takes"


def test_every_scene_key_is_declared_with_a_range_or_a_kind_that_needs_none() -> None:
    for section in SECTIONS:
        for p in section_params(section):
            assert p.help, p.path
            if p.kind in (Kind.NUMBER, Kind.VECTOR, Kind.COLOR):
                assert p.hi is not None or p.lo is not None or p.positive, p.path
            if p.step is not None or p.factor is not None:
                assert p.kind in (Kind.NUMBER, Kind.DIRECTION), p.path


def test_log_sliders_give_imgui_a_precision() -> None:
    """Dear ImGui's logarithmic slider takes its smallest step from the format's precision;
    "%g" has none and pins the grab to one end."""
    import re

    from game.config.params import Widget

    for p in PARAMS.values():
        if p.widget is Widget.LOG_SLIDER:
            assert re.search(r"%\.\d+[fg]", p.fmt), p.path
