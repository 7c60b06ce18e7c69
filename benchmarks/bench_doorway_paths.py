"""Where the doorway's robots walk: the mean path over the straight line, split by where and how it was walked.

    python benchmarks/bench_doorway_paths.py                    # the crowd table's doorway-24
    python benchmarks/bench_doorway_paths.py --spacing 8        # targets 8 m apart: spaced, not packed
    python benchmarks/bench_doorway_paths.py --one-way          # the left group alone, nobody coming the other way
    python benchmarks/bench_doorway_paths.py --door 9 --per-side 14 --technique wavefront

The run is ``crowdbench.run_robpath``'s, and so is the mean path (robots home, up to arrival). Each step's
displacement is put to the robot's state at the end of that step: the escape layer's mode, the Petri net's place
(a record's winner and loser apart), and how far the robot is from the dividing wall. The parts of each split add
up to the mean path.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

import numpy as np

from robpath.engine.conflicts import Place
from robpath.engine.crowdbench import SPACING, doorway_world, first_home, run_robpath
from robpath.engine.techniques import technique_names

BANDS = (0.0, 3.0, 6.0, 8.0, 12.0, np.inf)     # [m] from the dividing wall's centre line
PLACES = ("P1", "P2 moving", "P3 conflict", "P4 winner", "P5 checking", "P6 waiting", "P4 loser")


def breakdown(per_side: int, door: float, spacing: float, technique: str | None, one_way: bool = False) -> dict:
    world = doorway_world(per_side, door, spacing)
    scenario = world.scenario if technique is None else replace(world.scenario, technique=technique)
    if one_way:                         # the left group's robots come first, each with its own target
        scenario = replace(scenario, robots=scenario.robots[:per_side], targets=scenario.targets[:per_side])
    modes, places = [], []

    def record(sim) -> None:
        modes.append(sim.mode.copy())
        net = sim.conflicts
        if net is None:                                           # the net turned off: everyone moves (P2)
            places.append(np.ones(len(sim.pos), np.int8))
            return
        loser = (net.place == Place.TASK4_NEGOTIATING) & ~net.winner     # P4 holds both robots of a record
        places.append(np.where(loser, len(PLACES) - 1, net.place))

    run = run_robpath(scenario, on_step=record)
    track = run["_track"]
    goal = np.array([t.position for t in scenario.targets])
    straight = np.hypot(*(goal - track[0]).T)
    first = first_home(track, goal, np.array([t.radius for t in scenario.targets]))
    rows = np.flatnonzero((first >= 0) & (straight > 0))
    steps = np.hypot(*np.diff(track, axis=0).transpose(2, 0, 1))                # (T, N)
    steps[np.arange(len(steps))[:, None] >= first[None, :]] = 0.0              # nothing after arrival
    share = steps[:, rows] / straight[rows]                                     # (T, R)
    mid = scenario.world.width / 2
    off_wall = np.abs((track[1:, rows, 0] + track[:-1, rows, 0]) / 2 - mid)

    def split(label: np.ndarray, names) -> dict:
        return {name: float(np.where(label == k, share, 0.0).sum(axis=0).mean()) for k, name in enumerate(names)}

    band = np.digitize(off_wall, BANDS[1:-1])
    bands = [f"{lo:g}-{hi:g} m" for lo, hi in zip(BANDS[:-1], BANDS[1:])]
    name = world.name + (", the left group alone" if one_way else "")
    return {"world": name, "spacing": spacing, "door": door, "arrived": run["arrived"], "robots": run["robots"],
            "last_arrival_s": run["last_arrival_s"], "path": run["path_ratio_mean"],
            "by mode": split(np.array(modes)[:, rows], ("descending", "wall following", "random walk")),
            "by place": split(np.array(places)[:, rows], PLACES),
            "by distance from the dividing wall": split(band, bands)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--per-side", type=int, default=12)
    p.add_argument("--door", type=float, default=10.0, help="door width [m]")
    p.add_argument("--spacing", type=float, default=SPACING, help="lattice spacing of starts and targets [m]")
    p.add_argument("--technique", choices=technique_names(), help="instead of the world's modified-escape")
    p.add_argument("--one-way", action="store_true", help="only the left group, bound for the right side")
    a = p.parse_args()
    out = breakdown(a.per_side, a.door, a.spacing, a.technique, a.one_way)
    print(f"{out['world']}, targets {out['spacing']:g} m apart, door {out['door']:g} m: "
          f"{out['arrived']}/{out['robots']} home, last {out['last_arrival_s']} s, mean path {out['path']}")
    for key in ("by mode", "by place", "by distance from the dividing wall"):
        print(f"  {key}: " + ", ".join(f"{name} {value:.2f}" for name, value in out[key].items()))


if __name__ == "__main__":
    main()
