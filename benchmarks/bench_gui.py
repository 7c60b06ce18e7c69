"""Frames per second of the live window: the engine stepping AND the canvas drawing every frame.

    QT_QPA_PLATFORM=offscreen python benchmarks/bench_gui.py [--robots 1000,10000] [--frames 30]

What each column means: see ``robpath.gui.bench``. ``robpath bench --gui`` measures the same.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from robpath.gui.bench import bench_live_window  # noqa: E402  (after choosing the Qt platform)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", default="1000,10000")
    parser.add_argument("--frames", type=int, default=30)
    parser.add_argument("--technique", default="modified-escape")
    parser.add_argument("--no-trails", action="store_true")
    args = parser.parse_args(argv)
    print(f"{'robots':>7}  {'fps':>7}  {'engine ms':>10}  {'paint ms':>9}  {'robots ms':>10}  {'targets ms':>10}  "
          f"{'paint-only fps':>14}  {'build s':>7}")
    for n in (int(x) for x in args.robots.split(",")):
        r = bench_live_window(n, args.frames, args.technique, not args.no_trails)
        print(f"{r['robots']:>7}  {r['fps']:>7.1f}  {r['engine_ms']:>10.2f}  {r['paint_ms']:>9.2f}  "
              f"{r['robots_ms']:>10.2f}  {r['targets_ms']:>10.2f}  {r['paint_only_fps']:>14.1f}  "
              f"{r['build_s']:>7.2f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
