"""Robot placement: groups expanded clear of obstacles, of each other and of every explicit robot."""

import numpy as np
import pytest

from robpath.errors import ScenarioError
from robpath.model import RectObstacle, RobotGroup, RobotSpec, Scenario, Target, World
from robpath.model.placement import expand_robots


def _min_gap(robots):
    xy = np.array([r.position for r in robots])
    r = np.array([r.radius for r in robots])
    d = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1)) - r[:, None] - r[None, :]
    np.fill_diagonal(d, np.inf)
    return d.min()


def test_group_keeps_clear_of_an_explicit_robot_listed_after_it():
    scenario = Scenario(world=World(20, 20), robots=(RobotGroup("grid", 4, (0, 0, 4, 4)),
                                                     RobotSpec("late", (1, 1))))
    robots = expand_robots(scenario)
    assert [r.id for r in robots] == ["g1-1", "g1-2", "g1-3", "g1-4", "late"]
    assert _min_gap(robots) > 0


def test_random_group_with_mixed_radii_never_overlaps():
    scenario = Scenario(world=World(30, 30), robots=(RobotSpec("big", (15, 15), radius=2.0),
                                                     RobotGroup("random", 300, (0, 0, 30, 30), radius=0.3)),
                        obstacles=(RectObstacle(id="o1", center=(5, 5), size=(4, 4)),))
    robots = expand_robots(scenario)
    assert len(robots) == 301 and _min_gap(robots) > 0
    xy = np.array([r.position for r in robots[1:]])
    inside_box = (np.abs(xy[:, 0] - 5) < 2 + 0.3) & (np.abs(xy[:, 1] - 5) < 2 + 0.3)
    assert not inside_box.any()


def test_an_area_too_small_is_refused_with_the_count_it_holds():
    scenario = Scenario(world=World(20, 20), robots=(RobotGroup("random", 2000, (0, 0, 20, 20)),))
    with pytest.raises(ScenarioError, match=r"robots\[0\].*expected room for 2000 robots.*found room for \d+"):
        expand_robots(scenario)


def test_a_grid_of_mass_points_in_a_blocked_area_is_refused():
    scenario = Scenario(world=World(20, 20), robots=(RobotGroup("grid", 50, (1, 1, 3, 3), radius=0.0),),
                        obstacles=(RectObstacle(id="o1", center=(2, 2), size=(2.5, 2.5)),))
    with pytest.raises(ScenarioError, match="found room for 0"):
        expand_robots(scenario)


def test_nearest_target_is_assigned_and_kept_explicit_targets_win():
    scenario = Scenario(world=World(20, 20), robots=(RobotSpec("a", (2, 2)), RobotSpec("b", (2, 3), target="far")),
                        targets=(Target("near", (4, 4)), Target("far", (18, 18))))
    assert [r.target for r in expand_robots(scenario)] == ["near", "far"]
