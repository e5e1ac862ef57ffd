"""The same sweep on a process pool and on a Dask cluster writes the same CSV (wall
times aside), and runs with no GL module loaded."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from helpers_sweep import only_message, sweep, without_wall

from game import ROOT
from game.sweep import execute

GRID = (
    "--vary",
    "simulation.step_hz=60:240:3:log",
    "--vary",
    "swing[2].rod_length=0.8,1.0",
    "--seconds",
    "1.5",
    "--no-picture",
)


def test_pool_and_dask_write_the_same_rows(tmp_path: Path) -> None:
    distributed = pytest.importorskip(
        "dask.distributed",
        reason="Dask distributed is not installed (pip install 'swingball[cluster]')",
    )
    here, pool, cluster = tmp_path / "here", tmp_path / "pool", tmp_path / "cluster"
    assert sweep(*GRID, "--workers", "1", "--out", str(here)).code == 0
    assert sweep(*GRID, "--workers", "2", "--out", str(pool)).code == 0
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as local:
        outcome = sweep(*GRID, "--scheduler", local.scheduler_address, "--out", str(cluster))
    assert outcome.code == 0, outcome.stderr
    assert without_wall(here) == without_wall(pool) == without_wall(cluster)
    assert len(without_wall(here)) == 1 + 6


def test_an_unreachable_scheduler_is_one_clear_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip(
        "dask.distributed",
        reason="Dask distributed is not installed (pip install 'swingball[cluster]')",
    )
    monkeypatch.setattr(execute, "CONNECT_SECONDS", 1.0)
    outcome = sweep(
        "--vary", "ball.mass=1,2", "--seconds", "0.5", "--scheduler", "tcp://127.0.0.1:9",
        "--out", str(tmp_path / "out"),
    )  # fmt: skip
    assert outcome.code == 2
    only_message(outcome.stderr, "--scheduler: cannot reach tcp://127.0.0.1:9")
    assert not (tmp_path / "out").exists()


def test_a_sweep_loads_no_gl(tmp_path: Path) -> None:
    """In-process runs (--workers 1): neither the renderer nor the window toolkit loads."""
    code = (
        "import sys\n"
        "from game.cli import main\n"
        f"rc = main(['sweep', '--vary', 'simulation.step_hz=60,120', '--seconds', '0.5', "
        f"'--workers', '1', '--out', {str(tmp_path / 'out')!r}])\n"
        "bad = sorted({m.split('.')[0] for m in sys.modules} & "
        "{'moderngl', 'pyglet', 'glcontext', 'imgui_bundle'} | "
        "{m for m in sys.modules if m.startswith('game.systems.render')})\n"
        "print(rc, bad)\n"
    )
    env_path = str(ROOT)
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=120,
        env={"PYTHONPATH": env_path, "PATH": "/usr/bin:/bin"},
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "0 []"
    assert (tmp_path / "out" / "sweep.png").exists()
