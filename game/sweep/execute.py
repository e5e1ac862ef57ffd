"""Where a sweep's tasks run: this process, a pool of processes over the cores, or an
existing Dask distributed cluster. Each calls `done(rows)` as every task finishes, in the
order they finish; the rows are the same wherever a task ran.
"""

from __future__ import annotations

import importlib
import multiprocessing
import signal
from collections.abc import Callable, Sequence
from typing import Any

from game.errors import UserError
from game.sweep.run import REFERENCE_FACTOR, Task, run_task

Done = Callable[[list[dict[str, Any]]], None]


def cost(task: Task) -> float:
    """Steps the task takes per simulated second (what its wall time goes as)."""
    rates = {p.scene.simulation.step_hz for p in task.points}
    if task.reference:
        rates |= {REFERENCE_FACTOR * r for r in rates}
    return sum(rates)


def ordered(tasks: Sequence[Task]) -> list[Task]:
    """Dearest first, so the pool's last tasks are short ones (no core idles long)."""
    return sorted(tasks, key=cost, reverse=True)


def _ignore_interrupt() -> None:
    """A worker leaves Ctrl-C to the parent, which ends the pool (no worker tracebacks)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_pool(tasks: Sequence[Task], workers: int, done: Done) -> None:
    """A process pool of `workers` (this process, for one), fed one task at a time; on an
    interruption (or any error) the pool is terminated: the running tasks are dropped, what
    finished is written."""
    if workers <= 1 or len(tasks) <= 1:
        for task in ordered(tasks):
            done(run_task(task))
        return
    with multiprocessing.Pool(min(workers, len(tasks)), initializer=_ignore_interrupt) as pool:
        for rows in pool.imap_unordered(run_task, ordered(tasks), chunksize=1):
            done(rows)


#: How long (s) to try reaching a scheduler before giving up.
CONNECT_SECONDS = 10.0


def connect(address: str) -> Any:
    """A Dask client of the scheduler at `address` (UserError: no Dask, or no scheduler)."""
    try:
        # Untyped: read as Any (the library has no type information).
        distributed: Any = importlib.import_module("dask.distributed")
    except ImportError:
        raise UserError(
            "--scheduler: needs Dask distributed: pip install 'swingball[cluster]'"
        ) from None
    try:
        return distributed.Client(address, timeout=CONNECT_SECONDS, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise UserError(f"--scheduler: cannot reach {address} ({exc})") from None


def run_dask(tasks: Sequence[Task], client: Any, done: Done) -> None:
    """Hand the tasks to a Dask cluster through `client` (see `connect`; its workers need
    swingball installed, and any mesh file the scene names at the same path)."""
    distributed: Any = importlib.import_module("dask.distributed")
    try:
        futures = [client.submit(run_task, t, pure=False) for t in ordered(tasks)]
        for future in distributed.as_completed(futures, loop=client.loop):
            done(future.result())
    except BaseException:
        client.cancel(futures)
        raise
    finally:
        client.close()
