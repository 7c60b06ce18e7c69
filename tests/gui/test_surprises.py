"""What surprised people in the window, each through real input events: a click that moved things, keys that did
nothing, a tool that stayed armed, stale words, lost trails, a lost run, a view that moved by itself."""

import numpy as np
from PySide6.QtCore import QEvent, QPointF, Qt
from PySide6.QtGui import QAction
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QLabel, QPushButton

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
    qtbot.mouseClick(dialog.id_edit, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: QApplication.focusWidget() is dialog.id_edit)
    QTest.keyClicks(dialog.id_edit, "r1")
    QTest.keyClick(dialog.id_edit, Qt.Key.Key_Return)
    assert dialog.robot == 0
    focus = QApplication.focusWidget()
    assert focus is not None and focus is not dialog.id_edit   # Enter gave the focus up: no text to type now
    QTest.keyPress(focus, Qt.Key.Key_Left)                     # held: it turns
    assert ctl.sim.manual[0] and ctl.sim.manual_command[0, 1] > 0
    QTest.keyRelease(focus, Qt.Key.Key_Left)
    assert ctl.sim.manual_command[0, 1] == 0
    QTest.keyClick(window.view, Qt.Key.Key_Up)                 # from the main window too
    assert ctl.sim.manual_command[0, 0] > 0
    QTest.keyClick(window.view, Qt.Key.Key_Down)
    assert ctl.sim.manual_command[0, 0] < 0
    dialog.activateWindow()                                    # typing in a text field: the arrows edit the text
    qtbot.mouseClick(dialog.id_edit, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: QApplication.focusWidget() is dialog.id_edit)
    dialog.id_edit.setCursorPosition(2)
    QTest.keyClick(dialog.id_edit, Qt.Key.Key_Left)
    assert dialog.id_edit.cursorPosition() == 1 and ctl.sim.manual_command[0, 1] == 0
    dialog.close()
    QTest.keyClick(window.view, Qt.Key.Key_Up)                 # released: the arrows are the view's again
    assert not ctl.sim.manual.any()


# --- 3: "Pick on canvas" ends with the dialog, Esc or V -------------------------------------------------------
def test_pick_on_canvas_ends_when_the_dialog_closes_and_with_escape_or_v(window, ui):
    opened(window)
    scene = window.scene
    dialog = window.live_actions.show_manual_dialog()
    pick = dialog.findChild(QPushButton, "manualPickButton")
    pick.click()
    assert scene.tool.name == "pick-robot"
    dialog.close()
    assert not scene.tool.live                                 # no live tool on
    ui.trigger("drawCircleAction")                             # the drawing tools work again
    ui.drag((15.0, 15.0), (17.0, 15.0))
    assert len(window.document.scenario.obstacles) == 2
    dialog = window.live_actions.show_manual_dialog()
    pick.click()
    QTest.keyClick(window.view, Qt.Key.Key_Escape)
    assert not scene.tool.live                                 # no live tool on
    pick.click()
    ui.trigger("selectModeAction")                             # V
    assert not scene.tool.live                                 # no live tool on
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
    assert dialog.robot == 1 and not window.scene.tool.live
    dialog.close()


# --- 9: a target too small for its robots --------------------------------------------------------------------------
def crowd(target_radius: float) -> Scenario:
    from robpath.model.entities import RobotGroup

    return Scenario(name="crowd", world=World(40.0, 30.0, True),
                    robots=(RobotGroup(kind="grid", count=31, area=(2.0, 2.0, 14.0, 28.0)),),
                    targets=(Target(id="t1", position=(34.0, 15.0), radius=target_radius),))


def test_the_editor_warns_when_a_target_has_no_room_for_its_robots(window, ui):
    opened(window, crowd(1.0))
    label = window.findChild(QLabel, "warningLabel")
    assert not label.isHidden() and "1 warning" in label.text()
    assert "targets[0].radius: warning:" in label.toolTip() and "31 are sent to it" in label.toolTip()
    ui.click((34.0, 15.0))                                     # select t1, make it roomy in the Properties panel
    box = window.properties.editor("radius")
    box.selectAll()
    QTest.keyClicks(box, "6")
    QTest.keyClick(box, Qt.Key.Key_Return)
    assert window.document.scenario.targets[0].radius == 6.0
    assert label.isHidden()


def test_a_clicked_target_is_sized_for_the_robots_it_draws(window, ui):
    from robpath.io.advice import scenario_warnings

    opened(window, crowd(1.0).with_(targets=()))
    ui.trigger("placeTargetAction")
    ui.click((34.0, 15.0))
    (target,) = window.document.scenario.targets
    assert target.radius > 3.1                                 # 31 robots of 0.25 m: 0.2 of (R / r)² at 3.1 m
    assert scenario_warnings(window.document.scenario) == []
    assert window.findChild(QLabel, "warningLabel").isHidden()


