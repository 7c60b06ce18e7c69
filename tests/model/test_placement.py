"""Robot placement: groups expanded clear of obstacles, of each other and of every explicit robot."""

import math
import time

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from robpath.errors import ScenarioError
from robpath.model import RectObstacle, RobotGroup, RobotSpec, Scenario, Target, World
from robpath.model.placement import expand_robots, room_bound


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
    # 1500 discs could be packed there (at most 1835), but darts thrown at random jam at about 1100
    scenario = Scenario(world=World(20, 20), robots=(RobotGroup("random", 1500, (0, 0, 20, 20)),))
    with pytest.raises(ScenarioError, match=r"robots\[0\].*expected room for 1500 robots.*found room for \d+"):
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


def test_room_bound_hand_worked():
    # a unit square holds the centres of four discs of radius 0.5 (its corners): 2/√3 + 2 + 1 = 4.15
    assert room_bound((0, 0, 1, 1), 0.5) == 4
    # a segment 10 long: 11 discs of diameter 1 in a row; 10/1 + 1 = 11
    assert room_bound((0, 0, 10, 0), 0.5) == 11
    assert room_bound((0, 0, 1, 1), 0.0) == math.inf and room_bound((2, 0, 1, 1), 0.5) == 0


@given(st.floats(0.5, 30), st.floats(0.5, 30), st.floats(0.05, 2.0), st.integers(1, 400))
@settings(max_examples=60, deadline=None)
@example(w=7.0, h=1.0, radius=1.0, count=1)        # a disc wider than its area: its centre still fits
def test_room_bound_never_refuses_what_the_grid_places(w, h, radius, count):
    scenario = Scenario(world=World(40, 40), robots=(RobotGroup("grid", count, (1, 1, 1 + w, 1 + h),
                                                                radius=radius),))
    # where a centre may lie: the area, kept a radius inside the world (a disc may reach out of the area)
    box = (max(1, radius), max(1, radius), min(1 + w, 40 - radius), min(1 + h, 40 - radius))
    try:
        placed = len(expand_robots(scenario))
    except ScenarioError as err:
        assert "found room for" in str(err) or "can fit" in str(err)
        if "can fit" in str(err):           # refused by the bound: then the grid must not place them all
            assert count > room_bound(box, radius)
        return
    assert placed == count <= room_bound(box, radius)


def test_a_million_robots_that_cannot_fit_are_refused_at_once():
    scenario = Scenario(world=World(100, 100), robots=(RobotGroup("random", 1_000_000, (0, 0, 100, 100)),),
                        targets=(Target("t", (50, 50)),))
    start = time.perf_counter()
    with pytest.raises(ScenarioError, match=r"room for 1000000 robots of radius 0.25.*at most 46126 can fit"):
        expand_robots(scenario)
    assert time.perf_counter() - start < 5          # before: 28-31 s, 8.5 GB, then std::bad_alloc


def test_overlapping_groups_count_the_robots_already_there():
    # centres lie in [0.25, 10]²: 2·9.75²/(√3·0.5²) + 2·9.75/0.5 + 1 = 479 discs of radius 0.25 at most, so the
    # second group of 300 cannot fit beside the first
    groups = tuple(RobotGroup("grid", 300, (0, 0, 10, 10)) for _ in range(3))
    with pytest.raises(ScenarioError, match=r"robots\[1\].*at most 179 can fit there beside the 300 robots"):
        expand_robots(Scenario(world=World(20, 20), robots=groups))


def test_group_targets_are_the_nearest_as_for_single_robots():
    targets = tuple(Target(f"t{k}", (float(x), float(y))) for k, (x, y) in enumerate([(2, 2), (18, 18), (2, 18)]))
    robots = expand_robots(Scenario(world=World(20, 20), robots=(RobotGroup("random", 200, (0, 0, 20, 20)),),
                                    targets=targets))
    xy = np.array([r.position for r in robots])
    txy = np.array([t.position for t in targets])
    nearest = np.argmin(((xy[:, None] - txy[None]) ** 2).sum(-1), axis=1)
    assert [r.target for r in robots] == [targets[k].id for k in nearest]


def test_a_radius_so_small_that_its_square_underflows_places_like_a_mass_point():
    """Found by the round-trip property: a radius of 3e-242 m made d² exactly 0 in the room bound and the
    random group's fill, a ZeroDivisionError instead of a placement."""
    from robpath.io import parse_scenario
    text = ("{version: 1, world: {width: 90, height: 70}, robot_defaults: {radius: 3.3e-242},"
            " robots: [{group: grid, count: 3, area: [2, 22, 40, 30]}, {group: random, count: 3, area: [50, 5, 80, 20]}]}")
    assert len(expand_robots(parse_scenario(text))) == 6


def test_a_grid_fits_where_only_a_lattice_of_oblong_cells_holds_it():
    """20 robots of radius 0.3 dragged over 3.05 × 3.30 m in the window were refused with "found room for 0":
    the grid tried square cells only, from 5 columns (0.61 m, under the 0.63 m a robot needs) upward. Four columns
    0.76 m apart and five rows 0.66 m apart hold them."""
    area = (0.5082352941176471, 4.218352941176471, 3.55764705882353, 7.521882352941177)
    scenario = Scenario(world=World(8, 8, True), robots=(RobotGroup("grid", 20, area, radius=0.3),))
    robots = expand_robots(scenario)
    xy = np.array([r.position for r in robots])
    assert len(robots) == 20 and _min_gap(robots) >= 0.6 * 0.05
    assert len(np.unique(xy[:, 0].round(6))) == 4 and len(np.unique(xy[:, 1].round(6))) == 5
    assert (xy >= np.array(area[:2])).all() and (xy <= np.array(area[2:])).all()


def test_a_refused_area_is_named_in_millimetres_not_in_sixteen_digits():
    area = (0.5082352941176471, 4.218352941176471, 1.55764705882353, 5.221882352941177)
    scenario = Scenario(world=World(8, 8), robots=(RobotGroup("grid", 9, area, radius=0.3),))
    with pytest.raises(ScenarioError) as err:
        expand_robots(scenario)
    assert "[0.508, 4.218, 1.558, 5.222]" in str(err.value), str(err.value)


def test_a_grid_too_dense_for_its_area_is_refused_with_the_count_a_grid_holds_there():
    """30 robots of radius 0.25 asked as a grid of a 3 m × 3 m area, seen in the window: refused with "found room
    for 0", though a grid of 25 fits there (cells at least 1.05 diameters apart: five by five)."""
    area = (16.281, 1.848, 19.278, 4.844)
    grid = Scenario(world=World(40, 30, True), robots=(RobotGroup("grid", 25, area, radius=0.25),))
    assert len(expand_robots(grid)) == 25
    with pytest.raises(ScenarioError, match="found room for 25;"):
        expand_robots(grid.with_(robots=(RobotGroup("grid", 30, area, radius=0.25),)))
