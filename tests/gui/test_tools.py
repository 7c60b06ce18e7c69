"""The canvas tools: one registry builds the menus and the toolbar, a tool registered from outside works like the
built-in ones (menu entry, toolbar button, key, the canvas's clicks), the keys switch tools, and Esc drops a drag
in progress. Everything through real input events on the window."""

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QLabel, QMenu, QToolBar

from robpath.gui.editor import tools
from robpath.gui.editor.edit_tools import DRAWN_KINDS, draw_action_name
from robpath.model.entities import RobotSpec, Target
from robpath.model.obstacles import CircleObstacle
from robpath.model.params import World
from robpath.model.scenario import Scenario

STAMP_ICON = ('<svg xmlns="http://www.w3.org/2000/svg" width="24" height="24" viewBox="0 0 24 24">'
              '<rect x="5" y="5" width="14" height="14" fill="#c0392b"/></svg>')


class StampTool(tools.CanvasTool):
    """A tool from outside RobPath: it writes down where the canvas was pressed and released."""

    name = "stamp"
    action = "stampAction"
    label = "S&tamp"
    title = "Stamp"
    hint = "click anywhere"
    tooltip = "Write down where the canvas is clicked"
    icon = STAMP_ICON
    shortcut = "K"
    menu = "obstacleMenu"

    def __init__(self, context):
        super().__init__(context)
        self.presses, self.releases = [], []

    def press(self, event) -> bool:
        self.presses.append((event.scenePos().x(), event.scenePos().y()))
        return True

    def release(self, event) -> bool:
        self.releases.append((event.scenePos().x(), event.scenePos().y()))
        return True


@pytest.fixture
def stamp():
    tools.register(StampTool)
    yield StampTool
    tools.unregister(StampTool.name)


@pytest.fixture
def window(stamp, window):
    """The shared window fixture, made once the stamp tool is registered."""
    return window


def action(window, name) -> QAction:
    found = window.findChild(QAction, name)
    assert found is not None, name
    return found


def mode_label(window) -> str:
    return window.findChild(QLabel, "modeLabel").text()


def yard() -> Scenario:
    return Scenario(name="yard", world=World(20.0, 10.0, True),
                    obstacles=(CircleObstacle(id="rock", center=(10.0, 5.0), radius=1.0),),
                    robots=(RobotSpec(id="r1", position=(2.0, 5.0)),),
                    targets=(Target(id="goal", position=(18.0, 5.0), radius=1.0),))


def test_the_registry_builds_the_toolbar_in_its_order_with_a_registered_tool_last(window):
    bar = window.findChild(QToolBar, "mainToolBar")
    names = [a.objectName() for a in bar.actions()]
    first, last = names.index("selectModeAction"), names.index("stampAction")
    assert names[first:last + 1] == ["selectModeAction", *(draw_action_name(k) for k in DRAWN_KINDS),
                                     "placeRobotAction", "placeRobotsInAreaAction", "placeTargetAction",
                                     "stampAction"]
    assert names[:3] == ["newAction", "openAction", "saveAction"] and bar.actions()[last + 1].isSeparator()
    stamp_action = action(window, "stampAction")
    assert not stamp_action.icon().isNull() and stamp_action.toolTip() == "Stamp (K)"
    obstacle_menu = window.findChild(QMenu, "obstacleMenu")
    assert obstacle_menu.actions()[-1] is stamp_action                     # the menu it names, after the kinds
    assert stamp_action.statusTip() == StampTool.tooltip


def test_a_registered_tool_is_chosen_on_the_toolbar_and_gets_the_canvas_clicks(window, ui):
    bar = window.findChild(QToolBar, "mainToolBar")
    QTest.mouseClick(bar.widgetForAction(action(window, "stampAction")), Qt.MouseButton.LeftButton)
    tool = window.scene.tool
    assert isinstance(tool, StampTool) and action(window, "stampAction").isChecked()
    assert not action(window, "selectModeAction").isChecked()
    assert mode_label(window) == "Stamp: click anywhere"
    assert window.view.viewport().cursor().shape() == Qt.CursorShape.CrossCursor
    ui.click((20.0, 30.0))
    ui.drag((40.0, 10.0), (45.0, 12.0))
    assert tool.presses == [pytest.approx((20.0, 30.0), abs=ui.pixel), pytest.approx((40.0, 10.0), abs=ui.pixel)]
    assert tool.releases[-1] == pytest.approx((45.0, 12.0), abs=ui.pixel)
    assert window.document.scenario.obstacles == () and window.undo_stack.count() == 0   # nothing else did
    ui.key(Qt.Key.Key_Escape)                                  # nothing in progress: back to Select
    assert window.scene.tool.name == "select" and action(window, "selectModeAction").isChecked()


