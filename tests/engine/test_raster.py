"""Map obstacles as rasters: distances against a brute-force reference, exactness near the cells, the mixed index,
and whole runs on maps with zero collisions."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robpath.engine.geometry import build_geometry
from robpath.engine.raster import MapAwareIndex, RasterObstacle, obstacle_index
from robpath.engine.simulation import Simulation
from robpath.io.occupancy import OccupancyGrid
from robpath.model import CircleObstacle, MapObstacle, RobotSpec, Scenario, Target, World


def brute_distance(occupied, cell, origin, pts):
    """Distance from each point to the union of occupied squares, by measuring every square."""
    rows, cols = np.nonzero(occupied)
    x0 = origin[0] + cols * cell
    y0 = origin[1] + rows * cell
    dx = np.maximum(np.maximum(x0[None] - pts[:, :1], 0), pts[:, :1] - (x0[None] + cell))
    dy = np.maximum(np.maximum(y0[None] - pts[:, 1:], 0), pts[:, 1:] - (y0[None] + cell))
    return np.sqrt(dx * dx + dy * dy).min(axis=1)


def query_all(raster, pts, exact, precise=np.inf):
    index, dist, nearest, normal = raster.query(pts, np.full(len(pts), 1e9), exact, precise)
    out = np.full(len(pts), np.nan)
    out[index] = dist
    return out, index, nearest, normal


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), density=st.floats(0.02, 0.4), cell=st.sampled_from([0.05, 0.5, 1.0]),
       exact=st.floats(0.0, 1.5), precise=st.sampled_from([0.0, 0.7, np.inf]))
def test_distance_is_never_short_and_exact_within_the_exact_reach(seed, density, cell, exact, precise):
    rng = np.random.default_rng(seed)
    occupied = rng.random((12, 15)) < density
    occupied[0, 0] = True
    origin = (0.7, -0.3)
    raster = RasterObstacle(occupied, cell, origin)
    w, h = 15 * cell, 12 * cell
    low = [origin[0] - 2 * cell, origin[1] - 2 * cell]
    pts = rng.uniform(low, [origin[0] + w + 2 * cell, origin[1] + h + 2 * cell], (400, 2))
    truth = brute_distance(occupied, cell, origin, pts)
    got, *_ = query_all(raster, pts, exact, precise)
    outside = truth > 0
    assert np.all(got[outside] >= truth[outside] - 1e-12)                 # never nearer than the truth
    on_map = (pts[:, 0] >= origin[0]) & (pts[:, 0] < origin[0] + w) & (pts[:, 1] >= origin[1]) \
        & (pts[:, 1] < origin[1] + h)
    long = outside & on_map
    assert np.all(got[long] <= truth[long] + 2.2 * cell + 1e-12)          # on the map at most 2.2 cells farther
    near = outside & (truth < exact)
    assert np.allclose(got[near], truth[near], atol=1e-12)                # exact where the speed cap looks
    assert np.all(got[~outside] <= 0)                                     # inside a cell: negative


def test_hand_worked_distances_and_normals():
    occupied = np.zeros((3, 3), bool)
    occupied[1, 1] = True                         # one cell: the square [1, 2] × [1, 2]
    raster = RasterObstacle(occupied, 1.0)
    pts = np.array([[0.5, 1.5], [2.6, 2.8], [1.5, 0.2], [1.6, 1.5]])
    dist, index, nearest, normal = query_all(raster, pts, 2.0)
    assert np.allclose(dist, [0.5, 1.0, 0.8, -0.4])
    assert np.allclose(nearest, [[1.0, 1.5], [2.0, 2.0], [1.5, 1.0], [2.0, 1.5]])
    assert np.allclose(normal, [[-1, 0], [0.6, 0.8], [0, -1], [1, 0]])     # inside: toward the way out


def test_points_beyond_reach_are_not_reported():
    occupied = np.zeros((20, 20), bool)
    occupied[0, 0] = True
    raster = RasterObstacle(occupied, 1.0)
    index, dist, _, _ = raster.query(np.array([[0.5, 3.0], [15.0, 15.0]]), np.array([3.0, 3.0]), 0.5)
    assert index.tolist() == [0] and np.isclose(dist[0], 2.0)


def test_an_empty_map_reports_nothing():
    raster = RasterObstacle(np.zeros((4, 4), bool), 1.0)
    assert len(raster.query(np.array([[1.0, 1.0]]), np.array([5.0]), 1.0)[0]) == 0


def map_obstacle(occupied, cell, origin=(0.0, 0.0), oid="m"):
    return MapObstacle(id=oid, file="in-memory.map", cell_size=cell, origin=origin,
                       grid=OccupancyGrid(occupied, cell))


def test_index_mixes_shapes_and_maps_in_one_sorted_answer():
    occupied = np.zeros((10, 10), bool)
    occupied[:, 5] = True                         # a wall x in [5, 6]
    obstacles = (CircleObstacle(id="c", center=(2.0, 5.0), radius=0.5), map_obstacle(occupied, 1.0))
    geometry = build_geometry(obstacles, World(width=10, height=10, walls=True), 1.0)
    index = obstacle_index(geometry, 4.0, 0.5)
    assert isinstance(index, MapAwareIndex)
    assert np.allclose(geometry.bounds()[1], [0, 0, 10, 10])
    pairs = index.pairs(np.array([[3.0, 5.0], [8.0, 8.0]]))
    found = {(int(r), geometry.ids[o]): d for r, o, d in zip(pairs.robot, pairs.obstacle, pairs.distance)}
    assert np.isclose(found[(0, "c")], 0.5) and np.isclose(found[(0, "m")], 2.0)
    assert np.isclose(found[(1, "m")], 2.0) and np.isclose(found[(1, "border-top")], 2.0)
    keys = list(zip(pairs.robot, pairs.obstacle))
    assert keys == sorted(keys)
    # without maps the plain index is used
    assert not isinstance(obstacle_index(build_geometry(obstacles[:1], World(), 1.0), 4.0), MapAwareIndex)


def corridor_world(n_robots=6):
    """A map with a one-cell-wide slit (1 m) the robots (radius 0.3) must pass to reach the other side."""
    occupied = np.zeros((8, 12), bool)
    occupied[:, 6] = True
    occupied[4, 6] = False                        # the slit: y in [4, 5]
    robots = tuple(RobotSpec(id=f"r{k}", position=(1.0 + 0.8 * (k % 3), 1.5 + 2.0 * (k // 3)), radius=0.3,
                             target=f"t{k}") for k in range(n_robots))
    targets = tuple(Target(id=f"t{k}", position=(9.5 + 0.8 * (k % 3) - 0.8, 1.5 + 2.0 * (k // 3)), radius=0.3)
                    for k in range(n_robots))
    from robpath.model import FieldParams
    return Scenario(world=World(width=12, height=8), obstacles=(map_obstacle(occupied, 1.0),), robots=robots,
                    targets=targets, technique="wavefront", field=FieldParams(rho0=0.5, length_scale=14.4))


@pytest.mark.slow
def test_robots_pass_a_slit_in_a_map_without_touching_it():
    sim = Simulation(corridor_world())
    for _ in range(3000):
        sim.step()
        if sim.all_arrived:
            break
    assert sim.all_arrived
    assert sim.metrics.robot_obstacle == 0 and sim.metrics.robot_robot == 0
    assert sim.metrics.min_obstacle_clearance > 0


def test_speed_cap_sees_the_exact_clearance_to_a_map():
    """A robot driven by hand straight at a map cell stops short of it: the cap uses the exact distance."""
    occupied = np.zeros((4, 8), bool)
    occupied[:, 5] = True                         # wall face at x = 5
    scenario = Scenario(world=World(width=8, height=4), obstacles=(map_obstacle(occupied, 1.0),),
                        robots=(RobotSpec(id="r", position=(2.0, 2.3), radius=0.3, max_speed=2.0),),
                        targets=(Target(id="t", position=(1.0, 1.0)),))
    sim = Simulation(scenario)
    sim.drive(0, 2.0, 0.0)
    for _ in range(200):
        sim.step()
    gap = 5.0 - 0.3 - sim.pos[0, 0]
    assert 0 < gap < 1e-3
    assert sim.metrics.robot_obstacle == 0


def test_speed_cap_sees_the_cell_ahead_of_a_robot_sliding_along_a_map_wall():
    """A robot sliding along a map's floor into a corner stops short of the wall ahead.

    The nearest occupied cell is the floor just below (closing speed zero), so a cap that saw only the nearest
    cell let the robot run into the wall ahead; every occupied cell within a step's reach must be a contact.
    """
    occupied = np.zeros((4, 8), bool)
    occupied[0, :] = True                         # floor face at y = 1
    occupied[:, 5] = True                         # wall face at x = 5: a corner at (5, 1)
    scenario = Scenario(world=World(width=8, height=4), obstacles=(map_obstacle(occupied, 1.0),),
                        robots=(RobotSpec(id="r", position=(2.03, 1.3 + 1e-4), radius=0.3, max_speed=2.0),),
                        targets=(Target(id="t", position=(1.0, 3.0)),))
    sim = Simulation(scenario)
    sim.drive(0, 2.0, 0.0)
    for _ in range(100):
        sim.step()
    gap = 5.0 - 0.3 - sim.pos[0, 0]
    assert sim.metrics.robot_obstacle == 0
    assert 0 < gap < 1e-3
    assert sim.metrics.min_obstacle_clearance > 0


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), density=st.floats(0.02, 0.4), cell=st.sampled_from([0.05, 0.5, 1.0]),
       reach_cells=st.floats(0.1, 8.0))
def test_cells_within_lists_every_occupied_square_in_reach(seed, density, cell, reach_cells):
    """The cap's contacts against a slow reference: every occupied square within reach, one row each."""
    rng = np.random.default_rng(seed)
    occupied = rng.random((12, 15)) < density
    origin = (-0.3, 0.7)
    raster = RasterObstacle(occupied, cell, origin)
    pts = origin + rng.uniform(-1, 16, (60, 2)) * cell
    reach = np.full(len(pts), reach_cells * cell)
    index, dist, normal = raster.cells_within(pts, reach)
    rows, cols = np.nonzero(occupied)
    for p in range(len(pts)):
        x0, y0 = origin[0] + cols * cell, origin[1] + rows * cell
        dx = np.maximum(np.maximum(x0 - pts[p, 0], 0), pts[p, 0] - (x0 + cell))
        dy = np.maximum(np.maximum(y0 - pts[p, 1], 0), pts[p, 1] - (y0 + cell))
        d = np.sqrt(dx * dx + dy * dy)
        want = np.sort(d[(d > 0) & (d <= reach[p])])
        assert np.allclose(np.sort(dist[index == p]), want)
    assert np.allclose(np.hypot(normal[:, 0], normal[:, 1]), 1.0)


