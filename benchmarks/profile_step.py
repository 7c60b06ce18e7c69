"""Where the time of one engine step goes, on the benchmark world of ``robpath bench``.

    python benchmarks/profile_step.py --robots 100000 --steps 10

Wraps the step's parts in timers (a handful of calls per step, so the timers cost nothing measurable) and prints
each part's milliseconds per step and share of the step. Parts nest: "sense" contains "robot pairs" and
"obstacle pairs"; "plan" contains sense, contacts, forces, the Petri net and the technique.
"""

from __future__ import annotations

import argparse
import functools
import time

from robpath.engine import conflicts, geometry, simulation
from robpath.engine.benchworld import bench_scenario
from robpath.engine.techniques import escape

# (class, method, label), outermost first
PARTS = [
    (simulation.Simulation, "step", "step"),
    (simulation.Simulation, "plan", "plan (sense, forces, net, technique, steering)"),
    (simulation.Simulation, "_sense", "  sense: neighbours, clearances"),
    (simulation.Simulation, "_robot_pairs", "    robot pairs (Verlet list, KD-tree)"),
    (geometry.ObstacleIndex, "pairs", "    obstacle pairs (nearest points, inside test)"),
    (simulation.Simulation, "_record_contacts", "  contacts into the metrics"),
    (simulation.Simulation, "_forces", "  forces (attraction, repulsion sums)"),
    (conflicts.ConflictNet, "update", "  Petri net update"),
    (escape.ModifiedEscape, "steer_force", "  technique (escape layer)"),
    (simulation.Simulation, "_context", "  step context (nearest obstacle per robot)"),
    (simulation.Simulation, "advance", "advance (integrate, arrivals, progress)"),
]


def profile(n_robots: int, steps: int) -> list[tuple[str, float]]:
    """(label, ms per step) of every part, timed over ``steps`` steps after 3 untimed ones."""
    spent: dict[str, float] = {}
    originals = []
    for cls, name, label in PARTS:
        method = getattr(cls, name)
        originals.append((cls, name, method))

        @functools.wraps(method)
        def timed(*args, _method=method, _label=label, **kwargs):
            t0 = time.perf_counter()
            try:
                return _method(*args, **kwargs)
            finally:
                spent[_label] = spent.get(_label, 0.0) + time.perf_counter() - t0
        setattr(cls, name, timed)
    try:
        sim = simulation.Simulation(bench_scenario(n_robots))
        for _ in range(3):
            sim.step()
        spent.clear()
        for _ in range(steps):
            sim.step()
    finally:
        for cls, name, method in originals:
            setattr(cls, name, method)
    return [(label, spent.get(label, 0.0) / steps * 1e3) for _, _, label in PARTS]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=100_000)
    parser.add_argument("--steps", type=int, default=10)
    args = parser.parse_args()
    rows = profile(args.robots, args.steps)
    total = rows[0][1]
    print(f"{args.robots} robots, {args.steps} steps, modified-escape with the Petri net")
    for label, ms in rows:
        print(f"{label:50s} {ms:9.2f} ms  {100 * ms / total:5.1f} %")


if __name__ == "__main__":
    main()
