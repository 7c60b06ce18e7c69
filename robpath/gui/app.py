"""``robpath gui``: open the window on a scenario (the bundled default without one), optionally run, record or
take a screenshot and exit.

``run_gui(args)`` reads these fields of an argparse namespace (missing ones take the defaults):

- ``scenario`` : str or None, the scenario file; None opens the bundled ``default.yaml``
- ``run`` : bool, start the simulation at once
- ``steps`` : int or None, with ``screenshot`` or ``record``: run this many ticks (each ``steps_per_tick`` engine
  steps, one frame), then save and exit with 0 instead of staying open
- ``screenshot`` : str or None, a PNG file of the main window after the run
- ``record`` : str or None, a GIF or MP4 of the run (needs imageio)

It raises RobpathError for a bad scenario or file; the command line turns that into its exit code.
"""

from __future__ import annotations

import sys
from pathlib import Path

from robpath.errors import RobpathError

DEFAULT_SCENARIO = "default.yaml"
MAX_TICK_WAIT_MS = 600_000     # a batch run (--steps) gives up after this long
WINDOW_FRAME_ALLOWANCE = 40    # [px] room left for the window manager's title bar


def default_scenario_path() -> Path:
    """The bundled default scenario: package data ``robpath.scenarios``, or ``scenarios/`` of a source tree."""
    try:
        from importlib.resources import files
        path = files("robpath.scenarios") / DEFAULT_SCENARIO
        if path.is_file():
            return Path(str(path))
    except ModuleNotFoundError:
        pass
    return Path(__file__).resolve().parents[2] / "scenarios" / DEFAULT_SCENARIO


def run_gui(args) -> int:
    """Show the main window for ``args`` (see the module docstring); returns the exit code."""
    from PySide6.QtWidgets import QApplication

    from robpath.gui.main_window import MainWindow
    from robpath.io import load_scenario

    path = getattr(args, "scenario", None)
    steps = getattr(args, "steps", None)
    screenshot = getattr(args, "screenshot", None)
    record = getattr(args, "record", None)
    if steps is not None and steps < 0:
        raise RobpathError(f"--steps: expected a number of ticks >= 0, got {steps}")
    if screenshot and Path(screenshot).suffix.lower() != ".png":
        raise RobpathError(f"--screenshot: expected a file ending in .png, got '{screenshot}'")
    batch = steps is not None and bool(screenshot or record)
    scenario_path = Path(path) if path else default_scenario_path()
    scenario = load_scenario(scenario_path)

    app = QApplication.instance() or QApplication(sys.argv[:1])
    window = MainWindow(scenario, path if path else None)
    window.resize(1280, 800)
    if not batch:
        # a window with its title bar taller than the screen hides its status bar: fit the screen's free area
        free = app.primaryScreen().availableGeometry()
        window.resize(min(1280, free.width()), min(800, free.height() - WINDOW_FRAME_ALLOWANCE))
    window.show()
    window.view.fit_world()
    if record and not window.live_actions.start_recording(record):
        window.close()
        raise RobpathError(f"--record: cannot record to {record}")
    if not batch:
        from robpath.gui.autosave import offer_recovery

        offer_recovery(window)                # after a crash or a kill: the unsaved work of last time
        if getattr(args, "run", False):
            window.simulation.start()
        return int(app.exec())

    _run_batch(window, steps, screenshot, record)
    return 0


def _run_batch(window, steps: int, screenshot: str | None, record: str | None) -> None:
    """Run ``steps`` ticks in the shown ``window`` (at most MAX_TICK_WAIT_MS), save the screenshot and the
    recording, and close it."""
    from PySide6.QtCore import QEventLoop, QTimer
    from PySide6.QtWidgets import QApplication

    simulation = window.simulation
    loop = QEventLoop()
    start_ticks = simulation.tick_count

    def on_stepped(_step):
        if simulation.tick_count - start_ticks >= steps:
            simulation.pause()
            loop.quit()

    simulation.stepped.connect(on_stepped)
    simulation.finished.connect(loop.quit)
    if steps > 0:
        simulation.start()
        if simulation.running:
            QTimer.singleShot(MAX_TICK_WAIT_MS, loop.quit)
            loop.exec()
    simulation.pause()
    simulation.stepped.disconnect(on_stepped)
    simulation.finished.disconnect(loop.quit)
    QApplication.instance().processEvents()
    window.live_actions.stop_recording()
    if record:
        print(f"robpath: wrote the recording {record}", file=sys.stderr)
    if screenshot:
        if not window.grab().save(str(screenshot)):
            window.close()
            raise RobpathError(f"--screenshot: could not write {screenshot}")
        print(f"robpath: wrote the screenshot {screenshot}", file=sys.stderr)
    window.document.undo_stack.setClean()
    window.close()
    window.deleteLater()
