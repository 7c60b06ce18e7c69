"""The editor's main window: the canvas, the property dock, the status bar and the file commands."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QSettings, Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QLabel, QMainWindow

from robpath.errors import RobpathError
from robpath.gui.autosave import Autosave
from robpath.gui.canvas import EditorScene, EditorView
from robpath.gui.charts import ChartsDock
from robpath.gui.controller import EditorController
from robpath.gui.dialogs import FileDialogs, MessageBox, UnsavedChanges
from robpath.gui.document import ScenarioDocument
from robpath.gui.live_menus import LiveActions
from robpath.gui.live_tools import LiveTools
from robpath.gui.menus import EditorActions
from robpath.gui.properties import PropertyPanel
from robpath.gui.run_summary import RunSummaryDock
from robpath.gui.simulation_controller import SimulationController
from robpath.model.scenario import Scenario

RECENT_KEY = "recentFiles"
RECENT_LIMIT = 10
APP_NAME = "RobPath"


class MainWindow(QMainWindow):
    """``MainWindow(scenario=None, path=None, settings=None)``; ``settings`` (a QSettings) keeps Open Recent.

    Parts: ``document``, ``scene`` (with ``robots_item``), ``view``, ``controller`` (edits), ``simulation``
    (the live SimulationController), ``live_tools`` (Drag Obs, Obs Delete, robot picking), ``actions`` and
    ``live_actions`` (by object name) and ``menuBar()``.
    """

    def __init__(self, scenario: Scenario | None = None, path: str | Path | None = None,
                 settings: QSettings | None = None, parent=None):
        super().__init__(parent)
        self.setObjectName("mainWindow")
        self.settings = settings if settings is not None else QSettings(APP_NAME, APP_NAME)
        self.document = ScenarioDocument(scenario, path, self)
        self.undo_stack = self.document.undo_stack
        self.scene = EditorScene(self)
        self.view = EditorView(self.scene, self)
        self.view.setObjectName("canvasView")
        self.setCentralWidget(self.view)
        self.controller = EditorController(self.document, self.scene, self)
        self.properties = PropertyPanel(self.document, self.scene, self)
        self.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, self.properties)
        self.simulation = SimulationController(self.document, self.scene, self.view, self.controller, self)
        self.live_tools = LiveTools(self.view, self.controller, self.simulation, self)
        self.actions = EditorActions(self)
        self.live_actions = LiveActions(self)
        self.run_summary = RunSummaryDock(self)          # shows itself when a run ends
        self.charts = ChartsDock(self)                   # View ▸ Live Charts
        self.autosave = Autosave(self)                   # a recovery file while there are unsaved changes
        self._sim_label = QLabel()
        self._sim_label.setObjectName("simulationLabel")
        self.statusBar().addPermanentWidget(self._sim_label)
        self._cursor_label = QLabel()
        self._cursor_label.setObjectName("cursorLabel")
        self._cursor_label.setMinimumWidth(150)
        self._counts_label = QLabel()
        self._counts_label.setObjectName("countsLabel")
        self.statusBar().addPermanentWidget(self._counts_label)
        self.statusBar().addPermanentWidget(self._cursor_label)
        self.controller.statusMessage.connect(self.show_status)
        self.properties.statusMessage.connect(self.show_status)
        self.scene.statusMessage.connect(self.show_status)
        self.simulation.statusMessage.connect(self.show_status)
        self.simulation.statusChanged.connect(self._show_simulation)
        self.live_tools.statusMessage.connect(self.show_status)
        self.view.cursorMoved.connect(self._show_cursor)
        self.document.pathChanged.connect(self._update_title)
        self.document.dirtyChanged.connect(self._update_title)
        self.document.changed.connect(self._update_title)
        self.resize(1280, 800)
        self._update_title()

    # --- file commands ----------------------------------------------------------------------------------------
    def new_scenario(self):
        if self.maybe_save():
            self.simulation.discard()
            self.document.reset(Scenario())
            self.view.fit_world()

    def open_dialog(self):
        if not self.maybe_save():
            return
        start = str(self.document.path.parent) if self.document.path else ""
        path = FileDialogs.open_path(self, start)
        if path:
            self.open_scenario(path)

    def open_scenario(self, path: str | Path) -> bool:
        """Load ``path`` into the window; a bad file is reported and the current document stays as it was."""
        try:
            self.simulation.discard()
            self.document.load(path)
        except (RobpathError, OSError) as err:
            MessageBox.show_error(self, str(err) if isinstance(err, RobpathError) else f"{path}: {err.strerror}")
            return False
        self._remember(path)
        self.scene.clear_selection()
        self.view.auto_fit = True
        self.view.fit_world()
        self.show_status(f"Opened {path}")
        return True

    def save(self) -> bool:
        if self.document.path is None:
            return self.save_as()
        return self._save_to(self.document.path)

    def save_as(self, path: str | Path | None = None) -> bool:
        if not path:
            suggestion = str(self.document.path) if self.document.path else "scenario.yaml"
            path = FileDialogs.save_path(self, suggestion)
            if not path:
                return False
        return self._save_to(path)

    def _save_to(self, path) -> bool:
        try:
            self.document.save(path)
        except (RobpathError, OSError) as err:
            MessageBox.show_error(self, str(err) if isinstance(err, RobpathError) else f"{path}: {err.strerror}")
            return False
        self._remember(path)
        self.show_status(f"Saved {path}")
        return True

    def maybe_save(self) -> bool:
        """True when it is fine to drop the document: unmodified, saved now, or the user discards it."""
        if not self.document.dirty:
            return True
        answer = UnsavedChanges.ask(self, self._display_name())
        if answer == UnsavedChanges.SAVE:
            return self.save()
        return answer == UnsavedChanges.DISCARD

    def closeEvent(self, event):
        if self.maybe_save():
            self.live_actions.real_mode.leave(message=False)     # stop commands, then the link is closed
            self.simulation.pause()
            self.live_actions.stop_recording()
            self.autosave.stop()                             # a clean close leaves no recovery behind
            event.accept()
        else:
            event.ignore()

    # --- recent files -----------------------------------------------------------------------------------------
    def recent_files(self) -> list[str]:
        value = self.settings.value(RECENT_KEY, [])
        if isinstance(value, str):
            value = [value]
        return [str(v) for v in (value or [])]

    def _remember(self, path):
        path = str(Path(path).resolve())
        files = [path] + [p for p in self.recent_files() if p != path]
        self.settings.setValue(RECENT_KEY, files[:RECENT_LIMIT])

    def populate_recent_menu(self):
        menu = self.actions.recent_menu
        menu.clear()
        files = self.recent_files()
        for i, path in enumerate(files):
            action = menu.addAction(f"&{i + 1} {Path(path).name}")
            action.setObjectName(f"recentFileAction{i + 1}")
            action.setData(path)
            action.setToolTip(path)
            action.triggered.connect(self._open_recent)
        if not files:
            menu.addAction("(none)").setEnabled(False)

    def _open_recent(self):
        action = self.sender()
        if isinstance(action, QAction) and action.data() and self.maybe_save():
            self.open_scenario(action.data())

    # --- view commands ----------------------------------------------------------------------------------------
    def zoom_in(self):
        self.view.zoom_by(1.25)

    def zoom_out(self):
        self.view.zoom_by(0.8)

    def set_snap(self, enabled: bool):
        self.scene.snap_enabled = bool(enabled)

    def show_status(self, text: str):
        self.statusBar().showMessage(text, 5000)

    # --- title ------------------------------------------------------------------------------------------------
    def _display_name(self) -> str:
        path = self.document.path
        name = self.document.scenario.name
        if name and path:
            return f"{name} ({path.name})"
        return name or (path.name if path else "Untitled")

    def _update_title(self, *_):
        self.setWindowTitle(f"{self._display_name()}[*] — {APP_NAME}")
        self.setWindowModified(self.document.dirty)
        s = self.document.scenario
        robots = len(self.scene.robots_item.pos_xy)
        self._counts_label.setText(f"{len(s.obstacles)} obstacles · {robots} robots · {len(s.targets)} targets")

    def _show_simulation(self):
        self._sim_label.setText(self.simulation.status_text())

    def _show_cursor(self, x: float, y: float):
        self._cursor_label.setText(f"x {x:8.2f} m   y {y:8.2f} m")
