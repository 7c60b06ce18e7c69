"""What the live view draws besides the robots: trails (an image layer), the potential overlay, and a legend.

Trails are an ARGB image over the world in which each engine step stamps every robot's position (and the pixels
between it and the previous one); painting is one ``drawImage``, whatever the number of robots. The image has the
view's pixel density (resampled when the zoom changes), so drawing it is a plain blit, not a scaled one.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPoint, QRectF, Qt
from PySide6.QtGui import QColor, QImage, QPainter, QPixmap, QRegion
from PySide6.QtWidgets import QGraphicsItem, QLabel, QWidget

from robpath.engine.conflicts import Place

TRAIL_MAX_PIXELS = 4_000_000     # trail image area (16 MB); zoomed in further, the image is drawn scaled
TRAIL_MIN_DENSITY = 2.0          # [px / m]
TRAIL_ALPHA = 170
TRAIL_PEN = ((0, 0), (1, 0), (0, 1), (1, 1))     # pixel offsets stamped per position: a 2-pixel line
_PEN_X = np.array([[ox] for ox, _ in TRAIL_PEN], np.intp)
_PEN_Y = np.array([[oy] for _, oy in TRAIL_PEN], np.intp)
MAX_STAMPS = 64                  # pixels stamped between two positions at most (a jump, e.g. a rebuild, is cut)

STATE_PALETTE = ("#8a8f98", "#2ca02c", "#ff7f0e", "#d62728", "#17becf", "#9467bd")      # indexed by Place
STATE_NAMES = ("Task1 wait / parked", "Task2 moving", "Task3 conflict", "Task4 negotiating",
               "Task5 checking", "Task6 waiting")
CONNECTION_PALETTE = ("#b8bcc4", "#2ca02c", "#d62728")         # indexed by realmode.LinkState
CONNECTION_NAMES = ("never seen", "connected", "lost")
ARRIVED_COLOUR = "#8a8f98"
MANUAL_COLOUR = "#e377c2"
OVERLAY_ALPHA = 170

assert len(STATE_PALETTE) == len(Place)


def live_palette(colouring: str, target_palette, modes=()) -> tuple[list[str], list[str]]:
    """(colours, legend names) of a colouring: "state" (Petri-net place), "mode" (the technique's ``modes``:
    (name, colour) pairs), "target" or "connection" (real robots: never seen, connected, lost).

    The last two entries are always "arrived" and "driven by hand" (see ``colour_indices``); the state colouring
    shows arrived robots as Task1 (parked), so its legend leaves "arrived" out; the connection colouring shows
    the connection whatever else is true, so its legend leaves both out.
    """
    if colouring == "state":
        colours, names = list(STATE_PALETTE), list(STATE_NAMES)
    elif colouring == "connection":
        colours, names = list(CONNECTION_PALETTE), list(CONNECTION_NAMES)
    elif colouring == "mode":
        colours, names = [colour for _, colour in modes], [name for name, _ in modes]
    else:
        # the targets' own names are the live view's (``target_legend_names``): it knows the scenario
        colours = list(target_palette)
        names = ["no target"] + [f"target colour {k}" for k in range(1, len(colours))]
    return colours + [ARRIVED_COLOUR, MANUAL_COLOUR], names + ["arrived", "driven by hand"]


def colour_indices(sim, colouring: str, n_colours: int, target_colours=None, connection=None) -> np.ndarray:
    """(N,) intp palette index of every robot for ``live_palette(colouring)`` with ``n_colours`` entries;
    ``connection`` is the (N,) LinkState of real robots (None: never seen)."""
    if colouring == "connection":
        if connection is None or len(connection) != sim.n_robots:
            return np.zeros(sim.n_robots, np.intp)
        return np.asarray(connection, np.intp)
    if colouring == "state":
        # an arrived robot is parked (Task 1) at once: the net moves its token there only at its next update
        index = np.where(sim.arrived, int(Place.TASK1_WAIT_START), sim.place.astype(np.intp))
    elif colouring == "mode":
        index = np.clip(np.asarray(sim.mode, np.intp), 0, max(n_colours - 3, 0))   # a value past the modes: the last
    else:
        index = np.asarray(target_colours, np.intp) if target_colours is not None else np.zeros(sim.n_robots,
                                                                                                 np.intp)
    if colouring != "state":
        index = np.where(sim.arrived, n_colours - 2, index)
    return np.where(sim.manual, n_colours - 1, index)


def _argb(colour: str, alpha: int) -> int:
    """A premultiplied ARGB32 pixel value."""
    c = QColor(colour)
    a = alpha / 255.0
    return (alpha << 24) | (round(c.red() * a) << 16) | (round(c.green() * a) << 8) | round(c.blue() * a)


class TrailsItem(QGraphicsItem):
    """The robots' trails over the world rectangle; ``stamp`` after each step, ``clear`` on Refresh Screen."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setZValue(0.5)                      # above the background and overlay, under obstacles and robots
        self._rect = QRectF()
        self._pixels = np.zeros((1, 1), np.uint32)
        self._image = QImage()
        self._density = 0.0
        self._wanted_density = 0.0
        self._colours = np.zeros(1, np.uint32)
        self._last = None

    def set_world(self, width: float, height: float):
        self.prepareGeometryChange()
        self._rect = QRectF(0.0, 0.0, width, height)
        self._allocate(self._wanted_density or 10.0)

    def set_density(self, pixels_per_metre: float):
        """Follow the view's zoom [px / m]: the trails drawn so far are resampled, not lost."""
        self._wanted_density = float(pixels_per_metre)
        if not self._rect.isEmpty():
            old, old_density = self._pixels, self._density
            self._allocate(pixels_per_metre)
            if self._density != old_density and old.any():
                h, w = self._pixels.shape
                if self._density > old_density:
                    # zoomed in: interpolate, or every trail pixel drawn so far would become a block of pixels
                    source = QImage(old.data, old.shape[1], old.shape[0], 4 * old.shape[1],
                                    QImage.Format.Format_ARGB32_Premultiplied)
                    scaled = source.scaled(w, h, Qt.AspectRatioMode.IgnoreAspectRatio,
                                           Qt.TransformationMode.SmoothTransformation)
                    scaled = scaled.convertToFormat(QImage.Format.Format_ARGB32_Premultiplied)
                    rows = np.frombuffer(scaled.constBits(), np.uint32).reshape(h, scaled.bytesPerLine() // 4)
                    self._pixels[:] = rows[:, :w]
                else:
                    rows = np.minimum((np.arange(h) * old_density / self._density).astype(np.intp),
                                      old.shape[0] - 1)
                    cols = np.minimum((np.arange(w) * old_density / self._density).astype(np.intp),
                                      old.shape[1] - 1)
                    self._pixels[:] = old[rows[:, None], cols[None, :]]

    def _allocate(self, pixels_per_metre: float):
        width, height = self._rect.width(), self._rect.height()
        # never more than TRAIL_MAX_PIXELS, even in a world too large for TRAIL_MIN_DENSITY (kilometres wide)
        most = math.sqrt(TRAIL_MAX_PIXELS / max(width * height, 1e-9))
        density = min(max(TRAIL_MIN_DENSITY, min(float(pixels_per_metre), most)), most)
        w, h = max(1, int(math.ceil(width * density))), max(1, int(math.ceil(height * density)))
        if (h, w) == self._pixels.shape and density == self._density:
            return
        self._density = density
        self._pixels = np.zeros((h, w), np.uint32)
        # The image shares the array's memory; row 0 is the top of the world (y = height), as on screen.
        self._image = QImage(self._pixels.data, w, h, 4 * w, QImage.Format.Format_ARGB32_Premultiplied)
        self._last = None
        self.update()

    def set_palette(self, colours):
        self._colours = np.array([_argb(c, TRAIL_ALPHA) for c in colours], np.uint32)

    def clear(self):
        self._pixels.fill(0)
        self._last = None
        self.update()

    def stamp(self, pos: np.ndarray, colour_index: np.ndarray):
        """Mark (N, 2) positions [m] in colours ``colour_index`` (N,), joined to the previous stamp's."""
        h, w = self._pixels.shape
        top = self._rect.height() * self._density
        p = pos * self._density
        last = self._last if self._last is not None and self._last.shape == p.shape else p
        travel = float(np.max(np.abs(p - last), initial=0.0))
        if last is not p and travel < 1.0:
            # No robot has moved a pixel since the last stamp: wait until one has, then join from there. Zoomed
            # out, a crowd moves a fraction of a pixel a step, so most steps stamp nothing; what is not stamped
            # yet lies under the robots' own discs.
            return
        self._last = p.copy()
        # points 1 px apart at most, back from p to (not including) last, which the previous stamp marked
        count = max(1, int(math.ceil(travel))) if travel * 0 == 0 else MAX_STAMPS + 1
        if count > MAX_STAMPS:                         # NaN, or a jump: no joining line
            last, count = p, 1
        colours = self._colours.take(np.clip(colour_index, 0, len(self._colours) - 1))
        flat = self._pixels.reshape(-1)
        for t in np.linspace(1.0, 0.0, count, endpoint=False) if count > 1 else (1.0,):
            q = last + (p - last) * t
            ix = q[:, 0].astype(np.intp)
            iy = (top - q[:, 1]).astype(np.intp)
            # every pen pixel of every robot as one flat index (pen offset by pen offset, as painted before);
            # compress and one flat store: boolean-mask indexing costs several times more at 10,000 robots
            jx = ix[None, :] + _PEN_X
            jy = iy[None, :] + _PEN_Y
            inside = ((jx >= 0) & (jx < w) & (jy >= 0) & (jy < h)).ravel()
            where, values = (jy * w + jx).ravel(), np.tile(colours, len(TRAIL_PEN))
            if not inside.all():
                where, values = where.compress(inside), values.compress(inside)
            flat[where] = values

    def boundingRect(self) -> QRectF:
        return self._rect

    def paint(self, painter: QPainter, option, widget=None):
        if self._image.isNull():
            return
        on_screen = painter.worldTransform().mapRect(self._rect)
        painter.save()
        painter.resetTransform()          # y up in the scene, rows down in the image: draw in device pixels
        if abs(on_screen.width() - self._image.width()) < 1.0 and abs(on_screen.height() - self._image.height()) < 1.0:
            painter.drawImage(on_screen.topLeft().toPoint(), self._image)     # a plain blit
        else:
            # zoomed in past the image's largest density: interpolated lines, not blocks of pixels
            painter.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform, on_screen.width() > self._image.width())
            painter.drawImage(on_screen, self._image)
        painter.restore()


