"""What surprised people in the window, each through real input events: a click that moved things, keys that did
nothing, a tool that stayed armed, stale words, lost trails, a lost run, a view that moved by itself."""

import numpy as np
from PySide6.QtCore import QEvent, QPointF, Qt
from PySide6.QtGui import QAction
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QLabel, QPushButton

from robpath.gui.live_tools import Tool
from robpath.model.entities import RobotSpec, Target
from robpath.model.obstacles import CircleObstacle
from robpath.model.params import World
from robpath.model.scenario import Scenario

WAIT_MS = 60_000


def yard() -> Scenario:
    return Scenario(name="surprises", world=World(60.0, 40.0, True),
                    obstacles=(CircleObstacle(id="rock", center=(30.0, 20.0), radius=2.0),),
                    robots=(RobotSpec(id="r1", position=(5.0, 10.0)), RobotSpec(id="r2", position=(5.0, 30.0))),
                    targets=(Target(id="t1", position=(50.0, 20.0), radius=3.0),))


def opened(window, scenario=None):
    window.document.reset(scenario or yard())
    window.view.fit_world()
    QApplication.processEvents()
    return window.simulation


def settle():
    for _ in range(3):
        QApplication.processEvents()


def press_nudge_release(ui, xy, nudge_px: float):
    """Press at ``xy`` [m], let the window relayout, move ``nudge_px`` screen pixels, release there."""
    start = QPointF(ui.view.mapFromScene(QPointF(*xy)))
    ui._send_px(QEvent.Type.MouseButtonPress, start)
    settle()
    end = start + QPointF(nudge_px, 0.0)
    ui._send_px(QEvent.Type.MouseMove, end, button=Qt.MouseButton.NoButton, buttons=Qt.MouseButton.LeftButton)
    ui._send_px(QEvent.Type.MouseButtonRelease, end)
    settle()


# --- 1: a plain click never moves what it selects -----------------------------------------------------------
def test_a_click_with_a_tremor_selects_a_target_without_moving_it(window, ui):
    opened(window)
    small = QApplication.startDragDistance() - 1
    press_nudge_release(ui, (50.0, 20.0), small)
    assert window.scene.selected_keys() == [("target", 0)]
    assert window.document.scenario.targets[0].position == (50.0, 20.0)
    assert window.undo_stack.count() == 0 and not window.document.dirty


def test_a_click_selects_a_robot_or_an_obstacle_without_moving_it(window, ui):
    opened(window)
    small = QApplication.startDragDistance() - 1
    press_nudge_release(ui, (30.0, 21.0), small)
    assert window.scene.selected_keys() == [("obstacle", 0)]
    press_nudge_release(ui, (5.0, 10.0), small)
    assert window.scene.selected_keys() == [("robot", 0)]
    assert window.document.scenario.obstacles[0].center == (30.0, 20.0)
    assert window.document.scenario.robots[0].position == (5.0, 10.0)
    assert window.undo_stack.count() == 0


def test_a_drag_beyond_the_drag_distance_still_moves(window, ui):
    opened(window)
    press_nudge_release(ui, (50.0, 20.0), QApplication.startDragDistance() + 20)
    x, y = window.document.scenario.targets[0].position
    assert x > 50.0 and y == 20.0 and window.undo_stack.count() == 1


# --- 6: the view changes only when the user zooms, pans or asks to fit --------------------------------------
def test_selecting_and_starting_never_move_the_view(window, ui):
    ctl = opened(window)
    view = window.view
    before = view.transform(), view.mapToScene(0, 0), view.viewport().size()
    for xy in ((50.0, 20.0), (30.0, 21.0), (5.0, 10.0), (15.0, 35.0)):    # a target, an obstacle, a robot, nothing
        ui.click(xy)
        settle()
        assert (view.transform(), view.mapToScene(0, 0), view.viewport().size()) == before, xy
    ui.trigger("startAction")
    settle()
    ui.trigger("pauseAction")
    assert ctl.legend.isVisible()
    assert (view.transform(), view.mapToScene(0, 0)) == before[:2]


# --- 2: once a robot is chosen, the arrows drive it from anywhere but a text field ---------------------------
def test_after_choosing_by_id_the_arrows_drive_at_once_wherever_the_focus_is(window, ui, qtbot):
    ctl = opened(window)
    dialog = window.live_actions.show_manual_dialog()
    dialog.activateWindow()
    dialog.id_edit.setFocus()
    QTest.keyClicks(dialog.id_edit, "r1")
    QTest.keyClick(dialog.id_edit, Qt.Key.Key_Return)
    assert dialog.robot == 0
    focus = QApplication.focusWidget() or dialog
    QTest.keyPress(focus, Qt.Key.Key_Left)                     # held: it turns
    assert ctl.sim.manual[0] and ctl.sim.manual_command[0, 1] > 0
    QTest.keyRelease(focus, Qt.Key.Key_Left)
    assert ctl.sim.manual_command[0, 1] == 0
    QTest.keyClick(window.view, Qt.Key.Key_Up)                 # from the main window too
    assert ctl.sim.manual_command[0, 0] > 0
    QTest.keyClick(window.view, Qt.Key.Key_Down)
    assert ctl.sim.manual_command[0, 0] < 0
    dialog.id_edit.setFocus()                                  # typing in a text field: the arrows edit the text
    if QApplication.focusWidget() is dialog.id_edit:
        dialog.id_edit.setCursorPosition(2)
        QTest.keyClick(dialog.id_edit, Qt.Key.Key_Left)
        assert dialog.id_edit.cursorPosition() == 1 and ctl.sim.manual_command[0, 1] == 0
    dialog.close()
    QTest.keyClick(window.view, Qt.Key.Key_Up)                 # released: the arrows are the view's again
    assert not ctl.sim.manual.any()


