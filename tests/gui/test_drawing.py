"""Drawing every obstacle type with simulated mouse events on the canvas."""

import pytest
from PySide6.QtCore import Qt

from robpath.model.obstacles import (
    CircleObstacle,
    LObstacle,
    PointObstacle,
    PolygonObstacle,
    RectObstacle,
    UObstacle,
    WallObstacle,
)


def only_obstacle(window):
    obstacles = window.document.scenario.obstacles
    assert len(obstacles) == 1
    return obstacles[0]


def test_world_is_shown_with_y_up(window):
    view = window.view
    low, high = view.mapFromScene(10, 10), view.mapFromScene(10, 60)
    assert high.y() < low.y()
    assert view.mapFromScene(90, 10).x() > low.x()


def test_draw_rect(window, ui):
    ui.trigger("drawRectAction")
    assert window.scene.tool.name == "rect"
    ui.drag((10, 10), (20, 15))
    o = only_obstacle(window)
    assert isinstance(o, RectObstacle)
    assert o.center == pytest.approx((15, 12.5), abs=2 * ui.pixel)
    assert o.size == pytest.approx((10, 5), abs=2 * ui.pixel)
    assert o.angle == 0 and o.id == "o1"
    assert len(window.scene.obstacle_items()) == 1


def test_draw_circle_centre_then_radius(window, ui):
    ui.trigger("drawCircleAction")
    ui.drag((30, 30), (33, 34))
    o = only_obstacle(window)
    assert isinstance(o, CircleObstacle)
    assert o.center == pytest.approx((30, 30), abs=ui.pixel)
    assert o.radius == pytest.approx(5, abs=2 * ui.pixel)


def test_draw_point(window, ui):
    ui.trigger("drawPointAction")
    ui.click((40, 40))
    o = only_obstacle(window)
    assert isinstance(o, PointObstacle)
    assert o.position == pytest.approx((40, 40), abs=ui.pixel)


def test_draw_polygon_finished_by_double_click(window, ui):
    ui.trigger("drawPolygonAction")
    ui.click((50, 10))
    ui.move_to((55, 12), buttons=Qt.MouseButton.NoButton)
    ui.click((60, 10))
    ui.double_click((55, 20))
    o = only_obstacle(window)
    assert isinstance(o, PolygonObstacle)
    assert len(o.points) == 3
    for got, want in zip(o.points, [(50, 10), (60, 10), (55, 20)]):
        assert got == pytest.approx(want, abs=ui.pixel)


def test_draw_polygon_finished_by_enter(window, ui):
    ui.trigger("drawPolygonAction")
    for xy in [(10, 40), (20, 40), (20, 50), (10, 50)]:
        ui.click(xy)
    assert window.document.scenario.obstacles == ()
    ui.key(Qt.Key.Key_Return)
    o = only_obstacle(window)
    assert isinstance(o, PolygonObstacle) and len(o.points) == 4


def test_draw_wall_polyline(window, ui):
    ui.trigger("drawWallAction")
    for xy in [(40, 5), (40, 25), (55, 25)]:
        ui.click(xy)
    ui.key(Qt.Key.Key_Enter)
    o = only_obstacle(window)
    assert isinstance(o, WallObstacle)
    assert len(o.points) == 3 and o.thickness > 0
    assert o.points[1] == pytest.approx((40, 25), abs=ui.pixel)


@pytest.mark.parametrize("action, cls", [("drawUAction", UObstacle), ("drawLAction", LObstacle)])
def test_draw_letter_by_outer_box(window, ui, action, cls):
    ui.trigger(action)
    ui.drag((60, 30), (68, 36))
    o = only_obstacle(window)
    assert isinstance(o, cls)
    assert o.center == pytest.approx((64, 33), abs=2 * ui.pixel)
    assert o.size == pytest.approx((8, 6), abs=2 * ui.pixel)
    assert 0 < o.thickness <= min(o.size) / 3


def test_escape_cancels_the_drawing(window, ui):
    ui.trigger("drawPolygonAction")
    ui.click((10, 10))
    ui.click((20, 10))
    ui.key(Qt.Key.Key_Escape)
    assert not window.scene.drawing
    ui.click((20, 20))
    ui.key(Qt.Key.Key_Return)          # only one point since the cancel: no polygon
    assert window.document.scenario.obstacles == ()
    ui.key(Qt.Key.Key_Escape)          # nothing in progress: back to select
    assert window.scene.tool.name == "select"
    assert window.findChild(type(window.actions["selectModeAction"]), "selectModeAction").isChecked()


def test_drag_preview_is_shown_while_dragging(window, ui):
    ui.trigger("drawRectAction")
    ui.press((10, 10))
    ui.move_to((14, 13))
    assert window.scene._preview.isVisible()
    assert window.scene._preview.path().boundingRect().width() == pytest.approx(4, abs=2 * ui.pixel)
    ui.release((14, 13))
    assert not window.scene._preview.isVisible()


def test_a_click_is_not_a_rectangle(window, ui):
    ui.trigger("drawRectAction")
    ui.click((10, 10))
    assert window.document.scenario.obstacles == ()


def test_snap_to_grid(window, ui):
    ui.trigger("snapToGridAction")
    step = window.scene.grid_step
    ui.trigger("drawPointAction")
    ui.click((40.3 * step, 20.4 * step))
    assert only_obstacle(window).position == pytest.approx((40 * step, 20 * step))


def test_each_drawing_is_one_undo_step(window, ui):
    ui.trigger("drawRectAction")
    ui.drag((10, 10), (20, 15))
    ui.drag((30, 10), (40, 15))
    assert window.undo_stack.count() == 2
    ui.trigger("undoAction")
    assert len(window.document.scenario.obstacles) == 1
