"""Selecting, moving, deleting, the property panel, and undo/redo over a whole editing session."""

from dataclasses import replace

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDoubleSpinBox

from robpath.gui.dialogs import AreaPlacement
from robpath.model.entities import RobotSpec
from robpath.model.obstacles import CircleObstacle, RectObstacle
from robpath.model.scenario import Scenario


def draw_rect(ui, a=(10, 10), b=(20, 16)):
    ui.trigger("drawRectAction")
    ui.drag(a, b)
    ui.trigger("selectModeAction")


def test_move_an_obstacle_by_drag_is_one_undo_step(window, ui):
    draw_rect(ui)
    before = window.document.scenario
    steps = window.undo_stack.count()
    ui.drag((15, 13), (45, 33), steps=10)
    moved = window.document.scenario.obstacles[0]
    assert moved.center == pytest.approx((45, 33), abs=3 * ui.pixel)
    assert moved.size == before.obstacles[0].size
    assert window.undo_stack.count() == steps + 1
    ui.trigger("undoAction")
    assert window.document.scenario == before
    ui.trigger("redoAction")
    assert window.document.scenario.obstacles[0] == moved


def test_click_without_moving_records_nothing(window, ui):
    draw_rect(ui)
    steps = window.undo_stack.count()
    ui.click((15, 13))
    assert window.scene.selected_keys() == [("obstacle", 0)]
    assert window.undo_stack.count() == steps


def test_move_with_snap_lands_on_the_grid(window, ui):
    window.document.reset(Scenario(obstacles=(CircleObstacle(id="o1", center=(20.3, 20.3), radius=2),)))
    ui.trigger("snapToGridAction")
    step = window.scene.grid_step
    ui.drag((20.3, 20.3), (30.1, 30.2))
    cx, cy = window.document.scenario.obstacles[0].center
    assert cx / step == pytest.approx(round(cx / step)) and cy / step == pytest.approx(round(cy / step))


def test_delete_selection(window, ui):
    draw_rect(ui)
    draw_rect(ui, (30, 30), (36, 34))
    ui.click((33, 32))
    ui.trigger("deleteAction")
    obstacles = window.document.scenario.obstacles
    assert len(obstacles) == 1 and obstacles[0].center == pytest.approx((15, 13), abs=2 * ui.pixel)
    assert window.scene.selected_keys() == []


def test_rubber_band_selects_items_and_robots(window, ui):
    draw_rect(ui, (10, 10), (14, 14))
    ui.trigger("placeRobotAction")
    ui.click((20, 12))
    ui.click((60, 50))
    ui.trigger("selectModeAction")
    ui.drag((5, 5), (25, 20))
    assert sorted(window.scene.selected_keys()) == [("obstacle", 0), ("robot", 0)]
    assert list(window.scene.robots_item.selected) == [0]


def test_select_all_then_delete_empties_the_scenario(window, ui, dialog_log):
    draw_rect(ui)
    dialog_log.placement = AreaPlacement(30, "grid", True)
    ui.trigger("placeRobotsInAreaAction")
    ui.drag((40, 40), (60, 60))
    ui.trigger("placeTargetAction")
    ui.click((90, 60))
    ui.trigger("selectAllAction")
    assert len(window.scene.selected_keys()) == 3
    ui.trigger("deleteAction")
    s = window.document.scenario
    assert s.obstacles == () and s.robots == () and s.targets == ()


def test_deleting_a_target_sends_its_robots_to_the_nearest(window, ui, dialog_log):
    ui.trigger("placeTargetAction")
    ui.click((90, 60))
    ui.trigger("placeRobotAction")
    ui.click((10, 10))
    ui.trigger("selectModeAction")
    ui.click((10, 10))
    dialog_log.assign = (True, "t1")
    ui.trigger("assignTargetAction")
    ui.click((90, 60))
    ui.trigger("deleteAction")
    assert window.document.scenario.targets == ()
    assert window.document.scenario.robots[0].target is None