# --- 3: "Pick on canvas" ends with the dialog, Esc or V -------------------------------------------------------
def test_pick_on_canvas_ends_when_the_dialog_closes_and_with_escape_or_v(window, ui):
    opened(window)
    tools = window.live_tools
    dialog = window.live_actions.show_manual_dialog()
    pick = dialog.findChild(QPushButton, "manualPickButton")
    pick.click()
    assert tools.tool == Tool.PICK_ROBOT
    dialog.close()
    assert tools.tool == Tool.NONE
    ui.trigger("drawCircleAction")                             # the drawing tools work again
    ui.drag((15.0, 15.0), (17.0, 15.0))
    assert len(window.document.scenario.obstacles) == 2
    dialog = window.live_actions.show_manual_dialog()
    pick.click()
    QTest.keyClick(window.view, Qt.Key.Key_Escape)
    assert tools.tool == Tool.NONE
    pick.click()
    ui.trigger("selectModeAction")                             # V
    assert tools.tool == Tool.NONE
    dialog.close()


# --- 4 and 11: the dialog does not keep a robot the engine no longer has ---------------------------------------
def test_start_again_and_new_make_the_dialog_forget_its_robot(window, ui, dialog_log):
    ctl = opened(window)
    dialog = window.live_actions.show_manual_dialog()
    assert dialog.choose_id("r2")
    assert "Driving r2" in dialog.status.text()
    ui.trigger("startAgainAction")
    assert "Driving" not in dialog.status.text() and dialog.robot == -1
    assert not ctl.sim.manual.any()
    assert dialog.choose_id("r2")
    window.document.undo_stack.setClean()
    ui.trigger("newAction")                                    # an empty world: no robot 1 any more
    dialog.findChild(QPushButton, "manualForwardButton").click()
    assert dialog.robot == -1 and "Driving" not in dialog.status.text()
    dialog.close()


# --- 5: changing the colouring keeps the trails -----------------------------------------------------------------
def test_changing_the_colouring_keeps_the_trails(window, ui, qtbot):
    ctl = opened(window)
    ctl.steps_per_tick = 8
    ui.trigger("startAction")
    qtbot.waitUntil(lambda: ctl.sim.step_count >= 40, timeout=WAIT_MS)
    ui.trigger("pauseAction")
    drawn = int(np.count_nonzero(ctl.trails._pixels))
    assert drawn > 0
    ui.trigger("colourByModeAction")
    assert int(np.count_nonzero(ctl.trails._pixels)) == drawn


# --- 7: a broken file leaves the run alone ------------------------------------------------------------------------
def test_opening_a_broken_file_keeps_the_run(window, ui, dialog_log, tmp_path):
    ctl = opened(window)
    for _ in range(3):
        ui.trigger("stepAction")
    broken = tmp_path / "broken.yaml"
    broken.write_text("version: 1\nworld: {width: -3}\n")
    assert not window.open_scenario(broken)
    assert len(dialog_log.errors) == 1 and "broken.yaml" in dialog_log.errors[0]
    assert ctl.sim is not None and ctl.sim.step_count == 3
    assert "step 3" in window.findChild(QLabel, "simulationLabel").text()


# --- 8: Real Robots asks before it throws a run away ---------------------------------------------------------------
def test_real_robots_asks_before_resetting_a_run(window, ui, dialog_log):
    ctl = opened(window)
    for _ in range(3):
        ui.trigger("stepAction")
    dialog_log.confirm_answer = False
    ui.trigger("realRobotsModeAction")
    assert ctl.sim.step_count == 3 and not window.live_actions.real_mode.active
    assert window.findChild(QAction, "simulationModeAction").isChecked()


def test_enter_in_the_id_field_does_not_also_press_pick_on_canvas(window, ui):
    opened(window)
    dialog = window.live_actions.show_manual_dialog()
    dialog.id_edit.setFocus()
    QTest.keyClicks(dialog.id_edit, "r2")
    QTest.keyClick(dialog.id_edit, Qt.Key.Key_Return)
    assert dialog.robot == 1 and window.live_tools.tool == Tool.NONE
    dialog.close()
