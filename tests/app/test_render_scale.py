"""The render scale touches the 3D scene only: the HUD, help, gizmo labels and the panel are
drawn afterwards at the window's own pixels, so at scales 0.5 and 1.0 they are the same
pixels. Over a 3D scene of one flat colour (no objects, a solid sky: the same colour at any
scale), the whole window must then be identical; with the gizmo arrows in the scene, it may
differ only where the arrows are, never inside a HUD block."""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from app_drive import app_on, click, frames

from game import DEFAULT_SCENE
from game.config.schema import ScaleMode
from game.systems.hud import overlay
from game.world.components import HudMode
from game.world.edits import Assign

pytestmark = pytest.mark.gl

SCENE = """
[camera]
position = [0.0, 1.5, 6.0]
target = [0.0, 1.0, 0.0]

[[light]]
direction = [0.3, -1.0, -0.4]
power = 1.0

[[light]]
direction = [-0.5, -1.0, 0.2]
power = 0.6

[scene]
background = [0.30, 0.45, 0.62]

[render]
sky = "solid"
auto_scale = "off"
"""


def _pictures(tmp_path, monkeypatch, *, gizmos, panel, help_, hud=HudMode.LONG):
    """The window at scale 1.0 and 0.5 (and the frame stats and HUD rects of the latter)."""
    # The timing text changes frame by frame; what is drawn, not what it says, is tested.
    monkeypatch.setattr(overlay, "timing_line", lambda world, times: "timing")
    path = tmp_path / "flat.toml"
    path.write_text(SCENE)
    out = []
    with app_on(path, tmp_path, size=(800, 450)) as app:
        world = app.world
        world.ui.hud, world.ui.show_help, world.ui.show_panel = hud, help_, panel
        world.render = replace(world.render, gizmos=gizmos)
        for scale in (1.0, 0.5):
            world.render = replace(world.render, render_scale=scale)
            for _ in range(3):
                app.frame()
            assert app.times.scale == scale
            out.append(app.read_screen().astype(int))
        rects = dict(app.hud.layout.rects)
    return out[0], out[1], rects


@pytest.mark.parametrize(("panel", "help_"), [(False, False), (True, False), (False, True)])
def test_overlays_are_the_same_pixels_at_half_and_full_scale(tmp_path, monkeypatch, panel, help_):
    full, half, rects = _pictures(tmp_path, monkeypatch, gizmos=False, panel=panel, help_=help_)
    assert (full == half).all()
    # ...and the overlays are there: the HUD's text and backdrops change the flat colour.
    flat = np.array([np.bincount(full[..., c].ravel()).argmax() for c in range(3)])
    assert (np.abs(full - flat).sum(axis=2) > 30).sum() > 2000
    assert ("help" in rects) == help_ and ("status" in rects) != help_  # help hides it


def test_gizmo_labels_stay_sharp_while_the_arrows_are_scaled(tmp_path, monkeypatch):
    full, half, rects = _pictures(
        tmp_path, monkeypatch, gizmos=True, panel=False, help_=False, hud=HudMode.SHORT
    )
    changed = np.abs(full - half).sum(axis=2) > 0
    assert changed.sum() > 50  # the arrows are drawn at half the pixels
    labels = [name for name in rects if name.startswith("gizmo")]
    assert len(labels) == 2
    h = full.shape[0]
    for name, (x, y, w, hh) in rects.items():
        rows = slice(max(h - round(y + hh), 0), h - round(y))
        cols = slice(max(round(x), 0), round(x + w))
        assert not changed[rows, cols].any(), name


def test_the_panels_render_section_sets_the_mode_and_the_scale(tmp_path):
    with app_on(DEFAULT_SCENE, tmp_path, size=(900, 1400)) as app:
        world = app.world
        world.ui.show_panel = True
        frames(app, 2)
        click(app, "render:header")
        for key in ("render_scale", "auto_scale", "min_scale", "target_fps", "upscale"):
            assert key in app.panel.rects, key
        # The mode's combo edits through the same "set" action as every widget.
        app.editor.perform(world, "set", Assign(("render.auto_scale",), ScaleMode.OFF))
        assert world.render.auto_scale is ScaleMode.OFF
        click(app, "render_scale", 0.0)  # the slider's left end: its lowest value
        assert world.render.render_scale == pytest.approx(0.25, abs=0.02)
        frames(app, 2)
        assert app.times.scale == world.render.render_scale and not app.times.auto_scale
        app.editor.perform(world, "set", Assign(("render.auto_scale",), ScaleMode.ON))
        frames(app, 2)
        assert app.times.auto_scale


@pytest.mark.parametrize(
    ("render", "said"),
    [
        ('render_scale = 0.6\nauto_scale = "off"', "scale 0.60 (fixed)"),
        ('auto_scale = "on"', "(auto)"),
    ],
)
def test_headless_play_ends_its_line_with_the_scale(tmp_path, render, said):
    text = DEFAULT_SCENE.read_text(encoding="utf-8").replace(
        "[render]\n", f"[render]\n{render}\n", 1
    )
    scene = tmp_path / "scene.toml"
    scene.write_text(text)
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "game",
            "play",
            "--config",
            str(scene),
            "--headless",
            "--frames",
            "3",
            "--size",
            "200x150",
        ],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")},
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    line = proc.stdout.strip().splitlines()[-1]
    assert "median ms: frame" in line and said in line
