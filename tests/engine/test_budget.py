"""The robot-pair budget: a crowd too dense for memory is refused before the first step, with a clear message."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from robpath.engine import budget
from robpath.engine.simulation import Simulation
from robpath.errors import ScenarioError
from robpath.model import RobotDefaults, RobotGroup, Scenario, Target, World


def test_the_estimate_is_exact_for_a_small_crowd_and_close_for_a_large_one():
    rng = np.random.default_rng(18)
    small = rng.uniform(0, 30, (2000, 2))
    assert budget.robot_pairs_estimate(small, 1.5) == len(cKDTree(small).query_pairs(1.5))
    large = rng.uniform(0, 200, (40_000, 2))
    exact = len(cKDTree(large).query_pairs(1.5))
    assert abs(budget.robot_pairs_estimate(large, 1.5) - exact) < 0.05 * exact


def mass_points(count, side):
    return Scenario(world=World(side, side), robots=(RobotGroup("random", count, (0, 0, side, side)),),
                    targets=(Target("t", (side / 2, side / 2)),), robot_defaults=RobotDefaults(radius=0.0))


def test_mass_points_packed_too_densely_are_refused_before_any_pair_list(monkeypatch):
    monkeypatch.setattr(budget, "MAX_ROBOT_PAIRS", 100_000)
    # 5000 mass points on 10 m x 10 m: 50 per m², about 350 neighbours each within 1.5 m, 880,000 pairs
    with pytest.raises(ScenarioError, match=r"5000 robots start too close together.*pairs of robots within "
                                            r"1.5 m") as caught:
        Simulation(mass_points(5000, 10.0))
    assert caught.value.path == "robots"
    Simulation(mass_points(5000, 100.0))             # the same crowd spread out: about 9,000 pairs
