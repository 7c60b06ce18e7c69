"""Print a digest of every bundled scenario's trajectory, to check that a refactoring changes no result.

    python tools/trajectory_digest.py [--steps N] > before.txt   # on the old code
    python tools/trajectory_digest.py [--steps N] > after.txt    # on the new code
    diff before.txt after.txt                                     # empty: identical bit for bit

Each line is the scenario, the technique, the steps run and a SHA-256 of the positions, headings, places and
modes after every step, so a difference anywhere in the run shows.
"""

from __future__ import annotations

import argparse
import hashlib
from importlib.resources import files

import numpy as np

import robpath


def digest(path, technique: str | None, steps: int) -> str:
    scenario = robpath.load_scenario(path)
    sim = robpath.Simulation(scenario, technique=technique, seed=0)
    h = hashlib.sha256()
    for _ in range(steps):
        if sim.all_arrived:
            break
        sim.step()
        for array in (sim.pos, sim.heading, sim.place, sim.mode):
            h.update(np.ascontiguousarray(array).tobytes())
    return f"{sim.step_count:6d} {h.hexdigest()[:16]}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400, help="steps per scenario at most (default 400)")
    parser.add_argument("--techniques", default="scenario,classic,modified,modified-escape,wavefront",
                        help="comma-separated; 'scenario' is the file's own technique")
    args = parser.parse_args()
    scenarios = sorted(p for p in files("robpath.scenarios").iterdir() if p.name.endswith(".yaml"))
    for path in scenarios:
        for technique in args.techniques.split(","):
            name = None if technique == "scenario" else technique
            if path.name == "fig10_thousand_robots.yaml" and name not in (None, "modified-escape"):
                continue   # 1,000 robots: the file's own technique is enough
            print(f"{path.name:28s} {technique:16s} {digest(path, name, args.steps)}", flush=True)


if __name__ == "__main__":
    main()