class OverlayItem(QGraphicsItem):
    """A cached image of the potential U under everything else; ``set_image(image, rect)`` replaces it."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setZValue(-1)
        self._rect = QRectF()
        self._image = QImage()

    def set_image(self, image: QImage, rect: QRectF):
        self.prepareGeometryChange()
        self._image = image
        self._rect = QRectF(rect)
        self.update()

    def boundingRect(self) -> QRectF:
        return self._rect

    def paint(self, painter: QPainter, option, widget=None):
        if not self._image.isNull():
            painter.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform, True)
            painter.drawImage(self._rect, self._image)


LEGEND_STYLE = ("QLabel { background: rgba(255, 255, 255, 170); border: 1px solid #b0b4ba; border-radius: 4px; "
                "padding: 4px 6px; font-size: 11px; }")


class Legend(QLabel):
    """A small key to the robot colours, in the corner of the canvas.

    It shows a picture of the key: a QLabel lays its rich text out again on every paint, ~0.4 ms of every frame
    of a run. ``text()`` is still the key's rich text.
    """

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setObjectName("liveLegend")
        self.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents, True)
        self.html = ""
        self.move(10, 10)

    def show_palette(self, title: str, colours, names):
        rows = "".join(f"<tr><td valign='middle'><span style='color:{c}; font-size:14px'>&#9679;</span></td>"
                       f"<td valign='middle'>&nbsp;{n}</td></tr>"
                       for c, n in zip(colours, names))
        self.html = f"<b>{title}</b><table cellspacing='0' cellpadding='0'>{rows}</table>"
        source = QLabel()
        source.setFont(self.font())
        source.setStyleSheet(LEGEND_STYLE)
        source.setText(self.html)
        source.adjustSize()
        dpr = self.devicePixelRatioF()
        picture = QPixmap(source.size() * dpr)
        picture.setDevicePixelRatio(dpr)
        picture.fill(Qt.GlobalColor.transparent)
        source.render(picture, QPoint(), QRegion(), QWidget.RenderFlag.DrawChildren)
        self.setPixmap(picture)
        self.adjustSize()

    def text(self) -> str:
        """The key's rich text (the label itself shows a picture of it)."""
        return self.html
