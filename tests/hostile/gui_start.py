"""The child of test_gui_worlds: open a scenario in the window, press Start, and report how long the first
steps took and the longest turn of the event loop (a freeze shows there). ``python gui_start.py SCENARIO``."""

from __future__ import annotations

import json
import sys
import tempfile
import time

from ceiling import own_peak_mb
from PySide6.QtCore import QSettings
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QApplication

STEPS = 10


def main(path: str) -> None:
    app = QApplication([])
    from robpath.gui import MainWindow
    from robpath.io import load_scenario

    with tempfile.TemporaryDirectory() as folder:
        window = MainWindow(settings=QSettings(f"{folder}/settings.ini", QSettings.Format.IniFormat))
        window.resize(1100, 760)
        window.show()
        window.document.reset(load_scenario(path))
        window.view.fit_world()
        app.processEvents()
        start = time.perf_counter()
        window.findChild(QAction, "startAction").trigger()       # what the toolbar's Start does
        longest = 0.0
        while window.simulation.sim.step_count < STEPS and time.perf_counter() - start < 60:
            turn = time.perf_counter()
            app.processEvents()
            longest = max(longest, time.perf_counter() - turn)
        seconds = time.perf_counter() - start
        steps = window.simulation.sim.step_count
        window.simulation.pause()
        window.document.undo_stack.setClean()
        print(json.dumps({"steps": steps, "seconds": seconds, "longest_turn": longest,
                          "peak_mb": own_peak_mb()}))


if __name__ == "__main__":
    main(sys.argv[1])
