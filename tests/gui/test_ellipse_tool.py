"""The ellipse in the window: its tool in the Obstacle menu and on the toolbar, drawn by dragging its box on the
canvas, edited in the property panel, saved and opened again."""

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QMenu, QToolBar

from robpath.gui.main_window import MainWindow
from robpath.io import load_scenario
from robpath.model.obstacles.ellipse import EllipseObstacle


def test_in_the_obstacle_menu_and_on_the_toolbar_with_its_icon_and_key(window):
    action = window.findChild(QAction, "drawEllipseAction")
    assert action is not None and action.text() == "&Ellipse" and action.shortcut().toString() == "E"
    assert action in window.findChild(QMenu, "obstacleMenu").actions()
    bar = window.findChild(QToolBar, "mainToolBar")
    assert action in bar.actions() and not action.icon().isNull()
    assert action.toolTip() == "Ellipse (E)"


def draw_by_the_toolbar(window, ui):
    bar = window.findChild(QToolBar, "mainToolBar")
    QTest.mouseClick(bar.widgetForAction(window.findChild(QAction, "drawEllipseAction")), Qt.MouseButton.LeftButton)
    assert window.scene.tool.name == "ellipse"
    ui.drag((20, 20), (30, 26))


def test_drawn_by_dragging_its_box(window, ui):
    draw_by_the_toolbar(window, ui)
    (o,) = window.document.scenario.obstacles
    assert isinstance(o, EllipseObstacle)
    assert o.center == pytest.approx((25, 23), abs=2 * ui.pixel)
    assert o.semi_axes == pytest.approx((5, 3), abs=2 * ui.pixel)
    assert o.angle == 0 and o.id == "o1"
    assert len(window.scene.obstacle_items()) == 1


def test_a_click_is_not_an_ellipse(window, ui):
    ui.trigger("drawEllipseAction")
    ui.click((20, 20))
    assert window.document.scenario.obstacles == ()


def test_its_fields_in_the_property_panel(window, ui):
    draw_by_the_toolbar(window, ui)
    ui.trigger("selectModeAction")
    ui.click((25, 23))
    panel = window.properties
    a = panel.editor("semi_axes.0")
    assert a.value() == pytest.approx(5, abs=2 * ui.pixel) and "[metres]" in a.toolTip()
    assert "[degrees]" in panel.editor("angle").toolTip()
    a.lineEdit().selectAll()
    QTest.keyClicks(a.lineEdit(), "7")
    QTest.keyClick(a.lineEdit(), Qt.Key.Key_Return)
    (o,) = window.document.scenario.obstacles
    assert o.semi_axes[0] == 7.0


def test_saved_and_opened_again(window, ui, tmp_path, settings):
    draw_by_the_toolbar(window, ui)
    drawn = window.document.scenario
    path = tmp_path / "egg.yaml"
    assert window.save_as(path)
    assert "type: ellipse" in path.read_text()
    assert load_scenario(path) == drawn
    other = MainWindow(settings=settings)
    try:
        assert other.open_scenario(path)
        assert other.document.scenario == drawn
        assert len(other.scene.obstacle_items()) == 1
    finally:
        other.close()
        other.deleteLater()
