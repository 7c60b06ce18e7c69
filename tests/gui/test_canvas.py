"""The canvas view (zoom at the cursor, pan, fit, grid) and the all-robots item's array API."""

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QImage, QPainter, QWheelEvent
from PySide6.QtWidgets import QApplication

from robpath.gui.editor.canvas import EditorScene, grid_step_for
from robpath.gui.editor.robots_item import RobotsItem


def test_wheel_zooms_at_the_cursor(window):
    view = window.view
    anchor = QPoint(300, 200)
    before = view.mapToScene(anchor)
    scale = view.pixels_per_metre
    event = QWheelEvent(QPointF(anchor), QPointF(view.viewport().mapToGlobal(anchor)), QPoint(0, 0), QPoint(0, 240),
                        Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier, Qt.ScrollPhase.NoScrollPhase, False)
    QApplication.sendEvent(view.viewport(), event)
    assert view.pixels_per_metre == pytest.approx(scale * 1.44)
    after = view.mapToScene(anchor)
    assert (after.x(), after.y()) == pytest.approx((before.x(), before.y()), abs=2 / view.pixels_per_metre)
    assert window.scene.pixel_size == pytest.approx(1 / view.pixels_per_metre)


def test_middle_button_drag_pans(window, ui):
    view = window.view
    centre = view.mapToScene(view.viewport().rect().center())
    start = QPointF(view.mapFromScene(50, 35))
    ui.drag_px(start, start + QPointF(-10 / ui.pixel, 0), button=Qt.MouseButton.MiddleButton)
    moved = view.mapToScene(view.viewport().rect().center())
    assert moved.x() == pytest.approx(centre.x() + 10, abs=3 * ui.pixel)
    assert window.document.scenario.obstacles == () and window.undo_stack.count() == 0


def test_space_drag_pans_instead_of_selecting(window, ui, qtbot):
    view = window.view
    centre = view.mapToScene(view.viewport().rect().center())
    qtbot.keyPress(view, Qt.Key.Key_Space)
    start = QPointF(view.mapFromScene(50, 35))
    ui.drag_px(start, start + QPointF(0, -10 / ui.pixel))
    qtbot.keyRelease(view, Qt.Key.Key_Space)
    moved = view.mapToScene(view.viewport().rect().center())
    assert moved.y() == pytest.approx(centre.y() - 10, abs=3 * ui.pixel)


def test_fit_shows_the_whole_world(window):
    window.view.zoom_by(7.0)
    window.findChild(type(window.actions["fitWorldAction"]), "fitWorldAction").trigger()
    shown = window.view.mapToScene(window.view.viewport().rect()).boundingRect()
    assert shown.contains(QRectF(0, 0, 100, 70))
    assert shown.width() < 130 or shown.height() < 95


@pytest.mark.parametrize("ppm, step", [(10.0, 2.0), (100.0, 0.2), (1.0, 20.0), (3.0, 5.0)])
def test_grid_lines_are_never_denser_than_the_minimum(ppm, step):
    assert grid_step_for(ppm) == pytest.approx(step)


def test_robots_item_keeps_the_engine_arrays_and_picks_by_nearest_search(qapp):
    item = RobotsItem()
    pos = np.array([[1.0, 1.0], [5.0, 5.0], [5.6, 5.0]])
    heading = np.zeros(3)
    item.set_state(pos, heading, 0.25, np.array([0, 1, 2]))
    assert np.shares_memory(item.pos_xy, pos) and np.shares_memory(item.heading, heading)
    assert item.pick(5.1, 5.0) == 1
    assert item.pick(5.5, 5.1) == 2
    assert item.pick(3.0, 3.0) == -1
    assert item.pick(1.3, 1.0, tolerance=0.1) == 0
    assert list(item.indices_in_rect(6, 6, 4, 4)) == [1, 2]
    pos[0] = (9.0, 9.0)                     # the engine moves a robot in place
    assert item.pick(9.0, 9.0) == 0


def test_robots_item_paints_ten_thousand_robots(qapp):
    scene = EditorScene()
    world_w, world_h = 100.0, 100.0
    scene.set_world(scene.world.__class__(world_w, world_h))
    rng = np.random.default_rng(1)
    n = 10_000
    pos = rng.uniform(1, 99, (n, 2))
    pos[0] = (10.0, 90.0)                   # one known robot, drawn red on top, heading +x
    colour = np.ones(n, dtype=np.intp)
    colour[0] = 2
    heading = rng.uniform(-np.pi, np.pi, n)
    heading[0] = 0.0
    scene.robots_item.set_state(pos, heading, 0.3, colour)
    image = QImage(400, 400, QImage.Format.Format_ARGB32_Premultiplied)
    image.fill(QColor("white"))
    painter = QPainter(image)
    painter.setTransform(painter.transform().fromScale(4, -4) * painter.transform().fromTranslate(0, 400))
    scene.robots_item.paint(painter, None)
    painter.end()
    pixel = image.pixelColor(40 - 2, 400 - 360)      # y up: world y 90 is 40 px from the top; behind the marker
    red = QColor(scene.robots_item.palette[2])
    assert abs(pixel.red() - red.red()) < 40 and abs(pixel.green() - red.green()) < 40
    covered = sum(image.pixelColor(x, y) != QColor("white") for x in range(0, 400, 8) for y in range(0, 400, 8))
    assert covered > 0.2 * 50 * 50


