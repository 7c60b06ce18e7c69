"""The Techniques menu is built from the technique registry: a plug-in installed through the entry-point group
``robpath.techniques`` shows up in it, and choosing it runs the simulation with it."""

from __future__ import annotations

from PySide6.QtGui import QAction
from PySide6.QtWidgets import QLabel, QMenu

from robpath.gui.live.live_menus import technique_action_name
from robpath.model import CircleObstacle, RobotSpec, Scenario, Target, World


def test_a_plugin_technique_is_in_the_menu_and_runs(plugin_on_path, window, ui):
    menu = window.findChild(QMenu, "techniquesMenu")
    names = [a.text() for a in menu.actions() if a.isCheckable()]
    assert names == ["classic", "modified", "modified-escape", "wavefront", "straight-line"]
    action = window.findChild(QAction, technique_action_name("straight-line"))
    assert action.statusTip() == "steers by the attraction alone (a plug-in)"

    window.document.reset(Scenario(name="plug-in yard", world=World(20.0, 10.0, True),
                                   obstacles=(CircleObstacle(id="rock", center=(10.0, 8.0), radius=1.0),),
                                   robots=(RobotSpec("r1", (2.0, 5.0), target="t"),),
                                   targets=(Target("t", (18.0, 5.0), radius=0.5),)))
    ui.trigger(technique_action_name("straight-line"))
    assert window.document.scenario.technique == "straight-line" and action.isChecked()
    ctl = window.simulation
    for _ in range(3):
        ui.trigger("stepAction")
    assert ctl.sim.technique_name == "straight-line" and ctl.sim.step_count == 3
    assert type(ctl.sim.technique).__module__ == "robpath_plugin_demo"
    # the attraction alone heads the robot straight along +x at its target
    assert abs(ctl.sim.pos[0, 1] - 5.0) < 1e-9 and ctl.sim.pos[0, 0] > 2.0


def test_a_plugin_technique_colours_the_robots_by_its_own_modes(plugin_on_path, window, ui):
    """A technique owns its modes: Colour by Escape Mode shows the plug-in's names and colours, not the escape
    layer's."""
    window.document.reset(Scenario(name="plug-in modes", world=World(20.0, 10.0, True),
                                   robots=(RobotSpec("r1", (2.0, 5.0), target="t"),
                                           RobotSpec("r2", (14.0, 5.0), target="t")),
                                   targets=(Target("t", (18.0, 5.0), radius=0.5),)))
    ui.trigger(technique_action_name("straight-line"))
    ui.trigger("stepAction")
    ui.trigger("colourByModeAction")
    ui.trigger("stepAction")
    item = window.scene.robots_item
    assert item.colour_index.tolist() == [0, 1]                       # r1 far from its target, r2 near
    assert item.palette[:2] == ["#123456", "#abcdef"] and len(item.palette) == 4
    legend = window.findChild(QLabel, "liveLegend").text()
    assert "far" in legend and "near" in legend and "wall-following" not in legend
    ui.trigger(technique_action_name("modified-escape"))              # switched live: the escape layer's modes
    ui.trigger("stepAction")
    assert "wall-following" in window.findChild(QLabel, "liveLegend").text() and len(item.palette) == 5