# --- 11: the editor accepts only what the file format accepts, with the loader's message -----------------------------
def test_a_self_intersecting_polygon_is_refused_with_the_loaders_message(window, ui, dialog_log, tmp_path):
    from robpath.errors import ScenarioError
    from robpath.io import load_scenario, save_scenario
    from robpath.model.obstacles import PolygonObstacle

    opened(window)
    ui.trigger("drawPolygonAction")
    for xy in ((10.0, 5.0), (20.0, 15.0), (20.0, 5.0), (10.0, 15.0)):       # a bow tie
        ui.click(xy)
    ui.key(Qt.Key.Key_Return)
    assert len(window.document.scenario.obstacles) == 1 and window.undo_stack.count() == 0
    bow_tie = PolygonObstacle(id="o2", points=((10.0, 5.0), (20.0, 15.0), (20.0, 5.0), (10.0, 15.0)))
    path = tmp_path / "bow_tie.yaml"
    save_scenario(yard().with_(obstacles=yard().obstacles + (bow_tie,)), path)
    try:
        load_scenario(path)
    except ScenarioError as err:
        loader_says = err.format().split(": ", 1)[1]           # the same words, without file and line
    said = loader_says.split(" near (")[0]                     # the clicked corners are a pixel off (15, 10)
    assert len(dialog_log.errors) == 1 and dialog_log.errors[0].startswith(f"Not done: {said} near (")
    assert said.startswith("obstacles[1].points: expected a simple polygon")
    ui.trigger("stepAction")                                   # and the window goes on working
    assert window.simulation.sim.step_count == 1


def test_the_parameters_dialog_cannot_set_rho0_to_zero(window, ui, dialog_log):
    from dataclasses import replace

    ctl = opened(window)
    dialog_log.parameters = replace(window.document.scenario.field, rho0=0.0)
    ui.trigger("parametersAction")
    assert window.document.scenario.field.rho0 > 0 and window.undo_stack.count() == 0
    assert len(dialog_log.errors) == 1 and "field.rho0" in dialog_log.errors[0]
    ui.trigger("stepAction")                                   # no ZeroDivisionError on the next step
    assert ctl.sim.step_count == 1


def test_a_robot_radius_of_1000_m_typed_in_the_panel_is_refused_and_the_field_shows_the_radius(window, ui,
                                                                                             dialog_log):
    opened(window)
    box = window.properties.editor("robot_defaults.radius")
    box.setFocus()
    box.selectAll()
    QTest.keyClicks(box, "1000")
    QTest.keyClick(box, Qt.Key.Key_Return)
    assert window.document.scenario.robot_defaults.radius == 0.25
    assert box.value() == 0.25
    assert len(dialog_log.errors) == 1 and "robots[0].position" in dialog_log.errors[0]


# --- 12: the smaller ones -------------------------------------------------------------------------------------------
def test_a_status_message_is_given_room_to_be_read_whole(window):
    opened(window)
    window.show_status("Real robots on UDP 127.0.0.1:47800: Start drives them")
    assert window.findChild(QLabel, "countsLabel").isHidden()
    window.statusBar().clearMessage()
    assert not window.findChild(QLabel, "countsLabel").isHidden()


def test_counts_are_singular_for_one(window):
    opened(window, yard().with_(robots=yard().robots[:1]))
    assert window.findChild(QLabel, "countsLabel").text() == "1 obstacle · 1 robot · 1 target"


