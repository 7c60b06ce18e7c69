"""Live charts of a run in a dock: robots arrived, the smallest clearance of the moving robots, and the Petri net's
conflicts (detected, negotiated, waits) against simulated time.

Cheap by construction: one row of six numbers is appended per tick into a bounded buffer (``RunHistory``: when it
is full every other row is dropped and from then on only every second tick is kept, so a run of any length keeps
its whole shape in at most ``CAPACITY`` rows), and the curves are redrawn at most every ``REDRAW_S`` of wall time
and only while the dock is visible. pyqtgraph is imported when the dock is first shown.
"""

from __future__ import annotations

import time

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget, QLabel, QVBoxLayout, QWidget

from robpath.gui.docks import install_dock

CAPACITY = 4096               # rows kept of a run, whatever its length
REDRAW_S = 0.25               # [s] of wall time between two redraws while running
DOCK_HEIGHT = 230             # [px] when first shown: the canvas keeps most of the window
COLUMNS = ("time", "arrived", "clearance", "detected", "negotiated", "waits")
CONFLICT_CURVES = (("detected", "detected", "#d62728"), ("negotiated", "negotiated", "#1f77b4"),
                   ("waits", "waits", "#2ca02c"))


class RunHistory:
    """Rows of ``COLUMNS`` in a fixed (CAPACITY, 6) array; ``column(name)`` the kept values of one column."""

    def __init__(self, capacity: int = CAPACITY):
        self.capacity = capacity
        self.rows = np.empty((capacity, len(COLUMNS)))
        self.clear()

    def clear(self):
        self.count = 0            # rows kept
        self.stride = 1           # keep one sample in ``stride``
        self._offered = 0

    def __len__(self) -> int:
        return self.count

    def append(self, row):
        offered, self._offered = self._offered, self._offered + 1
        if offered % self.stride:
            return
        if self.count == self.capacity:       # full: keep every other row, then sample half as often
            kept = self.rows[::2].copy()
            self.count = len(kept)
            self.rows[:self.count] = kept
            self.stride *= 2
        self.rows[self.count] = row
        self.count += 1

    def column(self, name: str) -> np.ndarray:
        return self.rows[:self.count, COLUMNS.index(name)]


def sample(sim) -> tuple[float, ...]:
    """One row of ``COLUMNS`` for the simulation as it stands: arrivals, the smallest clearance [m] of the robots
    still moving (NaN when none is, or none senses anything), and the net's cumulative counters."""
    clearance = sim.last_clearance
    smallest = np.nan
    if clearance is not None:
        moving = clearance[~sim.arrived]
        if len(moving):
            smallest = float(moving.min())
            if not np.isfinite(smallest):
                smallest = np.nan
    counters = sim.conflicts.counters if sim.conflicts is not None else {}
    return (sim.time, float(np.count_nonzero(sim.arrived)), smallest, float(counters.get("detected", 0)),
            float(counters.get("negotiated", 0)), float(counters.get("waits", 0)))


