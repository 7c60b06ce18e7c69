"""Crowds in whole runs with the defaults a user gets (modified-escape, Petri net on, give way): every robot home,
no contact, the waits-for graph acyclic after every step, and no wait longer than the stated bound."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from robpath.engine.avoidance import HalfPlanes
from robpath.engine.conflicts import Place
from robpath.engine.crowdbench import circle_world, doorway_world, first_home, measure
from robpath.engine.simulation import Simulation, _planned_velocity
from robpath.model import RobotSpec

P4 = int(Place.TASK4_NEGOTIATING)
P6 = int(Place.TASK6_WAITING)


def run_checked(scenario):
    """Step to the end, checking the net's invariants (acyclic waits-for graph, bounded waiting, give way,
    safety) after every step; returns the simulation, the recorded positions and the longest unbroken wait."""
    sim = Simulation(scenario)
    net = sim.conflicts
    assert net is not None and net.settings.give_way
    track = [sim.pos.copy()]
    waited = np.zeros(sim.n_robots, np.int64)
    longest = 0
    for _ in range(scenario.sim.max_steps):
        sim.step()
        track.append(sim.pos.copy())
        problems = net.check_invariants(sim.pos, sim.vel, sim.radius, avoiding=sim.last_plan.avoiding)
        assert problems == [], f"step {sim.step_count}: {problems}"
        waiting = ((net.place == P4) & ~net.winner) | (net.place == P6)
        waited = np.where(waiting, waited + 1, 0)
        longest = max(longest, int(waited.max()))
        if sim.all_arrived:
            break
    return sim, np.array(track), longest


def wait_bound(net) -> int:
    """The stated bound [steps] on one unbroken wait: a record lives at most t_neg + 1 steps and a Task 6 wait at
    most t_wait + 1 (T4 and T8 fire on age); after either the robot moves freely for min_dwell steps or more."""
    return max(net.settings.t_neg, net.settings.t_wait) + 1


@pytest.mark.parametrize("world", [circle_world(40), doorway_world(6)], ids=lambda w: w.name)
def test_crowd_gets_every_robot_home_without_a_contact(world):
    sim, track, longest = run_checked(world.scenario)
    assert sim.all_arrived, f"{int(sim.arrived.sum())}/{sim.n_robots} home"
    assert sim.metrics.robot_robot == 0 and sim.metrics.robot_obstacle == 0
    m = measure(track, sim.target_pos[sim.target_index], sim.radius, sim.dt, sim.target_radius[sim.target_index],
                sim.index)
    assert m["arrived"] == sim.n_robots and m["contacts"] == 0 and m["deepest_overlap_m"] == 0.0
    assert longest <= wait_bound(sim.conflicts)
    assert sim.conflicts.counters["negotiated"] > 0, "the crowd never engaged the net"


def test_circle_swap_is_about_as_fast_as_straight_lines_allow():
    """40 robots on a 64 m circle: the straight swap takes 32 s at 2 m/s; the crowd, passing on the right, is
    home within twice that and the mean path within 1.3 times the straight line. Its targets, 5 m apart, are
    packed but a ring, so its robots avoid each other reciprocally (§12): 56 s and 1.13 measured, against 70.75 s
    and 1.55 when they steered as robots bound for a lattice do. The doorway's lattice is not open."""
    sim, track, _ = run_checked(circle_world(40).scenario)
    m = measure(track, sim.target_pos[sim.target_index], sim.radius, sim.dt, sim.target_radius[sim.target_index])
    straight = np.hypot(*(sim.target_pos[sim.target_index] - track[0]).T).max() / 2.0
    assert m["last_arrival_s"] <= 2.0 * straight
    assert m["path_ratio_mean"] <= 1.3
    ring, lattice = Simulation(circle_world(40).scenario), Simulation(doorway_world(6).scenario)
    assert ring._target_kinds().open.all() and not ring._target_kinds().spaced.any()
    assert not lattice._target_kinds().open.any()


