"""The wavefront technique: its fields (hand-worked distances, walls, recomputation) and whole runs."""

import math
from pathlib import Path

import numpy as np
import pytest

from robpath.engine.simulation import Simulation
from robpath.engine.techniques import technique_names
from robpath.engine.wavefront_field import NavigationFields
from robpath.io import load_scenario
from robpath.model import FieldParams, RectObstacle, RobotSpec, Scenario, Target, World

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
DATA = Path(__file__).resolve().parent.parent / "data" / "movingai"


def test_registered():
    assert "wavefront" in technique_names()


def test_open_world_distances_are_straight_and_diagonal_exact():
    world = World(width=20, height=20, walls=False)
    fields = NavigationFields(world, (), np.array([[10.0, 10.0]]), radius=0.3, rho0=0.5)
    pts = np.array([[16.0, 10.0], [10.0, 4.0], [14.0, 14.0], [6.0, 6.0]])
    dist, direction, known = fields.sample(pts, np.zeros(4, np.intp))
    assert known.all()
    # along the axes and the diagonals the 8-neighbour graph walks straight
    assert np.allclose(dist, [6.0, 6.0, 4 * math.sqrt(2), 4 * math.sqrt(2)], atol=1.5 * fields.h)
    assert np.allclose(direction, [[-1, 0], [0, 1], [-math.sqrt(0.5)] * 2, [math.sqrt(0.5)] * 2], atol=0.05)
    # anywhere else it is longer than the straight line by at most the octile excess (8.2 %)
    rng = np.random.default_rng(0)
    pts = rng.uniform(1, 19, (200, 2))
    dist, _, _ = fields.sample(pts, np.zeros(200, np.intp))
    straight = np.hypot(*(pts - 10.0).T)
    far = straight > 1
    assert np.all(dist[far] >= straight[far] - fields.h)
    assert np.all(dist[far] <= straight[far] * 1.083 + 2 * fields.h)


def test_a_wall_makes_the_way_round_it():
    # a wall from y = 0 to y = 8 at x = 5; target on its right, point on its left at the same height
    world = World(width=10, height=10, walls=True)
    wall = RectObstacle(id="w", center=(5.0, 4.0), size=(0.4, 8.0))
    fields = NavigationFields(world, (wall,), np.array([[8.0, 2.0]]), radius=0.3, rho0=0.5)
    dist, direction, known = fields.sample(np.array([[2.0, 2.0]]), np.zeros(1, np.intp))
    # round the wall's top (x 4.8..5.2, y 8) grown by the radius: at least the legs to its corners and across; the
    # octile excess and the cost of running near the wall keep it within a fifth more
    shortest = math.hypot(4.5 - 2.0, 8.3 - 2.0) + 1.0 + math.hypot(8.0 - 5.5, 8.3 - 2.0)
    assert known[0] and shortest <= dist[0] <= 1.2 * shortest
    assert direction[0, 1] > 0.8           # the way starts upward, not at the wall


def test_the_field_is_rebuilt_when_an_obstacle_is_deleted_or_dragged():
    wall = RectObstacle(id="w", center=(5.0, 4.0), size=(0.4, 8.0))
    scenario = Scenario(world=World(width=10, height=10), obstacles=(wall,), technique="wavefront",
                        robots=(RobotSpec(id="r", position=(2.0, 2.0)),),
                        targets=(Target(id="t", position=(8.0, 2.0)),))
    sim = Simulation(scenario)
    before = sim.technique.fields.sample(np.array([[2.0, 2.0]]), np.zeros(1, np.intp))[0][0]
    sim.move_obstacle("w", 0.0, 3.0)            # the wall's foot leaves a gap at the bottom
    dragged = sim.technique.fields.sample(np.array([[2.0, 2.0]]), np.zeros(1, np.intp))[0][0]
    sim.remove_obstacle("w")
    after = sim.technique.fields.sample(np.array([[2.0, 2.0]]), np.zeros(1, np.intp))[0][0]
    assert before > 14 and dragged < 7.5 and abs(after - 6.0) < 0.3


@pytest.mark.slow
def test_dead_ends_all_robots_home_without_collisions():
    """The paper's dead ends: plain ``modified`` is trapped in every one; the field has no minimum there."""
    scenario = load_scenario(SCENARIOS / "dead_ends.yaml")
    sim = Simulation(scenario, technique="wavefront")
    for _ in range(scenario.sim.max_steps):
        sim.step()
        if sim.all_arrived:
            break
    assert sim.all_arrived
    assert sim.metrics.robot_obstacle == 0 and sim.metrics.robot_robot == 0
    assert sim.step_count < 3697               # modified-escape needs 3697 steps here


