"""The live simulation in the window: Run, Techniques and Manual Command menus, live edits, overlay, run_gui."""

from argparse import Namespace
from dataclasses import replace

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QDialog, QLabel, QMenu, QPushButton

from robpath.engine.simulation import Simulation
from robpath.engine.techniques import technique_names
from robpath.gui.live.live_layers import TrailsItem
from robpath.gui.live.live_menus import technique_action_name
from robpath.model.entities import RobotSpec, Target
from robpath.model.obstacles import CircleObstacle
from robpath.model.params import World
from robpath.model.scenario import Scenario

WAIT_MS = 60_000


def yard() -> Scenario:
    """Three robots cross a 20 m × 10 m yard past a round rock to one target."""
    return Scenario(name="live yard", world=World(20.0, 10.0, True),
                    obstacles=(CircleObstacle(id="rock", center=(10.0, 5.0), radius=1.0),),
                    robots=(RobotSpec(id="r1", position=(2.0, 2.0)), RobotSpec(id="r2", position=(2.0, 5.0)),
                            RobotSpec(id="r3", position=(2.0, 8.0))),
                    targets=(Target(id="goal", position=(18.0, 5.0), radius=1.0),))


def next_to_a_post() -> Scenario:
    """One robot heading for a target with a post 0.55 m beside its rim, well inside ρ0."""
    return Scenario(name="post", world=World(20.0, 10.0, True),
                    obstacles=(CircleObstacle(id="post", center=(5.0, 6.3), radius=0.5),),
                    robots=(RobotSpec(id="r1", position=(5.0, 5.0)),),
                    targets=(Target(id="goal", position=(15.0, 5.0), radius=0.5),))


def opened(window, scenario):
    window.document.reset(scenario)
    window.view.fit_world()
    return window.simulation


def wait_steps(qtbot, sim_ctl, count):
    qtbot.waitUntil(lambda: sim_ctl.sim is not None and sim_ctl.sim.step_count >= count, timeout=WAIT_MS)


def obstacle_centre(sim, obstacle_id):
    k = sim.geometry.ids.index(obstacle_id)
    return sim.geometry.a[sim.geometry.starts[k]]


# --- Run menu ---------------------------------------------------------------------------------------------------
def test_start_pause_and_step(window, ui, qtbot):
    ctl = opened(window, yard())
    ui.trigger("startAction")
    assert ctl.running
    wait_steps(qtbot, ctl, 3)
    ui.trigger("pauseAction")
    assert not ctl.running
    paused_at = ctl.sim.step_count
    QApplication.processEvents()
    QApplication.processEvents()
    assert ctl.sim.step_count == paused_at                 # Pause stops the count
    with qtbot.waitSignal(ctl.stepped, timeout=WAIT_MS):
        ui.trigger("stepAction")
    assert ctl.sim.step_count == paused_at + 1             # Step adds exactly one
    ui.trigger("stepAction")
    assert ctl.sim.step_count == paused_at + 2
    text = window.findChild(QLabel, "simulationLabel").text()
    assert f"step {paused_at + 2}" in text and "arrived 0/3" in text


def test_faster_runs_more_steps_per_frame(window, ui, qtbot):
    ctl = opened(window, yard())
    ui.trigger("fasterAction")
    ui.trigger("fasterAction")
    assert ctl.steps_per_tick == 4
    ui.trigger("startAction")
    with qtbot.waitSignal(ctl.stepped, timeout=WAIT_MS) as blocker:
        pass
    assert blocker.args[0] % 4 == 0
    ui.trigger("pauseAction")
    for _ in range(3):
        ui.trigger("slowerAction")
    assert ctl.steps_per_tick == 1 and ctl.timer.interval() > 15


