"""Frames per second of the running window with the Live Charts dock hidden and shown, alternately.

    QT_QPA_PLATFORM=offscreen python benchmarks/bench_charts.py [--robots 1000] [--seconds 3] [--rounds 3]

The window runs on its own timer (engine steps, canvas, dock and all), as a user sees it; each round measures
``seconds`` of wall time with the dock hidden, then as long with it shown. Prints the median and range of each.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from dataclasses import replace

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtCore import QEventLoop, QSettings, QTimer  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from robpath.engine.benchworld import bench_scenario  # noqa: E402
from robpath.gui.main_window import MainWindow  # noqa: E402


def frames_per_second(app, window, seconds: float) -> float:
    ctl = window.simulation
    loop = QEventLoop()
    start_ticks, began = ctl.tick_count, time.perf_counter()
    QTimer.singleShot(int(1000 * seconds), loop.quit)
    loop.exec()
    if not ctl.running:
        raise SystemExit("the run ended while measuring; use a larger world (--robots) or fewer --seconds")
    return (ctl.tick_count - start_ticks) / (time.perf_counter() - began)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=1000)
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args(argv)
    app = QApplication.instance() or QApplication([])
    world = bench_scenario(args.robots)
    world = world.with_(sim=replace(world.sim, max_steps=10**9))     # no step budget ends the run while measuring
    window = MainWindow(world, settings=QSettings(os.devnull, QSettings.Format.IniFormat))
    window.resize(1280, 800)
    window.show()
    app.processEvents()
    window.view.fit_world()
    window.simulation.timer.setInterval(0)      # as fast as it can: the 15 ms tick would cap both at ~66 fps
    window.simulation.start()
    hidden, shown = [], []
    for _ in range(args.rounds):
        window.charts.hide()
        hidden.append(frames_per_second(app, window, args.seconds))
        window.charts.show()
        shown.append(frames_per_second(app, window, args.seconds))
    window.simulation.pause()
    charts = window.charts
    while len(charts.history) < charts.history.capacity:       # a full buffer: the dearest redraw there is
        charts.history.append(charts.history.rows[len(charts.history) - 1] + 0.05)
    redraw = []
    for _ in range(20):
        a = time.perf_counter()
        charts.redraw()
        charts.graphics.viewport().repaint()
        redraw.append(time.perf_counter() - a)
    window.document.undo_stack.setClean()
    window.close()
    print("per round, hidden / shown:", " ".join(f"{h:.1f}/{s:.1f}" for h, s in zip(hidden, shown)))
    for name, values in (("dock hidden", hidden), ("dock shown", shown)):
        print(f"{name}: {statistics.median(values):.1f} fps (range {min(values):.1f}–{max(values):.1f}) "
              f"over {args.rounds} × {args.seconds:g} s, {args.robots} robots; redraws {window.charts.redraws}")
    print(f"one redraw of a full history ({charts.history.capacity} rows, 5 curves) and its paint: "
          f"{1e3 * statistics.median(redraw):.1f} ms median; at most 4 a second")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
