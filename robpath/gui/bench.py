"""Frames per second of the live window: the engine stepping AND the canvas drawing every frame.

A 1280×800 main window on a generated benchmark world (``robpath.engine.benchworld``), trails on, one engine step
per frame. Each frame is timed in two parts: the engine (``Simulation.step`` plus stamping the trails) and the
paint (feeding the robots item and a synchronous repaint of the canvas: Qt, background, trails, targets, robots,
legend). Of the paint, "robots ms" is the robots item alone (its ``paint`` into an image of the canvas's size) and
"targets ms" what hiding the targets saves (the benchmark worlds give every robot its own target). The paint-only
rate (robots moving, no stepping) is what the window could draw with a faster engine. Run it on the offscreen
platform (QT_QPA_PLATFORM=offscreen), so that no window manager or screen refresh is measured.
"""

from __future__ import annotations

import os
import statistics
import sys
import time

from PySide6.QtCore import QSettings, qInstallMessageHandler
from PySide6.QtGui import QImage, QPainter
from PySide6.QtWidgets import QApplication, QStyleOptionGraphicsItem

from robpath.engine.benchworld import bench_scenario
from robpath.gui.main_window import MainWindow


def bench_live_window(n_robots: int, frames: int = 30, technique: str = "modified-escape", trails: bool = True
                      ) -> dict:
    """Median engine and paint milliseconds per frame, frames per second and the rest, for ``n_robots``."""
    previous = qInstallMessageHandler(_quiet_offscreen_notes)
    try:
        return _measure(n_robots, frames, technique, trails)
    finally:
        qInstallMessageHandler(previous)


def _quiet_offscreen_notes(mode, context, message: str) -> None:
    """Qt's message handler while measuring: the offscreen platform says on every window that it cannot pass
    size hints on, which is noise in a benchmark's output; everything else goes to stderr as usual."""
    if "propagateSizeHints" not in message:
        print(message, file=sys.stderr)


def _measure(n_robots: int, frames: int, technique: str, trails: bool) -> dict:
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
        ctl.advance(1)
        b = time.perf_counter()
        ctl.redraw()
        viewport.repaint()
        c = time.perf_counter()
        engine.append(b - a)
        paint.append(c - b)
    paint_only = []
    for k in range(frames):      # the robots move (a shifted view of the arrays), no engine step
        ctl.sim.observe(ctl.sim.pos + 0.01 * (1 if k % 2 else -1), ctl.sim.heading)
        a = time.perf_counter()
        ctl.redraw()
        viewport.repaint()
        paint_only.append(time.perf_counter() - a)
    robots = robots_paint_times(window, frames)
    targets = [window.scene.target_items(), getattr(window.scene, "targets_item", None)]
    for item in targets[0] + targets[1:]:       # how much of the paint is the targets
        if item is not None:
            item.setVisible(False)
    no_targets = []
    for k in range(frames):
        ctl.sim.observe(ctl.sim.pos + 0.01 * (1 if k % 2 else -1), ctl.sim.heading)
        a = time.perf_counter()
        ctl.redraw()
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