def test_measure_counts_contact_episodes_and_the_deepest_overlap():
    """Hand-worked: two discs of radius 1 overlap by 0.5 m in frames 1-2 and by 0.2 m in frame 4: two episodes."""
    x = [3.0, 1.5, 1.6, 3.0, 1.8]
    track = np.array([[[0.0, 0.0], [xi, 0.0]] for xi in x])
    goal = np.array([[0.0, 0.0], [1.8, 0.0]])
    m = measure(track, goal, np.ones(2), 0.5, np.full(2, 0.1))
    assert m["robot_contacts"] == 2 and m["deepest_overlap_m"] == pytest.approx(0.5)
    assert m["arrived"] == 2 and m["last_arrival_s"] == pytest.approx(2.0)
    # robot 1 walked 1.5 + 0.1 + 1.4 + 1.2 = 4.2 m for a 1.2 m straight line
    assert m["path_ratio_max"] == pytest.approx(4.2 / 1.2, abs=1e-3)


def test_first_home_is_the_first_frame_within_the_target_radius_and_minus_one_for_never():
    """Hand-worked: robot 0 enters its 0.5 m target at frame 2 and leaves it again; robot 1 never comes nearer
    than 0.6 m."""
    track = np.array([[[3.0, 0.0], [2.0, 0.0]], [[1.0, 0.0], [1.0, 0.0]], [[0.4, 0.0], [0.6, 0.0]],
                      [[2.0, 0.0], [0.6, 0.0]]])
    goal = np.zeros((2, 2))
    assert first_home(track, goal, np.full(2, 0.5)).tolist() == [2, -1]


def test_two_robots_pinned_together_do_not_renegotiate_for_ever():
    """The random swaps of the crowd benchmark ended with 7 of 100 robots away, in three pairs (and a third robot)
    that negotiated 21 to 32 times each: pinned against each other and against parked robots, they took turns to
    win record after record, and every held step restarted the stuck detector, so neither ever escaped. Pinned,
    a pair's records end by timing out, not by coming clear: the losers of those pairs lost 20 to 31 records to
    the timeout; now no robot loses more than 3. (Short records that end clear are traffic, not pinning: three
    robots meeting head-on in a gate between parked robots make some 30 between two of them before one goes
    round by another gate.)"""
    from collections import Counter

    from robpath.engine.crowdbench import random_swap_world

    sim = Simulation(random_swap_world(100).scenario)
    net = sim.conflicts
    timed_out = Counter()
    for _ in range(sim.scenario.sim.max_steps):
        sim.step()
        timed_out.update(np.flatnonzero(net.timed_out).tolist())     # the loser of a record that timed out
        if sim.all_arrived:
            break
    assert max(timed_out.values(), default=0) <= 8
    assert int(np.count_nonzero(net.place == P4)) == 0
    assert sim.all_arrived, f"{int(sim.arrived.sum())}/100 home"     # 99 before a robot stuck again at a gate's
                                                                      # mouth left the wall farther on
    assert sim.metrics.robot_robot == 0 and sim.metrics.robot_obstacle == 0


def test_crowd_variants_are_other_worlds_of_the_same_kinds():
    """The neighbours a change is also judged on: named apart from the benchmark's worlds and from each other,
    and each a different world from the one it varies (other starts and goals, another door)."""
    from robpath.engine.crowdbench import crowd_variants, crowd_worlds, random_swap_world

    variants = crowd_variants()
    names = [w.name for w in variants]
    assert len(set(names)) == len(names) == 12
    assert not set(names) & {w.name for w in crowd_worlds(full=True)}
    base = random_swap_world(100).scenario
    starts = {tuple(r.position for r in w.scenario.robots) for w in variants if w.name.startswith("random")}
    assert len(starts) == 8 and tuple(r.position for r in base.robots) not in starts
    door_walls = {w.scenario.obstacles[4].size for w in variants if w.name.startswith("doorway-24-")}
    assert door_walls == {(1.0, 15.5), (1.0, 14.5)}          # 40 m room: (40 − 9)/2 and (40 − 11)/2


