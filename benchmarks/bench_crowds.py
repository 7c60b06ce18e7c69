"""Crowds: RobPath (defaults: modified-escape, Petri net on) and ORCA on the same generated crowd worlds.

    python benchmarks/bench_crowds.py                  # every world, RobPath and ORCA, a table
    python benchmarks/bench_crowds.py --quick --json   # the small worlds only, as JSON
    python benchmarks/bench_crowds.py --worlds circle-50,doorway-24 --no-orca

The same as ``robpath bench --crowds``. Each run stops when every robot is home or at ten times the longest
straight-line time; both are measured from the recorded positions (``robpath.engine.crowdbench.measure``).
"""

from __future__ import annotations

import argparse
import json

from robpath.engine.crowdbench import crowd_table, run_crowds


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worlds", default=None, help="comma-separated world names (default: all)")
    p.add_argument("--quick", action="store_true", help="leave out the 250-robot circle")
    p.add_argument("--no-orca", action="store_true")
    p.add_argument("--json", action="store_true")
    args = p.parse_args()
    names = [w for w in args.worlds.split(",") if w] if args.worlds else None
    rows = run_crowds(names, full=not args.quick, orca=not args.no_orca)
    print(json.dumps(rows, indent=2) if args.json else crowd_table(rows))


if __name__ == "__main__":
    main()