def test_menus_have_their_actions(window):
    for menu_name, names in (("runMenu", ["startAction", "pauseAction", "stepAction", "simulationModeAction",
                                          "realRobotsModeAction", "recordAction"]),
                             ("techniquesMenu", [technique_action_name(n) for n in technique_names()]
                              + ["parametersAction"]),
                             ("manualMenu", ["startAgainAction", "refreshScreenAction", "robotBehaviourAction",
                                             "dragObsAction", "obsDeleteAction"]),
                             ("viewMenu", ["potentialOverlayAction", "showTrailsAction", "showLegendAction",
                                           "colourByModeAction"])):
        menu = window.findChild(QMenu, menu_name)
        assert menu is not None, menu_name
        present = {a.objectName() for a in menu.actions()}
        assert set(names) <= present, (menu_name, set(names) - present)


def test_the_legend_can_be_hidden_and_stays_hidden_across_runs(window, ui, qtbot):
    ctl = opened(window, yard())
    ui.trigger("stepAction")
    assert ctl.legend.isVisible()
    ui.trigger("showLegendAction")                 # off
    assert not ctl.legend.isVisible()
    ui.trigger("startAgainAction")
    ui.trigger("stepAction")
    assert not ctl.legend.isVisible()
    ui.trigger("showLegendAction")                 # on again
    assert ctl.legend.isVisible()


def _world_on_screen(view):
    """The world rectangle in viewport pixels: (left, top, right, bottom)."""
    world = view.editor_scene.world
    top_left, bottom_right = view.mapFromScene(0.0, world.height), view.mapFromScene(world.width, 0.0)
    return top_left.x(), top_left.y(), bottom_right.x(), bottom_right.y()


def test_the_legend_floats_over_the_canvas_and_never_moves_the_view(window, ui):
    view = window.view
    ctl = opened(window, yard())
    assert ctl.legend.isVisible()                  # ticked: drawn before a run too, naming the targets
    assert "goal" in ctl.legend.text()
    before = view.transform(), view.mapToScene(0, 0)
    ui.trigger("startAction")
    ui.trigger("pauseAction")
    ui.trigger("showLegendAction")                 # off
    ui.trigger("showLegendAction")                 # on
    assert not ctl.legend.isHidden()
    assert (view.transform(), view.mapToScene(0, 0)) == before


# --- Manual Command menu ----------------------------------------------------------------------------------------
def test_start_again_restores_the_initial_state_exactly(window, ui, qtbot):
    ctl = opened(window, yard())
    fresh = Simulation(window.document.scenario)
    ui.trigger("startAction")
    wait_steps(qtbot, ctl, 5)
    assert not np.array_equal(ctl.sim.pos, fresh.pos)
    ui.trigger("startAgainAction")
    assert not ctl.running and ctl.sim.step_count == 0 and ctl.sim.time == 0.0
    assert np.array_equal(ctl.sim.pos, fresh.pos) and np.array_equal(ctl.sim.heading, fresh.heading)
    assert np.array_equal(window.scene.robots_item.pos_xy, fresh.pos)
    ui.trigger("stepAction")
    fresh.step()
    assert np.array_equal(ctl.sim.pos, fresh.pos)          # and it runs on exactly as a new run would


@pytest.mark.parametrize("metres_per_step", [0.013, 0.25])     # a fraction of a pixel, and 2.5 pixels
def test_trails_are_unbroken_lines_however_slowly_robots_move(qapp, metres_per_step):
    trails = TrailsItem()
    trails.set_world(10.0, 10.0)
    trails.set_density(10.0)                                   # 10 px per metre: a 100 × 100 image
    trails.set_palette(["#d62728"])
    colour = np.zeros(1, np.intp)
    x = 1.0
    trails.stamp(np.array([[x, 5.0]]), colour)
    for _ in range(int(4.0 / metres_per_step)):                # 4 m to the right
        before = trails._pixels.copy()
        x += metres_per_step
        trails.stamp(np.array([[x, 5.0]]), colour)
        if metres_per_step < 0.1 and not np.array_equal(before, trails._pixels):
            assert trails._last[0, 0] == pytest.approx(x * 10.0)     # it stamps once it has moved a pixel
    row = trails._pixels[100 - 50]                             # image rows run down from y = 10 m
    marked = np.flatnonzero(row)
    assert marked[0] == 10 and marked[-1] >= int(x * 10.0) - 1 - 1   # from the start to within a pixel of the end
    assert np.all(np.diff(marked) == 1)                        # no gaps