def test_tools_switch_by_their_keys(window, ui):
    expected = (("R", "rect", "Rectangle"), ("K", "stamp", "Stamp"), ("Shift+B", "robot-area", "Robots in area"),
                ("Ctrl+D", "drag-obstacle", "Drag Obs"), ("V", "select", "Select"), ("T", "target", "Target"))
    window.view.setFocus()
    for key, name, title in expected:
        QTest.keySequence(window.view, key)
        assert window.scene.tool.name == name, key
        assert mode_label(window).startswith(f"{title}: "), key
        names = [t.action for t in window.scene.tools.values() if t.action]
        assert [n for n in names if action(window, n).isChecked()] == [window.scene.tool.action], key
    QTest.keySequence(window.view, "Ctrl+D")                   # a live tool's key turns it on ...
    assert window.scene.tool.name == "drag-obstacle"
    QTest.keySequence(window.view, "Ctrl+D")                   # ... and off again, back to Select
    assert window.scene.tool.name == "select"
    QTest.keySequence(window.view, "R")
    QTest.keySequence(window.view, "R")                        # an editing tool's key keeps it
    assert window.scene.tool.name == "rect" and action(window, "drawRectAction").isChecked()


def test_escape_cancels_a_shape_being_dragged_out(window, ui):
    ui.trigger("drawRectAction")
    ui.press((10.0, 10.0))
    for k in range(1, 5):
        ui.move_to((10.0 + 2.5 * k, 10.0 + 1.25 * k))
    preview = window.scene._preview
    assert window.scene.drawing and preview.isVisible()
    ui.key(Qt.Key.Key_Escape)
    assert not window.scene.drawing and not preview.isVisible()
    assert window.statusBar().currentMessage() == "Drawing cancelled"
    ui.move_to((21.0, 16.0))
    ui.release((21.0, 16.0))
    assert window.document.scenario.obstacles == () and window.undo_stack.count() == 0
    assert window.scene.tool.name == "rect"                    # the tool stays; the next drag draws
    ui.drag((10.0, 10.0), (20.0, 15.0))
    assert len(window.document.scenario.obstacles) == 1 and window.undo_stack.count() == 1


def test_escape_cancels_an_obstacle_being_dragged_mid_run_and_puts_it_back(window, ui):
    window.document.reset(yard())
    window.view.fit_world()
    ctl = window.simulation
    ui.trigger("stepAction")                                   # an engine to drag the obstacle in
    ui.trigger("dragObsAction")
    ui.press((10.0, 5.0))
    for k in range(1, 4):
        ui.move_to((10.0 + k, 5.0))
    assert ctl.sim.obstacles[0].center == pytest.approx((13.0, 5.0), abs=2 * ui.pixel)   # the engine has it there
    ui.key(Qt.Key.Key_Escape)
    assert ctl.sim.obstacles[0].center == pytest.approx((10.0, 5.0))                     # back where it was
    assert window.scene.obstacle_items()[0].pos().isNull()
    assert window.scene.tool.name == "select" and mode_label(window).startswith("Select")
    ui.move_to((14.0, 5.0))
    ui.release((14.0, 5.0))
    assert window.document.scenario.obstacles[0].center == (10.0, 5.0) and window.undo_stack.count() == 0
    assert ctl.sim.obstacles[0].center == pytest.approx((10.0, 5.0))


def test_the_registry_refuses_a_name_an_action_or_a_key_twice():
    registry = tools.ToolRegistry([StampTool])
    twin = type("Twin", (StampTool,), {"action": "twinAction", "shortcut": ""})
    with pytest.raises(ValueError, match="'stamp' is registered twice"):
        registry.register(twin)
    same_action = type("SameAction", (StampTool,), {"name": "other", "shortcut": ""})
    with pytest.raises(ValueError, match="both name the action stampAction"):
        registry.register(same_action)
    same_key = type("SameKey", (StampTool,), {"name": "other", "action": "otherAction", "shortcut": "k"})
    with pytest.raises(ValueError, match="its key k is already the tool 'stamp''s"):
        registry.register(same_key)
    undo_key = type("UndoKey", (StampTool,), {"name": "other", "action": "otherAction", "shortcut": "Ctrl+Z"})
    with pytest.raises(ValueError, match="already the action undoAction's"):
        registry.register(undo_key)
    with pytest.raises(ValueError, match="is registered twice"):
        tools.register(type("Select2", (tools.CanvasTool,), {"name": "select"}))   # the built-in registry too
    assert len(registry) == 1 and "other" not in registry