def test_property_panel_edits_are_undoable(window, ui):
    draw_rect(ui)
    ui.click((15, 13))
    panel = window.properties
    width = panel.editor("size.0")
    assert isinstance(width, QDoubleSpinBox)
    assert width.value() == pytest.approx(10, abs=2 * ui.pixel)
    steps = window.undo_stack.count()
    width.setValue(3.0)
    width.setValue(4.0)                 # the same field again: merged into one step
    panel.editor("angle").setValue(30.0)
    o = window.document.scenario.obstacles[0]
    assert isinstance(o, RectObstacle) and o.size[0] == 4.0 and o.angle == 30.0
    assert window.undo_stack.count() == steps + 2
    ui.trigger("undoAction")
    ui.trigger("undoAction")
    assert window.document.scenario.obstacles[0].size[0] == pytest.approx(10, abs=2 * ui.pixel)
    assert panel.editor("size.0").value() == pytest.approx(10, abs=2 * ui.pixel)   # the form follows undo


def test_property_panel_robot_parameters(window, ui):
    ui.trigger("placeTargetAction")
    ui.click((90, 60))
    ui.trigger("placeRobotAction")
    ui.click((10, 10))
    ui.trigger("selectModeAction")
    ui.click((10, 10))
    panel = window.properties
    panel.editor("heading").setValue(90.0)
    panel.editor("max_speed").setValue(0.5)
    target = panel.editor("target")
    target.setCurrentIndex(target.findData("t1"))
    panel.editor("position.0").setValue(12.0)
    robot = window.document.scenario.robots[0]
    assert isinstance(robot, RobotSpec)
    assert (robot.heading, robot.max_speed, robot.target, robot.position[0]) == (90.0, 0.5, "t1", 12.0)
    panel.editor("max_speed").setValue(panel.editor("max_speed").minimum())    # back to "default"
    assert window.document.scenario.robots[0].max_speed is None


def test_scenario_properties_when_nothing_is_selected(window, ui):
    panel = window.properties
    name = panel.editor("name")
    name.setText("Dead ends")
    name.editingFinished.emit()
    assert window.document.scenario.name == "Dead ends"
    assert window.windowTitle().startswith("Dead ends")
    panel.editor("world.width").setValue(50.0)
    assert window.document.scenario.world.width == 50.0


def test_a_long_scenario_name_shows_its_start_and_all_of_it_as_a_tooltip(window, ui):
    long_name = "Benchmark world with every robot and target written out, 10000 robots"
    window.document.push(replace(window.document.scenario, name=long_name), "Rename")
    name = window.properties.editor("name")
    assert name.text() == long_name
    assert name.cursorPosition() == 0
    assert name.toolTip().endswith("\n" + long_name)


def test_undo_back_to_the_start_and_redo_to_the_end(window, ui, dialog_log):
    start = window.document.scenario
    ui.trigger("drawRectAction")
    ui.drag((10, 10), (20, 15))
    ui.trigger("drawCircleAction")
    ui.drag((40, 40), (42, 42))
    ui.trigger("drawWallAction")
    for xy in [(60, 5), (60, 25), (75, 25)]:
        ui.click(xy)
    ui.key(Qt.Key.Key_Return)
    ui.trigger("placeTargetAction")
    ui.click((90, 60))
    ui.trigger("placeRobotAction")
    ui.click((5, 5))
    dialog_log.placement = AreaPlacement(100, "random", False)
    ui.trigger("placeRobotsInAreaAction")
    ui.drag((20, 30), (35, 45))
    ui.trigger("selectModeAction")
    ui.drag((15, 12), (25, 50))                 # move the rectangle
    ui.click((40, 40))
    ui.trigger("deleteAction")                  # delete the circle
    end = window.document.scenario
    assert len(end.obstacles) == 2 and len(end.robots) == 101 and len(end.targets) == 1
    assert window.undo_stack.count() == 8
    assert window.isWindowModified()
    for _ in range(window.undo_stack.count()):
        ui.trigger("undoAction")
    assert window.document.scenario == start
    assert not window.isWindowModified()
    for _ in range(window.undo_stack.count()):
        ui.trigger("redoAction")
    assert window.document.scenario == end
    assert window.scene.robots_item.count == 101
