"""The conventions people reach for first: a toolbar of the menus' own actions, Space to run, the current tool in
view, View > Properties, File > New with a size, File > Revert, and tooltips with units."""

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QLabel, QMenu, QToolBar, QToolButton

from robpath.gui.editor.properties import FIELDS, SCENARIO_FIELDS, UNIT_NAMES
from robpath.model.entities import RobotSpec, Target
from robpath.model.obstacles import CircleObstacle
from robpath.model.params import World
from robpath.model.scenario import Scenario

TOOLBAR_ACTIONS = ("newAction", "openAction", "saveAction", "selectModeAction", "drawRectAction",
                   "drawCircleAction", "drawPointAction", "drawPolygonAction", "drawWallAction", "drawUAction",
                   "drawLAction", "placeRobotAction", "placeRobotsInAreaAction", "placeTargetAction",
                   "startPauseAction", "stepAction", "startAgainAction", "slowerAction", "fasterAction")


def yard() -> Scenario:
    return Scenario(name="yard", world=World(20.0, 10.0, True),
                    obstacles=(CircleObstacle(id="rock", center=(10.0, 5.0), radius=1.0),),
                    robots=(RobotSpec(id="r1", position=(2.0, 5.0)),),
                    targets=(Target(id="goal", position=(18.0, 5.0), radius=1.0),))


def opened(window, scenario=None):
    window.document.reset(scenario or yard())
    window.view.fit_world()
    return window.simulation


def menu_actions(window) -> dict[str, QAction]:
    found = {}
    for menu in window.menuBar().findChildren(QMenu):
        for action in menu.actions():
            if action.objectName():
                found[action.objectName()] = action
    return found


def button(window, name) -> QToolButton:
    bar = window.findChild(QToolBar, "mainToolBar")
    return bar.widgetForAction(window.findChild(QAction, name))


def test_the_toolbar_holds_the_menus_own_actions_with_icons(window):
    bar = window.findChild(QToolBar, "mainToolBar")
    assert bar is not None and bar.isVisible()
    in_menus = menu_actions(window)
    on_bar = {a.objectName(): a for a in bar.actions() if not a.isSeparator() and a.objectName()}
    assert set(TOOLBAR_ACTIONS) <= set(on_bar)
    for name in TOOLBAR_ACTIONS:
        assert on_bar[name] is in_menus[name], name            # the same QAction object, not a copy
        assert not on_bar[name].icon().isNull(), name
    assert bar.findChild(QLabel, "speedLabel").text() == "1 step/frame, every 15 ms"
    assert in_menus["startPauseAction"].toolTip() == "Start / Pause (Space)"


def test_the_speed_is_shown_and_follows_faster_and_slower(window, qtbot):
    opened(window)
    speed = window.findChild(QLabel, "speedLabel")
    qtbot.mouseClick(button(window, "fasterAction"), Qt.MouseButton.LeftButton)
    assert speed.text() == "2 steps/frame, every 15 ms"
    qtbot.mouseClick(button(window, "slowerAction"), Qt.MouseButton.LeftButton)
    qtbot.mouseClick(button(window, "slowerAction"), Qt.MouseButton.LeftButton)
    assert speed.text() == "1 step/frame, every 30 ms"


def test_space_starts_and_pauses_but_not_while_typing(window, ui, qtbot):
    ctl = opened(window)
    window.view.setFocus()
    QTest.keyClick(window.view, Qt.Key.Key_Space)
    assert ctl.running
    QTest.keyClick(window.view, Qt.Key.Key_Space)
    assert not ctl.running
    QTest.keyClick(window.view, Qt.Key.Key_F5)                 # F5 and F6 stay
    assert ctl.running
    QTest.keyClick(window.view, Qt.Key.Key_F6)
    assert not ctl.running
    name = window.properties.editor("name")
    qtbot.mouseClick(name, Qt.MouseButton.LeftButton)         # into the Name field
    qtbot.waitUntil(lambda: QApplication.focusWidget() is name)
    QTest.keyClick(name, Qt.Key.Key_Space)
    assert not ctl.running and name.text().endswith(" ")
    qtbot.mouseClick(button(window, "startPauseAction"), Qt.MouseButton.LeftButton)   # the button still works
    assert ctl.running
    qtbot.mouseClick(button(window, "startPauseAction"), Qt.MouseButton.LeftButton)
    assert not ctl.running


def test_space_held_while_dragging_pans_and_does_not_start(window, ui):
    from PySide6.QtCore import QPointF

    ctl = opened(window)
    view = window.view
    before = view.mapToScene(0, 0)
    QTest.keyPress(view, Qt.Key.Key_Space)
    ui.drag_px(QPointF(300, 300), QPointF(360, 330))
    QTest.keyRelease(view, Qt.Key.Key_Space)
    assert view.mapToScene(0, 0) != before and not ctl.running


