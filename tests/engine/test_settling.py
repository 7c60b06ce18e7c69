"""Robots sharing a target settle toward its centre before they park, so it fills from the middle, not the rim.

A robot parked where it entered a shared target walled its rim off: twenty robots sent in the window to one
target on a MovingAI map, placed over some of its blocked cells, got eight home in 3,000 steps, the others
circling the map. A target of one robot is reached on entering it, as in the paper.
"""

from pathlib import Path

import numpy as np

from robpath.engine.report import run_to_end
from robpath.engine.simulation import SETTLE_GAIN, SETTLE_WINDOW, Simulation
from robpath.io.map_import import import_map
from robpath.model import RobotGroup, RobotSpec, Scenario, SimParams, Target, World

MAPS = Path(__file__).resolve().parents[1] / "data" / "movingai"


def _entered_and_parked(sim: Simulation, steps: int):
    """(step each robot's centre first lay inside its target, its arrival step) over ``steps`` steps."""
    entered = np.full(sim.n_robots, -1)
    for _ in range(steps):
        sim.step()
        k = sim.target_index
        inside = np.hypot(*(sim.target_pos[k] - sim.pos).T) <= sim.target_radius[k]
        entered[(entered < 0) & inside] = sim.step_count
        if sim.all_arrived:
            break
    return entered, sim.arrival_step.copy()


def test_a_robot_with_a_target_of_its_own_parks_as_it_enters():
    scenario = Scenario(world=World(20.0, 10.0), robots=(RobotSpec("r1", (2.0, 5.0), target="t"),),
                        targets=(Target("t", (15.0, 5.0), radius=3.0),), sim=SimParams(max_steps=2000))
    sim = Simulation(scenario)
    entered, parked = _entered_and_parked(sim, 2000)
    assert sim.all_arrived and parked[0] == entered[0]
    assert np.hypot(*(sim.pos[0] - (15.0, 5.0))) > 2.5          # on the rim, where it came in


def test_robots_sharing_a_target_go_on_toward_its_centre_and_park_where_they_stop_gaining():
    robots = tuple(RobotSpec(f"r{k}", (2.0, 2.0 + 2.0 * k), target="t") for k in range(4))
    scenario = Scenario(world=World(30.0, 10.0), robots=robots, targets=(Target("t", (20.0, 5.0), radius=4.0),),
                        sim=SimParams(max_steps=4000))
    sim = Simulation(scenario)
    entered = np.full(sim.n_robots, -1)
    best = np.full(sim.n_robots, np.inf)
    since = np.zeros(sim.n_robots, int)
    for _ in range(4000):
        was = sim.arrived.copy()
        sim.step()
        d = np.hypot(*(sim.target_pos[0] - sim.pos).T)
        inside = d <= 4.0
        entered[(entered < 0) & inside] = sim.step_count
        gained = d < best - SETTLE_GAIN
        since = np.where(inside & ~was, np.where(gained, 0, since + 1), 0)
        best = np.where(inside & ~was, np.where(gained, d, best), np.inf)
        new = sim.arrived & ~was
        for i in np.flatnonzero(new):
            # parked at the centre, or once it had come no nearer for the window
            assert d[i] <= sim.radius[i] or since[i] >= SETTLE_WINDOW - 1, (i, d[i], since[i])
        if sim.all_arrived:
            break
    assert sim.all_arrived and sim.metrics.robot_robot == 0
    assert (sim.arrival_step > entered).all()                  # none parked on entering
    assert max(np.hypot(*(sim.pos - (20.0, 5.0)).T)) < 4.0 - 1.0       # none left on the rim


def test_twenty_robots_sent_to_one_target_on_a_map_all_get_in(tmp_path):
    """The window's case: a target of 3.3 m over blocked cells of random-32-32-20, the robots dragged as a grid in
    the map's far corner; imported maps steer by wavefront. 8 of 20 got in while robots parked on the rim; 19 once
    they settled inward, the last following the walls round a block of two cells 2 m from the rim for 1,500 steps:
    its follow cycle never came back to where it began, and the map, one obstacle, gave it a cycle limit of
    tens of thousands of steps. A cycle now also fails back where it last came nearer the target."""
    scenario = import_map(str(MAPS / "random-32-32-20.map"), str(tmp_path / "map.yaml"))
    scenario = scenario.with_(robots=(RobotGroup("grid", 20, (1.02, 22.97, 10.67, 31.1)),),
                              targets=(Target("t1", (26.94, 5.69), 3.3),))
    sim = Simulation(scenario)
    assert sim.technique_name == "wavefront"
    run_to_end(sim, 4000)
    assert sim.all_arrived, f"{int(sim.arrived.sum())} of 20 home"
    assert sim.metrics.robot_robot == 0 and sim.metrics.robot_obstacle == 0


def test_a_target_sized_by_its_room_takes_every_robot_sent_to_it():
    """``room_radius``: 30 robots of 0.25 m from a grid 50 m away into one target of 3.06 m (0.2 of (R / r)²;
    0.73 left 2 of 30 out in 12,000 steps)."""
    from robpath.model.parking import room_radius

    radius = room_radius([0.25] * 30)
    scenario = Scenario(world=World(80.0, 40.0), robots=(RobotGroup("grid", 30, (2.0, 2.0, 9.2, 9.2), target="t"),),
                        targets=(Target("t", (60.0, 20.0), radius),), sim=SimParams(max_steps=6000))
    sim = Simulation(scenario)
    run_to_end(sim, 6000)
    assert sim.all_arrived, f"{int(sim.arrived.sum())} of 30 home in 6,000 steps"
    assert sim.metrics.robot_robot == 0


def test_with_settle_off_robots_park_where_they_enter_as_in_the_paper(tmp_path):
    from dataclasses import replace

    from robpath.io import load_scenario, save_scenario

    robots = tuple(RobotSpec(f"r{k}", (2.0, 2.0 + 2.0 * k), target="t") for k in range(4))
    scenario = Scenario(world=World(30.0, 10.0), robots=robots, targets=(Target("t", (20.0, 5.0), radius=4.0),),
                        sim=SimParams(max_steps=4000, settle=False))
    path = tmp_path / "paper.yaml"
    save_scenario(scenario, path)
    assert "settle: false" in path.read_text() and load_scenario(path).sim.settle is False
    sim = Simulation(load_scenario(path))
    entered, parked = _entered_and_parked(sim, 4000)
    assert sim.all_arrived and (parked == entered).all()
    assert replace(scenario.sim, settle=True) == SimParams(max_steps=4000)          # on by default