def brute_cells(occupied, cell, origin, p, reach):
    """Distances from point p to every occupied square within reach (but not touching it), sorted."""
    rows, cols = np.nonzero(occupied)
    x0, y0 = origin[0] + cols * cell, origin[1] + rows * cell
    dx = np.maximum(np.maximum(x0 - p[0], 0), p[0] - (x0 + cell))
    dy = np.maximum(np.maximum(y0 - p[1], 0), p[1] - (y0 + cell))
    d = np.sqrt(dx * dx + dy * dy)
    return np.sort(d[(d > 0) & (d <= reach)])


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), density=st.floats(0.02, 0.5), cell=st.sampled_from([0.05, 0.5, 1.0]),
       exact_cells=st.floats(0.1, 8.0))
def test_cap_contacts_after_a_query_are_every_square_in_reach(seed, density, cell, exact_cells):
    """After a query of the same points, cells_within filters the query's exact block instead of searching again:
    against a slow reference (every occupied square measured), for points on, next to, inside and off the map."""
    rng = np.random.default_rng(seed)
    occupied = rng.random((12, 15)) < density
    occupied[3, 4] = True
    origin = (0.4, -0.6)
    raster = RasterObstacle(occupied, cell, origin)
    pts = origin + rng.uniform(-1.5, 16.5, (80, 2)) * cell
    exact = exact_cells * cell
    raster.query(pts, np.full(len(pts), 3.0 * exact), exact, exact)
    reach = rng.uniform(0.0, 1.0, len(pts)) * exact
    reach[:10] = exact + 1e-12                    # a rounding error beyond exact, as the speed cap's reach may be
    assert raster._near_cells.covers(pts, reach)  # the fast path is the one under test
    index, dist, normal = raster.cells_within(pts, reach)
    assert np.all(np.diff(index) >= 0)            # by point, as the search gives them
    for p in range(len(pts)):
        assert np.allclose(np.sort(dist[index == p]), brute_cells(occupied, cell, origin, pts[p], reach[p]),
                           atol=1e-12)
    assert np.allclose(np.hypot(normal[:, 0], normal[:, 1]), 1.0)
    search = raster._cells_within_search(pts, reach, np.arange(len(pts)))
    assert all(np.array_equal(a, b) for a, b in zip((index, dist, normal), search))