class ChartsDock(QDockWidget):
    """``ChartsDock(window)``: docks itself at the bottom of ``window`` (a MainWindow), hidden until View ▸ Live
    Charts (``showChartsAction``). ``history`` is the run's RunHistory; ``plots`` the three pyqtgraph PlotItems
    and ``curves`` their curves by column name, once the dock was shown (empty before)."""

    def __init__(self, window):
        super().__init__("Live Charts", window)
        self.setObjectName("chartsDock")
        self.simulation = window.simulation
        self.window_ = window
        self.history = RunHistory()
        self.plots: list = []
        self.curves: dict = {}
        self.redraws = 0
        self._sim = None
        self._last_draw = 0.0
        body = QWidget(self)
        self._layout = QVBoxLayout(body)
        self._layout.setContentsMargins(2, 2, 2, 2)
        self._placeholder = QLabel("Charts appear when the dock is shown")
        self._layout.addWidget(self._placeholder)
        self.setWidget(body)
        install_dock(window, self, Qt.DockWidgetArea.BottomDockWidgetArea, "showChartsAction", "Live &Charts",
                     "Arrivals, minimum clearance and conflicts over the run's simulated time")
        self.visibilityChanged.connect(self._on_visibility)
        self.simulation.stepped.connect(self.on_stepped)
        self.simulation.rebuilt.connect(self.reset)         # Start Again, an edit of the robots
        self.simulation.discarded.connect(self.reset)       # New, Open
        self.simulation.stateChanged.connect(self._on_state)

    # --- data ---------------------------------------------------------------------------------------------------
    def on_stepped(self, _step: int):
        sim = self.simulation.sim
        if sim is None:
            return
        if sim is not self._sim:
            self.reset()
            self._sim = sim
        self.history.append(sample(sim))
        if self.curves and self.isVisible() and time.perf_counter() - self._last_draw >= REDRAW_S:
            self.redraw()

    def reset(self):
        """Start Again, a rebuilt simulation, New or Open: the charts start empty."""
        self.history.clear()
        self._sim = self.simulation.sim
        if self.curves:
            self.redraw()

    def _on_state(self, running: bool):
        if not running and self.curves and self.isVisible():
            self.redraw()              # the last rows of a paused or finished run

    # --- drawing ------------------------------------------------------------------------------------------------
    def _on_visibility(self, visible: bool):
        if visible and not self.curves:
            self._make_plots()
            if not self.isFloating():
                self.window_.resizeDocks([self], [DOCK_HEIGHT], Qt.Orientation.Vertical)
        if visible and self.curves:
            self.redraw()

    def _make_plots(self):
        import pyqtgraph as pg

        graphics = pg.GraphicsLayoutWidget()
        graphics.setBackground("w")
        graphics.setObjectName("chartsView")
        graphics.setMinimumHeight(120)
        pen = pg.mkPen("#333333", width=1)
        arrivals = graphics.addPlot(row=0, col=0)
        self.curves["arrived"] = arrivals.plot(pen=pen)
        clearance = graphics.addPlot(row=0, col=1)
        self.curves["clearance"] = clearance.plot(pen=pg.mkPen("#9467bd", width=1), connect="finite")
        conflicts = graphics.addPlot(row=0, col=2)
        conflicts.addLegend(offset=(5, 5), labelTextColor="#222222")
        for column, name, colour in CONFLICT_CURVES:
            self.curves[column] = conflicts.plot(pen=pg.mkPen(colour, width=1), name=name)
        self.plots = [arrivals, clearance, conflicts]
        titles = ("robots arrived", "min clearance of moving robots [m]", "conflicts (cumulative)")
        for plot, title in zip(self.plots, titles):
            plot.setTitle(title, color="#222222", size="9pt")    # dark on white: the default pens are light
            for side in ("left", "bottom"):
                plot.getAxis(side).setPen("#555555")
                plot.getAxis(side).setTextPen("#222222")
            plot.setLabel("bottom", "t [s]")
            plot.showGrid(x=True, y=True, alpha=0.3)
            plot.setMenuEnabled(False)
            plot.hideButtons()
            plot.setClipToView(True)
            plot.setDownsampling(auto=True, mode="peak")
            if plot is not arrivals:
                plot.setXLink(arrivals)
        self._layout.removeWidget(self._placeholder)
        self._placeholder.deleteLater()
        self._layout.addWidget(graphics)
        self.graphics = graphics

    def redraw(self):
        self._last_draw = time.perf_counter()
        self.redraws += 1
        t = self.history.column("time").copy()      # copies: the buffer changes under a kept view
        for column, curve in self.curves.items():
            curve.setData(t, self.history.column(column).copy())
        # arrivals from none to all, clearance from zero: a glance tells how far along and how close it is
        sim = self.simulation.sim
        reachable = int(np.count_nonzero(sim.target_index >= 0)) if sim is not None else 0
        self.plots[0].setYRange(0, max(1, reachable), padding=0.05)
        clearance = self.history.column("clearance")
        finite = clearance[np.isfinite(clearance)]
        self.plots[1].setYRange(0, float(finite.max()) if len(finite) else 1.0, padding=0.05)
        if len(t) == 0:             # no run yet: not the last run's span of time and counts
            self.plots[0].setXRange(0, 1, padding=0.05)
            self.plots[2].setYRange(0, 1, padding=0.05)
            self.plots[0].enableAutoRange(x=True)           # a set range turns following the data off
            self.plots[2].enableAutoRange(y=True)
