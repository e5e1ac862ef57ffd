"""The GL context check: asked for a feature the driver lacks, the app and the render command
stop at start with one message naming it (exit 2, no traceback); asked for what the driver
has, they run. Requirements are asked for through SWINGBALL_GL_REQUIRE (render/context.py).
"""

from __future__ import annotations

from pathlib import Path

import moderngl
import pytest
from cli_runs import assert_clean_failure, finish, start_cli

from game.systems.render import context as gl_context
from game.systems.render.context import REQUIRE_ENV, RenderError, check_capabilities

PLAY = ["play", "--headless", "--frames", "3", "--size", "48x32"]
RENDER = ["render", "--size", "48x32", "--out", "frame.png"]
MISSING_EXTENSION = "GL_SWINGBALL_no_such_extension"


@pytest.fixture(scope="module")
def ctx():
    ctx = moderngl.create_standalone_context(backend="egl", require=330)
    yield ctx
    ctx.release()


def test_missing_version_or_extension_stops_both_commands_naming_it(tmp_path: Path, ctx) -> None:
    have = f"{ctx.version_code // 100}.{ctx.version_code // 10 % 10}"
    present = sorted(ctx.extensions)[0]
    runs = {
        ("play", "4.6"): start_cli(PLAY, tmp_path, **{REQUIRE_ENV: "4.6"}),
        ("play", MISSING_EXTENSION): start_cli(
            PLAY, tmp_path, **{REQUIRE_ENV: f"3.3, {MISSING_EXTENSION}"}
        ),
        ("render", "9.0"): start_cli(RENDER, tmp_path, **{REQUIRE_ENV: "9.0"}),
        ("play", "present"): start_cli(PLAY, tmp_path, **{REQUIRE_ENV: f"{have},{present}"}),
    }
    outcomes = {key: finish(proc) for key, proc in runs.items()}
    ok = outcomes.pop(("play", "present"))
    assert ok.code == 0 and "Traceback" not in ok.stderr, ok.stderr
    for (_command, feature), outcome in outcomes.items():
        message = assert_clean_failure(outcome, feature, REQUIRE_ENV)
        assert "\n" not in message
        if feature[0].isdigit():
            assert f"OpenGL {feature} is required" in message and f"offers {have}" in message
        assert "headless frames" not in outcome.stdout  # stopped at start: no frame ran
    assert not (tmp_path / "frame.png").exists()


def test_check_names_the_first_missing_feature(ctx) -> None:
    check_capabilities(ctx, required=["3.3", *sorted(ctx.extensions)[:3]])
    with pytest.raises(RenderError, match=r"OpenGL 9\.9 is required"):
        check_capabilities(ctx, required=["3.3", "9.9", MISSING_EXTENSION])
    with pytest.raises(RenderError, match=MISSING_EXTENSION):
        check_capabilities(ctx, required=[MISSING_EXTENSION, "9.9"])


def test_a_limit_below_the_renderers_need_is_named(ctx, monkeypatch) -> None:
    have = int(ctx.info["GL_MAX_TEXTURE_SIZE"])
    monkeypatch.setattr(gl_context, "MIN_TEXTURE_SIZE", have * 2)
    with pytest.raises(
        RenderError,
        match=rf"has {have} texture size \(GL_MAX_TEXTURE_SIZE\); "
        rf"the renderer needs {have * 2}",
    ):
        check_capabilities(ctx, required=())