def test_spaced_targets_leave_room_for_a_robot_between_their_parked_robots():
    """Hand-worked, robots of 1.5 m on targets of 0.5 m: two robots parked on targets 5 m apart leave at least
    5 − 1 − 3 = 1 m between them, too little for a 3 m robot (packed); 8 m apart they leave 4 m (spaced). A target
    that two robots share fills from its rim and is never spaced."""
    from robpath.model.parking import spaced_targets

    positions = np.array([[0.0, 0.0], [5.0, 0.0], [0.0, 20.0], [8.0, 20.0], [40.0, 40.0]])
    spaced = spaced_targets(positions, np.full(5, 0.5), np.array([1, 1, 1, 1, 2]), robot_radius=1.5)
    assert spaced.tolist() == [False, False, True, True, False]
    assert spaced_targets(positions[:1], np.full(1, 0.5), np.ones(1, int), 1.5).tolist() == [True]


def test_a_doorway_with_targets_8_m_apart_has_spaced_targets():
    """The doorway's lattice 5 m apart is packed, so its robots steer as robots bound for a lattice; 8 m apart
    (``spacing``, the random swaps' spacing) its targets are spaced and its robots steer as for spaced targets."""
    packed, spaced = doorway_world(6), doorway_world(6, spacing=8.0)
    rows = np.unique([t.position[1] for t in spaced.scenario.targets])
    assert np.allclose(np.diff(rows), 8.0)
    for world, expected in ((packed, False), (spaced, True)):
        sim = Simulation(world.scenario)
        assert (sim._bound_for_spaced(sim.target_index) == expected).all(), world.name


def _robot_beside_a_post(post_gap: float) -> Simulation:
    """A robot 30 m from its goal with a robot parked on another target 2 m to its side, and one more target
    ``post_gap`` [m] from the post's: the crowd benchmark's robots and targets."""
    from robpath.engine.crowdbench import CRUISE, DT, RADIUS, SENSOR, TARGET_RADIUS, TURN_RATE
    from robpath.model import ConflictParams, RobotSpec, Scenario, SimParams, Target, World
    from robpath.model.params import RobotDefaults

    robots = (RobotSpec("m", (40.0, 20.0), heading=180.0, target="tm"),
              RobotSpec("post", (40.0, 25.0), target="tp"), RobotSpec("far", (70.0, 70.0), target="tq"))
    targets = (Target("tm", (10.0, 20.0), TARGET_RADIUS), Target("tp", (40.0, 25.0), TARGET_RADIUS),
               Target("tq", (40.0 + post_gap, 25.0), TARGET_RADIUS))
    return Simulation(Scenario(world=World(80.0, 80.0, walls=False), sim=SimParams(dt=DT),
                               conflicts=ConflictParams(enabled=True), robot_defaults=RobotDefaults(
                                   radius=RADIUS, max_speed=CRUISE, max_turn_rate=TURN_RATE, sensor_range=SENSOR),
                               robots=robots, targets=targets))


def test_a_robot_parked_on_a_spaced_target_pushes_as_a_post_in_a_gate():
    """The modified repulsion of a robot parked on another target is scaled by how much farther from the goal
    the passing robot is than the parked one (at least L_g), not by its whole goal distance: beside the post,
    30 m from its goal, the factor is 1 instead of 900. Among packed targets (the next one 5 m away) the parked
    robots are a wall, and the push keeps the whole factor."""
    for post_gap, expected in ((20.0, 1.0), (5.0, 30.0)):
        sim = _robot_beside_a_post(post_gap)
        assert sim.arrived.tolist() == [False, True, False]
        to_goal, rho_g, _ = sim._goal_frame()
        scaled = sim._goal_distance_past(np.array([0]), np.array([1]), rho_g)
        assert scaled[0] == pytest.approx(expected, abs=0.05)


