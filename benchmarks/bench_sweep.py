"""Sweep throughput: runs per minute and robot-steps per second, serial in one process, on two local worker
processes, and with the worlds of one configuration stepped together (batched), for 10-, 50- and 1,000-robot
worlds.

    python benchmarks/bench_sweep.py                 # the README's table
    python benchmarks/bench_sweep.py --sizes 10 --repeats 5

The worlds are ``robpath bench``'s (robots on a 2 m lattice among 20 polygons, the Petri net on, modified-escape),
every run a fixed number of steps (no robot arrives that soon), each seed a run. The two worker processes are a
``dask.distributed`` LocalCluster started before the timing (its start-up, printed apart, is a fixed cost per
sweep). Each mode is timed ``--repeats`` times, interleaved, and the median is shown with the range; a
robot-step is one robot advanced one step. Every mode's reports are checked equal to the serial ones.
"""

from __future__ import annotations

import argparse
import logging
import statistics
import tempfile
import time
from pathlib import Path

from robpath.engine.benchworld import bench_scenario
from robpath.io import save_scenario
from robpath.sweep.runner import execute
from robpath.sweep.spec import load_sweep

# (robots, runs, steps per run): about the same serial time for each size
PLAN = {10: (48, 150), 50: (24, 150), 1000: (4, 40)}
MODES = (("serial, one process", 0, 1), ("--workers 2", 2, 1), ("batched, one process", 0, 32),
         ("batched, --workers 2", 2, 32))
WALL_CLOCK = ("wall_time", "steps_per_second")


def sweep_file(folder: Path, robots: int, runs: int, steps: int) -> Path:
    world = folder / f"bench{robots}.yaml"
    save_scenario(bench_scenario(robots), world)
    path = folder / f"bench{robots}.sweep.yaml"
    path.write_text(f"sweep: 1\nscenarios: [{world.name}]\nseeds: {{first: 0, count: {runs}}}\n"
                    f"max_steps: {steps}\n", encoding="utf-8")
    return path


def timed(runs, workers: int, batch: int, scheduler: str | None) -> tuple[float, dict]:
    reports: dict = {}

    def done(results):
        for run, report in results:
            reports[run.key] = {k: v for k, v in report.items() if k not in WALL_CLOCK}

    start = time.perf_counter()
    execute(runs, done, batch=batch, workers=workers, scheduler=scheduler if workers else None)
    return time.perf_counter() - start, reports


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="10,50,1000", help="robots per world, comma-separated")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    from distributed import LocalCluster

    start = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    print(f"LocalCluster of 2 worker processes: started in {time.perf_counter() - start:.1f} s (not in the table)")
    try:
        rows = []
        with tempfile.TemporaryDirectory() as tmp:
            for robots in (int(s) for s in args.sizes.split(",")):
                n_runs, steps = PLAN.get(robots, (8, 100))
                _, runs = load_sweep(sweep_file(Path(tmp), robots, n_runs, steps))
                walls = {name: [] for name, _, _ in MODES}
                reference = None
                for _ in range(args.repeats):
                    for name, workers, batch in MODES:
                        wall, reports = timed(runs, workers, batch, cluster.scheduler_address)
                        if reference is None:
                            reference = reports
                        assert reports == reference, f"{name}: reports differ from the serial ones"
                        walls[name].append(wall)
                work = sum(r["robots"] * r["steps"] for r in reference.values())
                for name, _, _ in MODES:
                    w = walls[name]
                    rows.append((robots, name, len(runs), steps, statistics.median(w), min(w), max(w), work))
    finally:
        cluster.close()
    print("\n| robots | mode | runs × steps | runs per minute | robot-steps per second (range) | vs serial |")
    print("|---:|---|---:|---:|---:|---:|")
    serial = {}
    for robots, name, n_runs, steps, median, low, high, work in rows:
        serial.setdefault(robots, median)
        print(f"| {robots} | {name} | {n_runs} × {steps} | {60 * n_runs / median:,.0f} | {work / median:,.0f} "
              f"({work / high:,.0f}–{work / low:,.0f}) | {serial[robots] / median:.1f}× |")


if __name__ == "__main__":
    main()
