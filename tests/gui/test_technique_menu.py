"""The Techniques menu is built from the technique registry: a plug-in installed through the entry-point group
``robpath.techniques`` shows up in it, and choosing it runs the simulation with it."""

from __future__ import annotations

from PySide6.QtGui import QAction
from PySide6.QtWidgets import QMenu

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
