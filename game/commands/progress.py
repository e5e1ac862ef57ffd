"""The progress bar of the commands that run long (`render`'s videos, `sweep`)."""

from __future__ import annotations

import sys
import time


class Progress:
    """A one-line progress bar on stderr: items done of `total`, the time elapsed and the
    time left at the rate so far, reckoned in `cost` (default one per item still to do), so
    that dear items count for what they cost. A terminal's line is redrawn in place; a log
    gets a line every tenth. Off for fewer than `min_total` items."""

    def __init__(
        self, total: int, unit: str, cost: float | None = None, done: int = 0, min_total: int = 0
    ) -> None:
        self.total, self.unit, self.done = total, unit, done
        self.cost, self.cost_done = float(total - done) if cost is None else cost, 0.0
        self.on = total >= min_total
        self.start = time.perf_counter()
        self.tty = sys.stderr.isatty()
        self._shown = -1

    def add(self, items: int = 1, cost: float = 1.0) -> None:
        self.done += items
        self.cost_done += cost
        self.show()

    def show(self) -> None:
        if not self.on:
            return
        done, total = self.done, self.total
        pct = int(100 * done / total)
        if not self.tty and pct // 10 == self._shown // 10 and done != total:
            return
        self._shown = pct
        elapsed = time.perf_counter() - self.start
        eta = ""
        if self.cost_done > 0.0:
            eta = f"  eta {elapsed / self.cost_done * (self.cost - self.cost_done):5.1f} s"
        bar = "#" * (pct // 4) + "-" * (25 - pct // 4)
        end = "\r" if self.tty and done < total else "\n"
        sys.stderr.write(f"[{bar}] {done}/{total} {self.unit}  {elapsed:5.1f} s{eta}{end}")
        sys.stderr.flush()

    def finish(self) -> None:
        """End an unfinished line on a terminal (before a message that follows it)."""
        if self.on and self.tty and self.done < self.total:
            sys.stderr.write("\n")
