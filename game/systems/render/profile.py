"""The live frame profile: where each frame's time goes, by named section, in a ring buffer.

A section is a stretch of one frame: a GPU pass (shadow maps, main pass, HUD, ...) wrapped
in `with profile.section("main pass"):`, or CPU work the loop times itself and hands in
with `profile.add("physics", seconds)`. Sections do not nest (GL's timer queries cannot).
How a pass is timed (`Timing`):

- QUERIES: a GL timer query (GL_TIME_ELAPSED) around it, read `LAG` frames later, so the
  GPU and driver are never waited for; the pass's value is its GPU time.
- FINISH: `ctx.finish()` at both ends of the pass and the CPU clock between: on a CPU
  rasterizer (llvmpipe, ...) the "GPU" is the CPU, and its timer queries time only the
  command setup (llvmpipe: 0.4 ms for a full-screen pass that takes 112 ms), so this is
  the only measure of a pass there. It stalls the pipeline at each pass, so it is on only
  while a profile is asked for.
- CPU: the CPU clock only (what issuing the pass cost); used where timer queries are
  unavailable and stalls are not wanted.

`begin_frame()` starts a frame and closes the last one: its row is the time between the
two starts (`frame_ms`, the frame period, swap and waits included) and each section's ms;
`other_ms` is the rest of the frame period (event handling, swap, untimed Python). Rows go
into a `ProfileRing`, plain numpy arrays allocated once.
"""

from __future__ import annotations

import csv
import io
import math
import time
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager, nullcontext
from enum import Enum
from pathlib import Path

import moderngl
import numpy as np

from game.config.writer import atomic_write
from game.systems.render.context import is_software

#: Frames between a query's frame and the frame its result is read in.
LAG = 2
#: Rows kept by default (10 s at 60 fps).
CAPACITY = 600
#: The most sections a profile can tell apart.
MAX_SECTIONS = 24
#: The row's remainder column: the frame period less every timed section.
OTHER = "other"


def csv_name(section: str) -> str:
    """A section's CSV column: "main pass" -> "main_pass_ms"."""
    return section.replace(" ", "_") + "_ms"


class Timing(Enum):
    """How GPU passes are timed (see the module's docstring)."""

    QUERIES = "queries"
    FINISH = "finish"
    CPU = "cpu"


#: Why passes are not GPU-timed, for a timing asked for by name (QUERIES: they are).
NOTES = {
    Timing.CPU: "GL timer queries not used: CPU timers only",
    Timing.FINISH: "each pass timed on the CPU with glFinish at its ends",
}


