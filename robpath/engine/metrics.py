"""Run metrics: arrivals, collision episodes, minimum clearances, path lengths."""

from __future__ import annotations

import numpy as np

CONTACT_TOLERANCE = 1e-9   # [m] overlap smaller than this is round-off, not a collision


class Metrics:
    """Accumulates what ``robpath run --json`` reports. Collisions are counted once per contact episode:
    a robot–obstacle pair or a robot–robot pair that starts to overlap, not every step that it stays so."""

    def __init__(self, n_robots: int):
        self.n = n_robots
        self.robot_obstacle = 0
        self.robot_robot = 0
        self.min_obstacle_clearance = np.inf
        self.min_robot_clearance = np.inf
        self._obstacle_contacts = np.empty(0, np.int64)
        self._robot_contacts = np.empty(0, np.int64)
        self.path_length = np.zeros(n_robots)

    def record_contacts(self, obs_robot, obs_index, obs_clearance, n_obstacles, pair_i, pair_j, pair_clearance,
                        outside_world) -> tuple[np.ndarray, np.ndarray]:
        """Update from one state. Clearances are rim to boundary / rim to rim [m].

        Returns the robots that started a new collision in this state, with obstacle (first) and robot partners.
        """
        if len(obs_clearance):
            self.min_obstacle_clearance = min(self.min_obstacle_clearance, float(obs_clearance.min()))
        if len(pair_clearance):
            self.min_robot_clearance = min(self.min_robot_clearance, float(pair_clearance.min()))
        hit = obs_clearance < -CONTACT_TOLERANCE
        keys = np.concatenate([obs_robot[hit] * (n_obstacles + 1) + obs_index[hit],
                               np.flatnonzero(outside_world) * (n_obstacles + 1) + n_obstacles])
        new_obs = _not_in(keys, self._obstacle_contacts)
        self.robot_obstacle += len(new_obs)
        self._obstacle_contacts = keys
        touch = pair_clearance < -CONTACT_TOLERANCE
        rkeys = pair_i[touch].astype(np.int64) * self.n + pair_j[touch]
        new_rr = _not_in(rkeys, self._robot_contacts)
        self.robot_robot += len(new_rr)
        self._robot_contacts = rkeys
        return new_obs // (n_obstacles + 1), np.concatenate([new_rr // self.n, new_rr % self.n])


def _not_in(keys: np.ndarray, known: np.ndarray) -> np.ndarray:
    """The keys not among ``known``; without np.isin when either is empty (no contacts: almost every step)."""
    if len(keys) == 0 or len(known) == 0:
        return keys
    return keys[~np.isin(keys, known)]
