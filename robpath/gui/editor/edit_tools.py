"""The editing tools of the canvas: Select / Move, one drawing tool per obstacle kind, and placing robots and
targets. They act only through the scene: they emit its signals (an obstacle was drawn, a robot was requested, a
move ended), which the editor controller turns into undo commands.

Each obstacle kind with a ``TOOL`` gets its drawing tool from ``drawing_tool``: the kind's gesture picks the class
(drag, click or polyline) and the kind's own description fills in the name, menu entry, key, icon and hint, so a
new kind needs no edit here.
"""

from __future__ import annotations

from importlib.resources import files

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QPainterPath
from PySide6.QtWidgets import QApplication, QGraphicsScene

from robpath.gui.editor.items import ObstacleItem, TargetItem, obstacle_path
from robpath.gui.editor.tools import SELECT, CanvasTool
from robpath.model.obstacles import KINDS

DRAWN_KINDS = {name: kind for name, kind in KINDS.items() if kind.TOOL is not None}
MIN_DRAG_PIXELS = 3.0        # a press and release closer than this is a click, not a shape
PICK_PIXELS = 4.0            # a robot is hit when the click is this close to its rim


def draw_action_name(type_name: str) -> str:
    """The object name of the action that draws the obstacle kind ``type_name`` ("rect" → "drawRectAction")."""
    return f"draw{type_name.capitalize()}Action"


def icon_file(name: str) -> str:
    """The SVG document of ``robpath/gui/icons/tool-NAME.svg``."""
    return (files("robpath.gui.icons") / f"tool-{name}.svg").read_text(encoding="utf-8")


def beyond_drag_distance(press_screen: QPointF | None, screen_pos) -> bool:
    """Whether the cursor has left the press by the platform's drag distance: a click is not a drag."""
    if press_screen is None:
        return True
    return (QPointF(screen_pos) - press_screen).manhattanLength() >= QApplication.startDragDistance()


class SelectTool(CanvasTool):
    """Click to select (Ctrl or Shift adds), drag to move; a press on empty canvas drags a selection band.

    Qt selects and drags the obstacle and target items; the robots, all one item, are picked and dragged here.
    One drag is one ``moveFinished`` signal, when it ends.
    """

    name = SELECT
    action = "selectModeAction"
    label = "&Select / Move"
    title = "Select"
    hint = "click; drag to move"
    tooltip = "Select: click; drag to move"
    icon = icon_file("select")
    shortcut = "V"
    menu = "editMenu"
    cursor = Qt.CursorShape.ArrowCursor
    rubber_band = True

    def __init__(self, context):
        super().__init__(context)
        self._move_origin: QPointF | None = None     # where a move-drag started
        self._robot_drag = False
        self._moving = False
        self._press_screen: QPointF | None = None    # where (screen pixels) the press of a move happened
        self._dragging = False                       # the cursor has left the press by the drag distance
        self._grab_reference = (0.0, 0.0)

    def press(self, event) -> bool:
        scene, p = self.scene, event.scenePos()
        self._press_screen = QPointF(event.screenPos())
        self._dragging = False
        additive = bool(event.modifiers() & (Qt.KeyboardModifier.ControlModifier
                                             | Qt.KeyboardModifier.ShiftModifier))
        hit = scene.robots_item.pick(p.x(), p.y(), PICK_PIXELS * scene.pixel_size)
        if hit >= 0:
            self._robot_drag = scene.click_robot(int(scene.robot_entry[hit]), additive)
            self._moving = self._robot_drag
            self._move_origin = p
            self._grab_reference = tuple(scene.robots_item.pos_xy[hit])
            return True
        item = scene.entry_item_at(p)
        if not additive and (item is None or not item.isSelected()):
            scene.clear_robot_selection()
        if item is not None:
            self._moving = True
            self._move_origin = p
            self._grab_reference = item.reference
        return False                                 # Qt selects the item and starts dragging it, or the band

    def move(self, event) -> bool:
        if self._moving and not self._dragging:
            # A click is not a drag: nothing moves until the cursor, on the screen, has left the press by the
            # platform's drag distance. The view replays the last mouse event when its transform changes,
            # so without this a click whose selection relaid the window out moved what it selected.
            if not beyond_drag_distance(self._press_screen, event.screenPos()):
                return True
            self._dragging = True
        scene = self.scene
        if self._robot_drag:
            self._drag_selection_to(self.constrain_drag(event.scenePos() - self._move_origin))
            return True
        QGraphicsScene.mouseMoveEvent(scene, event)  # Qt drags the selected items ...
        grabber = scene.mouseGrabberItem()
        if self._moving and grabber is not None:     # ... and the selected robots follow
            offset = grabber.pos()
            scene.robots_item.set_drag_offset(scene.robots_item.selected, offset.x(), offset.y())
        return True

    def release(self, event) -> bool:
        if not self._robot_drag:
            QGraphicsScene.mouseReleaseEvent(self.scene, event)
        self._finish_move()
        return True

    def double_click(self, event) -> bool:
        return False

    def constrain_drag(self, offset: QPointF) -> QPointF:
        """While items are dragged, snap so that the grabbed entry's reference point lands on the grid."""
        scene = self.scene
        if not self._moving or not scene.snap_enabled:
            return offset
        rx, ry = self._grab_reference
        snapped = scene.snap(QPointF(rx + offset.x(), ry + offset.y()))
        return QPointF(snapped.x() - rx, snapped.y() - ry)

    def _drag_selection_to(self, offset: QPointF):
        scene = self.scene
        for item in scene.selectedItems():
            if isinstance(item, (ObstacleItem, TargetItem)):
                item.setPos(offset)
        scene.robots_item.set_drag_offset(scene.robots_item.selected, offset.x(), offset.y())

    def _finish_move(self):
        """One drag, one signal: read the offset, put everything back, and let a command do the move."""
        if not self._moving:
            return
        scene = self.scene
        offset = QPointF(0.0, 0.0)
        if self._robot_drag:
            offset = QPointF(*scene.robots_item.drag_offset)
        else:
            moved = [i for i in scene.selectedItems() if isinstance(i, (ObstacleItem, TargetItem))]
            if moved:
                offset = moved[0].pos()
        self._moving = False
        self._robot_drag = False
        self._dragging = False
        keys = scene.selected_keys()
        for item in scene.obstacle_items() + scene.target_items():
            item.setPos(0.0, 0.0)
        scene.robots_item.clear_drag_offset()
        if (offset.x() != 0.0 or offset.y() != 0.0) and keys:
            scene.moveFinished.emit(keys, offset.x(), offset.y())


