"""Frames per second of the live window: the engine stepping AND the canvas drawing every frame.

    QT_QPA_PLATFORM=offscreen python benchmarks/bench_gui.py [--robots 1000,10000] [--frames 30]

A 1280×800 main window on the generated benchmark worlds (``robpath.engine.benchworld``), trails on, one engine
step per frame. Each frame is timed in two parts: the engine (``Simulation.step`` plus stamping the trails) and the
paint (feeding the robots item and a synchronous repaint of the canvas: Qt, background, trails, targets, robots,
legend). Of the paint, "robots ms" is the robots item alone (its ``paint`` into an image of the canvas's size) and
"targets ms" what hiding the targets saves (the benchmark worlds give every robot its own target). The paint-only
rate (robots moving, no stepping) is what the window could draw with a faster engine.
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
    robots = robots_paint_times(window, frames)
    targets = [window.scene.target_items(), getattr(window.scene, "targets_item", None)]
    for item in targets[0] + targets[1:]:       # how much of the paint is the targets
        if item is not None:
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
    e, p, q, t, r = (statistics.median(x) for x in (engine, paint, paint_only, no_targets, robots))
    return {"robots": n_robots, "frames": frames, "build_s": build, "engine_ms": 1e3 * e, "paint_ms": 1e3 * p,
            "fps": 1.0 / (e + p), "paint_only_fps": 1.0 / q, "robots_ms": 1e3 * r, "targets_ms": 1e3 * (q - t)}


def robots_paint_times(window, frames: int) -> list[float]:
    """Seconds per call of the robots item's own paint, into an image of the viewport's size and transform."""
    from PySide6.QtGui import QImage, QPainter
    from PySide6.QtWidgets import QStyleOptionGraphicsItem

    viewport = window.view.viewport()
    image = QImage(viewport.size(), QImage.Format.Format_ARGB32_Premultiplied)
    item, option = window.scene.robots_item, QStyleOptionGraphicsItem()
    times = []
    painter = QPainter(image)
    painter.setRenderHints(window.view.renderHints())
    painter.setTransform(window.view.viewportTransform())
    for _ in range(frames):
        a = time.perf_counter()
        item.paint(painter, option)
        times.append(time.perf_counter() - a)
    painter.end()
    return times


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
        r = measure(n, args.frames, args.technique, not args.no_trails)
        print(f"{r['robots']:>7}  {r['fps']:>7.1f}  {r['engine_ms']:>10.2f}  {r['paint_ms']:>9.2f}  "
              f"{r['robots_ms']:>10.2f}  {r['targets_ms']:>10.2f}  {r['paint_only_fps']:>14.1f}  "
              f"{r['build_s']:>7.2f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
