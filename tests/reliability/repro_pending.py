"""Failing repros for bugs in files other helpers own; not collected by CI (the file name does
not start with test_). Run with `pytest tests/reliability/repro_pending.py`; move a test into
a test_*.py file once its fix lands.
"""

from __future__ import annotations

from pathlib import Path

from PIL import Image
from test_asset_faults import _drop, app, fresh_app  # noqa: F401 - fixtures


def test_repro_a_texture_that_breaks_after_it_was_applied_is_a_message_not_a_crash(
        fresh_app, tmp_path: Path) -> None:  # noqa: F811
    """game/app/loop.py + game/systems/render/textures.py: the image is checked when applied,
    but the renderer loads it at the next frame; if the file was overwritten (or deleted, or
    evicted from the texture cache and then changed) in between, every frame raises
    AssetError out of App.frame, which ends the app. Expected: a HUD message, the texture
    dropped (or the last good one kept), frames going on."""
    path = tmp_path / "soon-broken.png"
    Image.new("RGB", (4, 4), (1, 2, 3)).save(path)
    _drop(fresh_app, path)
    path.write_bytes(b"garbage")
    fresh_app.frame()  # raises AssetError today
    fresh_app.frame()
    assert any("soon-broken.png" in m.text for m in fresh_app.world.ui.messages)
    assert fresh_app.ctx.error == "GL_NO_ERROR" and not fresh_app.closing
