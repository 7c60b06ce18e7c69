"""The dead-end escape layer (``modified-escape``), the dead-end generator and its shortest-path yardstick."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point

from robpath.engine.deadends import dead_end, packed, shortest_path_length
from robpath.engine.simulation import Simulation
from robpath.engine.techniques import make_technique, technique_names
from robpath.engine.techniques.base import MODE_DESCENDING, MODE_WALL_FOLLOWING
from robpath.model.obstacles import RectObstacle, WallObstacle
from robpath.model.params import ConflictParams, World
from robpath.model.scenario import DEFAULT_TECHNIQUE, Scenario
from robpath.model.shapes import obstacle_region

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
SUITE_SCENES = 60            # per technique; the benchmark runs 240


def run(sim: Simulation, max_steps: int) -> Simulation:
    for _ in range(max_steps):
        sim.step()
        if sim.all_arrived:
            break
    return sim


# --------------------------------------------------------------------------- registry
def test_modified_escape_is_registered_and_the_default():
    assert "modified-escape" in technique_names()
    assert DEFAULT_TECHNIQUE == "modified-escape"
    technique = make_technique("modified-escape")
    assert technique.repulsion == "modified"


# --------------------------------------------------------------------------- generator
def test_generator_is_seeded_and_traps_by_construction():
    assert dead_end(7).scenario == dead_end(7).scenario
    assert dead_end(7).scenario != dead_end(8).scenario
    for seed in range(30):
        scene = dead_end(seed)
        sc = scene.scenario
        (u,), (robot,), (target,) = sc.obstacles, sc.robots, sc.targets
        region = obstacle_region(u)
        cavity = region.convex_hull.difference(region)
        start, goal = Point(robot.position), Point(target.position)
        assert cavity.contains(start.buffer(0.25)), seed                   # inside the cavity, clear of the walls
        assert not region.intersects(goal.buffer(target.radius + 0.25)), seed
        assert LineString([robot.position, target.position]).crosses(region), seed   # the back wall is in the way
        assert not region.convex_hull.contains(goal), seed                  # behind the back wall, outside the U
        assert 2.5 <= scene.cavity_width <= 5.0 and 2.5 <= scene.cavity_depth <= 5.0


def test_shortest_path_is_the_straight_line_in_the_open():
    sc = Scenario(world=World(20, 20), conflicts=ConflictParams(enabled=False))
    assert shortest_path_length(sc, (2, 3), (14, 8), 0.25) == pytest.approx(13.0)
    assert shortest_path_length(sc, (2, 3), (14, 8), 0.25, goal_radius=1.0) == pytest.approx(12.0)


def test_shortest_path_goes_round_a_wall_by_hand():
    # a wall of thickness 0.2 with flat ends from (10, 0) to (10, 12), grown by r + 0.02 = 0.27 with mitred
    # corners: the path turns at (10 ∓ 0.37, 12.27) and runs 0.74 m across the top
    wall = WallObstacle(id="w", points=((10.0, 0.0), (10.0, 12.0)), thickness=0.2)
    sc = Scenario(world=World(20, 20), conflicts=ConflictParams(enabled=False), obstacles=(wall,))
    grow = 0.25 + 0.02
    corner_left, corner_right = (10 - 0.1 - grow, 12 + grow), (10 + 0.1 + grow, 12 + grow)
    expected = math.dist((5, 2), corner_left) + 2 * (0.1 + grow) + math.dist(corner_right, (15, 2))
    assert shortest_path_length(sc, (5, 2), (15, 2), 0.25) == pytest.approx(expected, rel=1e-9)


# --------------------------------------------------------------------------- escape rates
@pytest.fixture(scope="module")
def scenes():
    return [dead_end(seed) for seed in range(1000, 1000 + SUITE_SCENES)]


def _packed_run(scenes, technique):
    sim = Simulation(packed(scenes, technique))
    return run(sim, scenes[0].max_steps)


def test_field_alone_stays_trapped(scenes):
    sim = _packed_run(scenes, "modified")
    assert sim.arrived.mean() <= 0.05
    assert sim.metrics.robot_obstacle == 0


def test_escape_gets_out_of_dead_ends(scenes):
    sim = _packed_run(scenes, "modified-escape")
    assert sim.arrived.mean() >= 0.95, np.flatnonzero(~sim.arrived)
    assert sim.metrics.robot_obstacle == 0
    assert sim.metrics.min_obstacle_clearance > 0
    # path against the shortest path of a disc robot: a detour, but a bounded one
    best = np.array([shortest_path_length(s.scenario, s.scenario.robots[0].position,
                                          s.scenario.targets[0].position, 0.25, s.scenario.targets[0].radius)
                     for s in scenes])
    ratio = sim.path_length[sim.arrived] / best[sim.arrived]
    assert np.all(ratio >= 1.0 - 1e-6)
    assert np.median(ratio) < 2.5


def test_packing_matches_a_single_scene_run():
    """The packed benchmark is a faithful stand-in: the field-only run is deterministic and identical alone."""
    scene = dead_end(3, technique="modified")
    alone = run(Simulation(scene.scenario), 400)
    together = run(Simulation(packed([scene, dead_end(4)], "modified")), 400)
    np.testing.assert_allclose(together.pos[0] - alone.pos[0], [0.0, 0.0], atol=1e-9)


# --------------------------------------------------------------------------- behaviour
def test_follow_direction_is_the_tangent_nearer_the_goal_bearing():
    """At every hit, the chosen tangent makes the smaller angle with the goal bearing, unless it is a tie."""
    from robpath.engine.techniques.escape import TIE_COS

    scenes = [dead_end(seed) for seed in range(20, 36)]
    sim = Simulation(packed(scenes, "modified-escape"))
    t = sim.technique
    checked = 0
    for _ in range(1500):
        before = t.mode.copy()
        sim.step()
        hit = np.flatnonzero((before == MODE_DESCENDING) & (t.mode == MODE_WALL_FOLLOWING))
        bearing = sim.target_pos[sim.target_index[hit]] - t.hit_point[hit]
        bearing /= np.linalg.norm(bearing, axis=1, keepdims=True)
        along = np.einsum("ij,ij->i", t.prev_tangent[hit], bearing)
        assert np.all(along >= -TIE_COS - 1e-9), (hit, along)
        checked += len(hit)
    assert checked >= len(scenes)              # every robot started to follow at least once
    assert sim.arrived.mean() > 0.5


def test_wall_following_keeps_its_distance_and_leaves_before_arriving():
    sim = Simulation(dead_end(2).scenario)
    modes = []
    clear_following = []
    for _ in range(4000):
        sim.step()
        modes.append(int(sim.mode[0]))
        if sim.mode[0] == MODE_WALL_FOLLOWING:
            clear_following.append(sim.last_context.nearest_clearance[0])
        if sim.all_arrived:
            break
    assert sim.all_arrived and sim.metrics.robot_obstacle == 0
    assert MODE_WALL_FOLLOWING in modes and modes[-1] == MODE_DESCENDING
    clear_following = np.array(clear_following[40:])     # after the turn onto the wall
    assert np.all(clear_following > 0.3)
    assert 0.6 < np.median(clear_following) < 1.4         # held near ½·ρ0 = 1 m


def test_same_seed_same_run():
    a = run(Simulation(dead_end(11).scenario), 1500)
    b = run(Simulation(dead_end(11).scenario), 1500)
    np.testing.assert_array_equal(a.pos, b.pos)
    np.testing.assert_array_equal(a.mode, b.mode)


def _follow_until(sim, steps=1500):
    for _ in range(steps):
        sim.step()
        if sim.mode[0] == MODE_WALL_FOLLOWING:
            for _ in range(30):                        # well onto the wall
                sim.step()
            assert sim.mode[0] == MODE_WALL_FOLLOWING
            return
    raise AssertionError("the robot never started to follow the wall")


def _dead_end_with_a_far_box(seed=5):
    sc = dead_end(seed).scenario
    far = RectObstacle(id="far", center=(3.0, 37.0), size=(1.0, 1.0))
    return sc.with_(obstacles=(*sc.obstacles, far))


@pytest.mark.parametrize("edit", ["drag", "remove"])
def test_stale_follow_state_is_dropped_and_the_robot_still_arrives(edit):
    sim = Simulation(_dead_end_with_a_far_box())
    _follow_until(sim)
    sim.move_obstacle("far", 0.5, 0.0)                  # an obstacle the robot does not follow: no effect
    assert sim.mode[0] == MODE_WALL_FOLLOWING
    if edit == "drag":
        sim.move_obstacle("u1", 0.0, 15.0)             # the dead end is dragged out of the way
    else:
        sim.remove_obstacle("u1")
    assert sim.mode[0] == MODE_DESCENDING
    assert sim.technique.followed[0] == -1
    run(sim, 2000)
    assert sim.all_arrived and sim.metrics.robot_obstacle == 0


def test_follow_state_dropped_when_the_wall_is_out_of_sight():
    sim = Simulation(_dead_end_with_a_far_box())
    _follow_until(sim)
    sim.pos[0] = (6.0, 6.0)                             # re-localised far from the followed wall
    sim.move_obstacle("far", 0.0, 0.0)                  # any edit makes the technique re-check its state
    assert sim.mode[0] == MODE_DESCENDING


def test_escape_state_is_per_robot_arrays():
    sim = Simulation(packed([dead_end(s) for s in range(4)], "modified-escape"))
    t = sim.technique
    for name in ("mode", "follow_dir", "hit_distance", "failed_cycles", "walk_left", "walk_heading"):
        assert getattr(t, name).shape == (4,), name
    assert t.hit_point.shape == (4, 2) and t.mode.dtype == np.int8


# --------------------------------------------------------------------------- shipped scenarios
@pytest.mark.slow
def test_fifteen_robots_leave_their_dead_ends():
    from robpath.io import load_scenario

    sc = load_scenario(SCENARIOS / "dead_ends.yaml")
    assert sc.technique == "modified-escape" and sc.conflicts.enabled
    sim = Simulation(sc)
    assert sim.n_robots == 15
    run(sim, sc.sim.max_steps)
    assert sim.all_arrived, [sim.ids[i] for i in np.flatnonzero(~sim.arrived)]
    assert sim.metrics.robot_obstacle == 0 and sim.metrics.robot_robot == 0
    # the field alone leaves them all in the dead ends
    trapped = run(Simulation(sc, technique="modified"), 1000)
    assert not trapped.arrived.any()


@pytest.mark.parametrize("name", ["rooms", "maze"])
def test_shipped_scenarios_load(name):
    from robpath.io import load_scenario

    sc = load_scenario(SCENARIOS / f"{name}.yaml", known_techniques=technique_names())
    assert sc.technique == "modified-escape"
    obstacles = shapely.union_all([obstacle_region(o) for o in sc.obstacles])
    for robot in sc.robots:
        assert not obstacles.intersects(Point(robot.position).buffer(0.25))


@pytest.mark.parametrize("seed", [1, 4])
def test_robots_held_in_place_beside_the_robots_parked_on_their_target_give_up_following(seed):
    """The bundled moving-obstacles hall at other seeds than its own: two robots reach the robots parked on the
    west of their target's rim together and follow them, each the other's obstacle too, back and forth over
    0.2 m for ever, because a robot following the robots parked on its own target never gave up. At seeds 1
    and 4 two of the twelve were still away after 6,000 steps (300 s). A robot that has not got a metre from
    where it began following in two cycles is held in place, not going round: it gives up, as along any wall."""
    from dataclasses import replace

    from robpath.io import load_scenario

    scenario = load_scenario(SCENARIOS / "moving_obstacles.yaml")
    sim = run(Simulation(replace(scenario, sim=replace(scenario.sim, seed=seed))), scenario.sim.max_steps)
    assert sim.all_arrived, f"{int(sim.arrived.sum())}/12 home after {sim.step_count} steps"
    assert sim.metrics.robot_robot == 0 and sim.metrics.robot_obstacle == 0


def _wall_between(moving: bool = False, neighbour: tuple[float, float] | None = None) -> Scenario:
    """A robot 10 m in front of a 14 m wall, its goal 15 m behind the wall; ``neighbour``: a second robot parked
    there on its own target."""
    from robpath.model import RobotSpec, SimParams, Target
    from robpath.model.obstacles.base import VelocityMotion

    wall = RectObstacle(id="wall", center=(15.0, 10.0), size=(1.0, 14.0),
                        motion=VelocityMotion((0.0, 0.02)) if moving else None)
    robots = [RobotSpec("r", (5.0, 10.0), heading=0.0, target="t")]
    targets = [Target("t", (30.0, 10.0), 0.5)]
    if neighbour is not None:
        robots.append(RobotSpec("n", neighbour, target="u"))
        targets.append(Target("u", neighbour, 0.5))
    return Scenario(world=World(40.0, 20.0, walls=False), sim=SimParams(max_steps=3000), obstacles=(wall,),
                    robots=tuple(robots), targets=tuple(targets))


def _first_follow_step(scenario: Scenario, monkeypatch, rule: bool = True) -> int:
    from robpath.engine.techniques import escape

    if not rule:
        monkeypatch.setattr(escape, "PRESSED_WINDOW", 10**9)
    sim = Simulation(scenario)
    for step in range(1, 1001):
        sim.step()
        if sim.mode[0] == MODE_WALL_FOLLOWING:
            return step
    raise AssertionError("never started to follow the wall")


def test_a_lone_robot_held_on_a_wall_by_a_goal_behind_it_is_stuck_at_once(monkeypatch):
    """The field's minimum in front of a wall is plain to see: a robot within ρ0 of it, its goal behind it, is
    stuck after PRESSED_WINDOW steps without progress or gain, not after the W steps without progress the other
    detectors wait (measured: step 163 against 215). The dead-end benchmark's robots take 375 steps, not 479."""
    with_rule = _first_follow_step(_wall_between(), monkeypatch)
    assert with_rule <= _first_follow_step(_wall_between(), monkeypatch, rule=False) - 40


@pytest.mark.parametrize("case", ["moving wall", "robot near"])
def test_a_robot_is_not_held_by_a_moving_wall_or_in_company(case, monkeypatch):
    """A moving obstacle goes away, and in a crowd the robots hold a robot (a wall beside a door and the crowd
    pressing through it): there the rule does not act, and the robot starts to follow when the W steps are up."""
    scenario = _wall_between(moving=True) if case == "moving wall" else _wall_between(neighbour=(5.0, 14.0))
    assert _first_follow_step(scenario, monkeypatch) == _first_follow_step(scenario, monkeypatch, rule=False)
