"""All robots as one graphics item, painted from NumPy arrays with a few ``drawPixmapFragments`` calls.

One Qt item per robot costs 10–100× the frame time at 10,000 robots; here each frame is one fragment array, drawn
in runs per (colour, on-screen size): a sheet pixmap holds every heading of one colour and size, and each fragment's
source rectangle picks the heading. Robots bigger than SHEET_MAX_RADIUS on screen (few fit) get one pixmap per
heading instead, so that no sheet grows huge.
"""

from __future__ import annotations

import math

import numpy as np
import shiboken6
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QPainter, QPainterPath, QPen, QPixmap
from PySide6.QtWidgets import QGraphicsItem

# Index 0 is for robots without a target; the others cycle over targets.
DEFAULT_PALETTE = ("#8a8f98", "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#e377c2",
                   "#8c564b", "#bcbd22")
TARGET_COLOURS = len(DEFAULT_PALETTE) - 1     # target k is drawn in DEFAULT_PALETTE[target_colour(k)]
MIN_PIXEL_RADIUS = 4.0      # [px] a robot never shrinks below this on screen, or a zoomed-out swarm vanishes
RADIUS_STEP = 0.5           # [px] on-screen radii are rounded to this, so zooming reuses a handful of pixmaps
PIXMAP_CACHE_LIMIT = 4096   # pixmaps kept; most are a few kB ...
PIXMAP_CACHE_BYTES = 64 << 20  # ... but zoomed far in one is megabytes: the cache holds at most this many bytes
HEADING_BINS = 64           # heading markers are pre-drawn every 5.6° (a power of two: see RobotsItem._blit)
SHEET_MAX_RADIUS = 24.0     # [px] up to this on-screen radius all headings share one sheet pixmap (≤ 3.4k px wide)
SELECTION_RING_LIMIT = 2000  # selected robots drawn with a ring each; beyond this only the first ones
RIM_FRACTION = 0.12         # the rim's width, a share of the radius (at least a pixel)
_FRAGMENT_FIELDS = 10       # QPainter::PixmapFragment is ten doubles: x y sx sy w h scaleX scaleY rotation opacity


def target_colour(index):
    """The palette index of target ``index`` (an int or an array; −1, no target, gives 0): the target colours
    cycle, so with more targets than TARGET_COLOURS several targets share a colour."""
    return np.where(np.asarray(index) >= 0, 1 + np.asarray(index) % TARGET_COLOURS, 0)


def target_legend_names(ids: list[str]) -> list[str]:
    """The key's name of each target colour in use, from the targets' ``ids`` in order: the id of its target, or
    the first two ids of the targets that share it and how many do ("t1, t10, … (6)")."""
    names = []
    for slot in range(min(len(ids), TARGET_COLOURS)):
        shared = ids[slot::TARGET_COLOURS]
        if len(shared) == 1:
            names.append(shared[0])
        else:
            names.append(", ".join(shared[:2]) + (f", … ({len(shared)})" if len(shared) > 2 else ""))
    return names


class PixmapCache(dict):
    """Pixmaps drawn once per key, emptied whole when full: PIXMAP_CACHE_LIMIT pixmaps or PIXMAP_CACHE_BYTES."""

    bytes = 0

    def get_or_draw(self, key, draw) -> QPixmap:
        pixmap = self.get(key)
        if pixmap is None:
            pixmap = draw()
            size = 4 * pixmap.width() * pixmap.height()
            if len(self) >= PIXMAP_CACHE_LIMIT or self.bytes + size > PIXMAP_CACHE_BYTES:
                self.clear()
            self[key] = pixmap
            self.bytes += size
        return pixmap

    def clear(self):
        super().clear()
        self.bytes = 0


def fragment_rows(dx: np.ndarray, dy: np.ndarray, dpr: float) -> np.ndarray:
    """(N, 10) QPainter.PixmapFragment rows centred at device pixels (dx, dy); the caller fills the source
    rectangle (columns 2–5). Scale 1/dpr: pixmaps are drawn at the device's pixel density."""
    fragments = np.zeros((len(dx), _FRAGMENT_FIELDS))
    fragments[:, 0] = dx
    fragments[:, 1] = dy
    fragments[:, 6:8] = 1.0 / dpr
    fragments[:, 9] = 1.0
    return fragments


