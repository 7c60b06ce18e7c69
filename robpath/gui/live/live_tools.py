"""The Manual Command canvas tools, at any time and also mid-run: Drag Obs, Obs Delete, and picking the robot the
Robot Behaviour dialog drives.

They are live tools: they act on the running engine through the window's controllers (``ToolContext.editor`` and
``.simulation``). A drag moves the engine's obstacle on every mouse move (the robots react while it moves) and is
recorded as one undo step on release, which patches the engine from the document before the next tick. Esc ends
a live tool (back to Select), dropping a drag in progress.
"""

from __future__ import annotations

from PySide6.QtCore import QPointF, Qt

from robpath.gui.editor.edit_tools import beyond_drag_distance
from robpath.gui.editor.edits import OBSTACLE
from robpath.gui.editor.items import ObstacleItem
from robpath.gui.editor.tools import SELECT, CanvasTool

PICK_ROBOT_PIXELS = 8.0        # a click this close to a robot's rim picks it


class LiveTool(CanvasTool):
    """What the live tools share: the pointing hand, Esc back to Select, and double clicks swallowed."""

    live = True
    menu = "manualMenu"
    cursor = Qt.CursorShape.PointingHandCursor

    def key(self, event) -> bool:
        if event.key() != Qt.Key.Key_Escape:
            return False
        self.scene.set_tool(SELECT)
        self.scene.statusMessage.emit("Back to Select")
        return True

    def double_click(self, event) -> bool:
        return event.button() == Qt.MouseButton.LeftButton

    def obstacle_at(self, p: QPointF) -> ObstacleItem | None:
        for item in self.scene.items(p):
            if isinstance(item, ObstacleItem) and item.key[0] == OBSTACLE:
                return item
        return None


class DragObstacleTool(LiveTool):
    name = "drag-obstacle"
    action = "dragObsAction"
    label = "&Drag Obs"
    title = "Drag Obs"
    hint = "drag an obstacle; Esc ends"
    tooltip = "Drag any obstacle, also while running"
    shortcut = "Ctrl+D"

    def __init__(self, context):
        super().__init__(context)
        self._dragged: ObstacleItem | None = None
        self._from = QPointF()
        self._press_screen = QPointF()       # [screen px] where the drag's press was
        self._dragging = False               # the cursor has left the press by the drag distance

    def activate(self):
        self.scene.statusMessage.emit("Drag Obs: drag any obstacle; the robots react at once")

    def press(self, event) -> bool:
        p = event.scenePos()
        self._press_screen, self._dragging = QPointF(event.screenPos()), False
        item = self.obstacle_at(p)
        if item is None:
            self.scene.statusMessage.emit("No obstacle there")
        else:
            self._dragged = item
            self._from = p
        return True

    def move(self, event) -> bool:
        if self._dragged is None:
            return False                     # hover: let the view report the cursor
        if not self._dragging:
            # as in Select, a click is not a drag: nothing moves before the platform's drag distance
            self._dragging = beyond_drag_distance(self._press_screen, event.screenPos())
            if not self._dragging:
                return True
        offset = event.scenePos() - self._from
        self._dragged.setPos(offset)
        self.context.simulation.preview_obstacle_offset(self._dragged.key[1], offset.x(), offset.y())
        return True

    def release(self, event) -> bool:
        if event.button() != Qt.MouseButton.LeftButton:
            return False
        item = self._dragged
        if item is None:
            return True
        self._dragged = None
        offset = event.scenePos() - self._from if self._dragging else QPointF()
        item.setPos(0.0, 0.0)
        moved = (offset.x() or offset.y()) and self.context.editor.move([item.key], offset.x(), offset.y())
        if not moved:
            self.context.simulation.preview_obstacle_offset(item.key[1], 0.0, 0.0)   # the engine's goes back
        return True

    @property
    def busy(self) -> bool:
        return self._dragged is not None

    def cancel(self):
        if self._dragged is not None:
            self._dragged.setPos(0.0, 0.0)
            self.context.simulation.preview_obstacle_offset(self._dragged.key[1], 0.0, 0.0)
            self._dragged = None


class DeleteObstacleTool(LiveTool):
    name = "delete-obstacle"
    action = "obsDeleteAction"
    label = "Obs D&elete"
    title = "Obs Delete"
    hint = "click an obstacle; Esc ends"
    tooltip = "Click an obstacle to delete it, also while running"
    shortcut = "Ctrl+Shift+D"

    def activate(self):
        self.scene.statusMessage.emit("Obs Delete: click an obstacle to delete it")

    def press(self, event) -> bool:
        item = self.obstacle_at(event.scenePos())
        if item is None:
            self.scene.statusMessage.emit("No obstacle there")
        else:
            self.scene.clear_selection()
            self.context.editor.delete_keys([item.key])
        return True

    def release(self, event) -> bool:
        return event.button() == Qt.MouseButton.LeftButton


class PickRobotTool(LiveTool):
    """Chosen by the Robot Behaviour dialog's "Pick on canvas": the robot clicked is the one it drives."""

    name = "pick-robot"
    menu = ""
    title = "Pick robot"
    hint = "click the robot to drive; Esc ends"

    def activate(self):
        self.scene.statusMessage.emit("Click the robot to drive")

    def press(self, event) -> bool:
        p, scene = event.scenePos(), self.scene
        hit = scene.robots_item.pick(p.x(), p.y(), PICK_ROBOT_PIXELS * scene.pixel_size)
        if hit >= 0:
            scene.set_tool(SELECT)
            scene.robotPicked.emit(hit)
        else:
            scene.statusMessage.emit("No robot there: click on a robot")
        return True

    def release(self, event) -> bool:
        return event.button() == Qt.MouseButton.LeftButton


TOOLS = (DragObstacleTool, DeleteObstacleTool, PickRobotTool)
