"""Defects the GUI fuzz test found, each through the input that found it."""

from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from robpath.model.entities import RobotGroup
from robpath.model.params import World
from robpath.model.scenario import Scenario


def type_into(box, text: str):
    editor = box.lineEdit()
    editor.setFocus()
    QTest.keyClick(editor, Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
    QTest.keyClicks(editor, text)
    QTest.keyClick(editor, Qt.Key.Key_Return)


def test_a_random_group_area_typed_upside_down_is_refused_with_the_loaders_message(window, ui):
    """Fuzz seed 9, action 1524: y1 typed below y0 of a random group raised ValueError (high - low < 0)."""
    group = RobotGroup(kind="random", count=3, area=(2.0, 4.0, 6.0, 8.0))
    window.document.reset(Scenario(world=World(20.0, 10.0), robots=(group,)))
    window.view.fit_world()
    ui.click(tuple(window.scene.robots_item.pos_xy[0]))        # a click on one of its robots selects the group
    box = window.properties.editor("area.3")
    assert box is not None
    type_into(box, "3")
    assert window.document.scenario.robots == (group,)           # refused, nothing changed
    assert window.statusBar().currentMessage() == \
        "robots[0].area: expected x0 < x1 and y0 < y1 in [x0, y0, x1, y1], got [2.0, 4.0, 6.0, 3.0]"


def test_deleting_the_last_target_mid_run_leaves_the_robots_without_one(window, ui, qtbot):
    """Fuzz seed 1, action 923: Delete on the only target of a live run raised IndexError in set_targets."""
    from robpath.model.entities import RobotSpec, Target

    window.document.reset(Scenario(world=World(20.0, 10.0), robots=(RobotSpec(id="r1", position=(2.0, 5.0)),),
                                   targets=(Target(id="t1", position=(18.0, 5.0), radius=1.0),)))
    window.view.fit_world()
    ui.trigger("stepAction")
    sim = window.simulation.sim
    assert sim is not None and sim.target_index[0] == 0
    ui.click((18.0, 5.0))                                   # select the target ...
    assert window.scene.selected_keys()
    ui.trigger("deleteAction")                              # ... and delete it while the engine has it
    assert window.document.scenario.targets == ()
    assert list(window.simulation.sim.target_index) == [-1] and not window.simulation.sim.arrived.any()
    ui.trigger("stepAction")                                # and the run goes on
