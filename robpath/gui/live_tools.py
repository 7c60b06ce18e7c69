"""The Manual Command canvas tools, at any time and also mid-run: Drag Obs, Obs Delete, pick a robot, and the right
mouse button on empty canvas (Refresh Screen).

An event filter on the canvas's viewport handles the left button while a tool is on, so the editor's modes never
see those clicks. A drag moves the engine's obstacle on every mouse move (the robots react while it moves) and is
recorded as one undo step on release, which patches the engine from the document before the next tick.
"""

from __future__ import annotations

import enum

from PySide6.QtCore import QEvent, QObject, QPointF, Qt, Signal
from PySide6.QtWidgets import QApplication

from robpath.gui.edits import OBSTACLE
from robpath.gui.items import ObstacleItem, TargetItem

PICK_ROBOT_PIXELS = 8.0        # a click this close to a robot's rim picks it


class Tool(enum.Enum):
    NONE = "none"
    DRAG_OBSTACLE = "drag-obstacle"
    DELETE_OBSTACLE = "delete-obstacle"
    PICK_ROBOT = "pick-robot"


class LiveTools(QObject):
    """Signals: ``robotPicked(index)``, ``toolChanged(tool)``, ``refreshRequested()``, ``statusMessage(text)``."""

    robotPicked = Signal(int)
    toolChanged = Signal(object)
    refreshRequested = Signal()
    statusMessage = Signal(str)

    def __init__(self, view, editor, simulation, parent=None):
        super().__init__(parent)
        self.view = view
        self.scene = view.scene()
        self.editor = editor                 # EditorController: records the edits
        self.simulation = simulation         # SimulationController: live engine moves
        self.tool = Tool.NONE
        self._dragged: ObstacleItem | None = None
        self._from = QPointF()
        self._press_px = QPointF()           # [viewport px] where the drag's press was
        self._dragging = False               # the cursor has left the press by the drag distance
        view.viewport().installEventFilter(self)
        view.installEventFilter(self)           # Escape on the canvas ends a tool

    def set_tool(self, tool: Tool):
        if tool != self.tool:
            self._cancel_drag()
            self.tool = tool
            self.view.viewport().setCursor(Qt.CursorShape.ArrowCursor if tool == Tool.NONE
                                           else Qt.CursorShape.PointingHandCursor)
            self.toolChanged.emit(tool)

    # --- events ---------------------------------------------------------------------------------------------
    def eventFilter(self, watched, event) -> bool:
        kind = event.type()
        if kind == QEvent.Type.KeyPress and event.key() == Qt.Key.Key_Escape and self.tool != Tool.NONE:
            self.set_tool(Tool.NONE)
            self.statusMessage.emit("Back to Select")
            return True
        if kind not in (QEvent.Type.MouseButtonPress, QEvent.Type.MouseMove, QEvent.Type.MouseButtonRelease,
                        QEvent.Type.MouseButtonDblClick):
            return False
        p = self.view.mapToScene(event.position().toPoint())
        if kind == QEvent.Type.MouseButtonPress:
            self._press_px, self._dragging = QPointF(event.position()), False
        elif kind == QEvent.Type.MouseMove and not self._dragging:
            # as in Select mode, a click is not a drag: nothing moves before the platform's drag distance
            self._dragging = (event.position() - self._press_px).manhattanLength() >= \
                QApplication.startDragDistance()
            if not self._dragging:
                return self._dragged is not None
        if kind == QEvent.Type.MouseButtonPress and event.button() == Qt.MouseButton.RightButton:
            if self._empty_at(p):
                self.refreshRequested.emit()
                return True
            return False
        if self.tool == Tool.NONE or event.button() not in (Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton):
            return False
        if kind == QEvent.Type.MouseButtonPress:
            self._press(p)
        elif kind == QEvent.Type.MouseMove:
            if self._dragged is None:
                return False          # hover: let the view report the cursor
            self._move(p)
        elif kind == QEvent.Type.MouseButtonRelease:
            self._release(p)
        return True

    def _press(self, p: QPointF):
        if self.tool == Tool.PICK_ROBOT:
            hit = self.scene.robots_item.pick(p.x(), p.y(), PICK_ROBOT_PIXELS * self.scene.pixel_size)
            if hit >= 0:
                self.set_tool(Tool.NONE)
                self.robotPicked.emit(hit)
            else:
                self.statusMessage.emit("No robot there: click on a robot")
            return
        item = self._obstacle_at(p)
        if item is None:
            self.statusMessage.emit("No obstacle there")
            return
        if self.tool == Tool.DELETE_OBSTACLE:
            self.scene.clear_selection()
            self.editor.delete_keys([item.key])
        else:
            self._dragged = item
            self._from = p

    def _move(self, p: QPointF):
        offset = p - self._from
        self._dragged.setPos(offset)
        self.simulation.preview_obstacle_offset(self._dragged.key[1], offset.x(), offset.y())

    def _release(self, p: QPointF):
        item = self._dragged
        if item is None:
            return
        self._dragged = None
        offset = p - self._from if self._dragging else QPointF()
        item.setPos(0.0, 0.0)
        if not ((offset.x() or offset.y()) and self.editor.move([item.key], offset.x(), offset.y())):
            self.simulation.preview_obstacle_offset(item.key[1], 0.0, 0.0)     # not moved: the engine's goes back

    def _cancel_drag(self):
        if self._dragged is not None:
            self._dragged.setPos(0.0, 0.0)
            self.simulation.preview_obstacle_offset(self._dragged.key[1], 0.0, 0.0)
            self._dragged = None

    # --- hit tests ------------------------------------------------------------------------------------------
    def _obstacle_at(self, p: QPointF) -> ObstacleItem | None:
        for item in self.scene.items(p):
            if isinstance(item, ObstacleItem) and item.key[0] == OBSTACLE:
                return item
        return None

    def _empty_at(self, p: QPointF) -> bool:
        if any(isinstance(i, (ObstacleItem, TargetItem)) for i in self.scene.items(p)):
            return False
        return self.scene.robots_item.pick(p.x(), p.y(), PICK_ROBOT_PIXELS * self.scene.pixel_size) < 0
