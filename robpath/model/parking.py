"""How many robots a target can take: arrived robots park where they enter its circle, so a target fills from its
rim, and once the rim is full the robots still coming find no way in.

Each parked robot takes about 1.7 diameters of the rim (it stops on entering, and the next one needs a gap to pass
it), so a target of radius R takes about 2πR / (3.4 r) robots of radius r. The factor sits between what runs show:
a 1 m target takes 5 to 7 robots of 0.25 m out of 31 sent (2πR / 3.4r = 7), and the 9 m target of ``swarm.yaml``
takes all 81 robots of 0.2 m sent to it (83).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

RIM_PER_ROBOT = 3.4          # rim length a parked robot takes, in robot radii


def rim_room_radius(robot_radii: Sequence[float]) -> float:
    """[m] the smallest target radius whose rim has room for robots of these radii (0 for none)."""
    return RIM_PER_ROBOT * float(sum(robot_radii)) / (2 * math.pi)


def rim_capacity(target_radius: float, robot_radius: float) -> int:
    """About how many robots of ``robot_radius`` [m] park on the rim of a target of ``target_radius`` [m]."""
    if robot_radius <= 0:
        return 1 << 30
    return int(2 * math.pi * target_radius / (RIM_PER_ROBOT * robot_radius))