def test_the_status_readouts_are_set_apart(window):
    opened(window)
    for name in ("modeLabel", "simulationLabel", "countsLabel", "cursorLabel"):
        label = window.findChild(QLabel, name)
        label.setText("readout")
        image = label.grab().toImage()
        assert image.pixelColor(0, image.height() // 2).name() == "#a0a5ad", name     # a rule on its left


def test_a_drawn_shape_is_saved_as_a_person_would_type_it(window, ui, tmp_path):
    opened(window)
    ui.trigger("drawCircleAction")
    ui.drag((15.0, 15.0), (17.3, 15.0))
    path = tmp_path / "drawn.yaml"
    window.save_as(path)
    text = path.read_text()
    numbers = [w.strip("[],{}") for w in text.split() if any(c.isdigit() for c in w)]
    decimals = [len(n.split(".")[1]) for n in numbers if "." in n and n.replace(".", "").replace("-", "").isdigit()]
    assert decimals and max(decimals) <= 6
    from robpath.io import load_scenario

    assert load_scenario(path) == window.document.scenario   # what is saved is what the window holds


def test_open_recent_shows_the_folder(window, tmp_path):
    from robpath.io import save_scenario

    for folder in ("one", "two"):
        (tmp_path / folder).mkdir()
        save_scenario(yard(), tmp_path / folder / "same.yaml")
        assert window.open_scenario(tmp_path / folder / "same.yaml")
    window.populate_recent_menu()
    texts = [a.text() for a in window.actions.recent_menu.actions()]
    assert len(texts) == 2 and texts[0] != texts[1]
    assert str(tmp_path / "two") in texts[0] or "two" in texts[0]


def test_the_name_field_is_wide_enough_for_a_usual_name(window):
    opened(window, yard().with_(name="Escape from dead ends"))
    name = window.properties.editor("name")
    settle()
    assert name.width() >= name.fontMetrics().horizontalAdvance("Escape from dead ends") + 8


def test_zoomed_in_trails_are_lines_not_blocks(window, ui, qtbot):
    from robpath.gui.live.live_layers import TRAIL_ALPHA

    ctl = opened(window)
    ctl.steps_per_tick = 8
    ui.trigger("startAction")
    qtbot.waitUntil(lambda: ctl.sim.step_count >= 40, timeout=WAIT_MS)
    ui.trigger("pauseAction")
    def alphas():
        return np.unique(ctl.trails._pixels >> 24)

    assert set(alphas()) <= {0, TRAIL_ALPHA}
    window.view.zoom_by(3.0)
    partial = [a for a in alphas() if 0 < a < TRAIL_ALPHA]
    assert partial                                                  # interpolated edges, not 3 × 3 blocks


def test_a_screenshot_says_where_it_was_written(tmp_path, monkeypatch, capsys):
    from argparse import Namespace

    from robpath.gui import app

    shot = tmp_path / "shot.png"
    assert app.run_gui(Namespace(scenario=None, run=False, steps=1, screenshot=str(shot), record=None)) == 0
    assert shot.is_file() and str(shot) in capsys.readouterr().err


def test_a_click_with_drag_obs_does_not_move_the_obstacle(window, ui):
    opened(window)
    ui.trigger("dragObsAction")
    press_nudge_release(ui, (30.0, 21.0), QApplication.startDragDistance() - 1)
    assert window.document.scenario.obstacles[0].center == (30.0, 20.0) and window.undo_stack.count() == 0
    press_nudge_release(ui, (30.0, 21.0), QApplication.startDragDistance() + 20)
    assert window.document.scenario.obstacles[0].center[0] > 30.0 and window.undo_stack.count() == 1


# --- a narrow window cut the run's readout short ----------------------------------------------------------------
def test_a_narrow_window_never_cuts_the_run_readout_short(window, qtbot):
    """At 1280 px in real-robot mode the status bar's readouts were squeezed until the run's read "arrived 0/!":
    now the cursor, then the counts, step aside, and come back when there is room again."""
    opened(window)
    window.resize(760, 600)
    qtbot.waitUntil(lambda: window.statusBar().width() <= 760)
    canvas = window.view.viewport()
    QTest.mouseMove(canvas, canvas.rect().center())
    QTest.keyClick(canvas, Qt.Key.Key_Space)                   # a run, so that its readout is long
    qtbot.waitUntil(lambda: window.simulation.sim is not None and window.simulation.sim.step_count >= 5,
                    timeout=WAIT_MS)
    QTest.keyClick(canvas, Qt.Key.Key_Space)
    sim_label = window.findChild(QLabel, "simulationLabel")
    mode_label = window.findChild(QLabel, "modeLabel")
    for label in (sim_label, mode_label):
        qtbot.waitUntil(lambda label=label: label.width() >= label.sizeHint().width())
    assert window.findChild(QLabel, "cursorLabel").isHidden()
    window.resize(1600, 760)
    qtbot.waitUntil(lambda: not window.findChild(QLabel, "cursorLabel").isHidden())
    assert not window.findChild(QLabel, "countsLabel").isHidden()


def test_a_clicked_target_sized_for_exactly_its_robots_is_not_a_tenth_larger(window, ui):
    """20 robots of 0.3 m need √(20 · 0.09 / 0.2) = 3 m, 3.0000000000000004 in floating point: the editor said
    "radius 3.1 m"."""
    from robpath.model.entities import RobotGroup
    from robpath.model.params import RobotDefaults

    scenario = Scenario(name="twenty", world=World(40.0, 30.0, True), robot_defaults=RobotDefaults(radius=0.3),
                        robots=(RobotGroup(kind="grid", count=20, area=(2.0, 2.0, 14.0, 28.0)),))
    opened(window, scenario)
    ui.trigger("placeTargetAction")
    ui.click((34.0, 15.0))
    (target,) = window.document.scenario.targets
    assert target.radius == 3.0
