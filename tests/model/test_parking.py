"""A target's rim room, by hand."""

import math

import pytest

from robpath.model.parking import RIM_PER_ROBOT, rim_capacity, rim_room_radius


def test_the_rim_room_of_hand_worked_cases():
    # 31 robots of 0.25 m need 31 * 3.4 * 0.25 = 26.35 m of rim: a radius of 26.35 / 2π = 4.194 m
    assert rim_room_radius([0.25] * 31) == pytest.approx(26.35 / (2 * math.pi))
    assert rim_capacity(1.0, 0.25) == 7                  # 2π / 0.85 = 7.39
    assert rim_capacity(9.0, 0.2) == 83                  # swarm.yaml's t-low takes its 81
    assert rim_room_radius([]) == 0.0
    assert rim_room_radius([0.3]) == 0.0                 # a lone robot enters anywhere: no rim to share
    assert rim_room_radius([0.3, 0.3]) == pytest.approx(2 * 3.4 * 0.3 / (2 * math.pi))
    r = rim_room_radius([0.3] * 40)
    assert rim_capacity(r + 1e-9, 0.3) == 40 and RIM_PER_ROBOT == 3.4
