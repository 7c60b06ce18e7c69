"""Engine throughput on generated worlds: the numbers behind ``robpath bench``."""

from __future__ import annotations

import gc
import time
import tracemalloc

import numpy as np

from robpath.engine.benchworld import bench_scenario
from robpath.engine.simulation import Simulation

WARMUP_STEPS = 3


def bench_engine(n_robots: int, steps: int, technique: str = "modified-escape", conflicts: bool = True,
                 seed: int = 0) -> dict:
    """Build the world, then time ``steps`` engine steps. Returns milliseconds per step (median and mean), the
    build time [s] and the engine state's memory per robot [bytes] (what the Simulation keeps after building)."""
    scenario = bench_scenario(n_robots, seed=seed, technique=technique, conflicts=conflicts)
    gc.collect()
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    t0 = time.perf_counter()
    sim = Simulation(scenario)
    build = time.perf_counter() - t0
    for _ in range(WARMUP_STEPS):
        sim.step()
    gc.collect()
    state_bytes = tracemalloc.get_traced_memory()[0] - before
    tracemalloc.stop()
    times = []
    for _ in range(steps):
        t = time.perf_counter()
        sim.step()
        times.append(time.perf_counter() - t)
    ms = np.array(times) * 1e3
    return {"robots": n_robots, "technique": technique, "conflicts": conflicts, "steps": steps,
            "ms_per_step_median": round(float(np.median(ms)), 3), "ms_per_step_mean": round(float(ms.mean()), 3),
            "build_s": round(build, 3), "state_bytes_per_robot": round(state_bytes / n_robots, 1),
            "real_time_factor": round(sim.dt / (float(np.median(ms)) / 1e3), 1)}
