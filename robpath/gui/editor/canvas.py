"""The editing canvas: a scene in world metres (y up) that hands its mouse and key events to the active tool, and
the view that zooms, pans and grids it.

As in Qt's diagramscene example the scene emits signals (an obstacle was drawn, a robot was requested, a drag
ended) and never touches widgets or the document; the editor controller turns the signals into commands. The
tools (``robpath.gui.editor.tools``) emit those signals; the scene has one of every registered tool and dispatches each
event to the active one, whichever it is.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QEvent, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QColor, QPainter, QPainterPath, QTransform
from PySide6.QtWidgets import QApplication, QGraphicsPathItem, QGraphicsScene, QGraphicsView

from robpath.gui.editor.edits import OBSTACLE, ROBOT, TARGET
from robpath.gui.editor.items import ObstacleItem, TargetItem, cosmetic_pen
from robpath.gui.editor.robots_item import DEFAULT_PALETTE, RobotsItem, target_colour
from robpath.gui.editor.targets_item import TargetsItem
from robpath.gui.editor.tools import SELECT, CanvasTool, ToolContext, registry
from robpath.model.params import World

TARGET_LABEL_LIMIT = 100     # more targets than this are drawn without their ids (the tooltip still names them)
EMPTY_PICK_PIXELS = 8.0     # a right click this close to a robot's rim is not on empty canvas
MIN_GRID_PIXELS = 14.0       # grid lines closer than this on screen are too dense to read
WORLD_FILL = QColor("#fbfbf8")
OUTSIDE_FILL = QColor("#d9dce1")
GRID_MINOR = QColor("#ebebe6")
GRID_MAJOR = QColor("#d3d3cc")
BORDER = QColor("#2b2f36")


def grid_step_for(pixels_per_metre: float) -> float:
    """The smallest 1-2-5 × 10^k step [m] whose lines are at least MIN_GRID_PIXELS apart."""
    wanted = MIN_GRID_PIXELS / max(pixels_per_metre, 1e-12)
    exponent = math.floor(math.log10(wanted))
    for mantissa in (1, 2, 5, 10):
        step = mantissa * 10.0 ** exponent
        if step >= wanted * (1 - 1e-9):
            return step
    return 10.0 ** (exponent + 1)


class EditorScene(QGraphicsScene):
    """Obstacles and targets as items, all robots as one RobotsItem, and the canvas tools. The targets are drawn
    by one TargetsItem; their TargetItems only paint while selected.

    ``tools`` holds one of every registered tool by name, ``tool`` the active one (Select to begin with).

    Signals (coordinates in metres): ``obstacleDrawn(obstacle)``, ``robotRequested(x, y)``,
    ``areaRequested(x0, y0, x1, y1)``, ``targetRequested(x, y)``, ``moveFinished(keys, dx, dy)`` once per drag,
    ``robotPicked(index)`` (Pick robot), ``emptyRightClicked()`` (the right button on empty canvas),
    ``selectionKeysChanged()``, ``toolChanged(tool)``, ``statusMessage(text)``.
    """

    obstacleDrawn = Signal(object)
    robotRequested = Signal(float, float)
    areaRequested = Signal(float, float, float, float)
    targetRequested = Signal(float, float)
    moveFinished = Signal(object, float, float)
    robotPicked = Signal(int)
    emptyRightClicked = Signal()
    selectionKeysChanged = Signal()
    toolChanged = Signal(object)
    statusMessage = Signal(str)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setItemIndexMethod(QGraphicsScene.ItemIndexMethod.NoIndex)
        self.world = World()
        self.pixel_size = 0.1          # [m / px] of the view, for pick tolerances and point markers
        self.grid_step = 1.0           # [m], the visible minor grid, which snapping uses
        self.snap_enabled = False
        self.grid_visible = True
        self.palette = [QColor(c) for c in DEFAULT_PALETTE]
        self.robots_item = RobotsItem(DEFAULT_PALETTE)
        self.addItem(self.robots_item)
        self.targets_item = TargetsItem()       # added before the TargetItems: the selected ones stack above it
        self.addItem(self.targets_item)
        self.robot_entry = np.empty(0, dtype=np.intp)    # expanded robot index -> index in scenario.robots
        self._obstacle_items: list[ObstacleItem] = []
        self._target_items: list[TargetItem] = []
        self._robot_selection: set[int] = set()          # selected entries of scenario.robots
        self._quiet = False                              # rebuilding: selection signals are bundled
        self._preview = QGraphicsPathItem()
        self._preview.setPen(cosmetic_pen("#1f77b4", 1.5, Qt.PenStyle.DashLine))
        self._preview.setBrush(QColor(31, 119, 180, 40))
        self._preview.setZValue(20)
        self._preview.setVisible(False)
        self.addItem(self._preview)
        self.selectionChanged.connect(self._on_qt_selection_changed)
        self.tools: dict[str, CanvasTool] = {}
        self.tool: CanvasTool | None = None
        self.install_tools()

    # --- content ----------------------------------------------------------------------------------------------
    def set_world(self, world: World):
        self.world = world
        w, h = world.width, world.height
        margin = 3 * max(w, h)
        self.setSceneRect(QRectF(-margin, -margin, w + 2 * margin, h + 2 * margin))
        self.robots_item.set_bounds(QRectF(-1, -1, w + 2, h + 2))

    def show_scenario(self, scenario, robots, robot_entry):
        """Rebuild the items from ``scenario``; ``robots`` are its expanded RobotSpecs (every field set) and
        ``robot_entry`` (N,) int maps each to its index in ``scenario.robots``. The selection is kept by key."""
        keys = self.selected_keys()
        self._quiet = True
        try:
            if scenario.world != self.world or self.sceneRect().isEmpty():
                self.set_world(scenario.world)
            for item in self._obstacle_items + self._target_items:
                self.removeItem(item)
            self._obstacle_items = [ObstacleItem((OBSTACLE, i), o, self.pixel_size)
                                    for i, o in enumerate(scenario.obstacles)]
            labels = len(scenario.targets) <= TARGET_LABEL_LIMIT
            colours = [self.palette[target_colour(i)] for i in range(len(scenario.targets))]
            self._target_items = [TargetItem((TARGET, i), t, colour, labels)
                                  for i, (t, colour) in enumerate(zip(scenario.targets, colours))]
            self.targets_item.set_targets(scenario.targets, colours, labels)
            for item in self._obstacle_items + self._target_items:
                self.addItem(item)
            n = len(robots)
            pos = np.array([r.position for r in robots], dtype=float).reshape(n, 2)
            heading = np.radians(np.array([r.heading for r in robots], dtype=float))
            radius = np.array([r.radius for r in robots], dtype=float)
            slot = {t.id: i for i, t in enumerate(scenario.targets)}
            colour = target_colour(np.array([slot.get(r.target, -1) for r in robots], dtype=np.intp))
            self.robot_entry = np.asarray(robot_entry, dtype=np.intp)
            self.robots_item.set_state(pos, heading, radius, colour)
            self.robots_item.set_labels([r.id for r in robots])
            self._apply_keys([k for k in keys if self._key_exists(k, scenario)])
        finally:
            self._quiet = False
        self.selectionKeysChanged.emit()

    def set_pixel_size(self, metres_per_pixel: float, grid_step: float):
        self.pixel_size = metres_per_pixel
        self.grid_step = grid_step
        self.targets_item.set_pixel_size(metres_per_pixel)
        for item in self._obstacle_items:
            item.set_pixel_size(metres_per_pixel)

    def obstacle_items(self) -> list[ObstacleItem]:
        return list(self._obstacle_items)

    def target_items(self) -> list[TargetItem]:
        return list(self._target_items)

    # --- selection --------------------------------------------------------------------------------------------
    def selected_keys(self) -> list:
        keys = [item.key for item in self._obstacle_items + self._target_items if item.isSelected()]
        return keys + [(ROBOT, i) for i in sorted(self._robot_selection)]

    def select_keys(self, keys):
        self._quiet = True
        try:
            self._apply_keys(keys)
        finally:
            self._quiet = False
        self.selectionKeysChanged.emit()

    def select_all(self):
        self.select_keys([item.key for item in self._obstacle_items + self._target_items]
                         + [(ROBOT, int(i)) for i in np.unique(self.robot_entry)])

    def clear_selection(self):
        self.select_keys([])

    def select_robots_in_rect(self, x0, y0, x1, y1, additive=False):
        inside = self.robots_item.indices_in_rect(x0, y0, x1, y1)
        entries = {int(i) for i in np.unique(self.robot_entry[inside])} if len(inside) else set()
        if not entries and additive:
            return
        self._robot_selection = (self._robot_selection | entries) if additive else entries
        self._update_robot_highlight()
        self.selectionKeysChanged.emit()

    def _apply_keys(self, keys):
        keys = set(keys)
        for item in self._obstacle_items + self._target_items:
            item.setSelected(item.key in keys)
        self._robot_selection = {i for kind, i in keys if kind == ROBOT}
        self._update_robot_highlight()

    def _update_robot_highlight(self):
        if self._robot_selection and len(self.robot_entry):
            chosen = np.flatnonzero(np.isin(self.robot_entry, list(self._robot_selection)))
        else:
            chosen = np.empty(0, dtype=np.intp)
        self.robots_item.set_selected(chosen)

    def _key_exists(self, key, scenario) -> bool:
        kind, i = key
        count = {OBSTACLE: len(scenario.obstacles), TARGET: len(scenario.targets), ROBOT: len(scenario.robots)}
        return 0 <= i < count[kind]

    def _on_qt_selection_changed(self):
        if not self._quiet:
            self.selectionKeysChanged.emit()

    def click_robot(self, entry: int, additive: bool) -> bool:
        """A click on a robot of entry ``entry``: with Ctrl or Shift (``additive``) it toggles the entry, else the
        entry becomes the selection unless it is in it already. True when the entry is selected after it."""
        if additive:
            self._robot_selection ^= {entry}
        elif entry not in self._robot_selection:
            self._quiet = True
            for item in self.selectedItems():
                item.setSelected(False)
            self._quiet = False
            self._robot_selection = {entry}
        self._update_robot_highlight()
        self.selectionKeysChanged.emit()
        return entry in self._robot_selection

    def clear_robot_selection(self):
        if self._robot_selection:
            self._robot_selection = set()
            self._update_robot_highlight()
            self.selectionKeysChanged.emit()

    def entry_item_at(self, p: QPointF):
        """The topmost obstacle or target item at ``p``, or None."""
        for item in self.items(p):
            if isinstance(item, (ObstacleItem, TargetItem)):
                return item
        return None

    # --- tools ------------------------------------------------------------------------------------------------
    def install_tools(self, editor=None, simulation=None):
        """One of every registered tool, acting on this scene (the live tools also through the window's ``editor``
        and ``simulation`` controllers, which a scene without a window does without); Select is chosen."""
        if self.tool is not None:
            self.tool.cancel()
        context = ToolContext(self, editor, simulation)
        self.tools = {cls.name: cls(context) for cls in registry()}
        self.tool = self.tools[SELECT]
        self.toolChanged.emit(self.tool)

    def set_tool(self, name: str):
        """Make the tool ``name`` the active one; choosing the active tool again drops its gesture in progress."""
        tool = self.tools[name]
        self.tool.cancel()
        if tool is not self.tool:
            self.tool = tool
            self.toolChanged.emit(tool)
        tool.activate()

    @property
    def drawing(self) -> bool:
        """A gesture of the active tool is in progress."""
        return self.tool.busy

    def snap(self, p: QPointF) -> QPointF:
        if not self.snap_enabled or self.grid_step <= 0:
            return QPointF(p)
        s = self.grid_step
        return QPointF(round(p.x() / s) * s, round(p.y() / s) * s)

    def constrain_drag(self, offset: QPointF) -> QPointF:
        """Where an item being dragged by Qt may go; the active tool decides (Select snaps to the grid)."""
        return self.tool.constrain_drag(offset)

    def distance_px(self, a: QPointF, b: QPointF) -> float:
        """The distance from ``a`` to ``b`` [m] in screen pixels."""
        return math.hypot(a.x() - b.x(), a.y() - b.y()) / max(self.pixel_size, 1e-12)

    def show_preview(self, path: QPainterPath, visible: bool = True):
        """The dashed outline of what the tool would make."""
        self._preview.setPath(path)
        self._preview.setVisible(visible)

    def hide_preview(self):
        self._preview.setVisible(False)

    # --- events: all to the active tool -------------------------------------------------------------------------
    def mousePressEvent(self, event):
        if event.button() == Qt.MouseButton.RightButton and self._empty_at(event.scenePos()):
            self.emptyRightClicked.emit()
            event.accept()
        elif event.button() == Qt.MouseButton.LeftButton and self.tool.press(event):
            event.accept()
        else:
            super().mousePressEvent(event)

    def mouseMoveEvent(self, event):
        if self.tool.move(event):
            event.accept()
        else:
            super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event):
        if self.tool.release(event):
            event.accept()
        else:
            super().mouseReleaseEvent(event)

    def mouseDoubleClickEvent(self, event):
        if self.tool.double_click(event):
            event.accept()
        else:
            super().mouseDoubleClickEvent(event)

    def keyPressEvent(self, event):
        if self.tool.key(event):
            event.accept()
        elif event.key() == Qt.Key.Key_Escape:
            # Esc drops the gesture in progress, else goes back to Select
            if self.tool.busy:
                self.tool.cancel()
                self.statusMessage.emit("Drawing cancelled")
            elif self.tool.name != SELECT:
                self.set_tool(SELECT)
            event.accept()
        else:
            super().keyPressEvent(event)

    def _empty_at(self, p: QPointF) -> bool:
        """No obstacle, target or robot at ``p`` (a robot within its rim's pick tolerance)."""
        if self.entry_item_at(p) is not None:
            return False
        return self.robots_item.pick(p.x(), p.y(), EMPTY_PICK_PIXELS * self.pixel_size) < 0


class EditorView(QGraphicsView):
    """The canvas widget: y up, zoom at the cursor (wheel), pan (middle button or Space + drag), fit, grid.

    Signals: ``zoomChanged(pixels_per_metre)``, ``cursorMoved(x, y)`` [m], ``spaceTapped()`` (Space pressed and
    released without panning: the window's Start/Pause).
    """

    zoomChanged = Signal(float)
    cursorMoved = Signal(float, float)
    spaceTapped = Signal()
    MIN_SCALE, MAX_SCALE = 0.05, 5000.0      # [px / m]
    FIT_MARGIN = 0.04                         # fraction of the world left around it by "fit"

    def __init__(self, scene: EditorScene, parent=None):
        super().__init__(scene, parent)
        self.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        self.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.FullViewportUpdate)
        self.setDragMode(QGraphicsView.DragMode.RubberBandDrag)
        self.setTransformationAnchor(QGraphicsView.ViewportAnchor.NoAnchor)
        self.setResizeAnchor(QGraphicsView.ViewportAnchor.AnchorViewCenter)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setCacheMode(QGraphicsView.CacheModeFlag.CacheNone)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.viewport().setMouseTracking(True)
        # Fit the world again on resize only until the user first works on the canvas (a click, a key, a zoom or
        # a pan): from then on the view changes only when the user zooms, pans or asks to fit, whatever the
        # docks around it do.
        self.auto_fit = True
        self._space_held = False
        self._space_panned = False
        self._pan_from = None
        self._band = None
        self.rubberBandChanged.connect(self._on_rubber_band_changed)
        self.setTransform(QTransform.fromScale(10.0, -10.0))
        scene.toolChanged.connect(self._on_tool_changed)

    @property
    def editor_scene(self) -> EditorScene:
        return self.scene()

    @property
    def pixels_per_metre(self) -> float:
        t = self.transform()
        return math.hypot(t.m11(), t.m12())

    def fit_world(self):
        """The whole world in view. The live legend floats over the canvas and never changes the fit."""
        world = self.editor_scene.world
        vw, vh = max(self.viewport().width(), 1), max(self.viewport().height(), 1)
        m = 1 + 2 * self.FIT_MARGIN
        s = min(vw / (world.width * m), vh / (world.height * m))
        self.setTransform(QTransform.fromScale(s, -s))
        self.centerOn(world.width / 2, world.height / 2)
        self._zoom_changed()

    def zoom_by(self, factor: float, anchor: QPointF | None = None):
        """Scale by ``factor`` keeping the scene point under ``anchor`` (viewport pixels; default: the centre)."""
        s = self.pixels_per_metre
        factor = min(max(factor, self.MIN_SCALE / s), self.MAX_SCALE / s)
        viewport_centre = QPointF(self.viewport().rect().center())
        anchor = viewport_centre if anchor is None else QPointF(anchor)
        inverse = self.viewportTransform().inverted()[0]
        fixed, centre = inverse.map(anchor), inverse.map(viewport_centre)
        self.setTransformationAnchor(QGraphicsView.ViewportAnchor.NoAnchor)
        self.scale(factor, factor)
        self.centerOn(fixed + (centre - fixed) / factor)
        self.auto_fit = False
        self._zoom_changed()

    def set_grid_visible(self, visible: bool):
        self.editor_scene.grid_visible = bool(visible)
        self.resetCachedContent()
        self.viewport().update()

    def _zoom_changed(self):
        s = self.pixels_per_metre
        self.editor_scene.set_pixel_size(1.0 / s, grid_step_for(s))
        self.zoomChanged.emit(s)

    # --- events -----------------------------------------------------------------------------------------------
    def wheelEvent(self, event):
        steps = event.angleDelta().y() / 120.0
        if steps:
            self.zoom_by(1.2 ** steps, event.position())
        event.accept()

    def resizeEvent(self, event):
        super().resizeEvent(event)
        if self.auto_fit:
            self.fit_world()

    def event(self, event):
        # Space is the window's Start/Pause shortcut; on the canvas it also pans while held with a drag, so the
        # canvas takes the key itself and tells a tap (spaceTapped) from a pan when it is released.
        if event.type() == QEvent.Type.ShortcutOverride and event.key() == Qt.Key.Key_Space \
                and not event.modifiers():
            event.accept()
            return True
        return super().event(event)

    def keyPressEvent(self, event):
        self.auto_fit = False
        if event.key() == Qt.Key.Key_Space:
            if not event.isAutoRepeat():
                self._space_held = True
                self._space_panned = False
            self.viewport().setCursor(Qt.CursorShape.OpenHandCursor)
            event.accept()
            return
        super().keyPressEvent(event)

    def keyReleaseEvent(self, event):
        if event.key() == Qt.Key.Key_Space:
            if not event.isAutoRepeat():
                self._space_held = False
                self._on_tool_changed(self.editor_scene.tool)
                if not self._space_panned:
                    self.spaceTapped.emit()
            event.accept()
            return
        super().keyReleaseEvent(event)

    def mousePressEvent(self, event):
        if event.button() == Qt.MouseButton.MiddleButton or (
                event.button() == Qt.MouseButton.LeftButton and self._space_held):
            self._pan_from = event.position()
            self._space_panned = self._space_held
            self.viewport().setCursor(Qt.CursorShape.ClosedHandCursor)
            event.accept()
            return
        self.auto_fit = False
        self.setFocus()
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event):
        p = self.mapToScene(event.position().toPoint())
        self.cursorMoved.emit(p.x(), p.y())
        if self._pan_from is not None:
            delta = event.position() - self._pan_from
            self._pan_from = event.position()
            self.horizontalScrollBar().setValue(self.horizontalScrollBar().value() - round(delta.x()))
            self.verticalScrollBar().setValue(self.verticalScrollBar().value() - round(delta.y()))
            self.auto_fit = False
            event.accept()
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event):
        if self._pan_from is not None:
            self._pan_from = None
            self._on_tool_changed(self.editor_scene.tool)
            event.accept()
            return
        super().mouseReleaseEvent(event)

    def _on_tool_changed(self, tool):
        """The tool's cursor, and the selection band for a tool that has one (Select)."""
        self.setDragMode(QGraphicsView.DragMode.RubberBandDrag if tool.rubber_band else QGraphicsView.DragMode.NoDrag)
        self.viewport().setCursor(Qt.CursorShape.OpenHandCursor if self._space_held else tool.cursor)

    def _on_rubber_band_changed(self, rect, from_scene, to_scene):
        # Qt selects the items under the band; the robots, which Qt does not pick, are added when it ends.
        if not rect.isNull():
            self._band = (from_scene, to_scene)
            return
        if self._band is not None:
            a, b = self._band
            self._band = None
            additive = bool(QApplication.keyboardModifiers() & Qt.KeyboardModifier.ControlModifier)
            self.editor_scene.select_robots_in_rect(a.x(), a.y(), b.x(), b.y(), additive=additive)

    # --- drawing ----------------------------------------------------------------------------------------------
    def drawBackground(self, painter: QPainter, rect: QRectF):
        painter.fillRect(rect, OUTSIDE_FILL)
        world = self.editor_scene.world
        world_rect = QRectF(0.0, 0.0, world.width, world.height)
        painter.fillRect(world_rect, WORLD_FILL)
        visible = rect.intersected(world_rect)
        if self.editor_scene.grid_visible and not visible.isEmpty():
            self._draw_grid(painter, visible)
        pen = cosmetic_pen(BORDER, 3.0 if world.walls else 1.5,
                           Qt.PenStyle.SolidLine if world.walls else Qt.PenStyle.DashLine)
        painter.setPen(pen)
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.drawRect(world_rect)

    def _draw_grid(self, painter: QPainter, visible: QRectF):
        step = grid_step_for(self.pixels_per_metre)
        mantissa = round(step / 10.0 ** math.floor(math.log10(step) + 1e-9))
        major = step * (2 if mantissa == 5 else 5)
        x0, x1, y0, y1 = visible.left(), visible.right(), visible.top(), visible.bottom()
        xs = np.arange(math.ceil(x0 / step), math.floor(x1 / step) + 1) * step
        ys = np.arange(math.ceil(y0 / step), math.floor(y1 / step) + 1) * step
        for colour, is_major in ((GRID_MINOR, False), (GRID_MAJOR, True)):
            painter.setPen(cosmetic_pen(colour, 1.0))
            pick_x = np.isclose(np.mod(xs + major / 2, major) - major / 2, 0, atol=step * 1e-6)
            pick_y = np.isclose(np.mod(ys + major / 2, major) - major / 2, 0, atol=step * 1e-6)
            for x in xs[pick_x == is_major]:
                painter.drawLine(QPointF(x, y0), QPointF(x, y1))
            for y in ys[pick_y == is_major]:
                painter.drawLine(QPointF(x0, y), QPointF(x1, y))
