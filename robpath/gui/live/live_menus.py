"""The live-simulation menus: Run, Techniques and Manual Command, and the View menu's live entries.

Every action has an object name (``findChild``) and, where it has one, its key from ``shortcuts.SHORTCUTS``.
"""

from __future__ import annotations

from PySide6.QtGui import QAction, QActionGroup
from PySide6.QtWidgets import QMenu

from robpath.errors import RobpathError
from robpath.gui.dialogs import FileDialogs, MessageBox, ParametersDialog
from robpath.gui.editor.menus import TOOLS_HERE, make_action
from robpath.gui.editor.tools import SELECT
from robpath.gui.live.live_tools import PickRobotTool


def technique_action_name(name: str) -> str:
    return f"technique_{name.replace('-', '_')}Action"


class LiveActions:
    """Creates the live actions and menus on ``window`` (a MainWindow with ``simulation``, ``scene`` and the
    editor's ``actions``, which hold the canvas tools' actions)."""

    def __init__(self, window):
        self.window = window
        self.simulation = window.simulation
        self.scene = window.scene
        self.by_name: dict[str, QAction] = {}
        self.manual_dialog = None
        self.recorder = None
        self._make_run_menu()
        self._make_techniques_menu()
        self._make_manual_menu()
        self._extend_view_menu()
        from robpath.gui.real.real_mode import RealMode

        self.real_mode = RealMode(window, self)
        self.simulation.stateChanged.connect(self._show_running)
        self.scene.robotPicked.connect(self._on_robot_picked)
        self.scene.emptyRightClicked.connect(self.simulation.refresh_screen)
        window.document.changed.connect(self._show_technique)
        self._show_running(False)
        self._show_technique()

    def __getitem__(self, name: str) -> QAction:
        return self.by_name[name]

    def _action(self, name, text, slot=None, checkable=False, tip="", group=None) -> QAction:
        action = make_action(self.window, name, text, slot, checkable, tip, group)
        self.by_name[name] = action
        return action

    def _menu(self, title: str, name: str) -> QMenu:
        menu = self.window.menuBar().addMenu(title)
        menu.setObjectName(name)
        return menu

    # --- Run ------------------------------------------------------------------------------------------------
    def _make_run_menu(self):
        s = self.simulation
        menu = self._menu("&Run", "runMenu")
        for action in (self._action("startPauseAction", "Start / Pa&use", self.start_or_pause,
                                    tip="Run, or pause a run (Space)"),
                       self._action("startAction", "&Start", s.start, tip="Run the simulation"),
                       self._action("pauseAction", "&Pause", s.pause, tip="Stop the clock"),
                       self._action("stepAction", "S&tep", s.step_once, tip="Advance exactly one step"),
                       None,
                       self._action("fasterAction", "&Faster", s.faster, tip="Twice the steps per frame"),
                       self._action("slowerAction", "S&lower", s.slower, tip="Half the steps per frame"),
                       None):
            menu.addSeparator() if action is None else menu.addAction(action)
        modes = QActionGroup(self.window)
        modes.setExclusive(True)
        self._action("simulationModeAction", "Si&mulation", self._simulation_mode, checkable=True, group=modes,
                     tip="The engine integrates the robots' motion").setChecked(True)
        self._action("realRobotsModeAction", "&Real Robots", self._real_robots_mode, checkable=True, group=modes,
                     tip="Drive the robots of the scenario's hardware section (or the emulator)")
        menu.addActions(modes.actions())
        menu.addSeparator()
        menu.addAction(self._action("recordAction", "&Record...", self._toggle_record, checkable=True,
                                    tip="Record the run as a GIF or MP4"))

    def _simulation_mode(self):
        if self.real_mode.active:
            self.real_mode.leave()
        else:
            self.window.show_status("Simulation mode")

    def _real_robots_mode(self):
        self.real_mode.enter()

    def show_simulation_mode(self):
        """Check Simulation in the Run menu (after Real robots failed or ended), without triggering it."""
        self.by_name["simulationModeAction"].setChecked(True)

    def show_connection_colouring(self, on: bool, otherwise: str = "state"):
        """Real robots mode colours by connection (and offers it); leaving it goes back to ``otherwise``."""
        action = self.by_name["colourByConnectionAction"]
        action.setEnabled(on)
        kind = "connection" if on else otherwise
        for colour_action, name in self._colouring_of.items():
            if name == kind:
                colour_action.setChecked(True)
        self.simulation.set_colouring(kind)

    def start_or_pause(self):
        """Space: start a paused run, pause a running one. A text field with the focus keeps its Space (Qt gives
        it the key before any shortcut), so typing a name never starts a run."""
        (self.simulation.pause if self.simulation.running else self.simulation.start)()

    def _show_running(self, running: bool):
        self.by_name["startAction"].setEnabled(not running)
        self.by_name["pauseAction"].setEnabled(running)

    def _toggle_record(self, on: bool):
        if on:
            path = FileDialogs.record_path(self.window)
            if not path or not self.start_recording(path):
                self._set_checked("recordAction", False)
        else:
            self.stop_recording()

    def start_recording(self, path) -> bool:
        from robpath.gui.live.recorder import Recorder

        try:
            self.recorder = Recorder(path)
        except RobpathError as err:
            MessageBox.show_error(self.window, str(err))
            return False
        self.simulation.frame_hook = self.recorder.add
        self._set_checked("recordAction", True)
        self.window.show_status(f"Recording to {path}")
        return True

    def stop_recording(self):
        if self.recorder is None:
            return
        recorder, self.recorder = self.recorder, None
        self.simulation.frame_hook = None
        recorder.close()
        self._set_checked("recordAction", False)
        self.window.show_status(f"Recorded {recorder.frames} frames to {recorder.path}")

    def _set_checked(self, name: str, checked: bool):
        action = self.by_name[name]
        action.blockSignals(True)
        action.setChecked(checked)
        action.blockSignals(False)

    # --- Techniques -----------------------------------------------------------------------------------------
    def _make_techniques_menu(self):
        from robpath.engine.techniques import technique_summaries

        menu = self._menu("T&echniques", "techniquesMenu")
        self.technique_group = QActionGroup(self.window)
        self.technique_group.setExclusive(True)
        self._technique_of: dict[QAction, str] = {}
        for name, summary in technique_summaries().items():
            action = self._action(technique_action_name(name), name, checkable=True, tip=summary,
                                  group=self.technique_group)
            self._technique_of[action] = name
            menu.addAction(action)
        self.technique_group.triggered.connect(self._on_technique)
        menu.addSeparator()
        menu.addAction(self._action("parametersAction", "&Parameters...", self.edit_parameters,
                                    tip="δ, α, ρ0, n, L_g and the robots' α, ρ0, applied live"))

    def _on_technique(self, action: QAction):
        name = self._technique_of.get(action)
        document = self.window.document
        if name and name != document.scenario.technique:
            document.push(document.scenario.with_(technique=name), f"Technique {name}")
            self.window.show_status(f"Technique: {name}")

    def _show_technique(self):
        current = self.window.document.scenario.technique
        for action, name in self._technique_of.items():
            if name == current and not action.isChecked():
                action.setChecked(True)

    def edit_parameters(self):
        document = self.window.document
        params = ParametersDialog.ask(self.window, document.scenario.field,
                                      lambda field: document.refusal(document.scenario.with_(field=field)))
        if params is not None and document.push(document.scenario.with_(field=params), "Edit field parameters"):
            self.window.show_status("Field parameters applied")

    # --- Manual Command -------------------------------------------------------------------------------------
    def _make_manual_menu(self):
        s = self.simulation
        menu = self._menu("&Manual Command", "manualMenu")
        menu.addAction(self._action("startAgainAction", "Start &Again", s.start_again,
                                    tip="Back to the initial state"))
        menu.addAction(self._action("refreshScreenAction", "&Refresh Screen", s.refresh_screen,
                                    tip="Clear the trails and redraw (also: right-click on empty canvas)"))
        menu.addAction(self._action("robotBehaviourAction", "Robot &Behaviour...", self.show_manual_dialog,
                                    tip="Drive one robot by hand while the others navigate"))
        menu.addSeparator()
        self.window.actions.fill_menu(menu, [TOOLS_HERE])          # Drag Obs, Obs Delete

    def show_manual_dialog(self):
        from robpath.gui.live.manual import RobotBehaviourDialog

        if self.manual_dialog is None:
            self.manual_dialog = RobotBehaviourDialog(self.simulation, self.window)
            self.manual_dialog.pickRequested.connect(self._pick_robot)
            self.manual_dialog.closedByUser.connect(self._end_picking)
        self.manual_dialog.show()
        self.manual_dialog.raise_()
        return self.manual_dialog

    def _pick_robot(self):
        self.scene.set_tool(PickRobotTool.name)

    def _end_picking(self):
        """The dialog closed: a pending "Pick on canvas" has nobody to pick for."""
        if self.scene.tool.name == PickRobotTool.name:
            self.scene.set_tool(SELECT)

    def _on_robot_picked(self, index: int):
        if self.manual_dialog is not None:
            self.manual_dialog.choose(index)

    # --- View -----------------------------------------------------------------------------------------------
    def _extend_view_menu(self):
        s = self.simulation
        menu = self.window.findChild(QMenu, "viewMenu")
        menu.addSeparator()
        colouring = QActionGroup(self.window)
        colouring.setExclusive(True)
        self._colouring_of: dict[QAction, str] = {}
        for name, text, kind in (("colourByStateAction", "Colour by Petri-net &State", "state"),
                                 ("colourByModeAction", "Colour by Escape &Mode", "mode"),
                                 ("colourByTargetAction", "Colour by &Target", "target"),
                                 ("colourByConnectionAction", "Colour by &Connection", "connection")):
            action = self._action(name, text, checkable=True, group=colouring)
            self._colouring_of[action] = kind
            menu.addAction(action)
        self.by_name["colourByStateAction"].setChecked(True)
        self.by_name["colourByConnectionAction"].setEnabled(False)     # real robots only
        self.by_name["colourByConnectionAction"].setStatusTip("Never seen, connected or lost (Real robots mode)")
        colouring.triggered.connect(self._on_colouring)
        menu.addSeparator()
        trails = self._action("showTrailsAction", "Show T&rails", s.set_trails, checkable=True)
        trails.setChecked(s.trails_on)
        menu.addAction(trails)
        legend = self._action("showLegendAction", "Show &Legend", s.set_legend, checkable=True,
                              tip="The key to the robot colours, in the canvas corner")
        legend.setChecked(s.legend_on)
        menu.addAction(legend)
        menu.addAction(self._action("potentialOverlayAction", "&Potential Overlay", s.set_overlay, checkable=True,
                                    tip="The potential U of the field under the robots"))

    def _on_colouring(self, action: QAction):
        self.simulation.set_colouring(self._colouring_of[action])
