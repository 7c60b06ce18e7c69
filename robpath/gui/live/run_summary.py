"""The end of a run: a panel with what ``robpath run`` reports (arrived, collisions, time, path lengths, conflicts).

The numbers come from the engine's own report (``robpath.engine.report.metrics_dict``), so the panel and
``robpath run --json`` agree for the same scenario and steps. The panel shows itself when a run ends (every robot
arrived, or the step budget spent) and forgets the numbers when the simulation is built afresh (Start Again, an
edit of the robots, New, Open).
"""

from __future__ import annotations

import json

from PySide6.QtCore import Qt
from PySide6.QtGui import QFontMetrics
from PySide6.QtWidgets import QApplication, QDockWidget, QFormLayout, QLabel, QPushButton, QWidget

from robpath.engine.report import format_clearance, metrics_dict
from robpath.gui.docks import install_dock

# (key, label) of the rows, in order; the values are written by ``_rows``
ROWS = (("outcome", "Outcome"), ("arrived", "Arrived"), ("collisions", "Collisions"), ("time", "Simulated time"),
        ("path", "Path length"), ("clearance", "Min clearance"), ("conflicts", "Conflicts"))
EMPTY = "—"


def run_report(sim, scenario_name: str, wall_time: float = 0.0) -> dict:
    """The metrics object of ``robpath run --json`` for ``sim`` as it stands: the last state is measured first,
    as ``run_to_end`` does (measuring twice counts nothing twice)."""
    sim.measure()
    return metrics_dict(sim, scenario_name, wall_time)


def _metres(x) -> str:
    return EMPTY if x is None else f"{format_clearance(x)} m"


def summary_rows(report: dict) -> dict[str, str]:
    """The panel's text for each row key of ``ROWS``."""
    c, k = report["collisions"], report["conflicts"]
    reachable = sum(1 for r in report["per_robot"] if r["target"] is not None)
    outcome = "Every robot arrived" if report["all_arrived"] else "Step budget spent before every robot arrived"
    return {
        "outcome": outcome,
        "arrived": f"{report['arrived']} of {reachable if reachable else report['robots']}",
        "collisions": f"{c['robot_obstacle']} robot–obstacle · {c['robot_robot']} robot–robot",
        "time": f"{report['sim_time']:.2f} s ({report['steps']} steps)",
        "path": f"mean {report['path_length']['mean']:.2f} m · max {report['path_length']['max']:.2f} m",
        "clearance": f"obstacle {_metres(report['min_clearance']['obstacle'])} · "
                     f"robot {_metres(report['min_clearance']['robot'])}",
        "conflicts": f"{k['detected']} detected · {k['negotiated']} negotiated · {k['waits']} waits",
    }


# a report with the widest values the rows show in practice (five-digit counts, overlaps below a millimetre)
_WIDEST = {"all_arrived": False, "arrived": 88888, "robots": 88888, "per_robot": [], "sim_time": 88888.88,
           "steps": 888888, "collisions": {"robot_obstacle": 8888, "robot_robot": 8888},
           "path_length": {"mean": 8888.88, "max": 8888.88}, "min_clearance": {"obstacle": -8.8e-4, "robot": -8.8e-4},
           "conflicts": {"detected": 88888, "negotiated": 88888, "waits": 8888}}


class RunSummaryDock(QDockWidget):
    """``RunSummaryDock(window)``: docks itself on ``window`` (a MainWindow), hidden until a run ends.

    ``report`` is the last run's metrics dict (None before one ended); ``label(key)`` the value label of a row.
    View ▸ Run Summary (``showRunSummaryAction``) shows or hides it.
    """

    def __init__(self, window):
        super().__init__("Run Summary", window)
        self.setObjectName("runSummaryDock")
        self.window_ = window
        self.report: dict | None = None
        body = QWidget(self)
        form = QFormLayout(body)
        self._labels: dict[str, QLabel] = {}
        for key, text in ROWS:
            label = QLabel(EMPTY, objectName=f"summary_{key}Label")
            label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
            self._labels[key] = label
            form.addRow(text, label)
        # room for the widest values from the start: the panel filling in at the end of a run would otherwise
        # widen the dock area, and the canvas would shrink under the user's eyes
        widest = max(QFontMetrics(label.font()).horizontalAdvance(text) for text in summary_rows(_WIDEST).values())
        for label in self._labels.values():
            label.setMinimumWidth(widest)
        self.copy_button = QPushButton("Copy as JSON", objectName="copySummaryButton")
        self.copy_button.setToolTip("The same metrics object as robpath run --json, to the clipboard")
        self.copy_button.setEnabled(False)
        self.copy_button.clicked.connect(self.copy_json)
        form.addRow(self.copy_button)
        self.setWidget(body)
        install_dock(window, self, Qt.DockWidgetArea.RightDockWidgetArea, "showRunSummaryAction", "Run &Summary",
                     "What the last run achieved: arrivals, collisions, time, path lengths, conflicts",
                     separator=True)              # the run's panels, below the drawing options
        simulation = window.simulation
        simulation.finished.connect(self.on_finished)
        simulation.rebuilt.connect(self.clear)           # Start Again, an edit of the robots
        simulation.discarded.connect(self.clear)         # New, Open: no run of this scenario yet

    def label(self, key: str) -> QLabel:
        return self._labels[key]

    def scenario_name(self) -> str:
        """What ``robpath run`` calls the scenario: its file name; an unsaved one by its name."""
        document = self.window_.document
        return document.path.name if document.path else (document.scenario.name or "Untitled")

    def on_finished(self):
        sim = self.window_.simulation.sim
        if sim is None:
            return
        self.show_report(run_report(sim, self.scenario_name()))
        self.show()
        self.raise_()
        bar = self.window_.statusBar()
        bar.showMessage(bar.currentMessage())     # the end-of-run message stays (others fade after 5 s)

    def show_report(self, report: dict):
        self.report = report
        for key, text in summary_rows(report).items():
            self._labels[key].setText(text)
        self.copy_button.setEnabled(True)

    def clear(self):
        self.report = None
        for label in self._labels.values():
            label.setText(EMPTY)
        self.copy_button.setEnabled(False)

    def copy_json(self):
        if self.report is not None:
            QApplication.clipboard().setText(json.dumps(self.report, indent=2))
