"""The benchmark harness: bench_engine, ``robpath bench`` and the optional ORCA comparison. No timing assertions."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from robpath.engine.bench import bench_engine

REPO = Path(__file__).resolve().parents[1]
ENGINE_KEYS = {"robots", "technique", "conflicts", "steps", "ms_per_step_median", "ms_per_step_mean", "build_s",
               "state_bytes_per_robot", "real_time_factor"}
ORCA_TIMES = ("ms_per_step_median", "ms_per_step_mean", "python_ms_per_step_median", "python_read_ms_median",
              "python_set_ms_median", "total_ms_per_step_median")


def test_bench_engine_returns_finite_positive_numbers():
    result = bench_engine(200, 2)
    assert set(result) == ENGINE_KEYS
    assert result["robots"] == 200 and result["steps"] == 2
    for key in ("ms_per_step_median", "ms_per_step_mean", "build_s", "state_bytes_per_robot", "real_time_factor"):
        assert math.isfinite(result[key]) and result[key] > 0, key


def test_cli_bench_json():
    run = subprocess.run([sys.executable, "-m", "robpath", "bench", "--robots", "200", "--steps", "2", "--json"],
                         capture_output=True, text=True, cwd=REPO, timeout=300)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert list(out) == ["engine"]
    assert [r["robots"] for r in out["engine"]] == [200]


def test_cli_bench_gui_json_reports_the_live_window():
    env = {k: v for k, v in os.environ.items() if k != "QT_QPA_PLATFORM"}     # the command picks offscreen itself
    run = subprocess.run([sys.executable, "-m", "robpath", "bench", "--robots", "150", "--steps", "2", "--gui",
                          "--frames", "2", "--json"], capture_output=True, text=True, cwd=REPO, timeout=300, env=env)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert list(out) == ["engine", "live_window"]
    (live,) = out["live_window"]
    assert set(live) == {"robots", "fps", "engine_ms", "paint_ms", "paint_only_fps"} and live["robots"] == 150
    assert live["fps"] == pytest.approx(1e3 / (live["engine_ms"] + live["paint_ms"]), rel=0.01)
    assert "propagateSizeHints" not in run.stderr


def test_cli_bench_load_json_times_the_round_trip():
    run = subprocess.run([sys.executable, "-m", "robpath", "bench", "--robots", "120", "--steps", "1", "--load",
                          "--json"], capture_output=True, text=True, cwd=REPO, timeout=300)
    assert run.returncode == 0, run.stderr
    (load,) = json.loads(run.stdout)["load"]
    assert set(load) == {"robots", "file_mb", "load_s", "build_s"} and load["robots"] == 120
    assert load["file_mb"] > 0 and load["load_s"] > 0 and load["build_s"] > 0


@pytest.mark.parametrize("flag", ["--steps", "--frames"])
def test_cli_bench_refuses_no_steps_or_frames(flag):
    run = subprocess.run([sys.executable, "-m", "robpath", "bench", "--robots", "50", flag, "0"],
                         capture_output=True, text=True, cwd=REPO, timeout=300)
    assert run.returncode == 2
    assert run.stderr.strip().endswith(f"{flag}: expected a positive number, got 0")
    assert "Traceback" not in run.stderr


def test_cli_bench_orca_without_pyrvo_names_the_extra():
    probe = ("import sys; sys.modules['pyrvo'] = None\n"
             "from robpath.cli import main\n"
             "sys.exit(main(['bench', '--robots', '200', '--steps', '1', '--orca']))\n")
    run = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd=REPO, timeout=300)
    assert run.returncode == 2
    assert "pip install robpath[orca]" in run.stderr


def test_bench_orca_builds_the_same_world():
    pytest.importorskip("pyrvo")
    from robpath.engine.bench import bench_orca
    from robpath.engine.benchworld import bench_scenario
    from robpath.engine.simulation import Simulation

    robots = Simulation(bench_scenario(200)).n_robots
    result = bench_orca(200, 2)
    assert result["agents"] == robots == 200
    assert result["obstacles"] == 20 and result["obstacle_vertices"] >= 3 * 20
    assert result["dt"] == 0.05
    assert result["params"]["radius"] == 0.25 and result["params"]["max_speed"] == 1.0
    for key in ORCA_TIMES:
        assert math.isfinite(result[key]) and result[key] > 0, key
    assert result["median_moved_m"] > 0


def test_cli_bench_orca_json():
    pytest.importorskip("pyrvo")
    run = subprocess.run([sys.executable, "-m", "robpath", "bench", "--robots", "200", "--steps", "2", "--orca",
                          "--json"], capture_output=True, text=True, cwd=REPO, timeout=300)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert [o["agents"] for o in out["orca"]] == [r["robots"] for r in out["engine"]] == [200]
    for o in out["orca"]:
        assert o["ratio_vs_do_step"] > 0 and o["ratio_vs_do_step_and_python"] > 0


def test_cli_bench_crowds_runs_a_world_beside_orca_and_refuses_unknown_names():
    pytest.importorskip("pyrvo")
    run = subprocess.run([sys.executable, "-m", "robpath", "bench", "--crowds", "circle-50", "--json"],
                         capture_output=True, text=True, cwd=REPO, timeout=600)
    assert run.returncode == 0, run.stderr
    rows = json.loads(run.stdout)
    assert [(r["world"], r["engine"]) for r in rows] == [("circle-50", "robpath"), ("circle-50", "orca")]
    ours = rows[0]
    assert ours["arrived"] == ours["robots"] == 50 and ours["contacts"] == 0
    bad = subprocess.run([sys.executable, "-m", "robpath", "bench", "--crowds", "circle-7"],
                         capture_output=True, text=True, cwd=REPO, timeout=300)
    assert bad.returncode == 2 and "unknown world 'circle-7'" in bad.stderr and "Traceback" not in bad.stderr


def test_cli_bench_crowds_steps_robpath_with_the_technique_and_net_asked_for():
    """``--technique`` and ``--no-conflicts`` were silently ignored by ``--crowds``: the rows now say what RobPath
    stepped, read from the run itself, and a technique that does not exist is a clear error."""
    run = subprocess.run([sys.executable, "-m", "robpath", "bench", "--crowds", "circle-50", "--technique",
                          "wavefront", "--no-conflicts", "--json"],
                         capture_output=True, text=True, cwd=REPO, timeout=600)
    assert run.returncode == 0, run.stderr
    rows = json.loads(run.stdout)
    ours = rows[0]
    assert (ours["engine"], ours["technique"], ours["conflicts"]) == ("robpath", "wavefront", False)
    assert ours["arrived"] == ours["robots"] == 50 and ours["contacts"] == 0
    assert all(r["technique"] is None and r["conflicts"] is None for r in rows[1:])       # ORCA, if installed
    bad = subprocess.run([sys.executable, "-m", "robpath", "bench", "--crowds", "circle-50", "--technique", "nope"],
                         capture_output=True, text=True, cwd=REPO, timeout=300)
    assert bad.returncode == 2 and "--technique" in bad.stderr and "nope" in bad.stderr
    assert "Traceback" not in bad.stderr


def test_the_crowd_table_names_the_technique_and_the_net_of_each_row():
    from robpath.engine.crowdbench import crowd_table

    row = {"world": "circle-50", "arrived": 50, "robots": 50, "last_arrival_s": 70.0, "contacts": 0,
           "deepest_overlap_m": 0.0, "path_ratio_mean": 1.2, "path_ratio_max": 1.5, "ms_per_step": 2.0}
    table = crowd_table([{**row, "engine": "robpath", "technique": "wavefront", "conflicts": False},
                         {**row, "engine": "orca", "technique": None, "conflicts": None}])
    head, ours, orca = table.splitlines()
    assert "technique" in head and "net" in head
    assert "wavefront" in ours and " off " in ours
    assert "wavefront" not in orca and " off " not in orca
