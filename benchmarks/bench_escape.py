"""Dead-end escape benchmark: ``modified`` against ``modified-escape`` over seeded random U-shaped dead ends.

For every technique it runs the same scenes (``robpath.engine.deadends``) and prints the success rate, the
number of robot–obstacle collisions, the median steps to arrival and the path length against the shortest path
of a disc robot (median and 90th percentile of the ratio, over the arrived robots). The scenes are packed side by
side into one simulation (one robot per scene, far apart), so a run is one vectorised step loop.

    python benchmarks/bench_escape.py [--scenes 240] [--first-seed 0]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robpath.engine.deadends import STEP_BUDGET, dead_end, packed, shortest_path_length  # noqa: E402
from robpath.engine.simulation import Simulation  # noqa: E402

TECHNIQUES = ("modified", "modified-escape")


def run(scenes, technique: str, max_steps: int = STEP_BUDGET) -> dict:
    """Run every scene with ``technique``; returns per-scene arrays (arrived, steps, path, collided) and totals."""
    sim = Simulation(packed(scenes, technique))
    for _ in range(max_steps):
        sim.step()
        if sim.all_arrived:
            break
    collided = np.zeros(sim.n_robots, bool)
    collided[[e.robot for e in sim.events if e.kind == "collided"]] = True
    return {"arrived": sim.arrived.copy(), "steps": sim.arrival_step.copy(), "path": sim.path_length.copy(),
            "collided": collided, "robot_obstacle": sim.metrics.robot_obstacle,
            "min_clearance": sim.metrics.min_obstacle_clearance}


def shortest_paths(scenes) -> np.ndarray:
    """(S,) shortest path length [m] of each scene's robot to its arrival disc."""
    out = []
    for scene in scenes:
        sc = scene.scenario
        (robot,), (target,) = sc.robots, sc.targets
        out.append(shortest_path_length(sc, robot.position, target.position, 0.25, target.radius))
    return np.array(out)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=240)
    parser.add_argument("--first-seed", type=int, default=0)
    args = parser.parse_args(argv)
    scenes = [dead_end(seed) for seed in range(args.first_seed, args.first_seed + args.scenes)]
    best = shortest_paths(scenes)
    print(f"{args.scenes} dead ends (seeds {args.first_seed}..{args.first_seed + args.scenes - 1}), "
          f"budget {STEP_BUDGET} steps of {scenes[0].scenario.sim.dt} s; shortest path median {np.median(best):.2f} m")
    header = (f"{'technique':<16} {'success':>8} {'collisions':>10} {'min clear [m]':>13} {'median steps':>12} "
              f"{'path/shortest median':>20} {'p90':>6} {'wall [s]':>8}")
    print(header)
    print("-" * len(header))
    for technique in TECHNIQUES:
        t0 = time.perf_counter()
        r = run(scenes, technique)
        wall = time.perf_counter() - t0
        ok = r["arrived"]
        rate = ok.mean()
        steps = f"{np.median(r['steps'][ok]):.0f}" if ok.any() else "—"
        ratio = r["path"][ok] / best[ok]
        med = f"{np.median(ratio):.2f}" if ok.any() else "—"
        p90 = f"{np.percentile(ratio, 90):.2f}" if ok.any() else "—"
        print(f"{technique:<16} {rate:>7.1%} {r['robot_obstacle']:>10d} {r['min_clearance']:>13.3f} {steps:>12} "
              f"{med:>20} {p90:>6} {wall:>8.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