class ProfileRing:
    """The last `capacity` frames: each frame's period and every section's ms (NaN where
    a frame did not run the section), oldest first through `rows()`."""

    def __init__(self, capacity: int = CAPACITY, sections: int = MAX_SECTIONS) -> None:
        if capacity < 1:
            raise ValueError(f"capacity {capacity}: at least 1 row")
        self.capacity = capacity
        self.names: list[str] = []
        self.frame_ms = np.full(capacity, np.nan)
        self.values = np.full((capacity, sections), np.nan)
        #: Each row's frame number (-1: empty).
        self.frame = np.full(capacity, -1, dtype=np.int64)
        self.head = 0
        self.count = 0

    def column(self, name: str) -> int:
        """The column of `name`, a new one the first time it is seen."""
        if name not in self.names:
            if len(self.names) >= self.values.shape[1]:
                raise ValueError(
                    f"profile section {name!r}: at most {self.values.shape[1]} sections"
                )
            self.names.append(name)
        return self.names.index(name)

    def push(self, frame: int, frame_ms: float, values: dict[int, float]) -> int:
        """Write one frame's row over the oldest; returns its slot (for late GPU times)."""
        slot = self.head
        self.frame[slot] = frame
        self.frame_ms[slot] = frame_ms
        self.values[slot] = np.nan
        self.values[slot, list(values)] = list(values.values())
        self.head = (self.head + 1) % self.capacity
        self.count = min(self.count + 1, self.capacity)
        return slot

    def set(self, slot: int, frame: int, col: int, ms: float) -> None:
        """Fill in a value that came late (a timer query), if that row still holds `frame`."""
        if self.frame[slot] == frame:
            self.values[slot, col] = ms

    def rows(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(frame numbers, frame ms, section ms (rows x len(names))), oldest first."""
        idx = (self.head - self.count + np.arange(self.count)) % self.capacity
        return self.frame[idx], self.frame_ms[idx], self.values[idx][:, : len(self.names)]

    def medians(self) -> dict[str, float]:
        """Each section's median ms over the rows that ran it, and the frame's."""
        _, frame_ms, values = self.rows()
        return {"frame": _median(frame_ms)} | {
            n: _median(values[:, i]) for i, n in enumerate(self.names)
        }


def _median(values: np.ndarray) -> float:
    kept = values[np.isfinite(values)]
    return float(np.median(kept)) if len(kept) else math.nan


#: One frame's timer queries waiting to be read: (frame, its ring slot, (column, query)s).
_Pending = tuple[int, int, list[tuple[int, moderngl.Query]]]


class FrameProfile:
    """Times a frame's sections into a ring. Disabled (`enabled` False), `section` is a
    shared no-op context and `add` returns at once, so it can stay wired in.

    `ctx` is the moderngl context the passes run in (None: CPU sections only); `timing`
    None picks FINISH on a CPU rasterizer, else QUERIES where the context makes them, else
    CPU; `note` says why passes are not GPU-timed ("" when they are)."""

    def __init__(
        self,
        ctx: moderngl.Context | None = None,
        timing: Timing | None = None,
        capacity: int = CAPACITY,
        clock: Callable[[], float] = time.perf_counter,
        enabled: bool = True,
    ) -> None:
        self.ctx = ctx
        self.clock = clock
        self.ring = ProfileRing(capacity)
        self.enabled = enabled
        self._frame = -1
        self._start: float | None = None
        self._open: str | None = None
        self._values: dict[int, float] = {}
        self._queries: list[tuple[int, moderngl.Query]] = []
        self._pending: list[_Pending] = []
        self._free: list[moderngl.Query] = []
        self._null: AbstractContextManager[None] = nullcontext()
        self.note = ""
        self.timing = self._choose(timing)

    def _choose(self, asked: Timing | None) -> Timing:
        ctx = self.ctx
        if ctx is None:
            if asked not in (None, Timing.CPU):
                raise ValueError(f"timing {asked}: needs a GL context")
            self.note = "no GL context: CPU timers only"
            return Timing.CPU
        renderer = str(ctx.info.get("GL_RENDERER", ""))
        if asked is None and is_software(renderer):
            self.note = (
                f"{renderer.split(' (')[0]}'s timer queries time only command setup: "
                "passes timed on the CPU with glFinish at their ends"
            )
            return Timing.FINISH
        asked = asked or Timing.QUERIES
        if asked is Timing.QUERIES:
            try:
                self._free.append(ctx.query(time=True))
            except Exception as exc:  # no ARB_timer_query: moderngl raises its own Error
                self.note = f"no GL timer queries ({exc}): CPU timers only"
                return Timing.CPU
        self.note = NOTES.get(asked, "")
        return asked

    # -- the frame -----------------------------------------------------------------------
    def begin_frame(self) -> None:
        """Close the last frame's row (its period ends now) and start timing a new one."""
        if not self.enabled:  # the frame in progress, if any, is dropped
            self._start = None
            self._values = {}
            self._free += [query for _, query in self._queries]
            self._queries = []
            return
        now = self.clock()
        self._close(now)
        self._frame += 1
        self._start = now
        self._collect(block=False)

    def finish(self) -> None:
        """Close the frame in progress now and read every outstanding timer query (waits
        for the GPU: at the end of a run)."""
        self._close(self.clock())
        self._start = None
        self._collect(block=True)

    def section(self, name: str) -> AbstractContextManager[None]:
        """Time the enclosed pass as `name` (how: `timing`); a no-op while disabled."""
        return self._null if not self.enabled or self._start is None else self._timed(name)

    @contextmanager
    def _timed(self, name: str) -> Iterator[None]:
        if self._open is not None:
            raise RuntimeError(f"profile section {name!r} inside {self._open!r}: they do not nest")
        col = self.ring.column(name)
        self._open = name
        try:
            if self.timing is Timing.QUERIES:
                assert self.ctx is not None
                query = self._free.pop() if self._free else self.ctx.query(time=True)
                self._queries.append((col, query))
                with query:
                    yield
            else:  # the CPU clock (FINISH: the GPU waited for at both ends)
                self._finish()
                with self.cpu(name):
                    yield
                    self._finish()
        finally:
            self._open = None

    def _finish(self) -> None:
        """With FINISH timing, wait until the GPU has done all work issued so far."""
        if self.timing is Timing.FINISH:
            assert self.ctx is not None
            self.ctx.finish()

    def add(self, name: str, seconds: float) -> None:
        """Hand in CPU time the caller measured itself (physics, world update, ...)."""
        if not self.enabled or self._start is None:
            return
        col = self.ring.column(name)
        self._values[col] = self._values.get(col, 0.0) + max(seconds, 0.0) * 1000.0

    @contextmanager
    def cpu(self, name: str) -> Iterator[None]:
        """Time the enclosed CPU work as `name` (never a GL query or a finish)."""
        t0 = self.clock()
        try:
            yield
        finally:
            self.add(name, self.clock() - t0)

    # -- reading -------------------------------------------------------------------------
    def _close(self, now: float) -> None:
        if self._start is None:
            return
        if self._open is not None:
            raise RuntimeError(f"profile section {self._open!r} still open at the frame's end")
        period = (now - self._start) * 1000.0
        values = dict(self._values)
        if self.timing is not Timing.QUERIES:
            values[self.ring.column(OTHER)] = max(period - sum(values.values()), 0.0)
        slot = self.ring.push(self._frame, period, values)
        if self._queries:
            self._pending.append((self._frame, slot, self._queries))
        self._queries = []
        self._values = {}

    def _collect(self, block: bool) -> None:
        """Read the timer queries of frames at least LAG old (all of them if `block`)."""
        due = [p for p in self._pending if block or self._frame - p[0] >= LAG]
        self._pending = self._pending[len(due) :]  # oldest first: the due ones lead
        for frame, slot, queries in due:
            sums: dict[int, float] = {}
            for col, query in queries:
                sums[col] = sums.get(col, 0.0) + int(query.elapsed) / 1e6
                self._free.append(query)
            for col, ms in sums.items():
                self.ring.set(slot, frame, col, ms)

    def write_csv(self, path: Path) -> None:
        """One row per frame kept, one column per section (ms), after a comment line
        naming how passes were timed."""
        frames, frame_ms, values = self.ring.rows()
        f = io.StringIO(newline="")
        f.write(f"# timing: {self.timing.value}" + (f"; {self.note}" if self.note else ""))
        f.write("\n")
        writer = csv.writer(f)
        writer.writerow(["frame", "frame_ms", *(csv_name(n) for n in self.ring.names)])
        for k in range(len(frames)):
            cells = [f"{v:.3f}" if math.isfinite(v) else "" for v in values[k]]
            writer.writerow([int(frames[k]), f"{frame_ms[k]:.3f}", *cells])
        atomic_write(Path(path), f.getvalue())  # the old file or the whole new one