def _paint_robots(item: RobotsItem, size: int, pixels_per_metre: float, origin=(0.0, 0.0)) -> QImage:
    """The item painted into a white size × size image, y up, world point ``origin`` at the bottom-left corner."""
    image = QImage(size, size, QImage.Format.Format_ARGB32_Premultiplied)
    image.fill(QColor("white"))
    painter = QPainter(image)
    painter.translate(0, size)
    painter.scale(pixels_per_metre, -pixels_per_metre)
    painter.translate(-origin[0], -origin[1])
    item.paint(painter, None)
    painter.end()
    return image


@pytest.mark.parametrize("heading", [0.0, 0.6, np.pi / 2, -3 * np.pi / 4, 3.0, 7.0, -100.0])
def test_robot_heading_marker_points_along_the_heading(qapp, heading):
    # 10 px radius on screen; any angle, also unwrapped or negative, must put the marker on the heading's side
    item = RobotsItem()
    item.set_state(np.array([[5.0, 5.0]]), np.array([heading]), 1.0, np.array([1]))
    image = _paint_robots(item, 100, 10.0)
    fill = QColor(item.palette[1])
    cx, cy = 50, 50
    ahead = image.pixelColor(round(cx + 6 * np.cos(heading)), round(cy - 6 * np.sin(heading)))
    behind = image.pixelColor(round(cx - 6 * np.cos(heading)), round(cy + 6 * np.sin(heading)))
    assert ahead.lightness() > 200                      # the white marker
    assert abs(behind.red() - fill.red()) < 30 and abs(behind.blue() - fill.blue()) < 30


def test_zoomed_in_only_robots_on_screen_are_drawn_but_edge_robots_are_whole(qapp):
    # a 200 × 200 m crowd seen through a 10 × 10 m window: robots off screen are skipped, one whose centre lies
    # just outside the left edge still shows the part of its disc that is inside
    rng = np.random.default_rng(4)
    pos = rng.uniform(0, 200, (20_000, 2))
    pos[0] = (99.8, 105.0)                  # centre 2 px left of the window (x from 100 m), radius 5 px
    pos[1] = (105.0, 105.0)
    item = RobotsItem()
    item.set_state(pos, np.zeros(len(pos)), 0.5, np.ones(len(pos), np.intp))
    image = _paint_robots(item, 100, 10.0, origin=(100.0, 100.0))
    assert image.pixelColor(1, 50) != QColor("white")
    assert image.pixelColor(45, 50) != QColor("white")


class _Device:
    def __init__(self, width, height):
        self._size = (width, height)

    def width(self):
        return self._size[0]

    def height(self):
        return self._size[1]


def test_on_device_keeps_every_disc_that_reaches_the_area():
    from robpath.gui.editor.robots_item import _on_device
    dx = np.array([50.0, -3.0, -9.0, 104.0, 50.0, 50.0])
    dy = np.array([50.0, 50.0, 50.0, 50.0, -6.9, 120.0])
    r = np.full(6, 5.0)
    # reach is the radius plus 2 px of rim and antialiasing: −3 and −6.9 (dy) reach in, −9 and 120 do not
    assert _on_device(_Device(100, 100), dx, dy, r).tolist() == [0, 1, 3, 4]
    assert _on_device(_Device(100, 100), dx[:2], dy[:2], r[:2]) is None      # all on screen: no copies


@pytest.mark.parametrize("offset", [0, 1 << 16])          # 16-bit keys take the radix sort, larger ones not
def test_sorted_runs_groups_equal_keys_in_a_stable_order(offset):
    from robpath.gui.editor.robots_item import sorted_runs
    order, key, runs = sorted_runs(np.array([3, 1, 3, 0, 1]) + offset)
    assert order.tolist() == [3, 1, 4, 0, 2]
    assert (key - offset).tolist() == [0, 1, 1, 3, 3]
    assert runs == [(0, 1), (1, 3), (3, 5)]
    assert sorted_runs(np.empty(0, np.intp))[2] == []
