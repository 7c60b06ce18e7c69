"""Crowds: RobPath (defaults: modified-escape, Petri net on) and ORCA on the same generated crowd worlds.

    python benchmarks/bench_crowds.py                  # every world, RobPath and ORCA, a table
    python benchmarks/bench_crowds.py --quick --json   # the small worlds only, as JSON
    python benchmarks/bench_crowds.py --worlds circle-50,doorway-24 --no-orca
    python benchmarks/bench_crowds.py --variants --no-orca     # other seeds and sizes of the random swaps and doorway
    python benchmarks/bench_crowds.py --technique wavefront    # RobPath with another technique (--no-conflicts: net off)
    python benchmarks/bench_crowds.py --plot docs/img/crowd_circle.png --worlds circle-100   # trajectories

The same as ``robpath bench --crowds``. Each run stops when every robot is home or at ten times the longest
straight-line time; both are measured from the recorded positions (``robpath.engine.crowdbench.measure``).
"""

from __future__ import annotations

import argparse
import json

from robpath.engine.crowdbench import crowd_table, crowd_variants, crowd_worlds, run_crowds, run_orca, run_robpath
from robpath.engine.techniques import technique_names


def plot_trajectories(world, path: str, orca: bool = True) -> None:
    """RobPath's (and ORCA's) trajectories in one world side by side, drawn from the recorded positions."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from robpath.io.atomic import atomic_write

    runs = [("RobPath (modified-escape, Petri net on)", run_robpath(world.scenario))]
    if orca:
        runs.append(("ORCA (RVO2)", run_orca(world.scenario)))
    fig, axes = plt.subplots(1, len(runs), figsize=(6 * len(runs), 6), squeeze=False)
    colours = plt.cm.hsv(np.linspace(0, 1, world.scenario.robots.__len__(), endpoint=False))
    for ax, (title, r) in zip(axes[0], runs):
        track = r.pop("_track")
        for k in range(track.shape[1]):
            ax.plot(track[:, k, 0], track[:, k, 1], lw=0.6, color=colours[k])
        ax.plot(track[0, :, 0], track[0, :, 1], "k.", ms=2)
        last = "—" if r["last_arrival_s"] is None else f"{r['last_arrival_s']:.0f} s"
        ax.set_title(f"{title}\n{r['arrived']}/{r['robots']} home, last {last}, {r['contacts']} contacts, "
                     f"path {r['path_ratio_mean']:.2f}× straight", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    fig.suptitle(world.summary)
    fig.tight_layout()
    atomic_write(path, lambda f: fig.savefig(f, format=path.rsplit(".", 1)[-1], dpi=80), binary=True)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worlds", default=None, help="comma-separated world names (default: all)")
    p.add_argument("--quick", action="store_true", help="leave out the 250-robot circle")
    p.add_argument("--variants", action="store_true",
                   help="instead: the random swaps at eight more seeds and four neighbours of the doorway")
    p.add_argument("--no-orca", action="store_true")
    p.add_argument("--technique", default=None, choices=technique_names(),
                   help="RobPath's technique (default: the worlds' modified-escape)")
    p.add_argument("--no-conflicts", action="store_true", help="RobPath with the Petri net off")
    p.add_argument("--json", action="store_true")
    p.add_argument("--plot", metavar="FILE", help="instead: draw the first world's trajectories into FILE")
    args = p.parse_args()
    names = [w for w in args.worlds.split(",") if w] if args.worlds else None
    if args.variants:
        names = [w.name for w in crowd_variants()]
    if args.plot:
        world = {w.name: w for w in crowd_worlds(True)}[names[0] if names else "circle-100"]
        plot_trajectories(world, args.plot, orca=not args.no_orca)
        return
    rows = run_crowds(names, full=not args.quick, orca=not args.no_orca, technique=args.technique,
                      conflicts=False if args.no_conflicts else None)
    print(json.dumps(rows, indent=2) if args.json else crowd_table(rows))


if __name__ == "__main__":
    main()