@pytest.mark.parametrize("seed", [1, 2, 11])
def test_random_swaps_pass_the_gates_of_the_parked_lattice_quickly(seed):
    """The random swaps of the crowd benchmark, every robot home by 120 s without a contact. At seed 1 the last
    robot was home at 313 s when the robots parked on the lattice pushed with the full factor (ρ_g/L_g)², hundreds
    of times the paper's push in the gates between them; scaled as posts (§8), by about 93 s. At seed 2 it was
    home at 211 s with the posts alone, when robots bound for spaced targets still pushed each other with the
    whole factor and the cap held robots pressed into a contact still; with the factor bounded and such robots
    sliding along the contact (§9), by about 88 s; with §10, by 75 s (seed 1) and 71.5 s (seed 2), with mean
    paths of 1.44 and 1.39 times the straight line. With the reciprocal avoidance of §11, by 64.5 and 70.2 s, with
    mean paths of 1.20 and 1.17: the paths are checked to be within 1.3. At seed 11 the last robot was home at
    121 s: it gave way in a one-lane gate between two parked robots to a robot it held up there, and the two
    danced for 70 s; a robot that makes way for the robot it holds up there (§13) is home by 63.5 s, and every
    robot of the three seeds by 90 s."""
    from robpath.engine.crowdbench import random_swap_world

    sim = Simulation(random_swap_world(100, seed=seed).scenario)
    start = sim.pos.copy()
    for _ in range(sim.scenario.sim.max_steps):
        sim.step()
        if sim.all_arrived:
            break
    assert sim.all_arrived and sim.time <= 90.0, f"{int(sim.arrived.sum())}/100 home at {sim.time:.0f} s"
    assert sim.metrics.robot_robot == 0 and sim.metrics.robot_obstacle == 0
    straight = np.hypot(*(sim.target_pos[sim.target_index] - start).T)
    moved = straight > 0            # as the benchmark measures: a robot may draw its own start for its goal
    assert float(np.mean(sim.metrics.path_length[moved] / straight[moved])) <= 1.3


def _two_robots_passing(packed: bool) -> Simulation:
    """A robot 30 m from its goal and a moving robot 3.5 m beside it (0.5 m rim to rim), bound for a target
    far away: the crowd benchmark's robots. With ``packed``, a third robot's target lies 5 m from the first
    robot's, too close for a robot to pass between robots parked on the two, so the first robot's target is
    packed, and two more targets 5 m from it on two other sides make a cluster that is not a row or a ring
    (not open: ``parking.open_targets``)."""
    from robpath.engine.crowdbench import CRUISE, DT, RADIUS, SENSOR, TARGET_RADIUS, TURN_RATE
    from robpath.model import ConflictParams, RobotSpec, Scenario, SimParams, Target, World
    from robpath.model.params import RobotDefaults

    robots = [RobotSpec("m", (40.0, 20.0), heading=180.0, target="tm"),
              RobotSpec("o", (40.0, 23.5), heading=0.0, target="to")]
    targets = [Target("tm", (10.0, 20.0), TARGET_RADIUS), Target("to", (70.0, 70.0), TARGET_RADIUS)]
    if packed:
        robots.append(RobotSpec("q", (70.0, 10.0), target="tq"))
        targets += [Target("tq", (10.0, 25.0), TARGET_RADIUS), Target("tr", (10.0, 15.0), TARGET_RADIUS),
                    Target("ts", (5.0, 20.0), TARGET_RADIUS)]
    return Simulation(Scenario(world=World(80.0, 80.0, walls=False), sim=SimParams(dt=DT),
                               conflicts=ConflictParams(enabled=True), robot_defaults=RobotDefaults(
                                   radius=RADIUS, max_speed=CRUISE, max_turn_rate=TURN_RATE, sensor_range=SENSOR),
                               robots=tuple(robots), targets=tuple(targets)))


