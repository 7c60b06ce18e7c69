"""The step as a pipeline: ``plan`` returns a plan that ``advance`` takes, the state is declared on construction,
one force kernel serves the step and the field map, and the built-in techniques read only their context."""

from __future__ import annotations

import ast
import inspect
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from robpath.engine import fields
from robpath.engine.deadends import dead_end
from robpath.engine.fieldmap import FieldMap
from robpath.engine.simulation import Simulation, StepPlan
from robpath.engine.techniques import escape, make_technique, potential, wavefront
from robpath.engine.techniques.base import StepContext, Surroundings
from robpath.io import load_scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def test_every_attribute_is_declared_when_the_simulation_is_built():
    """Before, ``plan``, ``step``, ``set_targets`` and the pair list created attributes on the way (``_events``,
    ``_held``, ``_ctx``, ``_obstacle_velocity``, ``_target_names``, ...) and the code probed them with hasattr."""
    sim = Simulation(load_scenario(SCENARIOS / "moving_obstacles.yaml"))
    declared = set(vars(sim))
    for _ in range(3):
        sim.step()
    sim.measure()
    sim.advance(sim.plan())
    sim.drive(0, 0.5, 10.0)
    sim.step()
    sim.release(0)
    sim.set_targets(sim.scenario.targets)
    sim.observe(sim.pos.copy(), sim.heading.copy())
    sim.with_field(rho0=sim.scenario.field.rho0 * 1.1)
    sim.set_technique("wavefront")
    sim.step()
    sim.reset()
    sim.step()
    _ = sim.robot_tree, sim.last_clearance, sim.heading_unit
    assert set(vars(sim)) == declared


def test_plan_returns_the_plan_that_advance_takes_and_step_is_advance_of_plan():
    stepped = Simulation(load_scenario(SCENARIOS / "default.yaml"))
    planned = Simulation(load_scenario(SCENARIOS / "default.yaml"))
    for _ in range(60):
        events = stepped.step()
        pos = planned.pos.copy()
        plan = planned.plan()
        assert isinstance(plan, StepPlan) and planned.last_plan is plan
        assert np.array_equal(planned.pos, pos)             # planning moves nothing
        assert plan.speed.shape == plan.omega.shape == (planned.n_robots,)
        assert isinstance(plan.context, StepContext)
        assert planned.advance(plan) == events
        assert np.array_equal(planned.pos, stepped.pos) and np.array_equal(planned.heading, stepped.heading)
    assert planned.events == stepped.events


def test_a_robot_put_inside_its_target_by_an_edit_mid_run_is_recorded_as_arrived():
    """Before, an arrival found outside a step (a target edit, a release) went into the last step's event list,
    after it had been copied into ``events``, and was lost."""
    sim = Simulation(load_scenario(SCENARIOS / "default.yaml"))
    for _ in range(5):
        sim.step()
    k = int(sim.target_index[0])
    targets = list(sim.scenario.targets)
    targets[k] = replace(targets[k], position=(float(sim.pos[0, 0]), float(sim.pos[0, 1])))
    sim.set_targets(targets)
    assert sim.arrived[0]
    assert [(e.kind, e.robot) for e in sim.events if e.step == sim.step_count] == [("arrived", 0)]


def test_the_field_map_and_the_step_sum_the_obstacle_repulsion_with_the_same_kernel():
    """One robot with a sensor range wider than the influence distance feels, at its start, exactly the force the
    field map gives at that point (the map has no other robots to leave out)."""
    scenario = dead_end(3, technique="modified").scenario
    sim = Simulation(scenario)
    assert sim.n_robots == 1 and np.all(sim.sensor_range >= scenario.field.rho0)
    probe = _Recording()
    sim.technique = probe
    probe.bind(sim._surroundings())
    sim.plan()
    target = sim.target_pos[sim.target_index[0]]
    fm = FieldMap(scenario, "modified", float(sim.radius[0]), target)
    assert np.array_equal(fm.force(sim.pos[:1]), probe.contexts[-1].force[:1])


def test_repulsion_sum_adds_each_pair_to_its_row_in_pair_order():
    rows = np.array([2, 0, 2])
    clearance = np.array([0.5, 1.0, 1.5])
    normal = np.array([[1.0, 0.0], [0.0, 1.0], [0.6, 0.8]])
    alpha = np.array([1.0, 2.0, 3.0])
    out = fields.repulsion_sum(rows, clearance, normal, 2.0, alpha, 4)
    each = fields.repulsive_force(clearance, normal, 2.0, alpha)
    assert out.shape == (4, 2)
    assert np.array_equal(out[0], each[1]) and np.array_equal(out[2], each[0] + each[2])
    assert np.array_equal(out[1], [0.0, 0.0]) and np.array_equal(out[3], [0.0, 0.0])


# ---------------------------------------------------------------------- the techniques read their context only
class _Recording(make_technique("modified").__class__):
    def __init__(self):
        super().__init__()
        self.contexts = []

    def steer_force(self, sim, ctx):
        self.contexts.append(ctx)
        return super().steer_force(sim, ctx)


def _without_the_simulation(name: str):
    """The built-in technique ``name``, handed None where the Simulation used to be."""
    base = type(make_technique(name))

    class Blind(base):
        def steer_force(self, sim, ctx):
            return super().steer_force(None, ctx)

    return Blind()


@pytest.mark.parametrize("name, path", [("modified-escape", "dead_ends.yaml"), ("wavefront", "maze.yaml")])
def test_the_built_in_techniques_steer_from_their_context_alone(name, path):
    """Handed no Simulation, escape and wavefront steer exactly as they do handed one (the run is the same bit
    for bit): the context names everything they read."""
    scenario = load_scenario(SCENARIOS / path)
    normal = Simulation(scenario, technique=name)
    blind = Simulation(scenario, technique=name)
    blind.technique = _without_the_simulation(name)
    blind.technique.bind(blind._surroundings())
    modes = set()
    for _ in range(300):
        normal.step()
        blind.step()
        modes.update(np.unique(normal.mode).tolist())
        assert np.array_equal(normal.pos, blind.pos)
    assert len(modes) >= 2          # the escape layer did more than descend


def test_the_built_in_techniques_name_no_simulation():
    """No built-in technique reads ``sim``: only ``steer_force`` takes it, for techniques written against it."""
    for module in (potential, escape, wavefront):
        tree = ast.parse(inspect.getsource(module))
        used = {node.lineno for node in ast.walk(tree) if isinstance(node, ast.Name) and node.id == "sim"}
        assert used == set(), f"{module.__name__} reads sim at lines {sorted(used)}"


def test_the_hooks_outside_a_step_are_handed_the_surroundings():
    seen = []

    class Watching(type(make_technique("wavefront"))):
        def bind(self, around):
            seen.append(("bind", around))
            super().bind(around)

        def obstacles_changed(self, around):
            seen.append(("obstacles_changed", around))
            super().obstacles_changed(around)

        def goal_frame(self, around, to_goal, rho_g, goal_unit):
            seen.append(("goal_frame", around))
            return super().goal_frame(around, to_goal, rho_g, goal_unit)

    sim = Simulation(load_scenario(SCENARIOS / "default.yaml"))
    sim.technique = Watching()
    sim.reset()
    sim.remove_obstacle(sim.obstacles[0].id)
    sim.step()
    assert {kind for kind, _ in seen} == {"bind", "obstacles_changed", "goal_frame"}
    assert all(type(around) is Surroundings for _, around in seen)
    around = seen[-1][1]
    assert around.pos is sim.pos and around.step_count == sim.step_count - 1
    assert around.obstacle_shapes == sim.obstacles
