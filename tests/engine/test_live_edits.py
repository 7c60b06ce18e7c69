"""Edits made while a simulation runs (the GUI's): the targets replaced live, in the engine and its scenario."""

import numpy as np

from robpath.engine.simulation import Simulation
from robpath.model.entities import RobotSpec, Target
from robpath.model.params import World
from robpath.model.scenario import Scenario


def test_with_targets_moves_the_goal_and_the_scenario_says_so():
    home = Target(id="home", position=(2.0, 5.0), radius=1.0)
    away = Target(id="away", position=(18.0, 5.0), radius=1.0)
    sim = Simulation(Scenario(world=World(20.0, 10.0, True), robots=(RobotSpec(id="r1", position=(2.0, 5.0)),),
                              targets=(home,)))
    sim.step()
    assert sim.arrived[0]                                # it starts on its target
    sim.with_targets((home, away), ["away"])
    assert sim.scenario.targets == (home, away) and sim.target_ids == ["home", "away"]
    assert sim.target_index[0] == 1 and not sim.arrived[0]          # a new goal: no longer parked
    np.testing.assert_array_equal(sim.target_pos[1], (18.0, 5.0))
