"""Warnings about a valid scenario: a target without room for the robots sent to it."""

from robpath.io.advice import scenario_warnings
from robpath.model import RobotGroup, RobotSpec, Scenario, Target, World
from robpath.model.params import RobotDefaults


def _sent(count: int, radius: float, target_radius: float) -> Scenario:
    return Scenario(world=World(60.0, 40.0), robot_defaults=RobotDefaults(radius=radius),
                    robots=(RobotGroup("grid", count, (2.0, 2.0, 20.0, 38.0), target="t1"),),
                    targets=(Target("t1", (50.0, 20.0), target_radius),))


def test_a_target_without_room_for_its_robots_is_named_with_the_room_it_has_and_needs():
    (warning,) = scenario_warnings(_sent(31, 0.25, 1.0))
    assert warning.startswith("targets[0].radius: warning: target 't1' (radius 1 m) has room for about 7 robots "
                              "of radius 0.25 m, and 31 are sent to it; the last may not get in. Make its radius "
                              "at least 3.11 m"), warning


def test_a_target_with_just_the_room_its_robots_need_is_not_warned_about():
    """20 robots of 0.2 m need 2 m, which the SLAM example's targets have; √(20 · 0.04 / 0.2) is 2.0000000000000004
    in floating point, and the window showed two warnings for them."""
    assert scenario_warnings(_sent(20, 0.2, 2.0)) == []
    assert scenario_warnings(_sent(20, 0.2, 1.9)) != []


def test_a_lone_robot_needs_no_room():
    scenario = Scenario(world=World(10.0, 10.0), robots=(RobotSpec("r1", (1.0, 1.0), target="t1"),),
                        targets=(Target("t1", (8.0, 8.0), 0.01),))
    assert scenario_warnings(scenario) == []
