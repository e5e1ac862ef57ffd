"""Every parameter the schema gives a panel widget is in the panel; the rest are not.

`Param.widget` is the schema's word on the panel: `Widget.NONE` says a key is edited
elsewhere or not at all. The panel is drawn with every section open and a pendulum swing
selected, and the values it reads (through `state.get`, and the board's three-part slider
by its declared name) are matched to their declarations.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
from app_expect import headless_app
from imgui_bundle import imgui

from game import DEFAULT_SCENE
from game.app.loop import App
from game.config.loader import load_scene
from game.config.params import Kind, Widget, table_path
from game.config.schema import PARAMS
from game.world import state
from game.world.build import build_world
from game.world.components import Selection

pytestmark = pytest.mark.gl


@pytest.fixture
def app(tmp_path_factory: pytest.TempPathFactory) -> Iterator[App]:
    with headless_app((800, 1400), tmp_path_factory.mktemp("coverage")) as app:
        yield app


def _shown(app: App, monkeypatch: pytest.MonkeyPatch, selection: Selection) -> set[str]:
    """The declaring paths of the values the panel shows in one frame."""
    world = build_world(load_scene(DEFAULT_SCENE))
    app.set_world(world)
    world.ui.show_panel = True
    world.ui.selected = selection
    read: set[str] = set()
    get = state.get

    def spy(w: Any, path: str) -> Any:
        read.add(table_path(path))
        return get(w, path)

    slider3 = imgui.slider_float3

    def spy3(label: str, *args: Any, **kwargs: Any) -> Any:
        read.update(p.path for p in PARAMS.values() if p.name == label and p.kind is Kind.VECTOR)
        return slider3(label, *args, **kwargs)

    monkeypatch.setattr(state, "get", spy)
    monkeypatch.setattr(imgui, "slider_float3", spy3)
    monkeypatch.setattr(imgui, "collapsing_header", lambda *a, **k: True)
    app.frame()
    app.frame()
    monkeypatch.undo()
    return read


def test_the_panel_shows_exactly_the_parameters_declared_with_a_widget(
    app: App, monkeypatch: pytest.MonkeyPatch
) -> None:
    pendulum = next(i for i, s in enumerate(app.world.swings) if s.swing and s.swing.is_pendulum)
    shown = _shown(app, monkeypatch, Selection.swing(pendulum))
    declared = {p.path for p in PARAMS.values() if p.widget is not Widget.NONE}
    assert declared - shown == set(), "declared with a widget, missing from the panel"
    assert {p for p in shown - declared if p in PARAMS} == set(), (
        "in the panel, declared Widget.NONE"
    )
    assert {"material.ka", "light.power", "swing.rod_length", "swing.board"} <= shown
