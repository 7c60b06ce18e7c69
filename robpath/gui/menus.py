"""The main window's actions and menus: every action has an object name and its shortcut from ``shortcuts``.

Later parts of the window (simulation, techniques, manual control) add their own menus after these.
"""

from __future__ import annotations

from PySide6.QtGui import QAction, QActionGroup, QKeySequence

from robpath.gui.canvas import Mode
from robpath.gui.live_tools import Tool
from robpath.gui.shortcuts import SHORTCUTS

OBSTACLE_ACTIONS = (          # (object name, text, mode)
    ("drawRectAction", "&Rectangle", Mode.RECT),
    ("drawCircleAction", "&Circle", Mode.CIRCLE),
    ("drawPointAction", "&Point", Mode.POINT),
    ("drawPolygonAction", "Pol&ygon", Mode.POLYGON),
    ("drawWallAction", "&Wall", Mode.WALL),
    ("drawUAction", "&U Shape", Mode.U),
    ("drawLAction", "&L Shape", Mode.L),
)


# what each tool is called and how it is used, for the status bar's mode label
MODE_HINTS = {
    Mode.SELECT: ("Select", "click; drag to move"),
    Mode.RECT: ("Rectangle", "drag it out"),
    Mode.CIRCLE: ("Circle", "drag from the centre"),
    Mode.POINT: ("Point", "click to place"),
    Mode.POLYGON: ("Polygon", "click the vertices; double-click or Enter to finish"),
    Mode.WALL: ("Wall", "click the points; double-click or Enter to finish"),
    Mode.U: ("U shape", "drag it out"),
    Mode.L: ("L shape", "drag it out"),
    Mode.ROBOT: ("Robot", "click to place"),
    Mode.ROBOT_AREA: ("Robots in area", "drag the area"),
    Mode.TARGET: ("Target", "click to place"),
}
TOOL_HINTS = {
    Tool.DRAG_OBSTACLE: ("Drag Obs", "drag an obstacle; Esc ends"),
    Tool.DELETE_OBSTACLE: ("Obs Delete", "click an obstacle; Esc ends"),
    Tool.PICK_ROBOT: ("Pick robot", "click the robot to drive; Esc ends"),
}


def tool_text(mode: Mode, tool: Tool) -> str:
    """The status bar's mode label: a live tool when one is on, else the editor's mode, with its hint."""
    name, hint = TOOL_HINTS.get(tool) or MODE_HINTS[mode]
    return f"{name}: {hint}"


def make_action(parent, name: str, text: str, slot=None, checkable: bool = False, tip: str = "",
                group=None) -> QAction:
    """An action with its object name and its key from the one shortcut table. A checkable action reports
    ``toggled``, except in an exclusive group, where only the user's choice (``triggered``) calls the slot."""
    action = QAction(text, parent)
    action.setObjectName(name)
    if name in SHORTCUTS:
        action.setShortcut(QKeySequence(SHORTCUTS[name]))
    if tip:
        action.setStatusTip(tip)
    action.setCheckable(checkable)
    if group is not None:
        group.addAction(action)
    if slot is not None:
        (action.toggled if checkable and group is None else action.triggered).connect(slot)
    return action


