"""The editor's main window: the canvas, the property dock, the status bar and the file commands."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QSettings, Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QLabel, QMainWindow

from robpath.errors import RobpathError
from robpath.gui.autosave import Autosave
from robpath.gui.dialogs import Confirm, FileDialogs, MessageBox, NewWorldDialog, UnsavedChanges
from robpath.gui.editor import map_layer
from robpath.gui.editor.canvas import EditorScene, EditorView
from robpath.gui.editor.controller import EditorController
from robpath.gui.editor.document import ScenarioDocument
from robpath.gui.editor.menus import EditorActions, tool_text
from robpath.gui.editor.properties import PropertyPanel
from robpath.gui.focus_keys import TogglesKeepSpace
from robpath.gui.live.charts import ChartsDock
from robpath.gui.live.live_menus import LiveActions
from robpath.gui.live.run_summary import RunSummaryDock
from robpath.gui.live.simulation_controller import SimulationController
from robpath.gui.toolbar import MainToolBar
from robpath.model.scenario import Scenario

RECENT_KEY = "recentFiles"
RECENT_LIMIT = 10
APP_NAME = "RobPath"
STATUS_BAR_SLACK = 48     # [px] the size grip and the gaps between the status bar's readouts


def plural(count: int, word: str) -> str:
    return f"{count} {word}{'' if count == 1 else 's'}"


def recent_label(path: str) -> str:
    """An Open Recent entry: the file's name and its folder (two files of one name in two folders differ)."""
    p = Path(path)
    folder = str(p.parent)
    home = str(Path.home())
    if folder == home or folder.startswith(home + "/"):
        folder = "~" + folder[len(home):]
    return f"{p.name}  —  {folder}"