class ClickTool(CanvasTool):
    """A click does it (at the snapped point); subclasses say what in ``clicked``."""

    def press(self, event) -> bool:
        q = self.scene.snap(event.scenePos())
        self.clicked(q.x(), q.y())
        return True

    def move(self, event) -> bool:
        return True

    def release(self, event) -> bool:
        return True

    def clicked(self, x: float, y: float):
        raise NotImplementedError


class DragTool(CanvasTool):
    """Press, drag, release: a shape from its two corners, previewed while dragging. Subclasses give the
    preview's ``outline`` and what the drag makes (``finish``)."""

    def __init__(self, context):
        super().__init__(context)
        self._start: QPointF | None = None        # anchor of the shape being dragged out

    def press(self, event) -> bool:
        self._start = self.scene.snap(event.scenePos())
        self._show(self._start)
        return True

    def move(self, event) -> bool:
        if self._start is not None:
            self._show(self.scene.snap(event.scenePos()))
        return True

    def release(self, event) -> bool:
        if event.button() == Qt.MouseButton.LeftButton and self._start is not None:
            start, end = self._start, self.scene.snap(event.scenePos())
            self.cancel()
            if self.scene.distance_px(start, end) >= MIN_DRAG_PIXELS:
                self.finish(start, end)
        return True

    @property
    def busy(self) -> bool:
        return self._start is not None

    def cancel(self):
        self._start = None
        self.scene.hide_preview()

    def _show(self, end: QPointF):
        self.scene.show_preview(self.outline(self._start, end))

    def outline(self, start: QPointF, end: QPointF) -> QPainterPath:
        raise NotImplementedError

    def finish(self, start: QPointF, end: QPointF):
        raise NotImplementedError


class DrawDragTool(DragTool):
    """Draws the obstacle kind ``kind`` by dragging (its ``from_drag``)."""

    kind = None

    def _shape(self, start: QPointF, end: QPointF):
        return self.kind.from_drag((start.x(), start.y()), (end.x(), end.y()))

    def outline(self, start, end) -> QPainterPath:
        shape = self._shape(start, end)
        return QPainterPath() if shape is None else obstacle_path(shape, self.scene.pixel_size)

    def finish(self, start, end):
        shape = self._shape(start, end)
        if shape is not None:
            self.scene.obstacleDrawn.emit(shape)


class DrawClickTool(ClickTool):
    """Draws the obstacle kind ``kind`` with a click (its ``from_click``)."""

    kind = None

    def clicked(self, x, y):
        shape = self.kind.from_click((x, y))
        if shape is not None:
            self.scene.obstacleDrawn.emit(shape)


