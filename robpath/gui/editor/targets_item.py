"""All targets as one cached graphics item, so that a live frame costs one blit whatever the number of targets.

One item per target costs ~6 µs a frame each (60 ms at 10,000), even cached. Here the targets are drawn with
``drawPixmapFragments`` (one pixmap per colour and on-screen size, like the robots) into Qt's device-coordinate
cache, which is redrawn only when the zoom, the targets or the selection change. The scene keeps a TargetItem per
target for picking, selection and dragging; those paint nothing unless selected (see ``TargetItem``), and the
targets they paint are left out here.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QFontMetricsF, QPainter, QPainterPath, QPixmap, QTransform
from PySide6.QtWidgets import QGraphicsItem

from robpath.gui.editor.items import (
    TARGET_FILL_ALPHA,
    TARGET_PEN_PIXELS,
    cosmetic_pen,
    target_label_colour,
    target_path,
)
from robpath.gui.editor.robots_item import (
    RADIUS_STEP,
    PixmapCache,
    device_xy,
    draw_fragments,
    fragment_rows,
    sorted_runs,
)

SPRITE_MAX_RADIUS = 64.0    # [px] targets bigger on screen (few fit) are drawn as paths, not from pixmaps
LABEL_MARGIN_PIXELS = 120.0  # room around the targets for their ids, which keep their size on screen


class TargetsItem(QGraphicsItem):
    """Every target of the scenario in world coordinates [m], with its id when ``labels`` is on.

    ``set_targets(targets, colours, labels)``: the model's Target entries and one QColor each.
    ``set_skipped(index, skipped)``: target ``index`` is drawn by its own item (selected or being dragged).
    """

    def __init__(self, parent=None):
        super().__init__(parent)
        self.xy = np.empty((0, 2))
        self.radius = np.empty(0)
        self.colour_index = np.empty(0, np.intp)
        self.colours: list[QColor] = []
        self.ids: list[str] = []
        self.labels = False
        self.skipped = np.empty(0, bool)
        self._pixel_size = 0.1        # [m / px] of the view: the labels' margin in the bounding rectangle
        self._rect = QRectF()
        self._pixmaps = PixmapCache()
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)     # the TargetItems are picked, not this
        self.setZValue(2)
        self.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)

    # --- data -------------------------------------------------------------------------------------------------
    def set_targets(self, targets, colours, labels: bool):
        n = len(targets)
        self.xy = np.array([t.position for t in targets], dtype=float).reshape(n, 2)
        self.radius = np.array([t.radius for t in targets], dtype=float)
        self.ids = [str(t.id) for t in targets]
        palette = {}
        self.colour_index = np.array([palette.setdefault(QColor(c).rgba(), len(palette)) for c in colours], np.intp)
        self.colours = [QColor.fromRgba(rgba) for rgba in palette]
        self.labels = bool(labels)
        self.skipped = np.zeros(n, bool)
        self._pixmaps.clear()
        self._update_rect()

    def set_skipped(self, index: int, skipped: bool):
        if 0 <= index < len(self.skipped) and self.skipped[index] != skipped:
            self.skipped[index] = skipped
            self.update()

    def set_pixel_size(self, metres_per_pixel: float):
        if metres_per_pixel != self._pixel_size:
            self._pixel_size = metres_per_pixel
            self._update_rect()

    @property
    def count(self) -> int:
        return len(self.xy)

    def _update_rect(self):
        self.prepareGeometryChange()
        if self.count == 0:
            self._rect = QRectF()
        else:
            lo = (self.xy - self.radius[:, None]).min(axis=0)
            hi = (self.xy + self.radius[:, None]).max(axis=0)
            m = (LABEL_MARGIN_PIXELS if self.labels else 2 * TARGET_PEN_PIXELS) * self._pixel_size
            self._rect = QRectF(lo[0] - m, lo[1] - m, hi[0] - lo[0] + 2 * m, hi[1] - lo[1] + 2 * m)
        self.update()

    # --- QGraphicsItem ----------------------------------------------------------------------------------------
    def boundingRect(self) -> QRectF:
        return self._rect

    def shape(self) -> QPainterPath:
        return QPainterPath()      # never hit by Qt's item picking or rubber band

    def paint(self, painter: QPainter, option, widget=None):
        t = painter.worldTransform()
        scale = math.hypot(t.m11(), t.m12())           # [px / m]
        if self.count == 0 or scale <= 0:
            return
        # Only what is exposed (Qt redraws the cache in parts when the view scrolls).
        area = option.exposedRect
        x, y, r = self.xy[:, 0], self.xy[:, 1], self.radius
        reach = r + (LABEL_MARGIN_PIXELS if self.labels else 2 * TARGET_PEN_PIXELS) / scale
        shown = np.flatnonzero(~self.skipped & (x + reach >= area.left()) & (x - reach <= area.right())
                               & (y + reach >= area.top()) & (y - reach <= area.bottom()))
        if len(shown) == 0:
            return
        steps = np.rint(r[shown] * scale / RADIUS_STEP).astype(np.intp)
        small = steps * RADIUS_STEP <= SPRITE_MAX_RADIUS
        self._paint_sprites(painter, t, shown[small], steps[small])
        for i in shown[~small].tolist():        # zoomed far in: a few big targets, drawn as TargetItem draws them
            painter.setPen(cosmetic_pen(self.colours[self.colour_index[i]], TARGET_PEN_PIXELS))
            painter.setBrush(self._fill(self.colour_index[i]))
            painter.drawPath(target_path(x[i], y[i], r[i]))
        if self.labels:
            self._paint_labels(painter, t, shown)

    # --- helpers ----------------------------------------------------------------------------------------------
    def _paint_sprites(self, painter: QPainter, t: QTransform, shown: np.ndarray, steps: np.ndarray):
        if len(shown) == 0:
            return
        dpr = painter.device().devicePixelRatioF() if painter.device() else 1.0
        xy = self.xy[shown]
        key = self.colour_index[shown] * (int(steps.max()) + 1) + steps       # one run per (colour, size)
        order, _, runs = sorted_runs(key)
        fragments = fragment_rows(*device_xy(t, xy[order]), dpr)
        colours, steps = self.colour_index[shown][order], steps[order]
        painter.save()
        painter.resetTransform()
        for lo, hi in runs:
            pixmap = self._pixmap(int(colours[lo]), steps[lo] * RADIUS_STEP, dpr)
            fragments[lo:hi, 4:6] = float(pixmap.width())
            draw_fragments(painter, fragments, lo, hi, pixmap)
        painter.restore()

    def _paint_labels(self, painter: QPainter, t: QTransform, shown: np.ndarray):
        painter.save()
        painter.resetTransform()           # upright text of a fixed size although the view flips y
        font = QFont()
        painter.setFont(font)
        ascent = QFontMetricsF(font).ascent()
        for i in shown.tolist():
            x, y, r = self.xy[i, 0], self.xy[i, 1], self.radius[i]
            anchor = t.map(QPointF(x + 1.1 * r, y + 0.4 * r))        # the text's top left, as TargetItem puts it
            painter.setPen(target_label_colour(self.colours[self.colour_index[i]]))
            painter.drawText(anchor + QPointF(0.0, ascent), self.ids[i])
        painter.restore()

    def _fill(self, colour: int) -> QColor:
        fill = QColor(self.colours[colour])
        fill.setAlpha(TARGET_FILL_ALPHA)
        return fill

    def _pixmap(self, colour: int, radius_px: float, dpr: float) -> QPixmap:
        """A target of ``radius_px`` screen pixels as TargetItem draws it (disc, cross, 2-pixel rim); cached."""
        return self._pixmaps.get_or_draw((colour, radius_px, dpr), lambda: self._draw(colour, radius_px, dpr))

    def _draw(self, colour: int, radius_px: float, dpr: float) -> QPixmap:
        r = radius_px * dpr
        side = 2 * int(math.ceil(r + 2 * dpr))      # even: the centre is on a pixel corner, so 2-px lines are crisp
        pixmap = QPixmap(side, side)
        pixmap.fill(Qt.GlobalColor.transparent)
        p = QPainter(pixmap)
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        p.setPen(cosmetic_pen(self.colours[colour], TARGET_PEN_PIXELS * dpr))
        p.setBrush(self._fill(colour))
        p.drawPath(target_path(side / 2.0, side / 2.0, r))
        p.end()
        return pixmap