def test_cap_contacts_of_moved_points_are_searched_again():
    """The query's block belongs to the points it was asked about: once they move (in place, as the engine moves
    its robots), or for other points, cells_within searches again."""
    occupied = np.zeros((10, 10), bool)
    occupied[:, 5] = True                         # a wall x in [5, 6]
    raster = RasterObstacle(occupied, 1.0)
    pts = np.array([[3.5, 5.0], [8.0, 2.0]])
    raster.query(pts, np.full(2, 4.0), 1.6)
    reach = np.full(2, 1.6)
    index, dist, _ = raster.cells_within(pts, reach)
    assert index.tolist() == [0, 0] and np.allclose(dist, [1.5, 1.5])     # the cells either side of y = 5
    pts += [[1.0, 0.0], [-1.0, 0.0]]              # both 1 m nearer the wall: 0.5 and 1.0 from it
    index, dist, _ = raster.cells_within(pts, reach)
    assert sorted(set(index.tolist())) == [0, 1]
    for p in range(2):
        assert np.allclose(np.sort(dist[index == p]), brute_cells(occupied, 1.0, (0, 0), pts[p], 1.6))
    other = np.array([[7.2, 7.0]])
    index, dist, _ = raster.cells_within(other, np.full(1, 1.6))
    assert np.allclose(np.sort(dist), brute_cells(occupied, 1.0, (0, 0), other[0], 1.6))


def test_a_map_of_more_than_32767_rows_keeps_its_distances():
    """The feature transform packs row and column in one int32 up to 32,767 rows; beyond, in one int64."""
    occupied = np.zeros((40_000, 3), bool)
    occupied[[5, 33_000, 39_999], [1, 0, 2]] = True
    raster = RasterObstacle(occupied, 1.0)
    assert raster.nearest.dtype == np.int64
    pts = np.array([[1.5, 3.0], [2.9, 33_002.5], [0.2, 39_990.0], [1.5, 20_000.0]])
    truth = brute_distance(occupied, 1.0, (0.0, 0.0), pts)
    got, *_ = query_all(raster, pts, 20.0)
    assert np.allclose(got, truth)
    assert RasterObstacle(occupied[:30_000], 1.0).nearest.dtype == np.int32
