"""How many robots a target can take, and which targets are spaced and open.

Robots sharing a target settle toward its centre before they park (``Simulation._settling``): each goes on
inside the circle until it stops coming nearer the centre (robots parked deeper hold it), so the target fills
from the middle. They park where they stop, not packed tight, and ROOM_FILL of (R / r)² is room for them, R the
target's radius and r the robots'. Measured: 30 robots of 0.25 m sent from one side of an open world all got into
targets of 2.0 and 2.5 m (0.47 and 0.30 of (R / r)²), 100 into 4.0, 4.5 and 6.0 m (0.39, 0.31, 0.17), slowly,
the last after 6,200 to 7,000 steps, while 1.6 m (0.73) left 2 of 30 out for 12,000 steps; in the SLAM office of
``tools/make_slam_map.py`` targets of 1.5 m (0.28, for 20 robots of 0.2 m) left 8 of 40 out for 20,000 steps and
2.0 m (0.2) took all 40 in 3,683. When robots parked where they entered, a target filled from its rim and took
about 2πR / (3.4 r) of them.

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

ROOM_FILL = 0.2              # the share of (R / r)² the robots sharing a target of radius R fill
RIM_PER_ROBOT = 3.4          # rim length a robot parked on the rim took, in robot radii
ROUND_OFF = 1e-9             # relative slack when a radius or a count is compared with what it needs


def room_radius(robot_radii: Sequence[float]) -> float:
    """[m] the smallest target radius with room for robots of these radii (0 for none, and for one: a lone robot
    arrives as its centre enters the circle, so any radius takes it): by their areas, √(Σ r² / ROOM_FILL), or by
    the rim they took when they parked on it, RIM_PER_ROBOT · Σ r / 2π, whichever is smaller. Settling only leaves
    the rim freer, so a rim with room for them all still takes them; beyond about 17 robots their areas ask less."""
    if len(robot_radii) <= 1:
        return 0.0
    by_area = math.sqrt(sum(r * r for r in robot_radii) / ROOM_FILL)
    by_rim = RIM_PER_ROBOT * float(sum(robot_radii)) / (2 * math.pi)
    return min(by_area, by_rim)


def room_capacity(target_radius: float, robot_radius: float) -> int:
    """About how many robots of ``robot_radius`` [m] a target of ``target_radius`` [m] takes (``room_radius``)."""
    if robot_radius <= 0:
        return 1 << 30
    room = max(ROOM_FILL * (target_radius / robot_radius) ** 2,
               2 * math.pi * target_radius / (RIM_PER_ROBOT * robot_radius))
    return int(room * (1 + ROUND_OFF))      # 20 robots of 0.2 m fit 2 m, not 19.99999999999999 of them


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
    (``_tight_pairs`` says when robots pass). A target shared by several robots is never spaced: its robots
    park all over it (``room_capacity``).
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
