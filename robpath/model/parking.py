"""How many robots a target can take: arrived robots park where they enter its circle, so a target fills from its
rim, and once the rim is full the robots still coming find no way in.

Each parked robot takes about 1.7 diameters of the rim (it stops on entering, and the next one needs a gap to pass
it), so a target of radius R takes about 2πR / (3.4 r) robots of radius r. The factor sits between what runs show:
a 1 m target takes 5 to 7 robots of 0.25 m out of 31 sent (2πR / 3.4r = 7), and the 9 m target of ``swarm.yaml``
takes all 81 robots of 0.2 m sent to it (83).

Targets for one robot each can be packed too: when the robots parked on two neighbouring targets leave a gap
narrower than a robot, the parked robots are a wall, and a target whose neighbours fill first cannot be reached
(``spaced_targets``), unless the packed targets form a row or a ring (``open_targets``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

RIM_PER_ROBOT = 3.4          # rim length a parked robot takes, in robot radii


def rim_room_radius(robot_radii: Sequence[float]) -> float:
    """[m] the smallest target radius whose rim has room for robots of these radii (0 for none, and for one: a
    lone robot arrives as its centre enters the circle, from any side, so any radius takes it)."""
    if len(robot_radii) <= 1:
        return 0.0
    return RIM_PER_ROBOT * float(sum(robot_radii)) / (2 * math.pi)


def rim_capacity(target_radius: float, robot_radius: float) -> int:
    """About how many robots of ``robot_radius`` [m] park on the rim of a target of ``target_radius`` [m]."""
    if robot_radius <= 0:
        return 1 << 30
    return int(2 * math.pi * target_radius / (RIM_PER_ROBOT * robot_radius))


def _tight_pairs(positions: np.ndarray, radii: np.ndarray, robot_radius: float):
    """(a (P,), b (P,), distance (P,) [m]) the pairs of targets whose parked robots may leave less than a robot's
    width between them, and the distance between their centres.

    A robot parks anywhere in its target's circle, so two robots parked on targets a and b leave a gap of at least
    |p_a − p_b| − R_a − R_b − 2r; a robot of radius r passes when that is 2r or more."""
    if len(positions) < 2:
        empty = np.empty(0, np.intp)
        return empty, empty, np.empty(0)
    width = 2 * robot_radius
    reach = 2 * width + 2 * float(radii.max())       # farther apart than this, any two targets leave room
    a, b = cKDTree(positions).query_pairs(reach, output_type="ndarray").T
    distance = np.hypot(*(positions[a] - positions[b]).T)
    tight = distance - radii[a] - radii[b] - width < width
    return a[tight], b[tight], distance[tight]


def spaced_targets(positions: np.ndarray, radii: np.ndarray, robots_per_target: np.ndarray,
                   robot_radius: float) -> np.ndarray:
    """(T,) bool: the targets where a robot parks alone and leaves room for any robot to pass between it and the
    robot parked on any other target.

    positions (T, 2) [m], radii (T,) [m], robots_per_target (T,) int, robot_radius [m] the largest robot's
    (``_tight_pairs`` says when robots pass). A target shared by several robots fills from its rim
    (``rim_capacity``), so it is never spaced.
    """
    positions = np.asarray(positions, float).reshape(-1, 2)
    a, b, _ = _tight_pairs(positions, np.asarray(radii, float), robot_radius)
    return _alone(np.asarray(robots_per_target), a, b)


def _alone(robots_per_target: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(T,) bool: the targets for one robot at most that are in none of the tight pairs (a, b)."""
    spaced = robots_per_target <= 1
    spaced[a] = False
    spaced[b] = False
    return spaced


def open_targets(positions: np.ndarray, radii: np.ndarray, robots_per_target: np.ndarray,
                 robot_radius: float) -> np.ndarray:
    """(T,) bool: the targets that every order of parking leaves open to their robots: the spaced ones, and those
    of the chains of packed targets.

    Packed targets too close for a robot to pass between their parked robots (``_tight_pairs``) join into
    clusters. A cluster is a chain, a row or a ring of targets, when each of its targets is for one robot at most
    and has at most two such neighbours, whose parked robots leave it a way in. A neighbour's robot parks
    anywhere in its circle, so at least D = |p_a − p_b| − R_b from the target's centre; a robot of radius r
    coming straight at the centre passes it only at an angle of asin(2r / D) or more from its direction. Each
    neighbour closes a sector of twice that, and the two sectors must not close the whole circle. In a chain no
    order of parking walls a target in. In a lattice it does: a target whose four neighbours fill first cannot
    be reached, so there the order in which robots arrive decides who gets home.
    """
    positions = np.asarray(positions, float).reshape(-1, 2)
    radii = np.asarray(radii, float)
    per_target = np.asarray(robots_per_target)
    a, b, distance = _tight_pairs(positions, radii, robot_radius)
    spaced = _alone(per_target, a, b)
    n = len(positions)
    if len(a) == 0:
        return spaced
    ends = np.concatenate([a, b])
    nearest = np.concatenate([distance - radii[b], distance - radii[a]])      # D, seen from a, then from b
    closed = 2 * np.arcsin(np.minimum(1.0, 2 * robot_radius / np.maximum(nearest, 1e-12)))
    degree = np.bincount(ends, minlength=n)
    sector = np.bincount(ends, weights=closed, minlength=n)
    link = (degree <= 2) & (sector < 2 * np.pi) & (per_target <= 1)
    _, cluster = connected_components(coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n)), directed=False)
    broken = np.bincount(cluster, weights=~link, minlength=cluster.max() + 1) > 0
    return spaced | ~broken[cluster]