class DrawPolylineTool(CanvasTool):
    """Draws the obstacle kind ``kind`` point by point (its ``from_points``): click the points, double-click or
    Enter to finish, Backspace takes the last point back."""

    kind = None

    def __init__(self, context):
        super().__init__(context)
        self._points: list[QPointF] = []

    def press(self, event) -> bool:
        q = self.scene.snap(event.scenePos())
        if not self._points or self.scene.distance_px(self._points[-1], q) > MIN_DRAG_PIXELS:
            self._points.append(q)
        self._show(q)
        return True

    def move(self, event) -> bool:
        if self._points:
            self._show(self.scene.snap(event.scenePos()))
        return True

    def release(self, event) -> bool:
        return True

    def double_click(self, event) -> bool:
        self.finish()
        return True

    def key(self, event) -> bool:
        if event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            self.finish()
            return True
        if event.key() == Qt.Key.Key_Backspace and self._points:
            self._points.pop()
            self._show(self._points[-1] if self._points else None)
            return True
        return False

    @property
    def busy(self) -> bool:
        return bool(self._points)

    def cancel(self):
        self._points = []
        self.scene.hide_preview()

    def finish(self):
        """End the polyline being drawn (a polygon needs 3 vertices, a wall 2) and emit its obstacle."""
        points = tuple((p.x(), p.y()) for p in self._points)
        self.cancel()
        kind = self.kind
        shape = kind.from_points(points) if len(points) >= kind.TOOL.min_points else None
        if shape is not None:
            self.scene.obstacleDrawn.emit(shape)
        else:
            self.scene.statusMessage.emit(f"A {kind.TOOL.name.lower()} needs at least {kind.TOOL.min_points} points")

    def _show(self, cursor: QPointF | None):
        points = list(self._points) + ([cursor] if cursor is not None else [])
        path = QPainterPath()
        if points:
            path.moveTo(points[0])
            for p in points[1:]:
                path.lineTo(p)
            if self.kind.TOOL.closed and len(points) >= 3:
                path.closeSubpath()
        self.scene.show_preview(path, visible=bool(points))


# one drawing tool class per gesture; the kind's Tool fills in the rest
GESTURE_TOOLS = {"drag": DrawDragTool, "click": DrawClickTool, "polyline": DrawPolylineTool}


def drawing_tool(kind) -> type[CanvasTool]:
    """The canvas tool that draws obstacle kind ``kind``, described by its ``TOOL``."""
    t = kind.TOOL
    return type(f"Draw{kind.__name__}Tool", (GESTURE_TOOLS[t.gesture],), {
        "kind": kind, "name": kind.type, "action": draw_action_name(kind.type), "label": t.label,
        "title": t.name, "hint": t.hint, "tooltip": f"Draw a {kind.type} obstacle: {t.hint}; Esc cancels",
        "icon": t.svg, "shortcut": t.key, "menu": "obstacleMenu",
        "__doc__": f"Draws a {kind.type} obstacle: {t.hint}."})


class PlaceRobotTool(ClickTool):
    name = "robot"
    action = "placeRobotAction"
    label = "Place &One Robot"
    title = "Robot"
    hint = "click to place"
    tooltip = "Click to place a robot"
    icon = icon_file("robot")
    shortcut = "B"
    menu = "robotsMenu"

    def clicked(self, x, y):
        self.scene.robotRequested.emit(x, y)


class PlaceRobotsInAreaTool(DragTool):
    name = "robot-area"
    action = "placeRobotsInAreaAction"
    label = "Place Robots in &Area..."
    title = "Robots in area"
    hint = "drag the area"
    tooltip = "Drag the area, then choose how many robots"
    icon = icon_file("robots-area")
    shortcut = "Shift+B"
    menu = "robotsMenu"

    def outline(self, start, end) -> QPainterPath:
        path = QPainterPath()
        path.addRect(QRectF(start, end).normalized())
        return path

    def finish(self, start, end):
        x0, x1 = sorted((start.x(), end.x()))
        y0, y1 = sorted((start.y(), end.y()))
        if x1 > x0 and y1 > y0:
            self.scene.show_preview(self.outline(start, end))       # the area stays drawn while the dialog asks
            try:
                self.scene.areaRequested.emit(x0, y0, x1, y1)
            finally:
                self.scene.hide_preview()


class PlaceTargetTool(ClickTool):
    name = "target"
    action = "placeTargetAction"
    label = "&Place Target"
    title = "Target"
    hint = "click to place"
    tooltip = "Click to place a target"
    icon = icon_file("target")
    shortcut = "T"
    menu = "targetMenu"

    def clicked(self, x, y):
        self.scene.targetRequested.emit(x, y)


TOOLS = (SelectTool, *(drawing_tool(kind) for kind in DRAWN_KINDS.values()),
         PlaceRobotTool, PlaceRobotsInAreaTool, PlaceTargetTool)
