"""Moving obstacles: where each one is after t seconds of its ``motion``."""

from __future__ import annotations

import numpy as np

from robpath.model.obstacles import PathMotion, VelocityMotion


class ObstacleMotion:
    """Integrates the motions of the moving obstacles; obstacle k is at ``start + offset[k]``.

    velocity motions bounce off the world border (their bounding box is kept inside it); path motions follow
    their waypoints, anchored at the obstacle's start (the path's first point is where the obstacle starts).
    """

    def __init__(self, motions: list, bounds: np.ndarray, world_size: tuple[float, float]):
        """motions : per obstacle a Motion or None; bounds : (M, 4) start bounding boxes [m]."""
        self.motions = list(motions)
        self.bounds = np.asarray(bounds, dtype=float).reshape(-1, 4)
        self.world = np.asarray(world_size, dtype=float)
        self.offset = np.zeros((len(self.motions), 2))
        self.velocity = np.array([m.velocity if isinstance(m, VelocityMotion) else (0.0, 0.0)
                                  for m in self.motions], dtype=float).reshape(-1, 2)
        self.moving = [k for k, m in enumerate(self.motions) if m is not None]
        self.time = 0.0

    def advance(self, dt: float) -> list[tuple[int, float, float]]:
        """Advance by dt [s]; returns (obstacle, dx, dy) for each obstacle that moved."""
        self.time += dt
        moved = []
        for k in self.moving:       # a loop over the few moving obstacles, not over robots
            motion = self.motions[k]
            if isinstance(motion, VelocityMotion):
                new = self.offset[k] + self.velocity[k] * dt
                lo = self.bounds[k, :2] + new
                hi = self.bounds[k, 2:] + new
                for axis in range(2):
                    if lo[axis] < 0 or hi[axis] > self.world[axis]:
                        self.velocity[k, axis] = -self.velocity[k, axis]
                        new[axis] = self.offset[k, axis] + self.velocity[k, axis] * dt
            else:
                new = path_position(motion, self.time) - np.asarray(motion.path[0], dtype=float)
            delta = new - self.offset[k]
            if delta.any():
                self.offset[k] = new
                moved.append((k, float(delta[0]), float(delta[1])))
        return moved


def path_position(motion: PathMotion, t: float) -> np.ndarray:
    """Position [m] after t [s] along the waypoints at constant speed; looped or stopping at the end."""
    pts = np.asarray(motion.path, dtype=float)
    if motion.loop:
        pts = np.vstack([pts, pts[:1]])
    seg = np.diff(pts, axis=0)
    lengths = np.hypot(seg[:, 0], seg[:, 1])
    total = lengths.sum()
    if total <= 0 or motion.speed <= 0:
        return pts[0]
    s = motion.speed * t
    s = s % total if motion.loop else min(s, total)
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    i = int(np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1))
    frac = (s - cum[i]) / lengths[i] if lengths[i] > 0 else 0.0
    return pts[i] + frac * seg[i]