def device_xy(t, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Scene points xy (N, 2) [m] in device pixels under the painter's world transform t: (x (N,), y (N,))."""
    return t.m11() * xy[:, 0] + t.m21() * xy[:, 1] + t.dx(), t.m12() * xy[:, 0] + t.m22() * xy[:, 1] + t.dy()


def sorted_runs(key: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[tuple[int, int]]]:
    """Rows grouped by a non-negative key, one draw call per group: (the stable order that sorts ``key``, the
    sorted keys, the (lo, hi) row ranges of equal keys in that order)."""
    # keys that fit 16 bits get NumPy's radix sort, several times faster than the general stable sort
    order = np.argsort(key.astype(np.uint16) if key.max(initial=0) < 1 << 16 else key, kind="stable")
    key = key.take(order)
    bounds = [0, *(np.flatnonzero(key[1:] != key[:-1]) + 1).tolist(), len(key)] if len(key) else [0]
    return order, key, list(zip(bounds[:-1], bounds[1:]))


def _on_device(device, dx: np.ndarray, dy: np.ndarray, r_px: np.ndarray) -> np.ndarray | None:
    """Indices of the robots whose disc reaches into the device's area, or None when all of them do."""
    width, height = device.width(), device.height()
    # beyond the radius a sprite holds the rim's outer half (at least half a pixel) and a pixel of antialiasing
    reach = r_px * (1.0 + RIM_FRACTION / 2) + 2.0
    far = float(reach.max())
    if dx.min() > -far and dy.min() > -far and dx.max() < width + far and dy.max() < height + far:
        return None
    return np.flatnonzero((dx > -reach) & (dx < width + reach) & (dy > -reach) & (dy < height + reach))


def draw_fragments(painter: QPainter, fragments: np.ndarray, lo: int, hi: int, pixmap: QPixmap):
    """Blit rows lo:hi of ``fragment_rows`` with one drawPixmapFragments call (painter in device pixels)."""
    # Qt gets a pointer to the first PixmapFragment; the rows stay alive in the caller during the call.
    first = shiboken6.wrapInstance(fragments.ctypes.data + lo * fragments.strides[0], QPainter.PixmapFragment)
    painter.drawPixmapFragments(first, hi - lo, pixmap)


class RobotsItem(QGraphicsItem):
    """Every robot of a scene, in world coordinates [m].

    ``set_state(pos, heading, radius, colour_index)`` takes the engine's arrays by reference (no copy):
    pos : (N, 2) float [m]; heading : (N,) float [rad], counter-clockwise from +x; radius : (N,) or scalar [m];
    colour_index : (N,) int, an index into ``palette``. Call it again (or ``update()``) after the arrays change.
    """

    def __init__(self, palette=DEFAULT_PALETTE, parent=None):
        super().__init__(parent)
        self.palette = [QColor(c) for c in palette]
        self.pos_xy = np.empty((0, 2))
        self.heading = np.empty(0)
        self.radius = np.empty(0)
        self.colour_index = np.empty(0, dtype=np.intp)
        self.labels: list[str] | None = None
        self.selected = np.empty(0, dtype=np.intp)
        self._offset_indices = np.empty(0, dtype=np.intp)
        self._offset = (0.0, 0.0)
        self._bounds = QRectF()
        self._pixmaps = PixmapCache()
        self._fragments = np.zeros((0, _FRAGMENT_FIELDS))
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)   # picking is done by `pick`, not by Qt
        self.setZValue(10)

    # --- data -------------------------------------------------------------------------------------------------
    def set_bounds(self, rect: QRectF):
        """The area robots can be in [m] (the world); painting outside it is not guaranteed."""
        self.prepareGeometryChange()
        self._bounds = QRectF(rect)

    def set_palette(self, palette):
        """Colours (anything QColor takes) that ``colour_index`` indexes; the cached robot pixmaps are redrawn."""
        colours = [QColor(c) for c in palette]
        if [c.rgba() for c in colours] != [c.rgba() for c in self.palette]:
            self.palette = colours
            self._pixmaps.clear()
            self.update()

    def set_state(self, pos, heading, radius, colour_index):
        """Show N robots; see the class docstring for shapes and units. Arrays are kept, not copied."""
        pos = np.asarray(pos, dtype=float)
        n = len(pos)
        self.pos_xy = pos.reshape(n, 2)
        self.heading = np.broadcast_to(np.asarray(heading, dtype=float), (n,))
        self.radius = np.broadcast_to(np.asarray(radius, dtype=float), (n,))
        self.colour_index = np.broadcast_to(np.asarray(colour_index, dtype=np.intp), (n,))
        if len(self.selected) and self.selected.max() >= n:
            self.selected = self.selected[self.selected < n]
        self.update()

    def set_labels(self, labels):
        """Names shown next to selected robots (a sequence of N strings), or None."""
        self.labels = list(labels) if labels is not None else None
        self.update()

    def set_selected(self, indices):
        self.selected = np.unique(np.asarray(indices, dtype=np.intp).ravel())
        self.update()

    def set_drag_offset(self, indices, dx: float, dy: float):
        """Draw the robots at ``indices`` shifted by (dx, dy) [m] while the user drags them."""
        self._offset_indices = np.asarray(indices, dtype=np.intp).ravel()
        self._offset = (float(dx), float(dy))
        self.update()

    @property
    def drag_offset(self) -> tuple[float, float]:
        """The (dx, dy) [m] the dragged robots are drawn shifted by."""
        return self._offset

    def clear_drag_offset(self):
        self.set_drag_offset([], 0.0, 0.0)

    @property
    def count(self) -> int:
        return len(self.pos_xy)

    # --- picking ----------------------------------------------------------------------------------------------
    def pick(self, x: float, y: float, tolerance: float = 0.0) -> int:
        """Index of the robot whose disc (grown by ``tolerance`` [m]) contains (x, y) and is nearest; -1 if none."""
        if self.count == 0:
            return -1
        reach = np.hypot(self.pos_xy[:, 0] - x, self.pos_xy[:, 1] - y) - self.radius
        best = int(np.argmin(reach))
        return best if reach[best] <= tolerance else -1

    def indices_in_rect(self, x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
        """Indices of robots whose centre lies in the rectangle (corners in any order) [m]."""
        (x0, x1), (y0, y1) = sorted((x0, x1)), sorted((y0, y1))
        p = self.pos_xy
        return np.flatnonzero((p[:, 0] >= x0) & (p[:, 0] <= x1) & (p[:, 1] >= y0) & (p[:, 1] <= y1))

    # --- QGraphicsItem ----------------------------------------------------------------------------------------
    def boundingRect(self) -> QRectF:
        return self._bounds

    def shape(self) -> QPainterPath:
        return QPainterPath()      # never hit by Qt's item picking or rubber band

    def paint(self, painter: QPainter, option, widget=None):
        if self.count == 0:
            return
        t = painter.worldTransform()
        scale = math.hypot(t.m11(), t.m12())           # [px / m]
        if scale <= 0:
            return
        device = painter.device()
        dpr = device.devicePixelRatioF() if device else 1.0
        xy = self._display_positions()
        # Positions and headings in device pixels: every fragment is then a plain translated blit of a cell of a
        # pixmap drawn once per (colour, size), the fast path of the raster engine; rotating and scaling each
        # fragment costs ~20× more.
        dx, dy = device_xy(t, xy)
        r_px = np.maximum(self.radius * scale, MIN_PIXEL_RADIUS)
        heading, colour_index = self.heading, self.colour_index
        shown = _on_device(device, dx, dy, r_px) if device else None
        if shown is not None:                      # zoomed in: only the robots on screen cost a blit
            dx, dy, r_px, heading, colour_index = (a.take(shown) for a in (dx, dy, r_px, heading, colour_index))
        if len(dx):
            self._blit(painter, t, dpr, dx, dy, r_px, heading, colour_index)
        self._paint_selection(painter, xy, scale)

    def _blit(self, painter: QPainter, t, dpr: float, dx, dy, r_px, heading, colour_index):
        """Draw robots at device pixels (dx, dy) with on-screen radii r_px, in runs of one pixmap each."""
        if t.m12() == 0 and t.m21() == 0 and t.m11() > 0 and abs(t.m22()) == t.m11():
            screen_heading = heading * (HEADING_BINS / (2 * math.pi) * math.copysign(1.0, t.m22()))  # the y flip
        else:
            cos, sin = np.cos(heading), np.sin(heading)
            screen_heading = np.arctan2(t.m12() * cos + t.m22() * sin, t.m11() * cos + t.m21() * sin)
            screen_heading *= HEADING_BINS / (2 * math.pi)
        # HEADING_BINS is a power of two, so the bitwise and is the modulo, negative bins included (and ~6×
        # cheaper than %)
        bins = np.rint(screen_heading, out=screen_heading).astype(np.intp)
        bins &= HEADING_BINS - 1
        steps = np.rint(r_px * (1.0 / RADIUS_STEP)).astype(np.intp)
        colours = np.minimum(np.maximum(colour_index, 0), len(self.palette) - 1)
        n_steps = int(steps.max()) + 1
        # One run per (colour, size); only big robots, drawn from single pixmaps, also split by heading.
        key = colours * n_steps
        key += steps
        key *= HEADING_BINS
        big = steps > SHEET_MAX_RADIUS / RADIUS_STEP
        if big.any():
            key[big] += bins[big]
        order, key, runs = sorted_runs(key)
        fragments = self._fragment_rows(dx.take(order), dy.take(order), dpr)
        bins = bins.take(order)
        painter.save()
        painter.resetTransform()
        for lo, hi in runs:
            rest, heading_bin = divmod(int(key[lo]), HEADING_BINS)
            colour, step = divmod(rest, n_steps)
            radius_px = step * RADIUS_STEP
            if radius_px <= SHEET_MAX_RADIUS:
                pixmap = self._sheet(colour, radius_px, dpr)
                side = pixmap.height()
                np.multiply(bins[lo:hi], side, out=fragments[lo:hi, 2], casting="unsafe")  # the heading's cell
            else:
                pixmap = self._pixmap(colour, radius_px, dpr, heading_bin)
                side = pixmap.width()
                fragments[lo:hi, 2] = 0.0
            fragments[lo:hi, 4:6] = float(side)
            draw_fragments(painter, fragments, lo, hi, pixmap)
        painter.restore()

    def _fragment_rows(self, dx: np.ndarray, dy: np.ndarray, dpr: float) -> np.ndarray:
        """``fragment_rows`` in a buffer kept from frame to frame (only x and y change between frames)."""
        buffer = self._fragments
        if buffer.shape[0] != len(dx) or buffer[0, 6] != 1.0 / dpr:
            buffer = self._fragments = fragment_rows(dx, dy, dpr)
        else:
            buffer[:, 0] = dx
            buffer[:, 1] = dy
        return buffer

    # --- helpers ----------------------------------------------------------------------------------------------
    def _display_positions(self) -> np.ndarray:
        if len(self._offset_indices) == 0 or self._offset == (0.0, 0.0):
            return self.pos_xy
        xy = np.array(self.pos_xy, dtype=float)
        xy[self._offset_indices] += self._offset
        return xy

    def _pixmap(self, colour: int, radius_px: float, dpr: float, heading_bin: int = 0) -> QPixmap:
        """A disc of ``radius_px`` screen pixels with a heading marker at the screen angle
        ``heading_bin`` · 360° / HEADING_BINS (y pointing down, as on screen); drawn once and cached."""
        return self._cached((colour, radius_px, dpr, heading_bin), [heading_bin], colour, radius_px, dpr)

    def _sheet(self, colour: int, radius_px: float, dpr: float) -> QPixmap:
        """Every heading bin of ``_pixmap`` side by side in one row of square cells (bin k at x = k · height)."""
        return self._cached((colour, radius_px, dpr, "sheet"), range(HEADING_BINS), colour, radius_px, dpr)

    def _cached(self, key, heading_bins, colour: int, radius_px: float, dpr: float) -> QPixmap:
        return self._pixmaps.get_or_draw(key, lambda: self._draw(heading_bins, colour, radius_px, dpr))

    def _draw(self, heading_bins, colour: int, radius_px: float, dpr: float) -> QPixmap:
        r = radius_px * dpr
        rim = max(1.0, RIM_FRACTION * r)
        # the rim's outer half and a pixel of antialiasing, no more: every blitted pixel costs, 10,000 a frame
        side = int(math.ceil(2 * r + rim + 1))
        pixmap = QPixmap(side * len(heading_bins), side)
        pixmap.fill(Qt.GlobalColor.transparent)
        fill = self.palette[colour]
        p = QPainter(pixmap)
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        disc_pen = QPen(fill.darker(170), rim)
        marker_pen = QPen(QColor("white") if fill.lightness() < 150 else QColor("black"), max(1.0, 0.22 * r),
                          Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap)
        for cell, heading_bin in enumerate(heading_bins):
            cx, cy = cell * side + side / 2.0, side / 2.0
            p.setPen(disc_pen)
            p.setBrush(fill)
            p.drawEllipse(QPointF(cx, cy), r, r)
            p.setPen(marker_pen)
            angle = heading_bin * 2 * math.pi / HEADING_BINS      # screen angle: y grows downward
            p.drawLine(QPointF(cx, cy), QPointF(cx + 0.9 * r * math.cos(angle), cy + 0.9 * r * math.sin(angle)))
        p.end()
        return pixmap

    def _paint_selection(self, painter: QPainter, xy: np.ndarray, scale: float):
        chosen = self.selected[self.selected < len(xy)][:SELECTION_RING_LIMIT]
        if len(chosen) == 0:
            return
        pen = QPen(QColor("#ffb000"), 2.0)
        pen.setCosmetic(True)
        painter.setPen(pen)
        painter.setBrush(Qt.BrushStyle.NoBrush)
        for i in chosen:
            r = max(float(self.radius[i]), MIN_PIXEL_RADIUS / scale) + 3.0 / scale
            painter.drawEllipse(QPointF(float(xy[i, 0]), float(xy[i, 1])), r, r)
        if len(chosen) == 1 and self.labels is not None and chosen[0] < len(self.labels):
            i = int(chosen[0])
            r = max(float(self.radius[i]), MIN_PIXEL_RADIUS / scale)
            anchor = painter.worldTransform().map(QPointF(float(xy[i, 0]) + r, float(xy[i, 1]) + r))
            painter.save()
            painter.resetTransform()        # text upright although the view flips y
            painter.setPen(QColor("#202020"))
            painter.drawText(anchor + QPointF(3, -3), self.labels[i])
            painter.restore()
