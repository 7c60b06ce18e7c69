"""The vectorised engine against the loop-based reference on random small worlds: forces and steps to 1e-9."""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference as ref

from robpath.engine.simulation import Simulation
from robpath.model import Scenario

TOL = 1e-9


def reference_world_at(scenario: Scenario, sim: Simulation) -> ref.RefWorld:
    world = ref.world_of(scenario)
    for robot, p, h, parked in zip(world.robots, sim.pos, sim.heading, sim.arrived):
        robot.pos = (float(p[0]), float(p[1]))
        robot.heading = float(h)
        if sim.step_count:          # before the first step nothing has parked yet: inside a target is home
            robot.parked = bool(parked)
    return world


def probed(scenario: Scenario):
    sim = Simulation(scenario)
    probe = ref.force_probe(sim.technique_name)
    sim.technique = probe
    probe.bind(sim)
    return sim, probe


def angle_diff(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


def compare_step(scenario, sim, probe, step_no):
    world = reference_world_at(scenario, sim)
    expected_force = [ref.sensed_force(world, i) for i in range(len(world.robots))]
    expected = ref.step(world)
    was_arrived = sim.arrived.copy()
    sim.step()
    force = probe.forces[-1]
    for i, (f_ref, (pos, heading, speed)) in enumerate(zip(expected_force, expected)):
        scale = max(1.0, math.hypot(*f_ref))
        assert math.hypot(force[i, 0] - f_ref[0], force[i, 1] - f_ref[1]) <= TOL * scale, (
            f"step {step_no} robot {i}: engine force {force[i]}, reference {f_ref}")
        if sim.arrived[i] and not was_arrived[i]:
            assert sim.speed[i] == 0.0      # the engine parks a robot in the step it arrives: speed reads 0
        else:
            assert sim.speed[i] == pytest.approx(speed, abs=TOL), (step_no, i)
        assert angle_diff(sim.heading[i], heading) <= TOL, (step_no, i, sim.heading[i], heading)
        assert math.hypot(sim.pos[i, 0] - pos[0], sim.pos[i, 1] - pos[1]) <= TOL, (step_no, i, sim.pos[i], pos)
    return sum(s > 0 or angle_diff(h, r.heading) > 1e-6 for (_, h, s), r in zip(expected, world.robots))


@pytest.mark.parametrize("seed", range(30))
def test_first_step_matches_reference(seed):
    scenario = ref.random_world(seed)
    sim, probe = probed(scenario)
    changed = compare_step(scenario, sim, probe, 0)     # robots that moved or turned
    assert changed >= 1


@pytest.mark.parametrize("seed", range(30, 42))
def test_twenty_steps_in_lockstep(seed):
    """Each step starts the reference from the engine's state, so round-off cannot accumulate."""
    scenario = ref.random_world(seed)
    sim, probe = probed(scenario)
    for k in range(20):
        compare_step(scenario, sim, probe, k)
    assert np.hypot(*(sim.pos - np.array([r.position for r in scenario.robots])).T).max() > 0.05


def test_random_worlds_exercise_every_kind_and_both_techniques():
    """The generator really covers what the comparison claims to cover."""
    kinds, techniques, walls, interacting = set(), set(), set(), 0
    for seed in range(42):
        sc = ref.random_world(seed)
        kinds |= {type(o).__name__ for o in sc.obstacles}
        techniques.add(sc.technique)
        walls.add(sc.world.walls)
        world = ref.world_of(sc)
        for i, robot in enumerate(world.robots):
            fa = ref.f_att(robot.pos, robot.goal, world.fld.delta)
            f = ref.sensed_force(world, i)
            interacting += math.hypot(f[0] - fa[0], f[1] - fa[1]) > 1e-6
    assert len(kinds) == 7 and techniques == {"classic", "modified"} and walls == {True, False}
    assert interacting >= 40
