"""Frames per second of the live window: the engine stepping AND the canvas drawing every frame.

    QT_QPA_PLATFORM=offscreen python benchmarks/bench_gui.py [--robots 1000,10000] [--frames 30]

A 1280×800 main window on the generated benchmark worlds (``robpath.engine.benchworld``), trails on, one engine
step per frame. Each frame is timed in two parts: the engine (``Simulation.step`` plus stamping the trails) and the
paint (feeding the robots item and a synchronous repaint of the canvas). The paint-only rate (robots moving, no
stepping) is what the window could draw with a faster engine; the benchmark worlds give every robot its own
target, so the last column shows the paint without the N target items.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


def measure(n_robots: int, frames: int, technique: str, trails: bool) -> dict:
    from PySide6.QtCore import QSettings
    from PySide6.QtWidgets import QApplication

    from robpath.engine.benchworld import bench_scenario
    from robpath.gui.main_window import MainWindow

    app = QApplication.instance() or QApplication([])
    settings = QSettings(os.devnull, QSettings.Format.IniFormat)
    window = MainWindow(bench_scenario(n_robots, technique=technique), settings=settings)
    window.resize(1280, 800)
    window.show()
    app.processEvents()
    window.view.fit_world()
    ctl = window.simulation
    ctl.set_trails(trails)
    t0 = time.perf_counter()
    ctl.start()
    ctl.timer.stop()               # frames are driven here, one by one, so that engine and paint can be timed
    build = time.perf_counter() - t0
    viewport = window.view.viewport()
    engine, paint = [], []
    for _ in range(frames):
        a = time.perf_counter()
        ctl._advance(1)
        b = time.perf_counter()
        ctl._frame()
        viewport.repaint()
        c = time.perf_counter()
        engine.append(b - a)
        paint.append(c - b)
    paint_only = []
    for k in range(frames):      # the robots move (a shifted view of the arrays), no engine step
        ctl.sim.pos = ctl.sim.pos + 0.01 * (1 if k % 2 else -1)
        a = time.perf_counter()
        ctl._frame()
        viewport.repaint()
        paint_only.append(time.perf_counter() - a)
    for item in window.scene.target_items():      # how much of the paint is the targets (one item each)
        item.setVisible(False)
    no_targets = []
    for k in range(frames):
        ctl.sim.pos = ctl.sim.pos + 0.01 * (1 if k % 2 else -1)
        a = time.perf_counter()
        ctl._frame()
        viewport.repaint()
        no_targets.append(time.perf_counter() - a)
    window.document.undo_stack.setClean()
    window.close()
    window.deleteLater()
    app.processEvents()
    e, p, q, t = (statistics.median(x) for x in (engine, paint, paint_only, no_targets))
    return {"robots": n_robots, "frames": frames, "build_s": build, "engine_ms": 1e3 * e, "paint_ms": 1e3 * p,
            "fps": 1.0 / (e + p), "paint_only_fps": 1.0 / q,
            "paint_no_targets_ms": 1e3 * t}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", default="1000,10000")
    parser.add_argument("--frames", type=int, default=30)
    parser.add_argument("--technique", default="modified-escape")
    parser.add_argument("--no-trails", action="store_true")
    args = parser.parse_args(argv)
    print(f"{'robots':>7}  {'fps':>7}  {'engine ms':>10}  {'paint ms':>9}  {'paint-only fps':>14}  "
          f"{'paint w/o targets ms':>20}  {'build s':>7}")
    for n in (int(x) for x in args.robots.split(",")):
        r = measure(n, args.frames, args.technique, not args.no_trails)
        print(f"{r['robots']:>7}  {r['fps']:>7.1f}  {r['engine_ms']:>10.2f}  {r['paint_ms']:>9.2f}  "
              f"{r['paint_only_fps']:>14.1f}  {r['paint_no_targets_ms']:>20.2f}  {r['build_s']:>7.2f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