def test_a_moving_robot_pushes_one_bound_for_a_spaced_target_with_a_bounded_factor():
    """The goal distance in the modified push of a moving robot is at most L_g = 1 m: 30 m from its goal, the
    factor is 1, the paper's push, instead of 30² = 900. A robot bound for a packed target that is not open
    keeps the whole factor."""
    for packed, expected in ((False, 1.0), (True, 30.0)):
        sim = _two_robots_passing(packed)
        assert not sim.arrived.any()
        assert bool(sim._target_kinds().spaced[0]) is not packed
        _, rho_g, _ = sim._goal_frame()
        assert rho_g[0] == pytest.approx(30.0)
        scaled = sim._goal_distance_past(np.array([0]), np.array([1]), rho_g)
        assert scaled[0] == pytest.approx(expected)


def test_with_a_map_sized_length_scale_the_bound_is_the_push_reach():
    """The maps benchmark sets L_g to the map's scale (45 m in the maze): bounded at L_g alone, ρ_g would stay
    30 m and the push between moving robots be 800 times §9's; the bound is the smaller of L_g and the push's
    reach, ρ0,r + r_i + r_j = 4 m."""
    scenario = _two_robots_passing(False).scenario
    sim = Simulation(replace(scenario, field=replace(scenario.field, length_scale=45.0)))
    _, rho_g, _ = sim._goal_frame()
    assert sim._goal_distance_past(np.array([0]), np.array([1]), rho_g)[0] == pytest.approx(4.0)


def test_a_robot_bound_for_a_spaced_target_turns_with_a_quarter_of_the_weight_while_it_avoids():
    """field.robot_vortex is 4: a robot bound for a packed target that is not open turns round a moving robot with 4, one bound
    for a spaced target, which avoids the others reciprocally, with 1; round a parked robot neither does.
    Without the avoidance (robot_horizon 0) the spaced one turns with 2 (§10), and without the bounded push as
    well, with 4."""
    def weight(sim):
        return sim._vortex_weight(np.array([0]), np.array([1])).tolist()

    for packed, expected in ((False, 1.0), (True, 4.0)):
        sim = _two_robots_passing(packed)
        assert weight(sim) == [expected]
        sim.arrived[1] = True
        assert weight(sim) == [0.0]
        scenario = sim.scenario
        unavoiding = replace(scenario.field, robot_horizon=0.0)
        assert weight(Simulation(replace(scenario, field=unavoiding))) == [4.0 if packed else 2.0]
        paper = replace(unavoiding, robot_bounded_push=False)
        assert weight(Simulation(replace(scenario, field=paper))) == [4.0]


PRESSED_ALLOW = 0.5 * (1e-4 - 1e-6) / 0.25     # [m/s] the cap's allowance toward a robot 0.1 mm away, Δt 0.25 s


def _pressed_against(sim: Simulation, *offsets):
    """Put robots 1, 2, ... of ``sim`` touching robot 0 (0.1 mm rim to rim) along the unit ``offsets``; return
    their contacts and a plan of robot 0 alone, held back, for 2 m/s along (1, 1): (contacts, steer_by, speed,
    held)."""
    for k, (ux, uy) in enumerate(offsets, start=1):
        sim.pos[k] = sim.pos[0] + (3.0 + 1e-4) * np.array([ux, uy])
    steer_by = np.zeros((sim.n_robots, 2))
    steer_by[0] = (1.0, 1.0)
    speed = np.zeros(sim.n_robots)
    speed[0] = 2.0
    held = np.zeros(sim.n_robots, bool)
    held[0] = True
    return sim._cap_contacts(sim._sense(), None), steer_by, speed, held


NO_PLANES = HalfPlanes(np.empty(0, np.intp), np.empty((0, 2)), np.empty(0))


