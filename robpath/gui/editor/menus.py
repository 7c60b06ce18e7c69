"""The main window's actions and menus: every action has an object name and its key (from ``shortcuts``, or for a
canvas tool its own); the canvas tools' actions, menu entries and checked state come from the scene's tools.

Later parts of the window (simulation, techniques, manual control) add their own menus after these.
"""

from __future__ import annotations

from PySide6.QtGui import QAction, QActionGroup, QKeySequence

from robpath.gui.editor.tools import SELECT
from robpath.gui.shortcuts import ACTION_SHORTCUTS

TOOLS_HERE = "*tools"     # in a menu's list of entries: where the tools that name this menu go, in registry order


def tool_text(tool) -> str:
    """The status bar's tool label: the active tool's name and how it is used."""
    return tool.status_text


def make_action(parent, name: str, text: str, slot=None, checkable: bool = False, tip: str = "",
                group=None, shortcut: str | None = None) -> QAction:
    """An action with its object name and its key (``shortcut``, by default the one shortcut table's). A checkable
    action reports ``toggled``, except in a group, where only the user's choice (``triggered``) calls the slot."""
    action = QAction(text, parent)
    action.setObjectName(name)
    key = ACTION_SHORTCUTS.get(name, "") if shortcut is None else shortcut
    if key:
        action.setShortcut(QKeySequence(key))
    if tip:
        action.setStatusTip(tip)
    action.setCheckable(checkable)
    if group is not None:
        group.addAction(action)
    if slot is not None:
        (action.toggled if checkable and group is None else action.triggered).connect(slot)
    return action


class EditorActions:
    """Creates the editor's QActions on ``window`` and the File/Edit/View/Obstacle/Robots/Target menus, and one
    checkable action per canvas tool of the scene (``tool_actions``): the active tool's is checked.

    ``window`` provides the slots: new_scenario, open_dialog, save, save_as, close, undo_stack, controller,
    scene, view, and populate_recent_menu.
    """

    def __init__(self, window):
        self.window = window
        self.by_name: dict[str, QAction] = {}
        # The editing tools' entries look like radio buttons (at most one checked: none while a tool without an
        # action of its own, Pick robot, is on), the live tools' like check boxes, as Manual Command's always did;
        # show_tool keeps exactly the active tool's checked across both.
        self.tool_group = QActionGroup(window)
        self.tool_group.setExclusionPolicy(QActionGroup.ExclusionPolicy.ExclusiveOptional)
        self.live_tool_group = QActionGroup(window)
        self.live_tool_group.setExclusionPolicy(QActionGroup.ExclusionPolicy.None_)
        for group in (self.tool_group, self.live_tool_group):
            group.triggered.connect(self._on_tool_action)
        self._tool_of: dict[QAction, object] = {}
        self._make_actions()
        self._make_tool_actions()
        self._make_menus()
        window.scene.toolChanged.connect(self.show_tool)
        self.show_tool(window.scene.tool)

    def __getitem__(self, name: str) -> QAction:
        return self.by_name[name]

    def _action(self, name: str, text: str, slot=None, checkable=False, tip: str = "") -> QAction:
        action = make_action(self.window, name, text, slot, checkable, tip)
        self.by_name[name] = action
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
        undo.setShortcut(QKeySequence(ACTION_SHORTCUTS["undoAction"]))
        redo = w.undo_stack.createRedoAction(w, "&Redo")
        redo.setObjectName("redoAction")
        redo.setShortcut(QKeySequence(ACTION_SHORTCUTS["redoAction"]))
        self.by_name.update(undoAction=undo, redoAction=redo)
        self._action("deleteAction", "&Delete", w.controller.delete_selection, tip="Delete the selection")
        self._action("selectAllAction", "Select &All", w.scene.select_all)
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
        self._action("assignTargetAction", "&Assign Target...", w.controller.assign_target,
                     tip="Aim the selected robots at a target, or at the nearest one")

    def _make_tool_actions(self):
        for tool in self.window.scene.tools.values():
            if tool.action:
                group = self.live_tool_group if tool.live else self.tool_group
                action = make_action(self.window, tool.action, tool.label, checkable=True, tip=tool.tooltip,
                                     group=group, shortcut=tool.shortcut)
                self.by_name[tool.action] = action
                self._tool_of[action] = tool

    def tool_actions(self, menu: str) -> list[QAction]:
        """The actions of the tools that name the menu ``menu``, in registry order."""
        return [action for action, tool in self._tool_of.items() if tool.menu == menu]

    def fill_menu(self, menu, entries):
        """Add ``entries`` to ``menu``: action names, "-" for a separator, TOOLS_HERE for the menu's tools."""
        for entry in entries:
            if entry == "-":
                menu.addSeparator()
            elif entry == TOOLS_HERE:
                menu.addActions(self.tool_actions(menu.objectName()))
            else:
                menu.addAction(self.by_name[entry])

    def _menu(self, title: str, name: str, entries):
        menu = self.window.menuBar().addMenu(title)
        menu.setObjectName(name)
        self.fill_menu(menu, entries)
        return menu

    def _make_menus(self):
        file_menu = self._menu("&File", "fileMenu", ["newAction", "openAction"])
        self.recent_menu = file_menu.addMenu("Open &Recent")
        self.recent_menu.setObjectName("recentMenu")
        self.recent_menu.aboutToShow.connect(self.window.populate_recent_menu)
        self.fill_menu(file_menu, ["-", "saveAction", "saveAsAction", "revertAction", "-", "quitAction"])
        self._menu("&Edit", "editMenu", ["undoAction", "redoAction", "-", "deleteAction", "selectAllAction", "-",
                                         TOOLS_HERE])
        self._menu("&View", "viewMenu", ["fitWorldAction", "zoomInAction", "zoomOutAction", "-", "showGridAction",
                                         "snapToGridAction", "showPropertiesAction"])
        self._menu("&Obstacle", "obstacleMenu", [TOOLS_HERE])
        self._menu("&Number of Robots", "robotsMenu", [TOOLS_HERE])
        self._menu("&Target", "targetMenu", [TOOLS_HERE, "assignTargetAction"])

    def _on_tool_action(self, action: QAction):
        scene = self.window.scene
        tool = self._tool_of[action]
        # a live tool's entry turns it off again (Manual Command's Drag Obs, Obs Delete); an editing tool's keeps it
        scene.set_tool(SELECT if tool is scene.tool and tool.live else tool.name)
        self.show_tool(scene.tool)         # the group unchecks an entry chosen twice: check the active tool's

    def show_tool(self, tool):
        for action, t in self._tool_of.items():
            if action.isChecked() != (t is tool):
                action.setChecked(t is tool)