def test_refresh_screen_clears_the_trails(window, ui, qtbot):
    ctl = opened(window, yard())
    ui.trigger("startAction")
    wait_steps(qtbot, ctl, 5)
    ui.trigger("pauseAction")
    assert ctl.trails._pixels.any()
    ui.trigger("refreshScreenAction")
    assert not ctl.trails._pixels.any()
    ui.trigger("stepAction")
    assert ctl.trails._pixels.any()
    ui.press((1.0, 9.5), button=Qt.MouseButton.RightButton)       # empty canvas: the same as Refresh Screen
    ui.release((1.0, 9.5), button=Qt.MouseButton.RightButton)
    assert not ctl.trails._pixels.any()


def test_obstacle_dragged_mid_run_moves_in_the_engine_at_once(window, ui, qtbot):
    ctl = opened(window, yard())
    ui.trigger("startAction")
    wait_steps(qtbot, ctl, 2)
    ui.trigger("dragObsAction")
    before = ctl.sim.step_count
    ui.press((10.0, 5.0))
    for k in range(1, 4):
        ui.move_to((10.0, 5.0 + k))
    assert obstacle_centre(ctl.sim, "rock") == pytest.approx((10.0, 8.0), abs=2 * ui.pixel)   # while dragging
    ui.move_to((10.0, 8.5))
    ui.release((10.0, 8.5))
    assert ctl.sim.step_count == before                       # no tick in between: the same tick
    assert obstacle_centre(ctl.sim, "rock") == pytest.approx((10.0, 8.5), abs=2 * ui.pixel)
    assert window.document.scenario.obstacles[0].center == pytest.approx((10.0, 8.5), abs=2 * ui.pixel)
    assert window.undo_stack.count() == 1
    assert ctl.running and ctl.sim.step_count == before      # robots kept their state, still running
    ui.trigger("undoAction")                                   # undo patches the engine too
    assert obstacle_centre(ctl.sim, "rock") == pytest.approx((10.0, 5.0))
    wait_steps(qtbot, ctl, before + 1)


def test_obstacle_deleted_mid_run_no_longer_repels(window, ui, qtbot):
    ctl = opened(window, next_to_a_post())
    ui.trigger("stepAction")
    ctx = ctl.sim.last_context
    assert not np.allclose(ctx.force, ctx.attractive)          # the post pushes the robot
    ui.trigger("startAction")
    ui.trigger("obsDeleteAction")
    ui.click((5.0, 6.3))
    assert [o.id for o in ctl.sim.obstacles] == []
    assert "post" not in ctl.sim.geometry.ids
    assert window.document.scenario.obstacles == ()
    at = ctl.sim.step_count
    wait_steps(qtbot, ctl, at + 1)
    ctx = ctl.sim.last_context
    assert np.allclose(ctx.force, ctx.attractive)              # only the target pulls now


def test_manual_dialog_drives_a_robot_to_a_point_while_the_others_arrive(window, ui, qtbot):
    ctl = opened(window, yard())
    ui.trigger("robotBehaviourAction")
    dialog = window.findChild(QDialog, "robotBehaviourDialog")
    assert dialog is not None and dialog.isVisible() and not dialog.isModal()
    dialog.findChild(QPushButton, "manualPickButton").click()
    ui.click((2.0, 5.0))                                       # pick r2 on the canvas
    assert dialog.robot == 1 and dialog.id_edit.text() == "r2"
    QTest.keyClick(dialog, Qt.Key.Key_Up)                      # the arrows drive it
    assert ctl.sim.manual[1] and ctl.sim.manual_command[1, 0] > 0
    QTest.keyClick(dialog, Qt.Key.Key_Space)
    assert ctl.sim.manual_command[1, 0] == 0
    dialog.goal_x.setValue(5.0)
    dialog.goal_y.setValue(8.5)
    dialog.findChild(QPushButton, "manualGoButton").click()
    ctl.steps_per_tick = 8
    ui.trigger("startAction")
    others = np.array([0, 2])
    qtbot.waitUntil(lambda: bool(ctl.sim.arrived[others].all()) and ctl.manual.reached(ctl.sim, 1),
                    timeout=WAIT_MS)
    assert ctl.sim.pos[1] == pytest.approx((5.0, 8.5), abs=0.2)
    assert not ctl.sim.arrived[1]
    ui.trigger("pauseAction")
    dialog.findChild(QPushButton, "manualReleaseButton").click()   # back to the technique
    assert not ctl.sim.manual[1]
    dialog.close()


