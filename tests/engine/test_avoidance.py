"""Reciprocal avoidance: the half-planes by hand, their promise as a property, and how the simulation uses them
(``docs/crowds.md`` §11)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robpath.engine.avoidance import half_planes, least_change
from robpath.engine.simulation import Simulation
from robpath.model import ConflictParams, RectObstacle, RobotSpec, Scenario, SimParams, Target, World
from robpath.model.params import RobotDefaults


def planes(rel_pos, rel_vel, own_vel, radius=2.0, share=0.5, horizon=2.0):
    """Robot 0's half-plane against one neighbour at rel_pos, as the simulation builds it for a pair apart."""
    change, normal = least_change(np.array([rel_pos], float), np.array([rel_vel], float), np.array([radius]),
                                  horizon)
    return half_planes(np.array([0]), np.array([own_vel], float), change, normal, np.array([share]))


def test_head_on_within_the_horizon_each_robot_steps_to_its_right():
    """A at the origin moving (1, 0), B 4 m ahead moving (−1, 0), radii summing to 2 m, τ = 2 s. The relative
    velocity (2, 0) runs along the cone's axis, whose half-angle is asin(2/4) = 30°: the nearest edge is 1 m away
    on the right leg, u = (−½, −√3/2). A, taking half, keeps to v·n ≥ 0 with n = (−½, −√3/2): its own (1, 0)
    leaves it, and the nearest allowed velocity is (¾, −√3/4), toward its right."""
    p = planes((4.0, 0.0), (2.0, 0.0), (1.0, 0.0))
    n = np.array([-0.5, -math.sqrt(3.0) / 2.0])
    assert p.normal[0].tolist() == pytest.approx(n.tolist(), abs=1e-12)
    assert p.allow[0] == pytest.approx(0.0, abs=1e-12)
    own = np.array([1.0, 0.0])
    assert -(own @ n) > p.allow[0]                      # the robot's own velocity leaves the half-plane
    nearest = own - min(own @ n, 0.0) * n
    assert nearest.tolist() == pytest.approx([0.75, -math.sqrt(3.0) / 4.0], abs=1e-12)
    assert nearest[1] < 0.0                             # to the right of the heading (1, 0)


def test_head_on_beyond_the_horizon_the_cut_off_disc_binds():
    """B 10 m ahead: at the relative (2, 0) they would close 4 m in τ = 2 s, not the 8 m between the rims, so the
    nearest edge of the truncated cone is the cut-off disc (centre (5, 0), radius 1): u = (2, 0), and A, taking
    half, may go up to 2 m/s toward B: v_x ≤ 2, which its own 1 m/s keeps."""
    p = planes((10.0, 0.0), (2.0, 0.0), (1.0, 0.0))
    assert p.normal[0].tolist() == pytest.approx([-1.0, 0.0])
    assert p.allow[0] == pytest.approx(2.0)


def test_the_whole_share_asks_twice_the_change():
    """Against a robot that does not avoid, A takes all of u: the half-plane moves from through v + u/2 to
    through v + u, so the allowance drops by |u|/2 along the normal (here 1 m/s · ½)."""
    half = planes((4.0, 0.0), (2.0, 0.0), (1.0, 0.0), share=0.5)
    whole = planes((4.0, 0.0), (2.0, 0.0), (1.0, 0.0), share=1.0)
    assert whole.normal[0].tolist() == pytest.approx(half.normal[0].tolist())
    assert whole.allow[0] == pytest.approx(half.allow[0] - 0.5)


