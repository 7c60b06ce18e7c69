"""Maps in the window: the occupancy grids drawn as the background (one image under everything else, so editing
happens on top of them) and File ▸ Import Map…, which opens a ROS or MovingAI map as a new scenario.

``install(window)`` adds both to a MainWindow; the map layer follows the document.
"""

from __future__ import annotations

import os

import numpy as np
from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QImage, QPainter
from PySide6.QtWidgets import QFileDialog, QGraphicsItem

from robpath.errors import RobpathError
from robpath.gui.dialogs import MessageBox

MAP_FILTER = "Maps (*.yaml *.yml *.map);;ROS map_server maps (*.yaml *.yml);;MovingAI maps (*.map);;All files (*)"
OCCUPIED_ARGB = 0xFF3C3F44        # the colour of an occupied cell
FREE_ARGB = 0x00000000            # free cells let the world's own background show
MAP_Z = -2.0                      # under the potential overlay (−1), the trails and every item


def grid_image(occupied: np.ndarray) -> QImage:
    """A QImage of a grid (rows, cols), row 0 at the bottom as in the world; the view flips y, so image row 0 is
    grid row 0."""
    rows, cols = occupied.shape
    image = QImage(cols, rows, QImage.Format.Format_ARGB32_Premultiplied)
    view = np.frombuffer(image.bits(), np.uint32, count=image.bytesPerLine() // 4 * rows).reshape(rows, -1)
    view[:, :cols] = np.where(occupied, np.uint32(OCCUPIED_ARGB), np.uint32(FREE_ARGB))
    return image


class MapLayer(QGraphicsItem):
    """Every map obstacle of the scenario as an image at its place; not selectable, takes no mouse button."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setZValue(MAP_Z)
        self._maps: list[tuple[QRectF, QImage]] = []
        self._key: tuple = ()
        self._rect = QRectF()

    @property
    def maps(self) -> list[tuple[QRectF, QImage]]:
        return list(self._maps)

    def set_scenario(self, scenario) -> None:
        maps = [o for o in scenario.obstacles if o.type == "map" and o.grid is not None]
        key = tuple((id(o.grid), o.origin) for o in maps)
        if key == self._key:
            return
        self.prepareGeometryChange()
        self._key = key
        self._maps = []
        for o in maps:
            w, h = o.grid.size
            self._maps.append((QRectF(o.origin[0], o.origin[1], w, h), grid_image(o.grid.occupied)))
        self._rect = QRectF()
        for rect, _ in self._maps:
            self._rect = self._rect.united(rect)
        self.update()

    def boundingRect(self) -> QRectF:
        return self._rect

    def paint(self, painter: QPainter, option, widget=None):
        # cells stay crisp squares when zoomed in: no smoothing
        painter.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform, False)
        for rect, image in self._maps:
            painter.drawImage(rect, image)


class MapDialogs:
    """The file dialog of File ▸ Import Map… (a classmethod, so tests can answer it)."""

    @classmethod
    def ask(cls, parent, directory: str = "") -> str | None:
        path, _ = QFileDialog.getOpenFileName(parent, "Import map", directory, MAP_FILTER)
        return path or None


def import_into(window, path: str) -> bool:
    """Open the map at ``path`` as a new, unsaved scenario in ``window`` (its MovingAI ``.scen`` of the same name,
    if there is one, gives the robots); a bad map is reported and the current document stays."""
    from robpath.io.map_import import import_map

    if not window.maybe_save():
        return False
    stem, suffix = os.path.splitext(path)
    scen = stem + ".scen" if suffix.lower() == ".map" and os.path.exists(stem + ".scen") else None
    try:
        scenario = import_map(path, stem + ".yaml", scen=scen)
        from robpath.io.checks import check_scenario
        check_scenario(scenario)
    except RobpathError as err:
        MessageBox.show_error(window, str(err))
        return False
    window.simulation.discard()
    window.document.reset(scenario)
    window.scene.clear_selection()
    window.view.auto_fit = True
    window.view.fit_world()
    window.show_status(f"Imported {path}" + (f" with the agents of {os.path.basename(scen)}" if scen else ""))
    return True


def install(window) -> MapLayer:
    """Add the map layer to the window's scene and File ▸ Import Map… after File ▸ Open."""
    from robpath.gui.editor.menus import make_action

    layer = MapLayer()
    window.scene.addItem(layer)
    window.map_layer = layer
    window.document.changed.connect(lambda: layer.set_scenario(window.document.scenario))
    layer.set_scenario(window.document.scenario)

    def ask_and_import():
        start = str(window.document.path.parent) if window.document.path else ""
        path = MapDialogs.ask(window, start)
        if path:
            import_into(window, path)

    action = make_action(window, "importMapAction", "Import &Map...", ask_and_import,
                         tip="Open a ROS map_server map (.yaml) or a MovingAI map (.map) as a new scenario")
    window.actions.by_name["importMapAction"] = action
    file_menu = window.menuBar().findChild(type(window.actions.recent_menu), "fileMenu")
    if file_menu is not None:
        file_menu.insertAction(window.actions.recent_menu.menuAction(), action)
    return layer