def test_choose_a_robot_by_id(window, ui):
    opened(window, yard())
    dialog = window.live_actions.show_manual_dialog()
    assert dialog.choose_id("r3") and dialog.robot == 2
    assert not dialog.choose_id("nobody") and dialog.robot == 2
    dialog.close()
    assert not window.simulation.sim.manual.any()              # closing releases it


# --- Techniques menu --------------------------------------------------------------------------------------------
def test_switch_technique_mid_run(window, ui, qtbot):
    ctl = opened(window, yard())
    ui.trigger("startAction")
    wait_steps(qtbot, ctl, 3)
    at = ctl.sim.step_count
    ui.trigger(technique_action_name("classic"))
    assert ctl.sim.technique_name == "classic" and ctl.sim.technique.repulsion == "classic"
    assert ctl.sim.step_count == at and window.document.scenario.technique == "classic"
    wait_steps(qtbot, ctl, at + 2)
    ui.trigger(technique_action_name("modified-escape"))
    assert ctl.sim.technique_name == "modified-escape"
    ui.trigger("undoAction")
    assert ctl.sim.technique_name == "classic"
    assert window.findChild(QAction, technique_action_name("classic")).isChecked()


def test_parameters_dialog_applies_live(window, ui, qtbot, dialog_log):
    ctl = opened(window, yard())
    ui.trigger("startAction")
    wait_steps(qtbot, ctl, 3)
    field = window.document.scenario.field
    dialog_log.parameters = replace(field, alpha=3.0, rho0=1.25, n=3.0, robot_rho0=0.5)
    ui.trigger("parametersAction")
    at = ctl.sim.step_count
    assert ctl.sim.scenario.field == dialog_log.parameters
    assert ctl.sim.geometry.alpha[0] == 3.0                    # the rock's gain is the new default α
    assert window.document.scenario.field == dialog_log.parameters
    assert window.undo_stack.count() == 1 and ctl.running
    wait_steps(qtbot, ctl, at + 1)
    ui.trigger("undoAction")
    assert ctl.sim.scenario.field == field


# --- editing while running --------------------------------------------------------------------------------------
def test_moving_the_target_mid_run_keeps_the_robots(window, ui, qtbot):
    ctl = opened(window, yard())
    ui.trigger("startAction")
    wait_steps(qtbot, ctl, 3)
    pos = ctl.sim.pos.copy()
    at = ctl.sim.step_count
    window.controller.move([("target", 0)], 0.0, -3.0)
    assert ctl.sim.target_pos[0] == pytest.approx((18.0, 2.0))
    assert ctl.sim.step_count == at and np.array_equal(ctl.sim.pos, pos)


def test_adding_a_robot_mid_run_rebuilds(window, ui, qtbot):
    ctl = opened(window, yard())
    ui.trigger("startAction")
    wait_steps(qtbot, ctl, 3)
    with qtbot.waitSignal(ctl.rebuilt, timeout=WAIT_MS):
        window.controller.place_robot(5.0, 9.0)
    assert ctl.sim.n_robots == 4 and ctl.sim.step_count <= 1
    assert "rebuilt" in window.statusBar().currentMessage()
    assert ctl.running