coordinate = st.floats(-12.0, 12.0, allow_nan=False)
speed = st.floats(-2.0, 2.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(px=coordinate, py=coordinate, ax=speed, ay=speed, bx=speed, by=speed)
def test_two_robots_that_each_take_half_are_apart_for_the_horizon(px, py, ax, ay, bx, by):
    """For any two robots apart, B's half-plane is A's mirrored (u_B = −u_A), and if each moves to the edge of its
    own, v + u/2, their relative velocity becomes vr + u, on the edge of the velocity obstacle: over τ they come
    no nearer than the sum of the radii."""
    radius, horizon = 3.0, 2.0
    rel = np.array([px, py])
    if rel @ rel <= (radius + 0.01) ** 2:
        return
    va, vb = np.array([ax, ay]), np.array([bx, by])
    pa = planes(rel, va - vb, va, radius=radius, horizon=horizon)
    pb = planes(-rel, vb - va, vb, radius=radius, horizon=horizon)
    na, nb = pa.normal[0], pb.normal[0]
    assert nb.tolist() == pytest.approx((-na).tolist(), abs=1e-9)
    # the edge points v + u/2: on the boundary −v·n = allow, the velocity of least change
    ua = 2.0 * (-pa.allow[0] - va @ na) * na
    ub = 2.0 * (-pb.allow[0] - vb @ nb) * nb
    assert ub.tolist() == pytest.approx((-ua).tolist(), abs=1e-9)
    rel_vel = (va + ua / 2.0) - (vb + ub / 2.0)
    # closest approach of B seen from A over [0, τ] at that relative velocity
    t = np.clip(-(rel @ -rel_vel) / max(rel_vel @ rel_vel, 1e-300), 0.0, horizon) if rel_vel @ rel_vel else 0.0
    gap = np.hypot(*(rel - rel_vel * t))
    assert gap >= radius * (1.0 - 1e-6)


# ------------------------------------------------------------------ in the simulation
def head_on(packing: str | None = None, horizon: float | None = None, net: bool = False) -> Simulation:
    """Two robots 8 m apart heading at each other, bound for targets 40 m behind each other (spaced: no other
    target near). With ``packing`` "row", a third robot's target lies 4 m from the first one's, which packs it in
    a row of two (open: ``parking.open_targets``); with "cluster", two more targets 4 m from it on two other
    sides give it three packed neighbours, a cluster that is not open. ``horizon``: field.robot_horizon, None
    for the default."""
    robots = [RobotSpec("a", (20.0, 30.0), heading=0.0, target="ta"),
              RobotSpec("b", (28.0, 30.0), heading=180.0, target="tb")]
    targets = [Target("ta", (60.0, 30.0), 0.5), Target("tb", (-12.0, 30.0), 0.5)]
    if packing:
        robots.append(RobotSpec("c", (5.0, 5.0), target="tc"))
        targets.append(Target("tc", (60.0, 34.0), 0.5))
    if packing == "cluster":
        targets += [Target("td", (60.0, 26.0), 0.5), Target("te", (64.0, 30.0), 0.5)]
    return Simulation(Scenario(
        world=World(80.0, 60.0, walls=False), sim=SimParams(dt=0.25, max_steps=400),
        conflicts=ConflictParams(enabled=net), robots=tuple(robots), targets=tuple(targets),
        robot_defaults=RobotDefaults(radius=1.5, max_speed=2.0, max_turn_rate=360.0, sensor_range=15.0)).with_(
        field=replace(Scenario().field, robot_horizon=Scenario().field.robot_horizon if horizon is None
                      else horizon)))


def moving(sim: Simulation) -> Simulation:
    sim.vel[0] = (2.0, 0.0)
    sim.vel[1] = (-2.0, 0.0)
    return sim


def test_robots_bound_for_spaced_targets_take_half_each_and_the_whole_toward_whom_they_give_way_to():
    sim = moving(head_on())
    everyone = np.ones(sim.n_robots, bool)
    assert sim._avoiding(everyone).tolist() == [True, True]
    sensed = sim._sense()
    half = sim._avoidance(sensed, everyone, None)
    assert sorted(half.robot.tolist()) == [0, 1]
    # a gives way to b: a takes the whole, b still its half
    given = sim._avoidance(sensed, everyone, np.array([[0], [1]]))
    a, b = (np.flatnonzero(given.robot == k)[0] for k in (0, 1))
    ha, hb = (np.flatnonzero(half.robot == k)[0] for k in (0, 1))
    assert given.allow[b] == pytest.approx(half.allow[hb])
    assert given.allow[a] < half.allow[ha] - 0.1
    # against a robot that does not avoid this step (standing, parked, hand-driven), the whole as well
    alone = sim._avoidance(sensed, np.array([True, False]), None)
    assert alone.robot.tolist() == [0]
    assert alone.allow[0] == pytest.approx(given.allow[a])


def test_robots_without_targets_have_nothing_to_avoid_for():
    """No target at all: no robot avoids, and the pair list reaches no farther than the step's own pairs."""
    sim = Simulation(Scenario(world=World(50.0, 10.0, False),
                              robots=(RobotSpec("a", (1.0, 3.0)), RobotSpec("b", (1.0, 7.0)))))
    assert sim._avoidance_reach() == 0.0
    sim.step()
    assert not sim.last_plan.avoiding.any()


def test_robots_in_contact_get_no_half_plane():
    """Touching (centres 3 m apart, radii 1.5 m): the safety cap holds the pair, the avoidance gives it nothing."""
    sim = moving(head_on())
    sim.pos[1] = sim.pos[0] + (3.0, 0.0)
    p = sim._avoidance(sim._sense(), np.ones(sim.n_robots, bool), None)
    assert len(p.robot) == 0 and p.normal.shape == (0, 2)


def test_no_avoidance_for_packed_targets_that_are_not_open_or_with_a_zero_horizon():
    """In a cluster that is not a row or a ring, a's packed target takes no avoidance; b's stays spaced. In a row
    of two with c's target, a's is open and a avoids as b does (c, not active here, does not). A zero horizon
    turns it off."""
    assert moving(head_on("cluster"))._avoiding(np.ones(3, bool)).tolist() == [False, True, False]
    assert moving(head_on("row"))._avoiding(np.array([True, True, False])).tolist() == [True, True, False]
    assert not moving(head_on(horizon=0.0))._avoiding(np.ones(2, bool)).any()


@pytest.mark.parametrize("net", [False, True])
def test_two_robots_met_head_on_pass_each_other_on_their_right_without_a_contact(net):
    """With the net on, the loser gives way by taking the whole avoidance; either way both get home, passing
    on their right (a, heading east, goes south of b), and keep apart: at least 5 cm rim to rim (9.6 cm measured
    without the net, 7.5 cm with it), where the field and the cap alone (robot_horizon 0) press them together to
    the cap's floor of 1 µm. The 40 m take 23.5 s against 20 s straight."""
    for horizon in (None, 0.0):
        sim = head_on(net=net, horizon=horizon)
        south_of_b = []
        for _ in range(sim.scenario.sim.max_steps):
            sim.step()
            if abs(sim.pos[0, 0] - sim.pos[1, 0]) < 3.0:
                south_of_b.append(sim.pos[0, 1] < sim.pos[1, 1])
            if sim.all_arrived:
                break
        assert sim.all_arrived
        assert sim.metrics.robot_robot == 0
        assert south_of_b and all(south_of_b)
        if horizon is None:
            assert sim.metrics.min_robot_clearance >= 0.05
            assert sim.time <= 25.0
        else:
            assert sim.metrics.min_robot_clearance < 1e-5


def _gate(parked_gap: float, wall: bool = False) -> tuple[Simulation, np.ndarray]:
    """a gives way to b, 0.5 m ahead of it, which plans 2 m/s straight at a but stands still (a holds it up);
    c stands parked on its own target ``parked_gap`` beside a; with ``wall``, a wall 0.5 m behind a. Returns the
    run and the planned velocities."""
    robots = (RobotSpec("a", (20.0, 30.0), heading=0.0, target="ta"),
              RobotSpec("b", (23.5, 30.0), heading=180.0, target="tb"),
              RobotSpec("c", (20.0, 33.0 + parked_gap), target="tc"))
    targets = (Target("ta", (60.0, 30.0), 0.5), Target("tb", (-12.0, 30.0), 0.5),
               Target("tc", (20.0, 33.0 + parked_gap), 0.5))
    obstacles = (RectObstacle(id="w", center=(17.0, 30.0), size=(2.0, 10.0)),) if wall else ()
    sim = Simulation(Scenario(
        world=World(80.0, 60.0, walls=False), sim=SimParams(dt=0.25), conflicts=ConflictParams(enabled=True),
        robots=robots, targets=targets, obstacles=obstacles,
        robot_defaults=RobotDefaults(radius=1.5, max_speed=2.0, max_turn_rate=360.0, sensor_range=15.0)))
    sim.arrived[2] = True
    planned = np.zeros((3, 2))
    planned[1] = (-2.0, 0.0)
    return sim, planned


def _stands_still_allowed(p, robot: int) -> bool:
    return bool(np.all(p.allow[p.robot == robot] >= 0.0))


def test_a_robot_giving_way_beside_a_parked_robot_makes_way_for_the_robot_it_holds_up():
    """In the random swaps two robots met in a one-lane gate between parked robots: the loser avoided its
    winner's velocity, and the winner, held up by the loser, hardly moved, so the loser stood in the gate and the
    two danced there for 70 s (seed 11). Beside a parked robot (0.6 m), the loser now avoids the velocity its
    winner plans: standing still is left out, backing away at full speed is allowed."""
    sim, planned = _gate(parked_gap=0.6)
    avoiding, give_way = np.array([True, True, False]), np.array([[0], [1]])
    sensed = sim._sense()
    assert _stands_still_allowed(sim._avoidance(sensed, avoiding, give_way), 0)
    made_way = sim._avoidance(sensed, avoiding, give_way, planned)
    assert not _stands_still_allowed(made_way, 0)
    mine = made_way.robot == 0
    back = np.array([-2.0, 0.0])
    assert np.all(-(made_way.normal[mine] @ back) <= made_way.allow[mine] + 1e-9)
    # b's own half-plane is as before: only the one giving way makes way
    assert _stands_still_allowed(made_way, 1) == _stands_still_allowed(sim._avoidance(sensed, avoiding, give_way), 1)


@pytest.mark.parametrize("case", ["no parked robot near", "a wall near too", "not held up", "not giving way"])
def test_a_robot_makes_way_only_when_it_holds_up_the_robot_it_gives_way_to_beside_a_parked_robot(case):
    """Among walls backing away cost more than it saved (the corridor swap, the maps' agents), so a wall within
    1 m turns the rule off as well."""
    sim, planned = _gate(parked_gap=5.0 if case == "no parked robot near" else 0.6, wall=case == "a wall near too")
    give_way = np.array([[0], [1]]) if case != "not giving way" else np.empty((2, 0), np.intp)
    if case == "not held up":
        sim.vel[1] = planned[1] * 0.6
    avoiding = np.array([True, True, False])
    sensed = sim._sense()
    before = sim._avoidance(sensed, avoiding, give_way)
    after = sim._avoidance(sensed, avoiding, give_way, planned)
    assert np.array_equal(before.robot, after.robot)
    assert np.allclose(before.allow, after.allow) and np.allclose(before.normal, after.normal)