def test_a_robot_the_cap_holds_takes_the_nearest_velocity_its_contacts_allow():
    """Robot m pressed against robot o (0.1 mm rim to rim, o due north of it), planning 2 m/s along (1, 1): the
    cap allows it only a = ½·(0.1 mm − 1 µm)/0.25 s = 0.198 mm/s toward o, so the nearest allowed velocity is
    (√2, a): the motion into o is taken out, the motion along it kept, and m slides east along o instead of
    standing. A robot not held back, or bound for a packed target that is not open, keeps its plan."""
    for packed in (False, True):
        sim = _two_robots_passing(packed)
        contacts, steer_by, speed, held = _pressed_against(sim, (0.0, 1.0))
        rows, v = sim._nearest_allowed_velocity(_planned_velocity(steer_by, speed), speed, contacts, NO_PLANES, held)
        if packed:
            assert len(rows) == 0
        else:
            assert rows.tolist() == [0]
            assert v[0].tolist() == pytest.approx([math.sqrt(2.0), PRESSED_ALLOW], rel=1e-9)
        rows, _ = sim._nearest_allowed_velocity(_planned_velocity(steer_by, speed), speed, contacts, NO_PLANES, np.zeros(sim.n_robots, bool))
        assert len(rows) == 0


def test_the_nearest_allowed_velocity_in_a_corner_of_two_contacts():
    """Pressed against robots due north and due east and planning along (1, 1), the nearest allowed velocity is
    (a, a). The averaged projections halve what is left in each sweep, so after PROJECTION_SWEEPS the excess
    over the allowance is at most 2^-8 of the first: that is what the directional cap then removes."""
    from robpath.engine.simulation import PROJECTION_SWEEPS

    scenario = _two_robots_passing(False).scenario
    sim = Simulation(replace(scenario, robots=scenario.robots + (RobotSpec("e", (60.0, 60.0), target="to"),)))
    contacts, steer_by, speed, held = _pressed_against(sim, (0.0, 1.0), (1.0, 0.0))
    rows, v = sim._nearest_allowed_velocity(_planned_velocity(steer_by, speed), speed, contacts, NO_PLANES, held)
    first = math.sqrt(2.0) - PRESSED_ALLOW
    assert rows.tolist() == [0]
    assert np.all(v[0] >= PRESSED_ALLOW - 1e-12)
    assert np.all(v[0] - PRESSED_ALLOW <= first * 2.0 ** -PROJECTION_SWEEPS * (1 + 1e-9))


def test_the_bundled_circle_is_the_benchmark_s_circle_of_50():
    """scenarios/crowd_circle.yaml, to watch in the window, is crowdbench's circle-50 written out."""
    from robpath.io import load_scenario

    bundled = Simulation(load_scenario(Path(__file__).resolve().parents[2] / "scenarios" / "crowd_circle.yaml"))
    generated = Simulation(circle_world(50).scenario)
    assert bundled.n_robots == generated.n_robots == 50
    np.testing.assert_allclose(bundled.pos, generated.pos, atol=1e-9)
    np.testing.assert_allclose(bundled.target_pos[bundled.target_index],
                               generated.target_pos[generated.target_index], atol=1e-9)
    assert bundled.scenario.field == generated.scenario.field and bundled.scenario.sim == generated.scenario.sim
    assert bundled.scenario.robot_defaults == generated.scenario.robot_defaults


def test_with_parked_robots_that_step_aside_every_target_of_one_robot_is_open():
    """``wavefront``'s parked robots step aside for a robot they block, so no order of parking walls a robot out
    for good, and its robots bound for the doorway's lattice of targets steer as robots bound for spaced ones:
    two groups of 8 swap through the door in 88.5 s (measured), all home, no contact. When they steered as
    robots bound for a lattice do, the groups jammed in the door and 3 of 16 got home."""
    world = doorway_world(8)
    scenario = replace(world.scenario, technique="wavefront")
    sim = Simulation(scenario)
    assert sim._bound_for_open(sim.target_index).all()
    assert not Simulation(world.scenario)._bound_for_open(sim.target_index).any()       # modified-escape
    sim, track, longest = run_checked(scenario)
    assert sim.all_arrived, f"{int(sim.arrived.sum())}/{sim.n_robots} home"
    m = measure(track, sim.target_pos[sim.target_index], sim.radius, sim.dt, sim.target_radius[sim.target_index],
                sim.index)
    assert m["contacts"] == 0 and m["path_ratio_mean"] <= 2.5 and longest <= wait_bound(sim.conflicts)