@pytest.mark.slow
def test_a_robot_parked_in_the_passage_sends_the_other_round_the_loop(tmp_path):
    """loop.map's first two agents: a2 parks in the left column that a1's shortest way takes; a1's field is
    solved again with a2 as an obstacle and a1 goes round the loop."""
    from robpath.io.map_import import import_map

    out = tmp_path / "loop.yaml"
    scenario = import_map(str(DATA / "loop.map"), str(out), scen=str(DATA / "loop.scen"), agents=2)
    sim = Simulation(scenario)
    for _ in range(3000):
        sim.step()
        if sim.all_arrived:
            break
    assert sim.all_arrived and sim.metrics.robot_obstacle == 0 and sim.metrics.robot_robot == 0
    assert sim.path_length[0] > 6              # round the loop: the way down the left column is 2 m


def test_keeps_the_field_for_moving_obstacles():
    moving = RectObstacle(id="m", center=(5.0, 5.0), size=(1.0, 1.0))
    from dataclasses import replace

    from robpath.model import VelocityMotion
    scenario = Scenario(world=World(width=10, height=10), obstacles=(replace(moving, motion=VelocityMotion((0.5, 0))),),
                        technique="wavefront", robots=(RobotSpec(id="r", position=(1.0, 1.0)),),
                        targets=(Target(id="t", position=(9.0, 9.0)),), field=FieldParams())
    sim = Simulation(scenario)
    fields = sim.technique.fields
    for _ in range(5):
        sim.step()
    assert sim.technique.fields is fields      # not rebuilt as the obstacle moves


def two_gap_world():
    """A wall across the world at x = 5 with a near gap (y 4.4..5.6) and a far one (y 8.2..9.6); a robot driven by
    hand stands still in the near gap."""
    wall = (RectObstacle(id="low", center=(5.0, 2.2), size=(0.4, 4.4)),
            RectObstacle(id="mid", center=(5.0, 6.9), size=(0.4, 2.6)))
    robots = (RobotSpec(id="r", position=(2.0, 5.0), radius=0.3, target="t"),
              RobotSpec(id="m", position=(5.0, 5.0), radius=0.3, target="t"))
    return Scenario(world=World(width=10, height=10), obstacles=wall, technique="wavefront",
                    robots=robots, targets=(Target(id="t", position=(8.0, 5.0), radius=0.3),),
                    field=FieldParams(rho0=0.5, length_scale=14.0))


@pytest.mark.slow
def test_a_robot_stuck_at_a_standing_robot_goes_round_by_the_other_gap():
    sim = Simulation(two_gap_world())
    sim.drive(1, 0.0, 0.0)                      # m stands in the near gap
    highest, detoured = 0.0, False
    near_gap = np.array([[4.0, 5.0]])
    straight = sim.technique.fields.sample(near_gap, np.zeros(1, np.intp))[0][0]
    for _ in range(3000):
        sim.step()
        highest = max(highest, sim.pos[0, 1])
        # the field the robot descends, once it is stuck, goes round m: from before the near gap it is far longer
        ahead = sim.technique.fields.sample(near_gap, np.zeros(1, np.intp))[0][0]
        detoured |= ahead > straight + 3.0
        if sim.arrived[0]:
            break
    assert detoured
    assert sim.arrived[0] and highest > 8.0      # through the far gap
    assert sim.metrics.robot_obstacle == 0 and sim.metrics.robot_robot == 0
    assert sim.step_count < 1500


def test_many_targets_coarsen_the_grid_to_the_budget():
    """The window waits for a rebuild (a drag, a technique switch): nodes × targets stays within MAX_VALUES, so
    a world of many targets gets a coarser grid instead of a rebuild of tens of seconds."""
    from robpath.engine.wavefront_field import MAX_VALUES, NavigationFields

    world = World(width=100.0, height=100.0)
    targets = np.column_stack([np.linspace(5, 95, 40), np.full(40, 50.0)])
    fields = NavigationFields(world, (), targets, radius=0.25, rho0=1.0)
    assert fields.fields.size <= MAX_VALUES * 1.01
    assert fields.h > 0.25 / 3.0                     # coarser than the radius alone would ask for