class EditorActions:
    """Creates the editor's QActions on ``window`` and the File/Edit/View/Obstacle/Robots/Target menus.

    ``window`` provides the slots: new_scenario, open_dialog, save, save_as, close, undo_stack, controller,
    scene, view, and populate_recent_menu.
    """

    def __init__(self, window):
        self.window = window
        self.by_name: dict[str, QAction] = {}
        self.mode_group = QActionGroup(window)
        self.mode_group.setExclusive(True)
        self.mode_group.triggered.connect(self._on_mode_action)
        self._mode_of: dict[QAction, Mode] = {}
        self._make_actions()
        self._make_menus()
        window.scene.modeChanged.connect(self.show_mode)

    def __getitem__(self, name: str) -> QAction:
        return self.by_name[name]

    def _action(self, name: str, text: str, slot=None, checkable=False, tip: str = "") -> QAction:
        action = make_action(self.window, name, text, slot, checkable, tip)
        self.by_name[name] = action
        return action

    def _mode_action(self, name: str, text: str, mode: Mode, tip: str = "") -> QAction:
        action = self._action(name, text, checkable=True, tip=tip)
        self.mode_group.addAction(action)
        self._mode_of[action] = mode
        return action

    def _make_actions(self):
        w = self.window
        self._action("newAction", "&New", w.new_scenario, tip="Start an empty scenario")
        self._action("openAction", "&Open...", w.open_dialog, tip="Open a scenario file")
        self._action("saveAction", "&Save", w.save)
        self._action("saveAsAction", "Save &As...", w.save_as)
        self._action("revertAction", "Re&vert", w.revert, tip="Discard the unsaved changes and read the file again")
        self._action("quitAction", "&Quit", w.close)
        undo = w.undo_stack.createUndoAction(w, "&Undo")
        undo.setObjectName("undoAction")
        undo.setShortcut(QKeySequence(SHORTCUTS["undoAction"]))
        redo = w.undo_stack.createRedoAction(w, "&Redo")
        redo.setObjectName("redoAction")
        redo.setShortcut(QKeySequence(SHORTCUTS["redoAction"]))
        self.by_name.update(undoAction=undo, redoAction=redo)
        self._action("deleteAction", "&Delete", w.controller.delete_selection, tip="Delete the selection")
        self._action("selectAllAction", "Select &All", w.scene.select_all)
        self._mode_action("selectModeAction", "&Select / Move", Mode.SELECT,
                          tip=f"Select: {MODE_HINTS[Mode.SELECT][1]}").setChecked(True)
        self._action("fitWorldAction", "&Fit World", w.view.fit_world)
        self._action("zoomInAction", "Zoom &In", w.zoom_in)
        self._action("zoomOutAction", "Zoom &Out", w.zoom_out)
        self._action("showGridAction", "Show &Grid", w.view.set_grid_visible, checkable=True).setChecked(True)
        self._action("snapToGridAction", "S&nap to Grid", w.set_snap, checkable=True)
        properties = w.properties.toggleViewAction()       # checked while shown; brings a closed panel back
        properties.setObjectName("showPropertiesAction")
        properties.setText("&Properties")
        properties.setStatusTip("Show or hide the Properties panel")
        self.by_name["showPropertiesAction"] = properties
        for name, text, mode in OBSTACLE_ACTIONS:
            self._mode_action(name, text, mode, tip=f"Draw a {mode.value} obstacle: {MODE_HINTS[mode][1]}; Esc cancels")
        self._mode_action("placeRobotAction", "Place &One Robot", Mode.ROBOT, tip="Click to place a robot")
        self._mode_action("placeRobotsInAreaAction", "Place Robots in &Area...", Mode.ROBOT_AREA,
                          tip="Drag the area, then choose how many robots")
        self._mode_action("placeTargetAction", "&Place Target", Mode.TARGET, tip="Click to place a target")
        self._action("assignTargetAction", "&Assign Target...", w.controller.assign_target,
                     tip="Aim the selected robots at a target, or at the nearest one")

    def _menu(self, title: str, name: str, action_names):
        menu = self.window.menuBar().addMenu(title)
        menu.setObjectName(name)
        for action_name in action_names:
            if action_name == "-":
                menu.addSeparator()
            else:
                menu.addAction(self.by_name[action_name])
        return menu

    def _make_menus(self):
        file_menu = self._menu("&File", "fileMenu", ["newAction", "openAction"])
        self.recent_menu = file_menu.addMenu("Open &Recent")
        self.recent_menu.setObjectName("recentMenu")
        self.recent_menu.aboutToShow.connect(self.window.populate_recent_menu)
        for name in ("-", "saveAction", "saveAsAction", "revertAction", "-", "quitAction"):
            file_menu.addSeparator() if name == "-" else file_menu.addAction(self.by_name[name])
        self._menu("&Edit", "editMenu", ["undoAction", "redoAction", "-", "deleteAction", "selectAllAction", "-",
                                         "selectModeAction"])
        self._menu("&View", "viewMenu", ["fitWorldAction", "zoomInAction", "zoomOutAction", "-", "showGridAction",
                                         "snapToGridAction", "showPropertiesAction"])
        self._menu("&Obstacle", "obstacleMenu", [name for name, _, _ in OBSTACLE_ACTIONS])
        self._menu("&Number of Robots", "robotsMenu", ["placeRobotAction", "placeRobotsInAreaAction"])
        self._menu("&Target", "targetMenu", ["placeTargetAction", "assignTargetAction"])

    def _on_mode_action(self, action: QAction):
        mode = self._mode_of.get(action)
        if mode is not None:
            self.window.scene.set_mode(mode)

    def show_mode(self, mode: Mode):
        for action, m in self._mode_of.items():
            if m == mode:
                action.setChecked(True)