def test_the_current_tool_is_always_in_view(window, ui, qtbot):
    opened(window)
    mode = window.findChild(QLabel, "modeLabel")
    assert button(window, "selectModeAction").isChecked() and mode.text().startswith("Select")
    qtbot.mouseClick(button(window, "drawPolygonAction"), Qt.MouseButton.LeftButton)
    assert button(window, "drawPolygonAction").isChecked() and not button(window, "selectModeAction").isChecked()
    assert mode.text() == "Polygon: click the vertices; double-click or Enter to finish"
    ui.key(Qt.Key.Key_Escape)                                  # back to Select
    assert button(window, "selectModeAction").isChecked() and mode.text().startswith("Select")
    ui.trigger("dragObsAction")
    assert mode.text().startswith("Drag Obs")
    ui.key(Qt.Key.Key_Escape)
    assert mode.text().startswith("Select")


def test_view_properties_brings_back_a_closed_panel(window, ui, qtbot):
    panel = window.properties
    panel.close()
    assert not panel.isVisible()
    action = window.findChild(QAction, "showPropertiesAction")
    assert action in window.findChild(QMenu, "viewMenu").actions() and not action.isChecked()
    action.trigger()
    qtbot.waitUntil(panel.isVisible)
    assert action.isChecked()


def test_new_asks_for_the_worlds_size(window, ui, dialog_log):
    dialog_log.new_world = World(35.0, 12.5, False)
    ui.trigger("newAction")
    assert window.document.scenario.world == World(35.0, 12.5, False)
    assert window.document.scenario.obstacles == () and not window.document.dirty
    before = window.document.scenario
    dialog_log.new_world = None                                # cancelled: nothing changes
    opened(window)
    ui.trigger("newAction")
    assert window.document.scenario != before and window.document.scenario.name == "yard"


def test_the_new_world_dialog_reads_its_fields():
    from robpath.gui.dialogs import NewWorldDialog

    dialog = NewWorldDialog(None, World(20.0, 10.0, True))
    dialog.width_box.setValue(50.0)
    dialog.walls.setChecked(False)
    assert dialog.world() == World(50.0, 10.0, False)
    dialog.deleteLater()


def test_revert_reads_the_file_again_after_asking(window, ui, dialog_log, tmp_path):
    from robpath.io import save_scenario

    path = tmp_path / "yard.yaml"
    save_scenario(yard(), path)
    assert window.open_scenario(path)
    ui.trigger("drawPointAction")
    ui.click((5.0, 8.0))
    assert len(window.document.scenario.obstacles) == 2 and window.document.dirty
    dialog_log.confirm_answer = False
    ui.trigger("revertAction")
    assert len(window.document.scenario.obstacles) == 2        # declined: kept
    dialog_log.confirm_answer = True
    ui.trigger("revertAction")
    assert window.document.scenario == yard().with_(name="yard") and not window.document.dirty
    assert len(dialog_log.confirmed) == 2 and "yard.yaml" in dialog_log.confirmed[0]


def test_every_property_field_has_a_tooltip_with_its_unit(window, ui):
    for fields in [SCENARIO_FIELDS] + list(FIELDS.values()):
        for spec in fields:
            unit = UNIT_NAMES.get(spec.suffix)
            assert spec.suffix == "" or unit, (spec.name, spec.suffix)
    opened(window)
    for spec in SCENARIO_FIELDS:
        tip = window.properties.editor(spec.name).toolTip()
        assert tip and (not spec.suffix or f"[{UNIT_NAMES[spec.suffix]}]" in tip), spec.name
    ui.click((18.0, 5.0))                                       # the target's fields
    assert "[metres]" in window.properties.editor("radius").toolTip()


def test_space_on_a_focused_check_box_toggles_it_and_does_not_start(window, qtbot):
    ctl = opened(window)
    walls = window.properties.editor("world.walls")
    assert walls.isChecked()
    walls.setFocus()
    qtbot.waitUntil(lambda: QApplication.focusWidget() is walls)
    QTest.keyClick(walls, Qt.Key.Key_Space)
    assert not window.document.scenario.world.walls and not ctl.running
    walls = window.properties.editor("world.walls")
    assert QApplication.focusWidget() is walls and not walls.isChecked()
    QTest.keyClick(walls, Qt.Key.Key_Space)
    assert window.document.scenario.world.walls and walls.isChecked() and not ctl.running
    window.view.setFocus()                                        # on the canvas Space runs again
    QTest.keyClick(window.view, Qt.Key.Key_Space)
    assert ctl.running
