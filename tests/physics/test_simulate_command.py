"""`swingball simulate`: JSON and CSV time series, a ball-less scene, argument errors."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
import sys

import pytest

from game import DEFAULT_SCENE
from game.cli import main

SWINGS_ONLY = """
[simulation]
step_hz = 240
[[swing]]
kind = "fixed"
center = [0.0, 1.0]
tilt = -10
board = [1.0, 0.05, 0.3]
[[swing]]
kind = "pendulum"
mount = [2.0, 3.0]
rod_length = 1.0
angle = 30
board = [1.0, 0.05, 0.3]
"""


def run_cli(capsys, *args: str) -> tuple[int, str, str]:
    code = main(["simulate", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_time_series_of_the_default_scene(capsys):
    code, out, _ = run_cli(
        capsys, "--config", str(DEFAULT_SCENE), "--seconds", "4", "--sample-hz", "10"
    )
    assert code == 0
    data = json.loads(out)
    assert data["step_hz"] == 240
    samples = data["samples"]
    assert len(samples) == 41
    assert [s["t"] for s in samples] == pytest.approx([k / 10 for k in range(41)], abs=1e-12)
    first = samples[0]
    assert set(first["ball"]) == {"x", "y", "angle", "vx", "vy", "omega"}
    assert (first["ball"]["x"], first["ball"]["y"]) == (-2.65, 3.2)
    assert first["swings"][0] == {"angle": -14.0, "omega": 0.0}  # the ramp: its tilt
    assert first["swings"][1]["angle"] == pytest.approx(5.0)
    assert all(math.isfinite(s["energy"]) for s in samples)
    summary = data["summary"]
    for key in ("runs_started", "runs_finished", "respawns", "max_ball_speed", "dropped_time"):
        assert key in summary
    assert summary["runs_started"] >= 1 and summary["dropped_time"] == 0.0
    assert summary["max_ball_speed"] > 1.0


def test_csv_has_flat_columns_and_the_same_numbers(capsys, tmp_path):
    target = tmp_path / "run.csv"
    code, out, _ = run_cli(
        capsys, "--seconds", "1", "--sample-hz", "4", "--format", "csv", "--out", str(target)
    )
    assert code == 0 and out == ""
    rows = list(csv.DictReader(io.StringIO(target.read_text())))
    assert len(rows) == 5
    assert list(rows[0])[:7] == [
        "t",
        "ball_x",
        "ball_y",
        "ball_angle",
        "ball_vx",
        "ball_vy",
        "ball_omega",
    ]
    assert "swing4_omega" in rows[0] and list(rows[0])[-1] == "energy"
    _, out, _ = run_cli(capsys, "--seconds", "1", "--sample-hz", "4")
    last = json.loads(out)["samples"][-1]
    assert float(rows[-1]["ball_x"]) == last["ball"]["x"]  # full precision, same run
    assert float(rows[-1]["swing2_angle"]) == last["swings"][2]["angle"]


def test_output_is_bit_for_bit_repeatable(capsys):
    outs = [run_cli(capsys, "--seconds", "3", "--sample-hz", "30")[1] for _ in range(2)]
    assert outs[0] == outs[1]


def test_ball_less_scene(capsys, write_scene):
    path = write_scene(SWINGS_ONLY)
    code, out, _ = run_cli(capsys, "--config", str(path), "--seconds", "2", "--sample-hz", "5")
    assert code == 0
    data = json.loads(out)
    assert all(s["ball"] is None for s in data["samples"])
    assert data["samples"][-1]["swings"][1]["angle"] != 30.0
    assert data["summary"]["runs_started"] == 0
    code, out, _ = run_cli(capsys, "--config", str(path), "--seconds", "1", "--format", "csv")
    row = out.splitlines()[1].split(",")
    assert row[1:7] == [""] * 6


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--seconds", "0"], "--seconds: found 0"),
        (["--seconds", "-3"], "--seconds: found -3"),
        (["--seconds", "nan"], "--seconds: found nan"),
        (["--seconds", "1e9"], "--seconds: found 1e+09"),
        (["--seconds", "1", "--sample-hz", "0"], "--sample-hz: found 0"),
        (["--seconds", "1", "--sample-hz", "1000"], "at most the scene's step_hz (240)"),
        (["--seconds", "1", "--out", "/no/such/folder/x.json"], "an existing folder"),
    ],
)
def test_bad_arguments_are_clear_errors(capsys, args, message):
    code, out, err = run_cli(capsys, *args)
    assert code == 2 and out == ""
    assert message in err and "Traceback" not in err


def test_the_out_name_sets_the_format_unless_told(capsys, tmp_path):
    """An --out run.csv without --format is CSV, not JSON under a .csv name; a --format
    that contradicts the name is one line, and writes nothing."""
    csv_out, json_out = tmp_path / "run.csv", tmp_path / "run.JSON"
    assert run_cli(capsys, "--seconds", "0.1", "--out", str(csv_out))[0] == 0
    assert csv_out.read_text(encoding="utf-8").startswith("t,ball_x,")
    assert run_cli(capsys, "--seconds", "0.1", "--out", str(json_out))[0] == 0
    assert json.loads(json_out.read_text(encoding="utf-8"))["step_hz"] == 240.0
    other = tmp_path / "other.csv"
    code, out, err = run_cli(capsys, "--seconds", "0.1", "--format", "json", "--out", str(other))
    assert (code, out) == (2, "") and not other.exists()
    assert err == (
        f"swingball: --format json: found --out {other}, a .csv name; expected a .json name "
        "(or --format csv)\n"
    )


@pytest.mark.skipif(sys.platform != "linux", reason="RLIMIT_FSIZE and SIGXFSZ as on Linux")
def test_a_write_that_fails_midway_keeps_the_old_file(tmp_path):
    """A disk that fills up as the series is written (here a file size limit of 4 kB) is
    one line, and the file already under that name is kept whole, not cut to 4 kB."""
    import resource
    import signal

    out = tmp_path / "run.json"
    out.write_text("the old run\n", encoding="utf-8")

    def limit() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past it fails with EFBIG
        resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))

    proc = subprocess.run(
        [sys.executable, "-m", "game", "simulate", "--seconds", "1", "--out", str(out)],
        capture_output=True,
        text=True,
        preexec_fn=limit,
        timeout=120,
    )
    assert proc.returncode == 2 and proc.stderr == (
        f"swingball: --out: cannot write {out} (File too large)\n"
    )
    assert out.read_text(encoding="utf-8") == "the old run\n"
    assert [p.name for p in tmp_path.iterdir()] == ["run.json"]


def test_a_sample_rate_far_below_one_a_run_gives_its_two_ends(capsys):
    """--sample-hz 1e-308: the first and the last instant, not an OverflowError traceback
    (the next sample's step, infinity, rounded to an int)."""
    code, out, err = run_cli(capsys, "--seconds", "1", "--sample-hz", "1e-308")
    assert (code, err) == (0, "")
    assert [s["t"] for s in json.loads(out)["samples"]] == [0.0, pytest.approx(1.0)]


def test_bad_config_is_a_config_error(capsys, write_scene):
    path = write_scene("[ball]\nradius = -1\n")
    code, _, err = run_cli(capsys, "--config", str(path), "--seconds", "1")
    assert code == 2 and "ball.radius" in err


def test_bench_physics_writes_its_table(tmp_path, monkeypatch, capsys):
    from game.bench import physics as bench_physics

    monkeypatch.setattr(bench_physics, "RATES", (60, 240))
    monkeypatch.setattr(bench_physics, "ITERATIONS", (10,))
    assert main(["bench", "physics", "--quick", "--out-dir", str(tmp_path)]) == 0
    rows = list(csv.DictReader((tmp_path / "physics.csv").open()))
    assert [(r["step_hz"], r["iterations"], r["default"]) for r in rows] == [
        ("60", "10", ""),
        ("240", "10", "yes"),
    ]
    assert float(rows[1]["period_rel_err"]) < 1e-4
    assert float(rows[1]["amplitude_err_deg"]) < 0.01
    md = (tmp_path / "physics.md").read_text()
    assert "| **240** | **10** | **yes** |" in md
    assert md in capsys.readouterr().out
    # The coupled cases: every case at each rate; at 240 Hz inside the contact's bars.
    coupled = list(csv.DictReader((tmp_path / "physics_coupled.csv").open()))
    assert len(coupled) == 12 and {r["step_hz"] for r in coupled} == {"60", "240"}
    for r in coupled:
        if r["step_hz"] == "240":
            assert float(r["sink_um"]) <= float(r["slop_um"]) == 6.0
            assert float(r["energy_drift_1s_pct"]) < 0.5
            assert float(r["angle_err_deg"]) < 0.2
    assert "| **240** |" in md.split("Coupled cases")[1]
