"""A target's room for the robots sent to it, and which targets are spaced and open, by hand."""

import math

import numpy as np
import pytest

from robpath.model.parking import RIM_PER_ROBOT, ROOM_FILL, room_capacity, room_radius


def test_the_room_of_a_shared_target_by_hand():
    # robots sharing a target settle toward its centre: 31 robots of 0.25 m fill 0.2 of (R / r)² at
    # R = 0.25 · √(31 / 0.2) = 3.112 m, less than the 31 · 3.4 · 0.25 / 2π = 4.194 m of rim they took when they
    # parked on it
    assert room_radius([0.25] * 31) == pytest.approx(0.25 * math.sqrt(31 / 0.2))
    # five robots ask less of the rim: 5 · 3.4 · 0.25 / 2π = 0.676 m, against 1.25 m by their areas
    assert room_radius([0.25] * 5) == pytest.approx(5 * 3.4 * 0.25 / (2 * math.pi))
    assert room_capacity(1.0, 0.25) == 7                 # by the rim: 2π / 0.85 = 7.39 (by area: 0.2 · 16 = 3.2)
    assert room_capacity(9.0, 0.2) == 405                # by area: swarm.yaml's t-low takes its 81 with room to spare
    assert room_radius([]) == 0.0
    assert room_radius([0.3]) == 0.0                     # a lone robot enters anywhere: no room to share
    assert room_radius([0.3, 0.5]) == pytest.approx(3.4 * 0.8 / (2 * math.pi))
    assert room_radius([0.5] * 40) == pytest.approx(math.sqrt(40 * 0.25 / 0.2))     # by their areas
    for k in (2, 5, 16, 17, 18, 40, 1000):
        r = room_radius([0.3] * k)
        assert room_capacity(r + 1e-9, 0.3) >= k, k
    assert ROOM_FILL == 0.2 and RIM_PER_ROBOT == 3.4
    assert room_capacity(1.0, 0.0) > 10 ** 9             # mass points: no limit


# Robots of 1.5 m on targets of 0.5 m, as in the crowd benchmark: two targets 5 m apart leave their parked robots
# 5 − 1 − 3 = 1 m, too little for a 3 m robot, so they are packed; 8 m apart they are spaced.
R_TARGET, R_ROBOT = 0.5, 1.5


def _open(positions, per_target=None):
    from robpath.model.parking import open_targets

    positions = np.asarray(positions, float)
    per = np.ones(len(positions), int) if per_target is None else np.asarray(per_target)
    return open_targets(positions, np.full(len(positions), R_TARGET), per, R_ROBOT)


def _ring(n: int, chord: float, centre=(0.0, 0.0)):
    radius = chord / (2 * math.sin(math.pi / n))
    angle = 2 * np.pi * np.arange(n) / n
    return np.column_stack([np.cos(angle), np.sin(angle)]) * radius + centre


def _lattice(cols: int, rows: int, spacing: float, origin=(0.0, 0.0)):
    xs, ys = np.meshgrid(np.arange(cols) * spacing, np.arange(rows) * spacing)
    return np.column_stack([xs.ravel(), ys.ravel()]) + origin


def test_a_ring_and_a_row_of_packed_targets_are_open():
    """Twelve targets on a ring, 5 m apart along it: each has two packed neighbours (the next but one is 9.66 m
    away, spaced), whose robots park at least 5 − 0.5 = 4.5 m from its centre, and each closes 2·asin(3 / 4.5) =
    83.6° of the ways in, 167.2° of 360° in all. A row's end has one neighbour. No order of parking walls a robot
    out of its target."""
    ring = _ring(12, 5.0)
    assert np.hypot(*(ring[2] - ring[0])) == pytest.approx(9.659, abs=1e-3)
    assert _open(ring).all()
    assert _open(_lattice(4, 1, 5.0)).all()


def test_the_five_robot_room_s_row_of_targets_is_open():
    """scenarios/real_five_robots.yaml: targets of 0.4 m, 1 m apart, for robots of 0.25 m. Two robots parked on
    neighbours may leave 1 − 0.8 − 0.5 = −0.3 m, so the row is packed; but they park at least 0.6 m from the
    middle target's centre, and each closes 2·asin(0.5 / 0.6) = 112.9°, 225.9° in all."""
    from robpath.model.parking import open_targets, spaced_targets

    row = _lattice(5, 1, 1.0)
    args = (row, np.full(5, 0.4), np.ones(5, int), 0.25)
    assert not spaced_targets(*args).any()
    assert open_targets(*args).all()


def test_a_lattice_of_packed_targets_is_not_open_not_even_at_its_corners():
    """3 × 4 targets 5 m apart (the doorway's): the two inner ones have four packed neighbours and are walled in
    once those fill, so the order of parking matters for the whole cluster, corners included."""
    assert not _open(_lattice(3, 4, 5.0)).any()


def test_a_chain_is_not_open_when_its_neighbours_nearly_touch_or_a_target_is_shared():
    """3.5 m apart, two parked neighbours may stand 3 m from the middle target's centre, no more than the 3 m
    between the centres of two robots touching: each closes 180°, and together they wall it in. A target two robots share fills from its rim, which
    makes its whole row a matter of order."""
    assert not _open(_lattice(3, 1, 3.5)).any()
    assert not _open(_lattice(4, 1, 5.0), per_target=[1, 2, 1, 1]).any()


def test_spaced_targets_are_open_and_each_cluster_is_judged_alone():
    ring, lattice = _ring(12, 5.0), _lattice(3, 4, 5.0, origin=(100.0, 0.0))
    lone = np.array([[0.0, 100.0], [8.0, 100.0]])                 # 8 m apart: spaced
    found = _open(np.concatenate([ring, lattice, lone]))
    assert found.tolist() == [True] * 12 + [False] * 12 + [True, True]
    assert _open(lone[:1]).tolist() == [True]
