"""The conflict scenarios with the Petri net on and off, and the net's share of a step at 1,000 robots.

Part 1 runs every ``scenarios/conflict_*.yaml`` through the real Simulation until every robot has arrived or
the file's ``sim.max_steps`` are spent, once with the net on and once with ``conflicts.enabled: false``, and
prints: arrivals, the time of the last arrival [s of simulated time], the minimum rim-to-rim separation of
any two robots [m], negotiations (T3 firings), waits (T7 firings), swaps (T4') and timeouts.

Part 2 steps 1,000 random robots (80 × 80 m, four obstacles, nine targets) and times
``sim.conflicts.update`` by wrapping it, against the whole ``sim.step``. Run from the repository root:

    python benchmarks/bench_conflict_scenarios.py [--steps 150] [--robots 1000]
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robpath.engine.benchworld import crowd_scenario  # noqa: E402
from robpath.engine.simulation import Simulation  # noqa: E402
from robpath.io import load_scenario  # noqa: E402

NAMES = ["conflict_head_on", "conflict_crossing", "conflict_three_way", "conflict_corridor", "conflict_ring"]
WARMUP = 10  # steps of part 2 not timed


def run_scenario(name: str, enabled: bool) -> dict:
    sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
    sc = sc.with_(conflicts=replace(sc.conflicts, enabled=enabled))
    sim = Simulation(sc)
    start = time.perf_counter()
    for _ in range(sc.sim.max_steps):
        if sim.all_arrived:
            break
        sim.step()
    sim.measure()
    wall = time.perf_counter() - start
    c = sim.conflicts.counters if sim.conflicts is not None else {}
    last = int(sim.arrival_step[sim.arrived].max()) if sim.arrived.any() else -1
    return {"name": name.removeprefix("conflict_"), "net": "on" if enabled else "off",
            "arrived": f"{int(sim.arrived.sum())}/{sim.n_robots}",
            "last_arrival": last * sim.dt if last >= 0 else float("nan"),
            "min_sep": sim.metrics.min_robot_clearance,
            "collisions": sim.metrics.robot_robot + sim.metrics.robot_obstacle,
            "negotiated": c.get("negotiated", "-"), "waits": c.get("waits", "-"),
            "swaps": c.get("swaps", "-"), "timeouts": c.get("timeouts", "-"),
            "steps": sim.step_count, "wall": wall}


def net_cost(n: int, steps: int) -> dict:
    sim = Simulation(crowd_scenario(n))
    net = sim.conflicts
    update = net.update
    spent: list[float] = []

    def timed_update(*args, **kwargs):
        t0 = time.perf_counter()
        update(*args, **kwargs)
        spent.append(time.perf_counter() - t0)

    net.update = timed_update  # an instance attribute shadows the method for this one net
    step_times, update_times = [], []
    for k in range(WARMUP + steps):
        spent.clear()
        t0 = time.perf_counter()
        sim.step()
        elapsed = time.perf_counter() - t0
        if k >= WARMUP:
            step_times.append(elapsed)
            update_times.append(sum(spent))
    s = np.array(step_times) * 1e3
    u = np.array(update_times) * 1e3
    return {"robots": sim.n_robots, "steps": steps, "step_median": float(np.median(s)), "step_mean": float(s.mean()),
            "net_median": float(np.median(u)), "net_mean": float(u.mean()), "share": float(u.sum() / s.sum()),
            "records": net.n_records, "negotiated": net.counters["negotiated"], "waits": net.counters["waits"]}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=150, help="timed steps of part 2 (default 150)")
    parser.add_argument("--robots", type=int, default=1000, help="robots of part 2 (default 1000)")
    args = parser.parse_args(argv)

    header = (f"{'scenario':<10} {'net':<3} {'arrived':>7} {'last arrival [s]':>16} {'min sep [m]':>11} "
              f"{'collisions':>10} {'negotiated':>10} {'waits':>5} {'swaps':>5} {'timeouts':>8} {'steps':>6} "
              f"{'wall [s]':>8}")
    print(header)
    print("-" * len(header))
    for name in NAMES:
        for enabled in (True, False):
            r = run_scenario(name, enabled)
            print(f"{r['name']:<10} {r['net']:<3} {r['arrived']:>7} {r['last_arrival']:>16.2f} {r['min_sep']:>11.3f} "
                  f"{r['collisions']:>10} {r['negotiated']!s:>10} {r['waits']!s:>5} {r['swaps']!s:>5} "
                  f"{r['timeouts']!s:>8} {r['steps']:>6} {r['wall']:>8.2f}")

    r = net_cost(args.robots, args.steps)
    print()
    print(f"per-step cost of the net at {r['robots']} robots ({r['steps']} steps after {WARMUP} warm-up):")
    print(f"  whole step   median {r['step_median']:7.2f} ms   mean {r['step_mean']:7.2f} ms")
    print(f"  net update   median {r['net_median']:7.2f} ms   mean {r['net_mean']:7.2f} ms   "
          f"({100 * r['share']:.1f} % of the step)")
    print(f"  (net load at the end: {r['records']} records; {r['negotiated']} negotiations, {r['waits']} waits)")


if __name__ == "__main__":
    main()
