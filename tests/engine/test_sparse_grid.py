"""The sparse, hierarchical form of BoxGrid: the same (robot, obstacle) pairs, bit for bit, as the dense grid,
and memory that follows the boxes, not the area they span (a 1,000 km world costs what a 10 m one does)."""

from __future__ import annotations

import numpy as np
import pytest
import reference as ref

from robpath.engine import geometry
from robpath.engine.geometry import BoxGrid, ObstacleIndex, build_geometry
from robpath.engine.simulation import Simulation
from robpath.io import load_scenario
from robpath.model import World

REPO_SCENARIOS = __import__("pathlib").Path(__file__).resolve().parents[2] / "scenarios"
FIELDS = ("robot", "obstacle", "distance", "nearest", "normal", "inside")


@pytest.fixture
def all_sparse(monkeypatch):
    """Every BoxGrid built while active takes the sparse form."""
    monkeypatch.setattr(geometry, "DENSE_MAX_CELLS", 0)
    monkeypatch.setattr(geometry, "DENSE_PER_BOX", 0)


def pairs_of(obstacles, world, pos, reach):
    index = ObstacleIndex(build_geometry(obstacles, world, 1.0), 3.0)
    return index, index.pairs(pos, reach)


@pytest.mark.parametrize("seed", range(6))
def test_sparse_and_dense_grids_give_the_same_pairs(seed, monkeypatch):
    rng = np.random.default_rng([seed, 1818])
    world = World(60.0, 40.0, walls=True)
    obstacles = [ref.random_obstacle(rng, ref.KINDS[j % len(ref.KINDS)], rng.uniform((3, 3), (57, 37)), f"o{j}",)
                 for j in range(int(rng.integers(5, 12)))]
    pos = np.vstack([rng.uniform((-5, -5), (65, 45), (300, 2)), [[1e6, -1e6], [-1e9, 3.0]]])
    reach = rng.uniform(0.2, 3.0, len(pos))
    dense_index, dense = pairs_of(obstacles, world, pos, reach)
    assert not dense_index.segment_grid.sparse
    monkeypatch.setattr(geometry, "DENSE_MAX_CELLS", 0)
    monkeypatch.setattr(geometry, "DENSE_PER_BOX", 0)
    sparse_index, sparse = pairs_of(obstacles, world, pos, reach)
    assert sparse_index.segment_grid.sparse and len(sparse_index.segment_grid.levels) >= 2
    assert len(dense.robot) > 50
    for name in FIELDS:
        assert np.array_equal(getattr(dense, name), getattr(sparse, name)), name


def test_a_sparse_grid_answers_in_point_order_with_boxes_ascending():
    boxes = np.array([[0, 0, 1, 1], [0, 0, 100, 100], [0.5, 0.5, 3, 3], [50, 50, 51, 51]], float)
    grid = BoxGrid(boxes, 1.0, sparse=True)
    point, box = grid.query(np.array([[0.7, 0.7], [50.5, 50.5], [-1e300, 1e300]]))
    # the unit box 0 and box 3 on level 0 (1 m cells), box 2 on level 2 (4 m), box 1 on level 7 (128 m);
    # the far point lies beyond every level's occupied cells
    assert point.tolist() == [0, 0, 0, 1, 1] and box.tolist() == [0, 1, 2, 1, 3]


def test_a_bundled_scenario_runs_the_same_with_sparse_grids(all_sparse, monkeypatch):
    scenario = load_scenario(REPO_SCENARIOS / "default.yaml")
    sparse = Simulation(scenario)
    for _ in range(300):
        sparse.step()
    assert sparse.index.segment_grid.sparse
    monkeypatch.undo()
    dense = Simulation(scenario)
    for _ in range(300):
        dense.step()
    assert not dense.index.segment_grid.sparse
    assert np.array_equal(dense.pos, sparse.pos) and np.array_equal(dense.heading, sparse.heading)


@pytest.mark.parametrize("side", [10.0, 1e6])
def test_a_huge_world_costs_what_a_small_one_does(side):
    geometry_ = build_geometry([], World(side, side, walls=True), 1.0)
    index = ObstacleIndex(geometry_, 3.0)
    held = sum(a.nbytes for grid in (index.segment_grid, index.solid_grid)
               for a in [getattr(grid, "cell_start", np.empty(0)), getattr(grid, "items", np.empty(0))]
               + [x for lv in grid.levels for x in (lv.keys, lv.items, lv.starts)])
    assert held < 10_000                        # bytes; the dense grid of 1,000 km would need 705 GiB
    pairs = index.pairs(np.array([[2.0, 2.0], [side / 2, side / 2]]))
    assert pairs.robot.tolist() == [0, 0] and pairs.obstacle.tolist() == [0, 3]
