"""The work a simulation would take on, estimated before it starts: refuse what cannot fit in memory.

The engine keeps every pair of robots within its interaction reach in one list (robot-robot repulsion, conflicts
and the clearance cap need them). That is the work of a step, and for sensible crowds it is a few dozen pairs per
robot; a million mass points in a small square would make hundreds of millions, gigabytes before the first step.
"""

from __future__ import annotations

import numpy as np

from robpath.errors import ScenarioError

MAX_ROBOT_PAIRS = 50_000_000    # robot pairs within reach at the start; each costs about 60 bytes per step
SAMPLE = 20_000                 # robots whose neighbours are counted to estimate the pairs of a larger crowd


def robot_pairs_estimate(pos: np.ndarray, reach: float) -> float:
    """The number of robot pairs with centres within ``reach`` [m] of each other: exact up to SAMPLE robots,
    else estimated from every k-th robot's neighbour count (deterministic). pos : (N, 2) [m]."""
    from scipy.spatial import cKDTree

    n = len(pos)
    if n < 2:
        return 0.0
    tree = cKDTree(pos, balanced_tree=False, compact_nodes=False)
    sample = pos[:: max(1, n // SAMPLE)]
    neighbours = tree.query_ball_point(sample, reach, return_length=True) - 1      # each counts itself
    return float(neighbours.mean()) * n / 2.0


def check_robot_pairs(pos: np.ndarray, reach: float) -> None:
    """Refuse (ScenarioError at ``robots``) a start with more than MAX_ROBOT_PAIRS robot pairs within reach."""
    pairs = robot_pairs_estimate(pos, reach)
    if pairs > MAX_ROBOT_PAIRS:
        per_robot = 2 * pairs / len(pos)
        raise ScenarioError(
            f"the {len(pos)} robots start too close together to simulate: about {pairs:.3g} pairs of robots "
            f"within {reach:g} m of each other ({per_robot:.0f} neighbours per robot; at most "
            f"{MAX_ROBOT_PAIRS:.0e} pairs fit in memory); spread them over a larger area or lower the count",
            path="robots")