# --- View -------------------------------------------------------------------------------------------------------
def test_potential_overlay_is_cached_until_obstacles_change(window, ui, monkeypatch):
    from robpath.gui.live import overlay

    calls = []
    real = overlay.potential_image

    def counting(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(overlay, "potential_image", counting)
    ctl = opened(window, yard())
    ui.trigger("potentialOverlayAction")
    assert ctl.overlay.isVisible() and not ctl.overlay._image.isNull() and len(calls) == 1
    ui.trigger("stepAction")
    ui.trigger(technique_action_name("modified-escape"))        # unchanged: no recomputation
    assert len(calls) == 1
    window.controller.move([("obstacle", 0)], 1.0, 0.0)
    assert len(calls) == 2


def test_colour_by_mode_and_state(window, ui):
    ctl = opened(window, yard())
    ui.trigger("stepAction")
    item = window.scene.robots_item
    assert len(item.palette) == 8 and np.array_equal(item.colour_index, ctl.sim.place)
    ui.trigger("colourByModeAction")
    assert len(item.palette) == 5 and np.array_equal(item.colour_index, ctl.sim.mode)


def test_record_a_gif(window, ui, qtbot, dialog_log, tmp_path):
    pytest.importorskip("imageio")
    ctl = opened(window, yard())
    dialog_log.record_path = str(tmp_path / "run.gif")
    ui.trigger("recordAction")
    ui.trigger("startAction")
    wait_steps(qtbot, ctl, 3)
    ui.trigger("pauseAction")
    ui.trigger("recordAction")
    assert (tmp_path / "run.gif").stat().st_size > 0
    assert "Recorded" in window.statusBar().currentMessage()


def test_record_to_an_unknown_format_is_refused(window, ui, dialog_log, tmp_path):
    dialog_log.record_path = str(tmp_path / "run.avi")
    ui.trigger("recordAction")
    assert len(dialog_log.errors) == 1 and ".gif or .mp4" in dialog_log.errors[0]
    assert not window.findChild(QAction, "recordAction").isChecked()


# --- robpath gui ------------------------------------------------------------------------------------------------
def test_run_gui_writes_a_screenshot_offscreen(qtbot, tmp_path, monkeypatch):
    from PySide6.QtGui import QImage

    from robpath.gui import app

    monkeypatch.setattr(app, "MAX_TICK_WAIT_MS", WAIT_MS)
    shot = tmp_path / "live.png"
    code = app.run_gui(Namespace(scenario=None, run=True, steps=3, screenshot=str(shot), record=None))
    assert code == 0
    image = QImage(str(shot))
    assert not image.isNull() and image.width() >= 800


def test_live_patches_keep_moving_obstacles_where_they_are():
    from robpath.gui.live import engine_sync
    from robpath.model.obstacles import VelocityMotion

    moving = CircleObstacle(id="cart", center=(10.0, 2.0), radius=0.5, motion=VelocityMotion(velocity=(0.0, 1.0)))
    scenario = yard().with_(obstacles=yard().obstacles + (moving,))
    sim = Simulation(scenario)
    for _ in range(20):
        sim.step()
    where = obstacle_centre(sim, "cart").copy()
    assert where[1] > 2.5
    engine_sync.set_field(sim, replace(scenario.field, alpha=2.0))
    assert obstacle_centre(sim, "cart") == pytest.approx(where)
    engine_sync.set_obstacles(sim, (scenario.obstacles[1],))            # the rock deleted, the cart kept moving
    assert obstacle_centre(sim, "cart") == pytest.approx(where) and "rock" not in sim.geometry.ids
    assert engine_sync.plan_sync(scenario, scenario.with_(field=replace(scenario.field, n=3.0))).field
    assert engine_sync.plan_sync(scenario, scenario.with_(robots=scenario.robots[:1])).rebuild


def test_the_parameters_dialog_edits_the_crowd_terms_too(window):
    """The rotational weight, the avoidance horizon, the bounded push and the attraction exponent were in the file
    only: the dialog showed the paper's seven parameters."""
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QCheckBox, QDoubleSpinBox

    from robpath.gui.dialogs import ParametersDialog

    field = window.document.scenario.field
    dialog = ParametersDialog(window, field)
    dialog.show()                   # laid out: a click lands on the check box, not on a widget of no size
    for name, typed in (("robot_vortex", "2"), ("robot_horizon", "0"), ("m", "1")):
        box = dialog.findChild(QDoubleSpinBox, f"parameter_{name}Spin")
        assert box.value() == getattr(field, name)
        box.setFocus()
        box.selectAll()
        QTest.keyClicks(box, typed)
    push = dialog.findChild(QCheckBox, "parameter_robot_bounded_pushCheck")
    assert push.isChecked() == field.robot_bounded_push
    QTest.mouseClick(push, Qt.MouseButton.LeftButton)
    assert dialog.params() == replace(field, robot_vortex=2.0, robot_horizon=0.0, m=1.0,
                                      robot_bounded_push=not field.robot_bounded_push)
    dialog.close()


def twelve_targets() -> Scenario:
    """Twelve robots in a row, each to its own target: more targets than the nine target colours."""
    return Scenario(name="twelve", world=World(60.0, 20.0, True),
                    robots=tuple(RobotSpec(id=f"r{k}", position=(4.0 + 4.5 * k, 4.0), target=f"t{k + 1}")
                                 for k in range(12)),
                    targets=tuple(Target(id=f"t{k + 1}", position=(4.0 + 4.5 * k, 16.0), radius=1.0)
                                  for k in range(12)))


def test_the_target_key_names_every_target_a_colour_stands_for_and_each_entry_once(window, ui):
    """With 12 targets and 9 colours, t10 is drawn in t1's colour. The key said "t1" before a run, "target 1"
    during one, and listed "arrived" and "driven by hand" twice."""
    ctl = opened(window, twelve_targets())
    before = ctl.legend.text()
    assert "t1, t10" in before and "t3, t12" in before and ">t4<" in before.replace("&nbsp;", "")
    ui.trigger("colourByTargetAction")
    ui.trigger("stepAction")
    live = ctl.legend.text()
    assert "t1, t10" in live and "t3, t12" in live and "target 1" not in live
    assert live.count("arrived") == 1 and live.count("driven by hand") == 1


def test_a_refused_parameter_keeps_the_dialog_open_with_what_was_typed(window, dialog_log):
    """ρ0 typed as 0 with n changed too: the dialog closed, the message said why, and the change of n was lost
    with it. Now the dialog stays open with both values, ρ0's box focused, and nothing is applied."""
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QDialogButtonBox, QDoubleSpinBox

    from robpath.gui.dialogs import ParametersDialog

    document = window.document
    field = document.scenario.field
    dialog = ParametersDialog(window, field, lambda f: document.refusal(document.scenario.with_(field=f)))
    dialog.show()
    for name, typed in (("n", "3"), ("rho0", "0")):
        box = dialog.findChild(QDoubleSpinBox, f"parameter_{name}Spin")
        box.setFocus()
        box.selectAll()
        QTest.keyClicks(box, typed)
    ok = dialog.findChild(QDialogButtonBox).button(QDialogButtonBox.StandardButton.Ok)
    QTest.mouseClick(ok, Qt.MouseButton.LeftButton)
    assert dialog.isVisible() and dialog.result() != ParametersDialog.DialogCode.Accepted
    assert len(dialog_log.errors) == 1 and "field.rho0" in dialog_log.errors[0]
    assert dialog.params() == replace(field, n=3.0, rho0=0.0)
    assert dialog.focusWidget() is dialog.findChild(QDoubleSpinBox, "parameter_rho0Spin")
    assert document.scenario.field == field
    rho0 = dialog.findChild(QDoubleSpinBox, "parameter_rho0Spin")      # corrected, it closes with both values
    QTest.keyClicks(rho0, "2.5")
    QTest.mouseClick(ok, Qt.MouseButton.LeftButton)
    assert dialog.result() == ParametersDialog.DialogCode.Accepted and dialog.params() == replace(field, n=3.0,
                                                                                                   rho0=2.5)
