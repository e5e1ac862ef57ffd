"""A shortened soak of the app (CI_FRAMES frames of the script in game/bench/soak/app.py; the full
20,000-frame run is game/bench/soak/run_app.py): no GL error on any frame, the renderer's live GL
objects the same at the end of every cycle (vertex arrays within their cache bound), resident
memory flat, and no creep in frame time."""

from __future__ import annotations

from pathlib import Path

import pytest

from game.bench.soak.app import CYCLE, run_soak

CI_FRAMES = 5 * CYCLE
#: Resident memory may move this much (MiB) between the second and the last cycle: allocator
#: noise is ~5 MiB here; one leaked 320x240 RGBA frame a frame would be 350 MiB by the end.
RSS_SLACK_MB = 16.0
#: The last cycle's median frame CPU time may be at most this times the second's. CPU time,
#: not wall time: other processes on the 2 cores made wall-time medians swing over 2x here.
#: The host's own speed drifts ~30 %; work that grows per frame has no bound.
CREEP_FACTOR = 1.6


@pytest.mark.gl
@pytest.mark.slow
def test_soak_stays_flat(tmp_path: Path) -> None:
    result = run_soak(CI_FRAMES, tmp_path)
    assert result.frames == CI_FRAMES
    assert result.gl_errors == []
    assert result.max_lights == 5
    assert result.sizes == {(320, 240), (200, 150), (240, 180)}  # and 320x0 skipped drawing
    cps = result.checkpoints
    assert [c.lights for c in cps] == [2] * 5
    for c in cps:
        kinds = {k: v for k, v in c.by_kind.items() if k != "VertexArray"}
        assert kinds == {k: v for k, v in cps[0].by_kind.items() if k != "VertexArray"}, (
            c.frame,
            c.by_kind,
            cps[0].by_kind,
        )
        assert c.by_kind.get("VertexArray", 0) <= c.vao_bound
    assert cps[-1].rss_mb - cps[1].rss_mb < RSS_SLACK_MB, [c.rss_mb for c in cps]
    second = result.median_ms(CYCLE, 2 * CYCLE, cpu=True)
    last = result.median_ms(4 * CYCLE, 5 * CYCLE, cpu=True)
    assert last < CREEP_FACTOR * second, (second, last)