def _clearance_by_the_index(fields, world, obstacles, radius, rho0):
    """The slow reference: every node measured by the engine's obstacle index, its inside test included."""
    from robpath.engine.geometry import build_geometry
    from robpath.engine.raster import obstacle_index

    index = obstacle_index(build_geometry(tuple(obstacles), world, 1.0), radius + rho0, radius + fields.h)
    xy = fields.node_xy()
    pairs = index.pairs(xy, radius + rho0)
    clear = np.full(len(xy), rho0)
    np.minimum.at(clear, pairs.robot, pairs.distance - radius)
    if world.walls:
        clear = np.minimum(clear, np.minimum.reduce([xy[:, 0], xy[:, 1], world.width - xy[:, 0],
                                                     world.height - xy[:, 1]]) - radius)
    return clear.reshape(fields.ny, fields.nx)


def test_clearance_matches_the_obstacle_index_inside_and_out():
    """Polygons' insides found row by row block exactly the nodes the index's inside test does, and every free
    node keeps the index's clearance bit for bit: overlapping and rotated polygons, an L, letters, circles, an
    ellipse, and vertices lying exactly on node rows."""
    from robpath.model.obstacles import CircleObstacle, LObstacle, PolygonObstacle
    from robpath.model.obstacles.ellipse import EllipseObstacle

    world = World(width=30, height=20, walls=True)
    obstacles = (RectObstacle(id="r", center=(8.0, 8.0), size=(6.0, 3.0), angle=30.0),
                 RectObstacle(id="over", center=(10.0, 9.0), size=(4.0, 4.0)),
                 PolygonObstacle(id="p", points=((15.0, 2.0), (22.0, 2.5), (18.0, 9.0), (17.0, 4.0))),
                 PolygonObstacle(id="rows", points=((2.25, 12.25), (6.25, 12.25), (6.25, 16.25), (2.25, 16.25))),
                 LObstacle(id="l", center=(23.0, 15.0), size=(6.0, 5.0), thickness=1.0, angle=15.0),
                 CircleObstacle(id="c", center=(25.0, 5.0), radius=2.0),
                 EllipseObstacle(id="e", center=(12.0, 16.0), semi_axes=(4.0, 1.5), angle=20.0))
    fields = NavigationFields(world, obstacles, np.array([[1.0, 1.0]]), radius=0.3, rho0=1.0)
    reference = _clearance_by_the_index(fields, world, obstacles, 0.3, 1.0)
    assert (reference <= 0).sum() > 1000                       # the world is well blocked
    assert np.array_equal(fields.clearance > 0, reference > 0)
    free = reference > 0
    assert np.array_equal(fields.clearance[free], reference[free])


def test_a_polygon_as_large_as_the_world_is_not_tested_node_by_edge(monkeypatch):
    """A defect found by the window's fuzzer: three large ellipses in a 50 × 1000 m world took 22-42 s to build
    the fields, every node in a polygon's box tested against all of its edges by the index's inside test. Counted,
    not timed: the fields no longer hand that test any (node, edge) row."""
    from robpath.engine.geometry import ObstacleIndex
    from robpath.model.obstacles.ellipse import EllipseObstacle

    tested = []
    original = ObstacleIndex._solid_containing

    def counting(self, pos, candidates):
        tested.append(len(candidates.edge_robot))
        return original(self, pos, candidates)

    monkeypatch.setattr(ObstacleIndex, "_solid_containing", counting)
    world = World(width=50, height=1000, walls=True)
    obstacles = (EllipseObstacle(id="a", center=(25.0, 300.0), semi_axes=(20.0, 250.0)),
                 EllipseObstacle(id="b", center=(10.0, 700.0), semi_axes=(400.0, 30.0), angle=80.0))
    fields = NavigationFields(world, obstacles, np.array([[5.0, 5.0]]), radius=0.25, rho0=1.0)
    assert sum(tested) == 0
    inside = fields.clearance <= 0
    assert inside.mean() > 0.3                      # the ellipses still block what they cover
    known = fields.sample(np.array([[25.0, 300.0], [2.0, 300.0]]), np.zeros(2, np.intp))[2]
    assert known.tolist() == [False, True]


