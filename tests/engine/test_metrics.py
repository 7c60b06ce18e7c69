"""Collision episodes: a contact is counted when it starts, not on every step that it lasts."""

import numpy as np

from robpath.engine.metrics import Metrics

NONE = np.empty(0, np.intp)
NO_CLEARANCE = np.empty(0)


def record(m: Metrics, obstacle_hits=(), robot_hits=(), outside=()):
    """One state of 3 robots and 2 obstacles: (robot, obstacle) and (i, j) pairs in contact, robots outside."""
    obs_robot = np.array([r for r, _ in obstacle_hits] + [0], np.intp)          # plus one pair clear of contact
    obs_index = np.array([o for _, o in obstacle_hits] + [1], np.intp)
    obs_clear = np.array([-0.01] * len(obstacle_hits) + [0.5])
    pair_i = np.array([i for i, _ in robot_hits] + [1], np.intp)
    pair_j = np.array([j for _, j in robot_hits] + [2], np.intp)
    pair_clear = np.array([-0.02] * len(robot_hits) + [0.3])
    out = np.zeros(3, bool)
    out[list(outside)] = True
    return m.record_contacts(obs_robot, obs_index, obs_clear, 2, pair_i, pair_j, pair_clear, out)


def test_a_contact_counts_once_per_episode():
    m = Metrics(3)
    new_obs, new_rr = record(m)
    assert len(new_obs) == len(new_rr) == 0 and m.robot_obstacle == m.robot_robot == 0
    new_obs, new_rr = record(m, obstacle_hits=[(0, 1)], robot_hits=[(0, 2)])
    assert new_obs.tolist() == [0] and sorted(new_rr.tolist()) == [0, 2]
    assert (m.robot_obstacle, m.robot_robot) == (1, 1)
    new_obs, new_rr = record(m, obstacle_hits=[(0, 1), (2, 0)], robot_hits=[(0, 2)])     # both last; one more
    assert new_obs.tolist() == [2] and len(new_rr) == 0
    assert (m.robot_obstacle, m.robot_robot) == (2, 1)
    record(m)                                                                        # all contacts end
    new_obs, new_rr = record(m, obstacle_hits=[(0, 1)], robot_hits=[(0, 2)])         # and start again
    assert (m.robot_obstacle, m.robot_robot) == (3, 2)
    assert m.min_obstacle_clearance == -0.01 and m.min_robot_clearance == -0.02


def test_leaving_the_world_is_a_contact_with_its_border():
    m = Metrics(3)
    assert record(m, outside=[1])[0].tolist() == [1]
    assert len(record(m, outside=[1])[0]) == 0
    assert m.robot_obstacle == 1
