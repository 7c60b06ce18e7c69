"""How many robots a target can take: arrived robots park where they enter its circle, so a target fills from its
rim, and once the rim is full the robots still coming find no way in.

Each parked robot takes about 1.7 diameters of the rim (it stops on entering, and the next one needs a gap to pass
it), so a target of radius R takes about 2πR / (3.4 r) robots of radius r. The factor sits between what runs show:
a 1 m target takes 5 to 7 robots of 0.25 m out of 31 sent (2πR / 3.4r = 7), and the 9 m target of ``swarm.yaml``
takes all 81 robots of 0.2 m sent to it (83).

Targets for one robot each can be packed too: when the robots parked on two neighbouring targets leave a gap
narrower than a robot, the parked robots are a wall, and a target whose neighbours fill first cannot be reached
(``spaced_targets``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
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


def spaced_targets(positions: np.ndarray, radii: np.ndarray, robots_per_target: np.ndarray,
                   robot_radius: float) -> np.ndarray:
    """(T,) bool: the targets where a robot parks alone and leaves room for any robot to pass between it and the
    robot parked on any other target.

    positions (T, 2) [m], radii (T,) [m], robots_per_target (T,) int, robot_radius [m] the largest robot's. A robot
    parks anywhere in its target's circle, so two robots parked on targets a and b leave a gap of at least
    |p_a − p_b| − R_a − R_b − 2r; a robot of radius r passes when that is 2r or more. A target shared by several
    robots fills from its rim (``rim_capacity``), so it is never spaced.
    """
    positions = np.asarray(positions, float).reshape(-1, 2)
    radii = np.asarray(radii, float)
    spaced = np.asarray(robots_per_target) <= 1
    if len(positions) < 2:
        return spaced
    width = 2 * robot_radius
    reach = 2 * width + 2 * float(radii.max())       # farther apart than this, any two targets leave room
    a, b = cKDTree(positions).query_pairs(reach, output_type="ndarray").T
    gap = np.hypot(*(positions[a] - positions[b]).T) - radii[a] - radii[b] - width
    tight = gap < width
    spaced[a[tight]] = False
    spaced[b[tight]] = False
    return spaced