# ---------------------------------------------------------------------- making way
def test_lowest_reachable_and_static_at_on_a_hand_worked_grid(monkeypatch):
    """A 4 m × 2 m open world with cells of 0.5 m (8 × 4 nodes) and the target at the centre of node (0, 0): the
    field is the octile distance, 0.5·(max(i, j) + (√2 − 1)·min(i, j)) at node (row i, column j). Two discs of
    radius 0.3 at (2, 0.5) and (2, 1.5) cover columns 3 and 4 for a robot of radius 0.3 (centres 0.354 m away,
    columns 2 and 5 are 0.79 m away), a wall between the two halves."""
    from robpath.engine import wavefront_field

    monkeypatch.setattr(wavefront_field, "CELLS_PER_RADIUS", 0.6)        # h = 0.3 / 0.6 = 0.5 m
    fields = NavigationFields(World(width=4, height=2, walls=False), (), np.array([[0.25, 0.25]]), radius=0.3,
                              rho0=0.5)
    assert (fields.h, fields.nx, fields.ny) == (0.5, 8, 4)
    octile = math.sqrt(2) - 1
    pts = np.array([[3.3, 1.2], [0.8, 1.8], [0.25, 0.25]])        # nodes (2, 6), (3, 1), (0, 0)
    assert fields.static_at(pts, np.zeros(3, np.intp)) == pytest.approx(
        [0.5 * (6 + 2 * octile), 0.5 * (3 + octile), 0.0], abs=1e-6)

    wall = np.array([[2.0, 0.5], [2.0, 1.5]])
    starts = np.array([[3.3, 1.2], [3.3, 1.2], [0.8, 1.8], [2.0, 0.5]])   # right, right, left, inside a disc
    disc_of = np.array([0, 0, 2, 2, 3, 3])                  # window 1 has no discs
    lowest = fields.lowest_reachable(np.zeros(4, np.intp), starts, np.tile([2.0, 1.0], (4, 1)), 2.0, disc_of,
                                     np.vstack([wall, wall, wall]), np.full(6, 0.3))
    # right of the wall the lowest node is (0, 5); without the wall, or from the left, the target's own node
    assert lowest == pytest.approx([2.5, 0.0, 0.0, np.inf], abs=1e-6)
    # a window of half-width 0.5 round node (2, 6) holds rows 1-3 and columns 5-7: its lowest node is (1, 5)
    small = fields.lowest_reachable(np.zeros(1, np.intp), pts[:1], pts[:1], 0.5, np.zeros(0, np.intp),
                                    np.zeros((0, 2)), np.zeros(0))
    assert small == pytest.approx([0.5 * (5 + octile)], abs=1e-6)

    # a field solved again round a disc changes; the static field it is asked about does not
    before = fields.fields.copy()
    fields.replan(np.array([0]), np.array([[2.0, 1.0]]), np.array([0.3]), detour=10.0)
    assert fields.fields[0, 2, 6] > before[0, 2, 6] + 1.0
    assert np.array_equal(fields.static, before)
    assert fields.static_at(pts[:1], np.zeros(1, np.intp)) == pytest.approx([0.5 * (6 + 2 * octile)], abs=1e-6)


def test_lowest_reachable_starts_from_the_nodes_within_its_slack(monkeypatch):
    """The hand-worked grid above (cells of 0.5 m, discs of radius 0.3 at (2, 0.5) and (2, 1.5) covering columns 3
    and 4): a robot at (2.45, 1.0) stands on node (2, 4), which the discs cover, so it reaches nothing; the nearest
    free nodes, (1, 5) and (2, 5) with centres (2.75, 0.75) and (2.75, 1.25), are 0.39 m away, so a slack of
    0.4 m lets it start there and reach the right half's lowest node, (0, 5) at 2.5 m, and 0.3 m does not."""
    from robpath.engine import wavefront_field

    monkeypatch.setattr(wavefront_field, "CELLS_PER_RADIUS", 0.6)
    fields = NavigationFields(World(width=4, height=2, walls=False), (), np.array([[0.25, 0.25]]), radius=0.3,
                              rho0=0.5)
    wall = np.array([[2.0, 0.5], [2.0, 1.5]])

    def lowest(slack):
        return fields.lowest_reachable(np.zeros(1, np.intp), np.array([[2.45, 1.0]]), np.array([[2.0, 1.0]]), 2.0,
                                       np.zeros(2, np.intp), wall, np.full(2, 0.3), start_slack=slack)[0]

    assert lowest(0.0) == np.inf
    assert lowest(0.3) == np.inf
    assert lowest(0.4) == pytest.approx(2.5, abs=1e-6)


def test_a_robot_cornered_in_a_pocket_of_the_maze_gets_out_and_home():
    """Five agents of the maze benchmark as they stood when a5 was cornered (``maze-pocket.yaml``): a31 heads for
    the goal a5 stands on, and the only way out leads between two robots parked on the goals beside it, with
    0.18 m to spare on either side, where their repulsion holds a5 still. Geometrically passable is not enough:
    asked with the parked robots 0.25 m larger, one steps aside; a robot kept waiting in the net escapes when
    nobody makes way for it. Before, a5 was still in the maze after 6,000 steps (300 s)."""
    sim = Simulation(load_scenario(DATA / "maze-pocket.yaml"))
    for _ in range(3000):
        sim.step()
        if sim.all_arrived:
            break
    assert sim.all_arrived
    assert sim.metrics.robot_obstacle == 0 and sim.metrics.robot_robot == 0


