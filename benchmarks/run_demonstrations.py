"""Run every bundled demonstration headless with its own technique and print a markdown table of the outcomes.

The demonstrations are the paper's figures as scenarios (Figs. 1, 3, 4, 6–7, 8–9, 10–11), the moving-obstacle
scene and every ``scenarios/conflict_*.yaml``. Fig. 1 runs twice: with its own technique (classic, where it is
meant to be trapped) and with ``modified``. Columns: scenario, technique, robots, arrived, steps, simulated
time, collisions (robot–obstacle / robot–robot), minimum clearance (obstacle / robot) and wall time.

    python benchmarks/run_demonstrations.py [--only NAME ...]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robpath.engine.report import format_clearance, run_to_end  # noqa: E402
from robpath.engine.simulation import Simulation  # noqa: E402
from robpath.io import load_scenario  # noqa: E402

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

# (scenario file stem, technique or None for the file's own)
RUNS = [
    ("fig1_classic_trap", None),
    ("fig1_classic_trap", "modified"),
    ("fig3_three_obstacles", None),
    ("fig4_four_obstacles", None),
    ("fig6_u_enclosure", None),
    ("dead_ends", None),
    ("fig10_thousand_robots", None),
    ("moving_obstacles", None),
]


def demonstration_runs() -> list[tuple[str, str | None]]:
    """Every run of the table: the fixed list, then the conflict scenarios found on disk."""
    return RUNS + [(p.stem, None) for p in sorted(SCENARIOS.glob("conflict_*.yaml"))]


def run_one(name: str, technique: str | None) -> dict:
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    sim = Simulation(scenario, technique=technique)
    wall = run_to_end(sim, scenario.sim.max_steps)
    m = sim.metrics
    return {"scenario": name, "technique": sim.technique_name, "robots": sim.n_robots,
            "arrived": int(sim.arrived.sum()), "steps": sim.step_count, "sim_time": sim.time,
            "robot_obstacle": int(m.robot_obstacle), "robot_robot": int(m.robot_robot),
            "clear_obstacle": float(m.min_obstacle_clearance), "clear_robot": float(m.min_robot_clearance),
            "wall": wall, "budget": scenario.sim.max_steps}


def table(rows: list[dict]) -> str:
    head = ("| scenario | technique | robots | arrived | steps | simulated time [s] | collisions obstacle / robot "
            "| min clearance obstacle / robot [m] | wall time [s] |")
    lines = [head, "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['scenario']} | {r['technique']} | {r['robots']} | {r['arrived']} | {r['steps']} "
                     f"| {r['sim_time']:.2f} | {r['robot_obstacle']} / {r['robot_robot']} "
                     f"| {format_clearance(r['clear_obstacle'])} / {format_clearance(r['clear_robot'])} "
                     f"| {r['wall']:.1f} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="*", default=None, metavar="NAME", help="scenario stems to run")
    args = parser.parse_args(argv)
    runs = [r for r in demonstration_runs() if args.only is None or r[0] in args.only]
    rows = []
    for name, technique in runs:
        rows.append(run_one(name, technique))
        print(f"{name} ({rows[-1]['technique']}): {rows[-1]['arrived']}/{rows[-1]['robots']} arrived",
              file=sys.stderr, flush=True)
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