class MainWindow(QMainWindow):
    """``MainWindow(scenario=None, path=None, settings=None)``; ``settings`` (a QSettings) keeps Open Recent.

    Parts: ``document``, ``scene`` (with ``robots_item``), ``view``, ``controller`` (edits), ``simulation``
    (the live SimulationController), ``actions`` and ``live_actions`` (by object name) and ``menuBar()``. The
    canvas tools, editing and live, are ``scene.tools``; ``scene.tool`` is the active one.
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
        self.scene.install_tools(self.controller, self.simulation)     # the live ones act through these
        self.actions = EditorActions(self)
        self.live_actions = LiveActions(self)
        map_layer.install(self)              # File ▸ Import Map… and the maps drawn under everything
        self.toolbar = MainToolBar(self)
        self.addToolBar(self.toolbar)
        self.view.spaceTapped.connect(self.live_actions.start_or_pause)
        self.toggles_keep_space = TogglesKeepSpace(self)   # Space on a focused check box toggles it
        self.run_summary = RunSummaryDock(self)          # shows itself when a run ends
        # the right dock area as wide from the start as the summary needs: the summary showing itself at a run's
        # end would otherwise widen the area and shrink the canvas under the user's eyes
        self.properties.setMinimumWidth(max(self.properties.minimumSizeHint().width(),
                                            self.run_summary.minimumSizeHint().width()))
        self.charts = ChartsDock(self)                   # View ▸ Live Charts
        self.autosave = Autosave(self)                   # a recovery file while there are unsaved changes
        self._make_status_bar()
        self.controller.statusMessage.connect(self.show_status)
        self.properties.statusMessage.connect(self.show_status)
        self.scene.statusMessage.connect(self.show_status)
        self.simulation.statusMessage.connect(self.show_status)
        self.simulation.statusChanged.connect(self._show_simulation)
        self.view.cursorMoved.connect(self._show_cursor)
        self.document.refused.connect(self._show_refusal)
        self.document.pathChanged.connect(self._update_title)
        self.document.dirtyChanged.connect(self._update_title)
        self.document.changed.connect(self._update_title)
        self.resize(1280, 800)
        self._update_title()

    def _make_status_bar(self):
        """The readouts, left to right: warnings, the tool, the run, the counts, the cursor."""
        self._mode_label = self._status_label("modeLabel")
        self._sim_label = self._status_label("simulationLabel")
        self._counts_label = self._status_label("countsLabel")
        self._cursor_label = self._status_label("cursorLabel")
        self._cursor_label.setMinimumWidth(150)
        self.statusBar().messageChanged.connect(self._fit_readouts)
        self._warning_label = QLabel()           # the scenario's warnings (robpath validate's), when it has any
        self._warning_label.setObjectName("warningLabel")
        self._warning_label.setStyleSheet("QLabel { color: #9a5b00; padding: 0 6px; }")
        self.statusBar().insertPermanentWidget(0, self._warning_label)
        self._warnings: list[str] = []
        self.document.changed.connect(self._show_warnings)
        self.scene.toolChanged.connect(self._show_tool)
        self._show_warnings()
        self._show_simulation()
        self._show_tool()

    def _status_label(self, name: str) -> QLabel:
        """A permanent status-bar readout, set off from its neighbours by a rule."""
        label = QLabel()
        label.setObjectName(name)
        label.setStyleSheet("QLabel { padding: 0 6px; border-style: solid; border-color: #a0a5ad; "
                            "border-width: 0 0 0 1px; }")
        self.statusBar().addPermanentWidget(label)
        return label

    # --- file commands ----------------------------------------------------------------------------------------
    def new_scenario(self):
        if not self.maybe_save():
            return
        world = NewWorldDialog.ask(self, self.document.scenario.world)
        if world is None:
            return
        self.simulation.discard()
        self.document.reset(Scenario(world=world))
        self.view.fit_world()

    def revert(self):
        """Throw the unsaved changes away and read the file again (asks first)."""
        path = self.document.path
        if path is None:
            self.show_status("Nothing to revert to: the scenario has never been saved")
            return
        if self.document.dirty and not Confirm.ask(self, f"Discard the changes and read {path.name} again?"):
            return
        self.open_scenario(path)

    def open_dialog(self):
        if not self.maybe_save():
            return
        start = str(self.document.path.parent) if self.document.path else ""
        path = FileDialogs.open_path(self, start)
        if path:
            self.open_scenario(path)

    def open_scenario(self, path: str | Path) -> bool:
        """Load ``path`` into the window; a bad file is reported and the current document stays as it was."""
        from robpath.io import load_scenario

        try:
            scenario = load_scenario(path)
        except (RobpathError, OSError) as err:
            MessageBox.show_error(self, str(err) if isinstance(err, RobpathError) else f"{path}: {err.strerror}")
            return False             # nothing but a successful open touches the document or the run
        self.simulation.discard()
        self.document.reset(scenario, path)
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
            action = menu.addAction(f"&{i + 1} " + recent_label(path).replace("&", "&&"))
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

    def _fit_readouts(self, *_):
        """The readouts that would not fit step aside rather than be cut short, the least needed first: the cursor,
        then the counts (a run's status, the tool and real-robot mode's connections stay). While a message shows,
        both step aside so that it can be read whole."""
        bar = self.statusBar()
        message = bool(bar.currentMessage())
        optional = (self._cursor_label, self._counts_label)
        kept = [w for w in bar.findChildren(QLabel) if w.parent() is bar and w not in optional and not w.isHidden()]
        used = sum(max(w.sizeHint().width(), w.minimumWidth()) for w in kept)
        room = bar.width() - STATUS_BAR_SLACK
        for label in reversed(optional):             # the counts claim their room before the cursor
            width = max(label.sizeHint().width(), label.minimumWidth())
            fits = not message and used + width <= room
            label.setVisible(fits)
            used += width if fits else 0

    def resizeEvent(self, event):
        super().resizeEvent(event)
        self._fit_readouts()

    def _show_refusal(self, text: str):
        """An edit the file format refuses was not made: say why, in the loader's words."""
        MessageBox.show_error(self, f"Not done: {text}")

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
        self._counts_label.setText(f"{plural(len(s.obstacles), 'obstacle')} · {plural(robots, 'robot')} · "
                                   f"{plural(len(s.targets), 'target')}")
        self._fit_readouts()

    def _show_simulation(self):
        self._sim_label.setText(self.simulation.status_text())
        self._fit_readouts()

    def _show_warnings(self):
        from robpath.io.advice import scenario_warnings

        warnings = scenario_warnings(self.document.scenario, self.controller.expanded_robots()[0])
        self._warning_label.setVisible(bool(warnings))
        self._warning_label.setText(f"⚠ {len(warnings)} warning{'s' if len(warnings) != 1 else ''}")
        self._warning_label.setToolTip("\n".join(warnings))
        if warnings and warnings != self._warnings:
            self.show_status(warnings[0])         # a new warning is said once; the label keeps it in view
        self._warnings = warnings
        self._fit_readouts()

    def _show_tool(self, *_):
        """The tool in use, always in view: its toolbar button is checked, its name and hint are here."""
        self._mode_label.setText(tool_text(self.scene.tool))
        self._fit_readouts()

    def show_properties(self):
        """View ▸ Properties: bring the panel back (also after it was closed or floated away)."""
        self.properties.show()
        self.properties.raise_()

    def _show_cursor(self, x: float, y: float):
        self._cursor_label.setText(f"x {x:8.2f} m   y {y:8.2f} m")