def test_robots_parked_side_by_side_across_a_corridor_s_mouth_make_way():
    """Seven agents of a maze run (``maze-mouth.yaml``): a4 and a21 are parked side by side on the goals at the top
    of a two-cell corridor and close it; a10 and a28 come up it, bound left along the corridor above. Within
    1.25 m neither finds a spot that opens the way and is no nearer the goals of the robots asking (the spots up
    in the corridor above are nearer: they would be in the way again), so nobody stepped aside and three agents
    stood there for the 300 s left of the run. With steps of up to 2 m, a21 steps 1.5 m up and to the right,
    past a4, and the left of the mouth opens: every agent is home in 799 steps (measured)."""
    sim = Simulation(load_scenario(DATA / "maze-mouth.yaml"))
    for _ in range(3000):
        sim.step()
        if sim.all_arrived:
            break
    assert sim.all_arrived, [sim.ids[i] for i in range(sim.n_robots) if not sim.arrived[i]]
    assert sim.metrics.robot_obstacle == 0 and sim.metrics.robot_robot == 0


def pocket_world():
    """A one-lane corridor (y 2.5..3.5, too narrow for two robots side by side) from x = 3 to x = 9, with a pocket
    above it at x 5.4..6.6 (up to y 4.5) just wide enough for one robot. b is parked on its target under the
    pocket; a's target is beyond it, and the only way there is through the corridor."""
    walls = (RectObstacle(id="low", center=(6.0, 1.25), size=(6.0, 2.5)),
             RectObstacle(id="high-left", center=(4.2, 4.75), size=(2.4, 2.5)),
             RectObstacle(id="high-right", center=(7.8, 4.75), size=(2.4, 2.5)),
             RectObstacle(id="pocket-top", center=(6.0, 5.25), size=(1.2, 1.5)))
    robots = (RobotSpec(id="a", position=(1.0, 3.0), radius=0.3, target="ta"),
              RobotSpec(id="b", position=(6.0, 3.0), radius=0.3, target="tb"))
    targets = (Target(id="ta", position=(11.0, 3.0), radius=0.3), Target(id="tb", position=(6.0, 3.0), radius=0.5))
    return Scenario(world=World(width=12, height=6), obstacles=walls, technique="wavefront", robots=robots,
                    targets=targets, field=FieldParams(rho0=0.5, length_scale=14.0))


def _run_pocket(steps: int = 3000):
    """The pocket world run to the end: (sim, the steps b stood aside, the steps b stood aside inside its target
    region, the steps b was parked while standing aside, b's highest y while standing aside)."""
    sim = Simulation(pocket_world())
    away = inside = parked_while_away = 0
    highest = 0.0
    for _ in range(steps):
        sim.step()
        if sim.technique.away[1]:
            away += 1
            inside += math.dist(sim.pos[1], sim.target_pos[1]) <= 0.5
            parked_while_away += bool(sim.arrived[1])
            highest = max(highest, sim.pos[1, 1])
        if sim.all_arrived:
            break
    return sim, away, inside, parked_while_away, highest


def test_a_parked_robot_steps_aside_into_the_pocket_and_the_waiting_robot_gets_home():
    """b leaves no way past it in the corridor; asked, it steps up into the pocket, a passes, and b goes back and
    parks again; nobody touches anything."""
    sim, away, _, _, highest = _run_pocket()
    assert sim.all_arrived
    assert away > 0 and highest > 3.6                    # b stood aside, up in the pocket
    assert sim.metrics.robot_obstacle == 0 and sim.metrics.robot_robot == 0
    assert math.dist(sim.pos[1], sim.target_pos[1]) <= 0.5      # b is home again


def test_a_robot_making_way_does_not_park_on_its_way_out():
    """b starts its step aside inside its own target region (radius 0.5 m): it is not parked again there, where
    it would stop and block a for good, but only once it has turned back."""
    sim, away, inside, parked_while_away, _ = _run_pocket()
    assert inside > 0                       # the check has something to catch
    assert parked_while_away == 0
    assert sim.arrived[1] and sim.arrival_step[1] > 0       # parked again after making way
    arrivals = [e for e in sim.events if e.kind == "arrived" and e.robot == 1]
    assert len(arrivals) == 2               # at the start, and back from the pocket
