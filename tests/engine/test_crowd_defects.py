"""The defects found on the way to crowds, each pinned by a test that failed before its fix."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robpath.engine.simulation import Simulation
from robpath.io import load_scenario
from robpath.model import RobotSpec

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def test_escape_layer_without_any_obstacle_does_not_crash():
    """Defect 4: no walls, no obstacles: a robot stuck among robots started wall following on an empty
    perimeter table (IndexError at step 162 of this ring)."""
    sc = load_scenario(SCENARIOS / "conflict_ring.yaml")
    sc = sc.with_(world=replace(sc.world, walls=False))
    sim = Simulation(sc)
    assert sim.geometry.n_obstacles == 0
    for _ in range(400):
        sim.step()
    assert sim.metrics.robot_robot == 0


def _three_in_a_row(gap_behind: float, gap_ahead: float, target=(20.0, 10.0)) -> Simulation:
    """Robot "a" at (10, 10) facing +x, robot "b" parked behind it and robot "c" parked ahead of it, at the
    given rim gaps [m]; "a" heads for ``target``, the others are already home. Net off."""
    from robpath.model import ConflictParams, RobotSpec, Scenario, Target, World

    r = 0.25
    bx = 10.0 - 2 * r - gap_behind
    cx = 10.0 + 2 * r + gap_ahead
    robots = (RobotSpec("a", (10.0, 10.0), heading=0.0, target="ta"),
              RobotSpec("b", (bx, 10.0), target="tb"), RobotSpec("c", (cx, 10.0), target="tc"))
    targets = (Target("ta", target, 0.1), Target("tb", (bx, 10.0), 0.1), Target("tc", (cx, 10.0), 0.1))
    sc = Scenario(world=World(30.0, 20.0, walls=False), conflicts=ConflictParams(enabled=False),
                  robots=robots, targets=targets)
    return Simulation(sc)


def test_a_robot_in_contact_is_still_capped_toward_its_other_neighbours():
    """Defect 1: at a gap at or below the contact floor behind it, a robot had no speed cap at all and could
    drive at full speed into a neighbour less than a step ahead."""
    from robpath.engine.simulation import CONTACT_FLOOR

    sim = _three_in_a_row(gap_behind=0.0, gap_ahead=0.02)
    sim.drive(0, 1.0, 0.0)              # full speed ahead: 0.05 m a step, the gap ahead is 0.02 m
    for _ in range(5):
        sim.step()
        gap_ahead = sim.pos[2, 0] - sim.pos[0, 0] - 0.5
        assert gap_ahead >= CONTACT_FLOOR * (1 - 1e-9)
    assert sim.metrics.robot_robot == 0
    assert sim.pos[0, 0] > 10.0         # it did close most of the gap


def test_a_robot_just_above_the_contact_floor_moves_away_at_full_speed():
    """Defect 2: the cap ignored the direction of motion, so a gap 1e-15 m above the floor held the robot at
    about 1e-14 m/s even when it drove away from the contact."""
    from robpath.engine.simulation import CONTACT_FLOOR

    sim = _three_in_a_row(gap_behind=CONTACT_FLOOR + 4e-15, gap_ahead=8.0, target=(14.0, 10.0))
    sensed = sim._sense()
    assert CONTACT_FLOOR < sensed.clearance[0] < CONTACT_FLOOR + 1e-13
    for _ in range(20):
        sim.step()
    assert sim.pos[0, 0] - 10.0 > 0.5          # a metre a second for a second, less the start
    assert sim.metrics.robot_robot == 0


def test_swarm_world_has_no_collision():
    """Defect 3: in swarm.yaml a robot wall following in the top-right corner, squeezed by the moving block,
    sat at or below the contact floor of the block, had no cap, and drove 0.059 m into the world's right wall
    with 0.008 m of clearance (step 3,802)."""
    sim = Simulation(load_scenario(SCENARIOS / "swarm.yaml"))
    for _ in range(3900):
        sim.step()
    assert sim.metrics.robot_obstacle == 0 and sim.metrics.robot_robot == 0
    assert sim.metrics.min_obstacle_clearance >= -1e-9


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000))
def test_the_directional_cap_keeps_every_gap_above_the_floor(seed):
    """Any crowd packed tight round a wall, driven by hand at random (full speed, any heading, either way), or by the
    field: after every step no two robots and no robot and wall are closer than the contact floor."""
    from robpath.engine.simulation import CONTACT_FLOOR
    from robpath.model import ConflictParams, RectObstacle, RobotSpec, Scenario, Target, World

    rng = np.random.default_rng(seed)
    r = 0.25
    pos = []
    while len(pos) < 12:                          # rejection sampling: gaps from 0 to a few cm
        p = rng.uniform([3.0, 3.0], [6.0, 6.0])
        if all(np.hypot(*(p - q)) >= 2 * r for q in pos) and abs(p[0] - 4.5) >= 0.25 + r:
            pos.append(p)
    robots = tuple(RobotSpec(f"r{k}", tuple(map(float, p)), heading=float(rng.uniform(-180, 180)), target=f"t{k}")
                   for k, p in enumerate(pos))
    targets = tuple(Target(f"t{k}", tuple(map(float, rng.uniform(1, 9, 2))), 0.1) for k in range(len(pos)))
    wall = RectObstacle(id="w", center=(4.5, 4.5), size=(0.5, 3.0))
    sc = Scenario(world=World(10.0, 10.0, walls=True), conflicts=ConflictParams(enabled=bool(seed % 2)),
                  robots=robots, targets=targets, obstacles=(wall,))
    sim = Simulation(sc)
    manual = rng.random(len(pos)) < 0.5
    for _ in range(15):
        for k in np.flatnonzero(manual):
            sim.drive(int(k), float(rng.choice([-1.0, 1.0])), float(rng.uniform(-120, 120)))
        sim.step()
        sim.measure()
    assert sim.metrics.min_robot_clearance >= CONTACT_FLOOR * (1 - 1e-6)
    assert sim.metrics.min_obstacle_clearance >= CONTACT_FLOOR * (1 - 1e-6)
    assert sim.metrics.robot_robot == 0 and sim.metrics.robot_obstacle == 0


# The rim of swarm.yaml's t-low (centre (110, 15), radius 9 m) as 80 robots of 0.2 m left it when one robot was
# still out: their bearings [deg] from the centre, at 8.97 m. Most gaps between them are narrower than a robot
# (0.4 m); about a dozen are 0.45 to 0.68 m wide.
_T_LOW_RIM = (
    -173.8, -170.4, -167.2, -164.0, -160.9, -157.6, -154.4, -151.0, -147.8, -141.9, -138.7, -135.5, -130.4,
    -124.0, -119.1, -116.0, -112.7, -107.8, -104.7, -101.4, -96.4, -91.5, -86.6, -81.7, -76.8, -73.7, -70.3,
    -66.8, -63.1, -58.2, -53.3, -50.1, -46.9, -42.0, -37.0, -32.1, -28.7, -25.4, -20.5, -15.6, -10.7, -3.8, -0.7,
    2.5, 8.9, 12.9, 17.0, 21.9, 26.8, 31.7, 36.6, 41.6, 46.5, 51.4, 56.3, 61.2, 66.1, 71.1, 76.0, 80.9, 85.8,
    90.7, 95.6, 100.6, 105.5, 110.4, 115.3, 120.3, 125.2, 130.1, 135.0, 139.9, 144.9, 149.8, 154.7, 161.2, 164.4,
    167.6, 173.7, 179.8)


@pytest.mark.parametrize("start", [(95.0, 15.0), (119.5, 3.0), (119.5, 28.0), (106.0, 1.0)])
def test_a_late_robot_slips_into_its_targets_parked_rim(start):
    """swarm.yaml got 199 of 200 robots home (it had got 200): the last robot for t-low reached the rim of robots
    parked there again and again but never got in. The factor (ρ_g/L_g)² of the modified repulsion made the push of
    the parked robots about eighty times stronger than far from a point goal, and wall following along them held
    it 0.3 m off and took it away round the other targets. One robot, from four sides, must get in."""
    sc = load_scenario(SCENARIOS / "swarm.yaml")
    rim = np.radians(_T_LOW_RIM)
    parked = [RobotSpec(f"p{k}", (110.0 + 8.97 * float(np.cos(a)), 15.0 + 8.97 * float(np.sin(a))), target="t-low")
              for k, a in enumerate(rim)]
    late = RobotSpec("late", start, target="t-low")
    sim = Simulation(sc.with_(robots=tuple(parked) + (late,), obstacles=()))
    for _ in range(1500):                               # 75 s; it used to circle for the whole 2,000 s run
        sim.step()
        if sim.all_arrived:
            break
    assert sim.all_arrived
    assert sim.metrics.robot_robot == 0 and sim.metrics.robot_obstacle == 0


def test_a_robot_stuck_at_the_mouth_of_a_gate_between_parked_robots_gets_through():
    """The random swaps of the crowd benchmark got 99 of 100 home: the last robot, 18 m from its goal, shuttled for
    the whole run at the mouth of a 4.6 m gate between two parked robots (it is 3 m wide). The modified repulsion,
    some 300 times the paper's that far from the goal, makes a shallow local minimum there. Each time the robot
    was found stuck it followed a parked robot until 0.5 m closer to its goal than where it was stuck, which is
    still inside that minimum's basin, left the wall and fell back. The same two parked robots and one robot from
    in front of the gate: it used to shuttle there for good; now it is home in under 60 s."""
    from robpath.engine.crowdbench import CRUISE, DT, RADIUS, SENSOR, TURN_RATE
    from robpath.model import ConflictParams, Scenario, SimParams, Target, World
    from robpath.model.params import RobotDefaults

    posts = {"a": (31.9, 71.9), "b": (32.4, 64.3)}
    robots = (RobotSpec("m", (36.0, 68.0), heading=180.0, target="tm"),
              *(RobotSpec(k, p, target=f"t{k}") for k, p in posts.items()))
    targets = (Target("tm", (16.0, 72.0), 0.5), *(Target(f"t{k}", p, 0.5) for k, p in posts.items()))
    sc = Scenario(world=World(60.0, 90.0, walls=False), sim=SimParams(dt=DT, max_steps=240),
                  conflicts=ConflictParams(enabled=True), robot_defaults=RobotDefaults(
                      radius=RADIUS, max_speed=CRUISE, max_turn_rate=TURN_RATE, sensor_range=SENSOR),
                  robots=robots, targets=targets)
    sim = Simulation(sc)
    assert sim.technique_name == "modified-escape" and sim.arrived[1:].all()
    for _ in range(240):
        sim.step()
        if sim.all_arrived:
            break
    assert sim.all_arrived, f"still {np.hypot(*(sim.pos[0] - (16.0, 72.0))):.1f} m from its goal"
    assert sim.metrics.robot_robot == 0


def test_the_cap_holds_a_robot_off_both_walls_of_a_concave_corner():
    """Figs. 6-7 with n = 3 (the dead-ends sweep, seeds 0 and 6): a robot following the walls into the inner
    corner of the start enclosure stepped 0.042 m into its floor, 0.07 m deep in the end. The cap took one
    contact per obstacle, its nearest point, here on the other wall of the same U, and the step along that wall
    went into the floor."""
    from robpath.model import LObstacle, Scenario, SimParams, Target, World

    # an L: a bar on the left (x 3–3.5) and one at the bottom (y 3–3.5), the inner corner at (3.5, 3.5); the
    # robot's nearest point is on the left bar, 50 µm off, and the bottom bar is 100 µm below it
    r = 0.25
    start = (3.5 + r + 5e-5, 3.5 + r + 1e-4)
    scenario = Scenario(world=World(10.0, 10.0), obstacles=(LObstacle(id="l", center=(5.0, 5.0), size=(4.0, 4.0)),),
                        robots=(RobotSpec("r1", start, heading=-90.0, target="t", radius=r),),
                        targets=(Target("t", (8.0, 8.0)),), sim=SimParams(dt=0.05))
    sim = Simulation(scenario)
    sim.drive(0, 1.0, 0.0)                   # straight down into the bottom bar, 0.05 m a step
    for _ in range(5):
        sim.step()
        pairs = sim.index.pairs(sim.pos, sim.radius + 1.0)
        assert (pairs.distance - r).min() >= 0, f"{(pairs.distance - r).min():.2e} m to the L"
    assert sim.metrics.robot_obstacle == 0


def test_a_robot_sliding_along_an_edge_past_a_convex_corner_is_not_slowed():
    """The other edge of a convex corner reaches the robot only at its end, which the near edge holds the robot off
    already: taken as a contact of its own, it capped a robot sliding past the corner, and changed the doorways."""
    from robpath.model import RectObstacle, Scenario, SimParams, Target, World

    r = 0.25
    # the box's bottom-left corner at (4, 4); the robot 1 cm below its bottom edge, 5 cm short of the corner's x
    start = (4.0 + 0.05, 4.0 - r - 0.01)
    scenario = Scenario(world=World(10.0, 10.0), obstacles=(RectObstacle(id="box", center=(5.0, 5.0), size=(2.0, 2.0)),),
                        robots=(RobotSpec("r1", start, heading=180.0, target="t", radius=r),),
                        targets=(Target("t", (1.0, 1.0)),), sim=SimParams(dt=0.05))
    sim = Simulation(scenario)
    sim.drive(0, 1.0, 0.0)                   # along the edge, past the corner, at full speed
    sim.step()
    assert sim.speed[0] == 1.0 and sim.pos[0, 0] == pytest.approx(4.0)
    assert sim.metrics.robot_obstacle == 0
