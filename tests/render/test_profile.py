"""The frame profile: its ring buffer, sections on a simulated clock (CPU timing, the
fallback without timer queries), and GL timer queries / glFinish timing on a real context
(structure and consistency only: no timed asserts)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import moderngl
import numpy as np
import pytest

from game.systems.render.context import is_software
from game.systems.render.profile import (
    LAG,
    OTHER,
    FrameProfile,
    ProfileRing,
    Timing,
    csv_name,
)


class Clock:
    """A simulated clock: `advance(ms)` moves it on."""

    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t

    def advance(self, ms: float) -> None:
        self.t += ms / 1000.0


def test_ring_wraps_keeps_the_newest_rows_oldest_first() -> None:
    ring = ProfileRing(capacity=3, sections=2)
    a = ring.column("a")
    for k in range(5):
        ring.push(k, 10.0 + k, {a: float(k)})
    frames, frame_ms, values = ring.rows()
    assert frames.tolist() == [2, 3, 4]
    assert frame_ms.tolist() == [12.0, 13.0, 14.0]
    assert values[:, 0].tolist() == [2.0, 3.0, 4.0]
    assert ring.medians() == {"frame": 13.0, "a": 3.0}


def test_ring_leaves_sections_a_frame_did_not_run_empty() -> None:
    ring = ProfileRing(capacity=4, sections=2)
    a, b = ring.column("a"), ring.column("b")
    ring.push(0, 5.0, {a: 1.0, b: 2.0})
    ring.push(1, 5.0, {a: 3.0})
    _, _, values = ring.rows()
    assert math.isnan(values[1, 1]) and values[0, 1] == 2.0
    assert ring.medians()["b"] == 2.0  # the median of the frames that ran it


def test_ring_late_value_lands_only_in_its_own_frame() -> None:
    ring = ProfileRing(capacity=2, sections=1)
    col = ring.column("gpu")
    slot = ring.push(0, 5.0, {})
    ring.set(slot, 0, col, 4.0)
    assert ring.rows()[2][0, 0] == 4.0
    ring.push(1, 5.0, {})
    ring.push(2, 5.0, {})  # overwrites slot 0: frame 0's late result no longer belongs there
    ring.set(slot, 0, col, 9.0)
    assert 9.0 not in ring.rows()[2]


def test_ring_refuses_more_sections_than_it_holds() -> None:
    ring = ProfileRing(capacity=2, sections=1)
    ring.column("a")
    assert ring.column("a") == 0
    with pytest.raises(ValueError, match="at most 1 sections"):
        ring.column("b")


def _cpu_profile(clock: Clock, capacity: int = 8) -> FrameProfile:
    profile = FrameProfile(None, capacity=capacity, clock=clock)
    assert profile.timing is Timing.CPU and "CPU timers only" in profile.note
    return profile


def test_sections_and_other_make_up_the_frame_on_a_simulated_clock() -> None:
    clock = Clock()
    profile = _cpu_profile(clock)
    for _ in range(3):
        profile.begin_frame()
        profile.add("physics", 0.002)
        with profile.section("main pass"):
            clock.advance(7.0)
        with profile.section("hud"):
            clock.advance(1.0)
        with profile.section("hud"):  # a section run twice in a frame adds up
            clock.advance(0.5)
        clock.advance(4.0)  # untimed: swap, events
    profile.finish()
    frames, frame_ms, values = profile.ring.rows()
    names = profile.ring.names
    assert frames.tolist() == [0, 1, 2]
    assert names == ["physics", "main pass", "hud", OTHER]
    np.testing.assert_allclose(frame_ms, 12.5)
    np.testing.assert_allclose(values[:, names.index("main pass")], 7.0)
    np.testing.assert_allclose(values[:, names.index("hud")], 1.5)
    # The loop's own physics time is not on the clock: "other" is what the sections leave.
    np.testing.assert_allclose(values[:, names.index(OTHER)], 12.5 - 7.0 - 1.5 - 2.0)
    np.testing.assert_allclose(values.sum(axis=1), frame_ms)


def test_disabled_profile_records_nothing_and_its_sections_are_no_ops() -> None:
    clock = Clock()
    profile = FrameProfile(None, clock=clock, enabled=False)
    profile.begin_frame()
    with profile.section("main pass"):
        clock.advance(5.0)
    profile.add("physics", 1.0)
    profile.begin_frame()
    profile.finish()
    assert profile.ring.count == 0 and profile.ring.names == []


def test_a_frame_cut_short_by_disabling_leaves_nothing_in_the_next_row() -> None:
    clock = Clock()
    profile = _cpu_profile(clock)
    profile.begin_frame()
    with profile.section("main pass"):
        clock.advance(50.0)
    profile.enabled = False
    profile.begin_frame()  # dropped: no row for the frame that was cut short
    clock.advance(1000.0)
    profile.enabled = True
    profile.begin_frame()
    with profile.section("sky"):
        clock.advance(2.0)
    profile.finish()
    _, frame_ms, values = profile.ring.rows()
    names = profile.ring.names
    assert frame_ms.tolist() == [pytest.approx(2.0)]
    assert math.isnan(values[0, names.index("main pass")])


def test_sections_do_not_nest() -> None:
    profile = _cpu_profile(Clock())
    profile.begin_frame()
    with profile.section("main pass"), pytest.raises(RuntimeError, match="do not nest"):  # noqa: SIM117
        with profile.section("sky"):
            pass


def test_csv_has_a_row_per_frame_and_a_column_per_section(tmp_path: Path) -> None:
    clock = Clock()
    profile = _cpu_profile(clock, capacity=4)
    for _ in range(6):
        profile.begin_frame()
        with profile.section("shadow maps"):
            clock.advance(2.0)
        clock.advance(1.0)
    profile.finish()
    out = tmp_path / "p.csv"
    profile.write_csv(out)
    lines = out.read_text().splitlines()
    assert lines[0].startswith("# timing: cpu")
    rows = list(csv.reader(lines[1:]))
    assert rows[0] == ["frame", "frame_ms", "shadow_maps_ms", "other_ms"]
    assert [int(r[0]) for r in rows[1:]] == [2, 3, 4, 5]  # the newest 4 of 6
    assert all(float(r[1]) == pytest.approx(3.0) for r in rows[1:])
    assert csv_name("floor light map") == "floor_light_map_ms"


def test_cpu_timing_needs_no_context_but_gpu_timing_does() -> None:
    with pytest.raises(ValueError, match="needs a GL context"):
        FrameProfile(None, timing=Timing.QUERIES)


def _draw(ctx: moderngl.Context, fbo: moderngl.Framebuffer) -> None:
    fbo.use()
    fbo.clear(0.2, 0.3, 0.4, 1.0)


@pytest.mark.gl
@pytest.mark.parametrize("timing", [Timing.QUERIES, Timing.FINISH, Timing.CPU])
def test_each_timing_fills_every_section_of_every_frame(
    ctx: moderngl.Context, timing: Timing
) -> None:
    fbo = ctx.simple_framebuffer((64, 64))
    try:
        profile = FrameProfile(ctx, timing=timing, capacity=10)
        assert profile.timing is timing
        frames = LAG + 3
        for _ in range(frames):
            profile.begin_frame()
            with profile.section("clear"):
                _draw(ctx, fbo)
            with profile.section("clear again"):
                _draw(ctx, fbo)
        # Frames at least LAG old have their query results; the newest wait for finish().
        if timing is Timing.QUERIES:
            _, _, values = profile.ring.rows()
            assert np.isfinite(values[: frames - LAG]).all()
            assert np.isnan(values[-1]).all()
        profile.finish()
        _, frame_ms, values = profile.ring.rows()
        assert len(frame_ms) == frames
        assert np.isfinite(values).all() and (values >= 0).all()
        if timing is not Timing.QUERIES:  # CPU-clocked sections lie inside the frame
            assert (values.sum(axis=1) <= frame_ms + 1e-6).all()
            assert profile.ring.names[-1] == OTHER
    finally:
        ctx.extra["home"].use()
        fbo.release()


@pytest.mark.gl
def test_the_timing_chosen_suits_the_context(ctx: moderngl.Context) -> None:
    profile = FrameProfile(ctx)
    if is_software(ctx.info["GL_RENDERER"]):  # its timer queries miss the rasterizing
        assert profile.timing is Timing.FINISH and "timer queries" in profile.note
    else:
        assert profile.timing is Timing.QUERIES and profile.note == ""


def test_a_csv_write_cut_short_keeps_the_old_file(tmp_path: Path, monkeypatch) -> None:
    """Ctrl-C (or a full disk) while the rows are written leaves the old profile whole, and
    the rows of a finished write are byte for byte what the csv module writes."""
    clock = Clock()
    profile = _cpu_profile(clock, capacity=4)
    for _ in range(3):
        profile.begin_frame()
        clock.advance(1.0)
    profile.finish()
    out = tmp_path / "p.csv"
    profile.write_csv(out)
    whole = out.read_bytes()
    assert whole.count(b"\r\n") == 4 and b"\nframe,frame_ms," in whole
    calls, original = [], ProfileRing.rows

    def rows(self) -> tuple:  # the third row's cells cannot be written
        calls.append(1)
        frames, frame_ms, values = original(self)
        return frames, frame_ms, [*values[:2], None]

    monkeypatch.setattr(ProfileRing, "rows", rows)
    with pytest.raises(TypeError):
        profile.write_csv(out)
    assert calls and out.read_bytes() == whole
    assert [p.name for p in tmp_path.iterdir()] == ["p.csv"]
