"""Sweeps on a real dask.distributed LocalCluster (a scheduler and two worker processes on localhost): the same
table as serial runs, a worker killed mid-sweep, resuming, Ctrl-C, and the table, summary and plots."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import robpath
from robpath.cli import main
from robpath.sweep.spec import load_sweep
from robpath.sweep.store import TABLE

distributed = pytest.importorskip("distributed")

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
TIMEOUT = 60.0


def _wait_until(condition, what: str, timeout: float = TIMEOUT, poll: float = 0.02):
    """Poll ``condition`` until it is true; fail naming ``what`` after ``timeout`` seconds."""
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for {what}")
        threading.Event().wait(poll)


def _write_sweep(folder: Path, body: str) -> Path:
    path = folder / "s.sweep.yaml"
    path.write_text(body, encoding="utf-8")
    return path


SMALL = f"""\
sweep: 1
scenarios: [{SCENARIOS / 'conflict_crossing.yaml'}, {SCENARIOS / 'fig3_three_obstacles.yaml'}]
techniques: [modified, modified-escape]
seeds: {{first: 3, count: 2}}
vary:
  field.n: [1, 2]
  robot_defaults.max_speed: [0.8, 1.0]
max_steps: 400
"""


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=50) as local:
        yield local


@pytest.fixture(scope="module")
def serial_table(tmp_path_factory):
    folder = tmp_path_factory.mktemp("serial")
    sweep = _write_sweep(folder, SMALL)
    rows = robpath.sweep(sweep, folder / "out", workers=0, batch=1)
    return rows, (folder / "out" / TABLE).read_text(), folder / "out"


def test_cluster_table_equals_serial_runs(cluster, serial_table, tmp_path):
    rows, text, _ = serial_table
    assert len(rows) == 2 * 2 * 2 * 2 * 2
    sweep = _write_sweep(tmp_path, SMALL)
    report: list = []
    clustered = robpath.sweep(sweep, tmp_path / "out", scheduler=cluster.scheduler_address, report=report)
    assert (tmp_path / "out" / TABLE).read_text() == text          # bit for bit, batched on two workers
    assert clustered == rows
    assert report == [{"runs": 32, "computed": 32, "reused": 0}]
    # every run's JSON is beside the table, with its wall-clock fields (which the table leaves out)
    runs = list((tmp_path / "out" / "runs").glob("*.json"))
    assert len(runs) == 32
    record = json.loads(runs[0].read_text())
    assert "wall_time" in record["report"] and "wall_time" not in text.splitlines()[0]
    assert {"field.n", "robot_defaults.max_speed"} <= set(record["run"]["overrides"])

    # run again: nothing is computed, no run file is written again, the same table
    stamps = {p: p.stat().st_mtime_ns for p in runs}
    report.clear()
    again = robpath.sweep(sweep, tmp_path / "out", scheduler=cluster.scheduler_address, report=report)
    assert report == [{"runs": 32, "computed": 0, "reused": 32}]
    assert again == rows
    assert {p: p.stat().st_mtime_ns for p in runs} == stamps


def test_rows_follow_the_sweep_and_overrides_take_effect(serial_table):
    rows, _, _ = serial_table
    first = rows[0]
    assert (first["technique"], first["seed"], first["field.n"], first["robot_defaults.max_speed"]) == \
        ("modified", 3, 1, 0.8)
    # a slower robot needs more steps to arrive; n changes the modified repulsion
    by = {(r["scenario"], r["technique"], r["seed"], r["field.n"], r["robot_defaults.max_speed"]): r for r in rows}
    name = str(SCENARIOS / "conflict_crossing.yaml")
    slow, fast = by[(name, "modified", 3, 1, 0.8)], by[(name, "modified", 3, 1, 1.0)]
    assert slow["all_arrived"] and fast["all_arrived"] and slow["steps"] > fast["steps"]
    assert by[(name, "modified", 3, 1, 1.0)]["path_length.mean"] != by[(name, "modified", 3, 2, 1.0)][
        "path_length.mean"]
    assert fast["arrival_time"] == fast["sim_time"]


def test_a_killed_worker_costs_only_its_runs(cluster, serial_table, tmp_path):
    rows, text, _ = serial_table
    sweep = _write_sweep(tmp_path, SMALL)
    client = distributed.Client(cluster.scheduler_address)
    try:
        pids_before = client.run(os.getpid)
        killed: dict = {}
        result: dict = {}

        def kill_a_busy_worker():
            busy = [w for w, tasks in client.processing().items() if tasks]
            if not busy:
                return False
            killed["pid"] = pids_before[busy[0]]
            killed["tasks"] = client.processing()[busy[0]]
            os.kill(killed["pid"], signal.SIGKILL)
            return True

        worker = threading.Thread(target=lambda: result.setdefault("rows", robpath.sweep(
            sweep, tmp_path / "out", scheduler=cluster.scheduler_address)))
        worker.start()
        _wait_until(kill_a_busy_worker, "a worker with a run in progress")
        worker.join(TIMEOUT)
        assert not worker.is_alive(), "the sweep did not finish after a worker was killed"
        assert result["rows"] == rows
        assert (tmp_path / "out" / TABLE).read_text() == text
        _wait_until(lambda: len(client.scheduler_info()["workers"]) == 2, "the nanny to restart the worker")
        assert killed["pid"] not in client.run(os.getpid).values()
    finally:
        client.close()


TINY = f"""\
sweep: 1
scenarios: [{SCENARIOS / 'fig3_three_obstacles.yaml'}]
techniques: [modified, modified-escape]
seeds: {{first: 0, count: 8}}
"""


def test_ctrl_c_keeps_the_finished_rows_and_a_rerun_computes_the_rest(tmp_path):
    sweep = _write_sweep(tmp_path, TINY)
    out = tmp_path / "out"
    # Ctrl-C as a terminal sends it: a shell that starts the tests in the background (``pytest &``) ignores
    # SIGINT in them, which the sweep would inherit and rightly keep, and it would then finish every run
    proc = subprocess.Popen([sys.executable, "-m", "robpath", "sweep", str(sweep), "--out", str(out),
                             "--workers", "0", "--batch", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        _wait_until(lambda: len(list((out / "runs").glob("*.json"))) >= 3 or proc.poll() is not None,
                    "the first runs on disk")
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=TIMEOUT)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert err.strip().endswith("robpath: interrupted")
    with open(out / TABLE, newline="") as handle:
        finished = list(csv.DictReader(handle))
    assert 3 <= len(finished) < 16
    assert len(list((out / "runs").glob("*.json"))) == len(finished)
    report: list = []
    rows = robpath.sweep(sweep, out, workers=0, report=report)
    assert report == [{"runs": 16, "computed": 16 - len(finished), "reused": len(finished)}]
    assert len(rows) == 16 and all(r["all_arrived"] for r in rows)


def test_summary_and_plots_are_written(serial_table):
    _, _, out = serial_table
    summary = (out / "summary.md").read_text()
    assert "## By technique and field.n" in summary and "## By technique and robot_defaults.max_speed" in summary
    # conflict_crossing arrives in every run, fig3's single robot too: 8 of 8 for each technique and n;
    # Wilson's interval of 8 of 8 is [8 / (8 + z²), 1] = [0.68, 1.00] (z = 1.96)
    assert "| modified | 1 | 8 | 1.00 [0.68, 1.00] |" in summary
    for name in ("success_field.n.png", "success_robot_defaults.max_speed.png", "distributions.png"):
        assert (out / "plots" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_prints_a_summary_line(tmp_path):
    sweep = _write_sweep(tmp_path, TINY.replace("count: 8", "count: 1"))
    result = subprocess.run([sys.executable, "-m", "robpath", "sweep", str(sweep), "--out", str(tmp_path / "o"),
                             "--workers", "0"], capture_output=True, text=True, timeout=TIMEOUT, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("2 runs (2 computed, 0 already in"), result.stdout
    assert "2 with every robot arrived" in result.stdout


BAD = [
    ("sweep: 1\nscenarios: [x.yaml]\nseed: {{count: 2}}\n", ":3: unknown key 'seed'; did you mean 'seeds'?"),
    ("sweep: 2\nscenarios: [x.yaml]\n", ":1: sweep: unsupported sweep version 2"),
    ("sweep: 1\n", ":1: missing required key 'scenarios'"),
    ("sweep: 1\nscenarios: [nowhere.yaml]\n", ":2: scenarios[0]: cannot read the file"),
    ("sweep: 1\nscenarios: [{ok}]\nvary:\n  field.q: [1]\n", ":4: vary.field.q: unknown key 'q' of field"),
    ("sweep: 1\nscenarios: [{ok}]\nvary:\n  feild.n: [1]\n",
     ":4: vary.feild.n: unknown scenario key 'feild.n'; did you mean 'field'?"),
    ("sweep: 1\nscenarios: [{ok}]\nvary:\n  sim.seed: [1]\n", ":4: vary.sim.seed: a sweep does not vary 'sim.seed'"),
    ("sweep: 1\nscenarios: [{ok}]\nvary:\n  field.n:\n    - 1\n    - -2\n",
     ":6: vary.field.n[1]: expected a number >= 0, got -2"),
    ("sweep: 1\nscenarios: [{ok}]\nvary:\n  field.n: 2\n", ":4: vary.field.n: expected a non-empty list of values"),
    ("sweep: 1\nscenarios: [{ok}]\ntechniques: [modifed]\n", ":3: techniques[0]: expected a known technique"),
    ("sweep: 1\nscenarios: [{ok}]\nseeds: {{first: -1, count: 2}}\n", ":3: seeds.first: expected an integer >= 0"),
    ("sweep: 1\nscenarios: [{ok}]\nmax_steps: 0\n", ":3: max_steps: expected a positive integer, got 0"),
]


@pytest.mark.parametrize("body, message", BAD)
def test_bad_sweep_files_get_one_line_naming_the_line(tmp_path, capsys, body, message):
    sweep = _write_sweep(tmp_path, body.format(ok=SCENARIOS / "conflict_crossing.yaml"))
    code = main(["sweep", str(sweep), "--out", str(tmp_path / "o"), "--workers", "0"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"robpath: {sweep}{message}"), err
    assert not (tmp_path / "o" / "runs").exists() or not list((tmp_path / "o" / "runs").iterdir())


def test_a_bad_value_in_a_combination_names_the_sweep_line(tmp_path):
    # a radius that the scenario's robots do not fit at: refused by the scenario's own checks
    sweep = _write_sweep(tmp_path, f"sweep: 1\nscenarios: [{SCENARIOS / 'conflict_crossing.yaml'}]\n"
                                   f"vary:\n  robot_defaults.radius: [0.25, 40]\n")
    with pytest.raises(robpath.errors.ScenarioError) as err:
        load_sweep(sweep)
    assert str(err.value).startswith(f"{sweep}:")
    assert "robot_defaults.radius = 40" in str(err.value) or "vary.robot_defaults.radius[1]" in str(err.value)


def test_workers_0_runs_in_this_process(tmp_path, monkeypatch):
    from robpath.sweep import runner

    calls = []
    real = runner.run_chunk
    monkeypatch.setattr(runner, "run_chunk", lambda task: calls.append(len(task)) or real(task))
    sweep = _write_sweep(tmp_path, TINY.replace("count: 8", "count: 2"))
    rows = robpath.sweep(sweep, None, workers=0)
    assert calls == [2, 2]                 # one chunk per technique, both seeds stepped together
    assert len(rows) == 4 and not (tmp_path / "runs").exists()


def test_a_bad_scheduler_address_is_one_line(tmp_path, capsys):
    sweep = _write_sweep(tmp_path, TINY.replace("count: 8", "count: 1"))
    code = main(["sweep", str(sweep), "--out", str(tmp_path / "o"), "--scheduler", "nonsense"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1
    assert err.startswith("robpath: --scheduler: cannot reach the Dask scheduler at nonsense: "), err


def test_moving_obstacles_run_one_at_a_time_with_the_same_rows(tmp_path):
    body = (f"sweep: 1\nscenarios: [{SCENARIOS / 'moving_obstacles.yaml'}]\nseeds: {{first: 0, count: 2}}\n"
            f"max_steps: 60\n")
    sweep = _write_sweep(tmp_path, body)
    together = robpath.sweep(sweep, None, workers=0)             # a chunk of two, which cannot be batched
    alone = robpath.sweep(sweep, None, workers=0, batch=1)
    assert together == alone and [r["steps"] for r in alone] == [60, 60]


def test_chunks_keep_every_worker_busy_and_small_worlds_together(tmp_path):
    from robpath.sweep.runner import chunks

    _, runs = load_sweep(_write_sweep(tmp_path, TINY.replace("count: 8", "count: 24")))   # 2 techniques × 24
    assert [len(c) for c in chunks(runs)] == [24, 24]                       # one worker: whole configurations
    assert [len(c) for c in chunks(runs, batch=10)] == [10, 10, 4, 10, 10, 4]
    assert [len(c) for c in chunks(runs, workers=4)] == [12] * 4           # a task for every worker
    assert all(len({r.config for r in c}) == 1 for c in chunks(runs, workers=3))
    assert [r for c in chunks(runs, workers=3) for r in c] == runs
    _, big = load_sweep(_write_sweep(tmp_path, f"sweep: 1\nscenarios: [{SCENARIOS / 'fig10_thousand_robots.yaml'}]\n"
                                               f"seeds: {{count: 3}}\n"))
    assert [len(c) for c in chunks(big)] == [1, 1, 1]                       # 1,000 robots: one world a task
