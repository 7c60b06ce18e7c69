"""Live charts: a bounded history of the run, drawn in a dock that View ▸ Live Charts shows, reset by Start Again."""

import time

import numpy as np
from PySide6.QtWidgets import QDockWidget

from robpath.gui.live.charts import COLUMNS, RunHistory
from robpath.model.entities import RobotSpec, Target
from robpath.model.obstacles import CircleObstacle
from robpath.model.params import World
from robpath.model.scenario import Scenario

RUN_MS = 60_000


def crossing() -> Scenario:
    """Two robots swap sides past a rock: conflicts, a clearance that dips, two arrivals."""
    return Scenario(name="crossing", world=World(20.0, 10.0, True),
                    obstacles=(CircleObstacle(id="rock", center=(10.0, 8.5), radius=0.8),),
                    robots=(RobotSpec(id="r1", position=(3.0, 5.0), target="east"),
                            RobotSpec(id="r2", position=(17.0, 5.0), heading=180.0, target="west")),
                    targets=(Target(id="east", position=(17.0, 5.0), radius=1.0),
                             Target(id="west", position=(3.0, 5.0), radius=1.0)))


def test_the_history_stays_bounded_and_keeps_the_whole_run():
    history = RunHistory(capacity=64)
    for k in range(10_000):
        history.append((0.05 * k, k // 100, 1.0, 0, 0, 0))
    t = history.column("time")
    assert len(history) <= 64 and len(history) >= 32
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    assert t[-1] >= 0.05 * (10_000 - history.stride)            # the end of the run is there, to one stride
    assert np.array_equal(history.column("arrived"), np.floor(t / 5.0 + 1e-9))   # rows stay whole
    history.clear()
    assert len(history) == 0 and history.stride == 1


def test_charts_follow_a_run_and_start_again_empties_them(window, ui, qtbot):
    window.document.reset(crossing())
    dock = window.findChild(QDockWidget, "chartsDock")
    assert dock is not None and not dock.isVisible() and dock.curves == {}
    ui.trigger("showChartsAction")
    assert dock.isVisible() and set(dock.curves) == set(COLUMNS[1:])
    ctl = window.simulation
    ui.trigger("fasterAction")
    began = time.perf_counter()
    with qtbot.waitSignal(ctl.finished, timeout=RUN_MS):
        ui.trigger("startAction")
    wall = time.perf_counter() - began
    sim = ctl.sim
    assert sim.all_arrived
    # one row per tick, drawn at most four times a second (plus the start and the final pause)
    assert len(dock.history) == ctl.tick_count
    assert dock.redraws <= 3 + 4 * wall + 1, (dock.redraws, wall)
    t, arrived = dock.curves["arrived"].getData()
    assert t[-1] == sim.time and arrived[-1] == 2 and arrived[0] == 0
    for column in ("detected", "negotiated", "waits"):
        assert dock.curves[column].getData()[1][-1] == sim.conflicts.counters[column]
    assert sim.conflicts.counters["detected"] >= 1
    clearance = dock.history.column("clearance")
    assert np.nanmin(clearance) > 0 and np.isnan(clearance[-1])     # nothing moves once both arrived
    ui.trigger("startAgainAction")
    assert len(dock.history) == 0 and dock.curves["arrived"].getData()[0] is None or \
        len(dock.curves["arrived"].getData()[0]) == 0
    ui.trigger("showChartsAction")
    assert not dock.isVisible()


def test_a_hidden_dock_records_but_draws_nothing(window, ui, qtbot):
    window.document.reset(crossing())
    dock = window.findChild(QDockWidget, "chartsDock")
    ctl = window.simulation
    with qtbot.waitSignal(ctl.stepped, timeout=RUN_MS):
        ui.trigger("startAction")
    qtbot.waitUntil(lambda: ctl.tick_count >= 5, timeout=RUN_MS)
    ui.trigger("pauseAction")
    assert dock.redraws == 0 and dock.curves == {} and len(dock.history) == ctl.tick_count
    ui.trigger("showChartsAction")                  # shown mid-run: the whole history so far
    assert len(dock.curves["arrived"].getData()[0]) == ctl.tick_count


def test_new_empties_the_charts_and_their_axes_start_again(window, ui, qtbot):
    """After New the curves were empty, but the axes kept the last run's span of time and conflicts."""
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest

    window.document.reset(crossing())
    dock = window.findChild(QDockWidget, "chartsDock")
    ui.trigger("showChartsAction")
    ui.trigger("fasterAction")
    with qtbot.waitSignal(window.simulation.finished, timeout=RUN_MS):
        ui.trigger("startAction")
    arrivals, _, conflicts = dock.plots
    assert arrivals.viewRange()[0][1] > 5 and conflicts.viewRange()[1][1] >= 1
    window.activateWindow()
    QTest.keyClick(window.view, Qt.Key.Key_N, Qt.KeyboardModifier.ControlModifier)         # File ▸ New
    assert window.simulation.sim is None and len(dock.history) == 0
    for plot in dock.plots:
        assert plot.viewRange()[0][1] <= 1.1, plot.viewRange()
    assert conflicts.viewRange()[1][1] <= 1.1
    window.document.reset(crossing())                       # and the next run's axes follow it again
    with qtbot.waitSignal(window.simulation.finished, timeout=RUN_MS):
        ui.trigger("startAction")
    assert arrivals.viewRange()[0][1] > 5 and conflicts.viewRange()[1][1] >= 1
