"""Placing robots (one, or up to 1000 in a dragged area) and targets, and aiming robots at targets."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from robpath.gui import dialogs
from robpath.gui.dialogs import AreaPlacement
from robpath.model.entities import RobotGroup, RobotSpec, Target
from robpath.model.obstacles import CircleObstacle, RectObstacle
from robpath.model.placement import expand_robots
from robpath.model.scenario import Scenario
from robpath.model.shapes import clear_discs, obstacle_region

REAL_ASK_PLACEMENT = dialogs.PlaceRobotsDialog.__dict__["ask"]       # before the tests' fixture replaces it


def with_obstacles(window):
    s = Scenario(name="area test", obstacles=(RectObstacle(id="o1", center=(30, 30), size=(10, 6)),
                                               CircleObstacle(id="o2", center=(50, 40), radius=4)))
    window.document.reset(s)
    return s


def assert_well_placed(scenario):
    robots = expand_robots(scenario)
    xy = np.array([r.position for r in robots])
    radius = np.array([r.radius for r in robots])
    assert (cKDTree(xy).query(xy, k=2)[0][:, 1] >= 2 * radius.max() - 1e-9).all()
    regions = [obstacle_region(o) for o in scenario.obstacles]
    assert clear_discs(regions, xy, radius).all()
    w, h = scenario.world.width, scenario.world.height
    assert ((xy >= radius[:, None]) & (xy <= np.array([w, h]) - radius[:, None])).all()
    return robots


def test_place_one_robot(window, ui):
    ui.trigger("placeRobotAction")
    ui.click((12, 8))
    robots = window.document.scenario.robots
    assert len(robots) == 1 and isinstance(robots[0], RobotSpec)
    assert robots[0].position == pytest.approx((12, 8), abs=ui.pixel)
    assert robots[0].id == "r1"
    assert window.scene.robots_item.count == 1


def test_no_robot_inside_an_obstacle_or_on_another(window, ui):
    with_obstacles(window)
    ui.trigger("placeRobotAction")
    ui.click((30, 30))                      # inside o1
    ui.click((12, 8))
    ui.click((12.1, 8))                     # overlaps r1
    assert [r.position for r in window.document.scenario.robots] == [pytest.approx((12, 8), abs=ui.pixel)]
    assert "No room" in window.statusBar().currentMessage()


@pytest.mark.parametrize("kind", ["grid", "random"])
@pytest.mark.parametrize("as_group", [True, False])
def test_place_1000_robots_in_an_area(window, ui, dialog_log, kind, as_group):
    with_obstacles(window)
    dialog_log.placement = AreaPlacement(1000, kind, as_group)
    ui.trigger("placeRobotsInAreaAction")
    ui.drag((20, 20), (60, 50))
    scenario = window.document.scenario
    if as_group:
        assert len(scenario.robots) == 1 and isinstance(scenario.robots[0], RobotGroup)
        group = scenario.robots[0]
        assert group.kind == kind and group.count == 1000
        assert group.area == pytest.approx((20, 20, 60, 50), abs=2 * ui.pixel)
    else:
        assert len(scenario.robots) == 1000
        assert all(isinstance(r, RobotSpec) for r in scenario.robots)
        assert len({r.id for r in scenario.robots}) == 1000
    robots = assert_well_placed(scenario)
    assert len(robots) == 1000
    xy = np.array([r.position for r in robots])
    assert (xy.min(axis=0) >= (20 - ui.pixel, 20 - ui.pixel)).all()
    assert (xy.max(axis=0) <= (60 + 2 * ui.pixel, 50 + 2 * ui.pixel)).all()
    assert window.scene.robots_item.count == 1000
    assert window.undo_stack.count() == 1


def test_area_that_cannot_hold_the_robots_is_refused(window, ui, dialog_log):
    before = with_obstacles(window)
    dialog_log.placement = AreaPlacement(1000, "random", True)
    ui.trigger("placeRobotsInAreaAction")
    ui.drag((2, 2), (6, 5))
    assert window.document.scenario == before
    assert len(dialog_log.errors) == 1 and "room for 1000 robots" in dialog_log.errors[0]
    assert window.undo_stack.count() == 0


def test_an_area_too_small_for_the_count_keeps_the_dialog_open_to_lower_it(window, ui, dialog_log, monkeypatch):
    """1000 robots asked of a 4 m × 3 m area: the message said at most so many fit, but the dialog had closed,
    and the area had to be dragged again, unseen behind the dialog. Now the area stays drawn while the dialog
    asks, the dialog stays open on the refusal, and a lower count places the robots in the same area."""
    from PySide6.QtCore import Qt, QTimer
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QApplication, QDialogButtonBox, QSpinBox

    monkeypatch.setattr(dialogs.PlaceRobotsDialog, "ask", REAL_ASK_PLACEMENT)
    before = with_obstacles(window)
    seen = {}

    def answer():
        dialog = QApplication.activeModalWidget()
        seen["area drawn"] = window.scene._preview.isVisible()
        count = dialog.findChild(QSpinBox, "robotCountSpin")
        ok = dialog.findChild(QDialogButtonBox).button(QDialogButtonBox.StandardButton.Ok)
        for typed in ("1000", "20"):
            count.setFocus()
            count.selectAll()
            QTest.keyClicks(count, typed)
            QTest.mouseClick(ok, Qt.MouseButton.LeftButton)
            seen.setdefault("open after the refusal", dialog.isVisible())

    QTimer.singleShot(0, answer)
    ui.trigger("placeRobotsInAreaAction")
    ui.drag((2, 2), (6, 5))
    assert seen == {"area drawn": True, "open after the refusal": True}
    assert len(dialog_log.errors) == 1 and "room for 1000 robots" in dialog_log.errors[0]
    group = window.document.scenario.robots[-1]
    assert isinstance(group, RobotGroup) and group.count == 20
    assert group.area == pytest.approx((2, 2, 6, 5), abs=2 * ui.pixel)
    assert window.document.scenario.obstacles == before.obstacles and window.undo_stack.count() == 1
    assert not window.scene._preview.isVisible()


def test_cancelled_area_dialog_changes_nothing(window, ui, dialog_log):
    dialog_log.placement = None
    ui.trigger("placeRobotsInAreaAction")
    ui.drag((2, 2), (20, 20))
    assert window.document.scenario == Scenario()


def test_new_robots_avoid_the_existing_ones(window, ui, dialog_log):
    ui.trigger("placeRobotAction")
    ui.click((10, 10))
    dialog_log.placement = AreaPlacement(50, "random", False)
    ui.trigger("placeRobotsInAreaAction")
    ui.drag((8, 8), (14, 14))
    robots = assert_well_placed(window.document.scenario)
    assert len(robots) == 51 and len({r.id for r in robots}) == 51


def test_place_targets(window, ui):
    ui.trigger("placeTargetAction")
    ui.click((90, 60))
    ui.click((90, 10))
    targets = window.document.scenario.targets
    assert [t.id for t in targets] == ["t1", "t2"]
    assert all(isinstance(t, Target) for t in targets)
    assert targets[1].position == pytest.approx((90, 10), abs=ui.pixel)
    assert len(window.scene.target_items()) == 2


def test_robots_take_the_colour_of_their_nearest_target(window, ui):
    ui.trigger("placeTargetAction")
    ui.click((90, 60))
    ui.click((10, 10))
    ui.trigger("placeRobotAction")
    ui.click((80, 55))
    ui.click((15, 15))
    colours = window.scene.robots_item.colour_index
    assert list(colours) == [1, 2]


def test_assign_target_to_selected_robots(window, ui, dialog_log):
    ui.trigger("placeTargetAction")
    ui.click((90, 60))
    ui.click((90, 10))
    ui.trigger("placeRobotAction")
    ui.click((10, 10))
    ui.click((20, 10))
    ui.trigger("selectModeAction")
    ui.click((10, 10))                          # picks robot r1 by nearest search
    assert window.scene.selected_keys() == [("robot", 0)]
    dialog_log.assign = (True, "t1")
    ui.trigger("assignTargetAction")
    robots = window.document.scenario.robots
    assert robots[0].target == "t1" and robots[1].target is None
    dialog_log.assign = (True, None)            # back to "nearest"
    ui.trigger("assignTargetAction")
    assert window.document.scenario.robots[0].target is None


def test_drag_a_robot_moves_it_in_one_step(window, ui):
    ui.trigger("placeRobotAction")
    ui.click((10, 10))
    ui.trigger("selectModeAction")
    ui.drag((10, 10), (25, 18))
    assert window.document.scenario.robots[0].position == pytest.approx((25, 18), abs=2 * ui.pixel)
    assert window.undo_stack.count() == 2
    ui.trigger("undoAction")
    assert window.document.scenario.robots[0].position == pytest.approx((10, 10), abs=ui.pixel)


def test_target_colours_cycle_and_the_key_names_the_targets_sharing_one():
    """Hand-worked with nine target colours: targets 0, 9 and 18 share colour 1; −1 (no target) is grey, 0."""
    from robpath.gui.editor.robots_item import target_colour, target_legend_names

    assert target_colour(np.array([-1, 0, 8, 9, 18])).tolist() == [0, 1, 9, 1, 1]
    assert target_legend_names(["a", "b"]) == ["a", "b"]
    ids = [f"t{k}" for k in range(1, 21)]
    names = target_legend_names(ids)
    assert len(names) == 9
    assert names[0] == "t1, t10, … (3)" and names[1] == "t2, t11, … (3)" and names[2] == "t3, t12"
