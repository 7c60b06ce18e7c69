"""Graphics items for obstacles and targets, drawn in world coordinates [m] from the model's entries."""

from __future__ import annotations

from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QBrush, QColor, QPainterPath, QPen, QPolygonF
from PySide6.QtWidgets import QGraphicsItem, QGraphicsPathItem, QGraphicsSimpleTextItem, QStyle

from robpath.model.obstacles import reference_point
from robpath.model.shapes import obstacle_region

OBSTACLE_FILL = QColor("#59606b")
OBSTACLE_EDGE = QColor("#2b2f36")
MOVING_FILL = QColor("#8a6d3b")
SELECTED_EDGE = QColor("#ffb000")
POINT_PIXEL_RADIUS = 7.0     # [px] a point obstacle has no size, so it is shown at a fixed screen size
TARGET_FILL_ALPHA = 60
TARGET_PEN_PIXELS = 2.0


def cosmetic_pen(colour, width: float = 1.0, style=Qt.PenStyle.SolidLine) -> QPen:
    """A pen whose width is in screen pixels whatever the zoom."""
    pen = QPen(QColor(colour), width, style)
    pen.setCosmetic(True)
    pen.setJoinStyle(Qt.PenJoinStyle.MiterJoin)
    return pen


def polygon_path(geometry) -> QPainterPath:
    """A QPainterPath of a shapely Polygon or MultiPolygon (holes kept by the odd-even fill)."""
    path = QPainterPath()
    polygons = list(geometry.geoms) if hasattr(geometry, "geoms") else [geometry]
    for polygon in polygons:
        for ring in [polygon.exterior, *polygon.interiors]:
            path.addPolygon(QPolygonF([QPointF(x, y) for x, y in ring.coords]))
            path.closeSubpath()
    return path


def obstacle_path(obstacle, pixel_size: float = 0.1) -> QPainterPath:
    """The obstacle's outline [m] as its kind draws itself (``outline()``): its region, an exact circle, or a marker
    of a few screen pixels."""
    path = QPainterPath()
    outline = obstacle.outline()
    if outline.shape == "circle":
        path.addEllipse(QPointF(*outline.center), outline.radius, outline.radius)
    elif outline.shape == "marker":
        # A diamond, so that a point obstacle is not mistaken for a robot.
        r = POINT_PIXEL_RADIUS * pixel_size
        x, y = outline.center
        path.addPolygon(QPolygonF([QPointF(x + r, y), QPointF(x, y + r), QPointF(x - r, y), QPointF(x, y - r)]))
        path.closeSubpath()
    else:
        path = polygon_path(obstacle_region(obstacle))
    return path


def target_path(x: float, y: float, r: float) -> QPainterPath:
    """A target's disc of radius ``r`` at (x, y) with a cross over its centre."""
    path = QPainterPath()
    path.addEllipse(QPointF(x, y), r, r)
    arm = 0.6 * r
    path.moveTo(x - arm, y)
    path.lineTo(x + arm, y)
    path.moveTo(x, y - arm)
    path.lineTo(x, y + arm)
    return path


def target_label_colour(colour: QColor) -> QColor:
    return QColor(colour).darker(140)


class _EntryItem(QGraphicsPathItem):
    """A selectable, movable item for one scenario entry; its geometry is in world coordinates at pos (0, 0).

    A drag moves the item's pos; the scene reads the offset when the drag ends and turns it into one command.
    """

    def __init__(self, key, reference: tuple[float, float]):
        super().__init__()
        self.key = key
        self.reference = reference         # the point snapping aligns to the grid [m]
        self.setFlags(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable
                      | QGraphicsItem.GraphicsItemFlag.ItemIsMovable
                      | QGraphicsItem.GraphicsItemFlag.ItemSendsGeometryChanges)
        # Antialiased paths cost about a millisecond each; a live run repaints them every frame, so keep a pixmap.
        self.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)

    def itemChange(self, change, value):
        scene = self.scene()
        if change == QGraphicsItem.GraphicsItemChange.ItemPositionChange and scene is not None \
                and hasattr(scene, "constrain_drag"):
            return scene.constrain_drag(value)
        return super().itemChange(change, value)

    def paint(self, painter, option, widget=None):
        selected = bool(option.state & QStyle.StateFlag.State_Selected)
        # Qt's own selection marker is a dashed bounding box; a highlighted outline reads better on shapes.
        option.state &= ~QStyle.StateFlag.State_Selected
        if selected:
            keep = self.pen()
            self.setPen(cosmetic_pen(SELECTED_EDGE, 3.0))
            super().paint(painter, option, widget)
            self.setPen(keep)
        else:
            super().paint(painter, option, widget)


class ObstacleItem(_EntryItem):
    def __init__(self, key, obstacle, pixel_size: float = 0.1):
        super().__init__(key, reference_point(obstacle))
        self.obstacle = obstacle
        self.setPath(obstacle_path(obstacle, pixel_size))
        self.setPen(cosmetic_pen(OBSTACLE_EDGE, 1.5))
        self.setBrush(QBrush(MOVING_FILL if obstacle.motion is not None else OBSTACLE_FILL))
        self.setZValue(1)
        self.setToolTip(f"{obstacle.id or 'obstacle'} ({obstacle.type})")

    def set_pixel_size(self, pixel_size: float):
        """Rescale a point obstacle's marker after a zoom (other shapes have a real size)."""
        if self.obstacle.outline().shape == "marker":
            self.setPath(obstacle_path(self.obstacle, pixel_size))


class TargetItem(_EntryItem):
    """A target region; ``label`` False leaves out its id (text costs ~60 µs a frame per label).

    It paints only while selected (highlighted, and moving with a drag); otherwise the scene's TargetsItem draws
    it with all the others in one cached layer, and this item is just what picking, selecting and dragging hit.
    """

    def __init__(self, key, target, colour: QColor, label: bool = True):
        super().__init__(key, target.position)
        self.target = target
        (x, y), r = target.position, target.radius
        self.setPath(target_path(x, y, r))
        fill = QColor(colour)
        fill.setAlpha(TARGET_FILL_ALPHA)
        self.setBrush(QBrush(fill))
        self.setPen(cosmetic_pen(colour, TARGET_PEN_PIXELS))
        self.setZValue(2)
        self.setToolTip(f"target {target.id}")
        # Qt skips items without contents when drawing (as cheaply as hidden ones) but still picks them.
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemHasNoContents, True)
        self.label = None
        if not label:
            return
        self.label = QGraphicsSimpleTextItem(target.id, self)
        # The view flips y; ignoring transformations keeps the text upright and at a readable size.
        self.label.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations, True)
        self.label.setBrush(QBrush(target_label_colour(colour)))
        self.label.setPos(x + 1.1 * r, y + 0.4 * r)
        self.label.setVisible(False)

    @property
    def painted(self) -> bool:
        """Whether this item draws the target itself (it is selected), not the scene's TargetsItem."""
        return not self.flags() & QGraphicsItem.GraphicsItemFlag.ItemHasNoContents

    def itemChange(self, change, value):
        if change == QGraphicsItem.GraphicsItemChange.ItemSelectedHasChanged:
            own = bool(value)
            self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemHasNoContents, not own)
            if self.label is not None:
                self.label.setVisible(own)
            scene = self.scene()
            if scene is not None and hasattr(scene, "targets_item"):
                scene.targets_item.set_skipped(self.key[1], own)
        return super().itemChange(change, value)
